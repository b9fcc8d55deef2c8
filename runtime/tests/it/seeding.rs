//! Seeding (SI 2A) on a torus, whose metric is known: G11 = (R - r cos theta)^2, G22 = r^2.

use crate::support;

use peristome_runtime::{read_seeds_csv, seed_surface, SeedingError, Surface};
use support::torus::{config, Torus};

#[test]
fn spacing_follows_the_metric() {
    let (big, r, delta) = (1.3, 0.2, 0.01);
    let surface = Surface::new(config(big, r, ""), "torus.toml", &Torus).unwrap();
    let seeds = seed_surface(&surface, &Torus, delta, 1_000_000).unwrap();
    // Group by cross-section: theta starts at theta1, steps by delta / r, and stops at the
    // last value at or below theta2; the next section is delta / (R - r cos(theta_last)) on.
    let mut sections: Vec<Vec<f64>> = Vec::new();
    let mut s_values: Vec<f64> = Vec::new();
    for seed in &seeds {
        if s_values.last() != Some(&seed.s) {
            s_values.push(seed.s);
            sections.push(Vec::new());
        }
        sections.last_mut().unwrap().push(seed.theta);
    }
    assert_eq!(s_values[0], 0.0);
    for (k, thetas) in sections.iter().enumerate() {
        assert!((thetas[0] + 1.0).abs() < 1e-14);
        for w in thetas.windows(2) {
            assert!((w[1] - w[0] - delta / r).abs() < 1e-12);
        }
        let last = *thetas.last().unwrap();
        assert!(last <= 2.0 + 1e-14 && last + delta / r > 2.0 - 1e-14);
        let next = s_values[k] + delta / (big - r * last.cos());
        match s_values.get(k + 1) {
            Some(&s) => assert!((s - next).abs() < 1e-15),
            None => assert!(next > std::f64::consts::PI),
        }
    }
    assert!(sections.len() > 100);
}

#[test]
fn ribbed_surfaces_are_seeded_in_the_valleys_only() {
    let (big, omega) = (1.3, 20.0);
    let ribs = format!("[ribs]\nheight = 0.01\nwavenumber = {omega}\nsharpness = 4\n");
    let surface = Surface::new(config(big, 0.2, &ribs), "torus.toml", &Torus).unwrap();
    let seeds = seed_surface(&surface, &Torus, 0.02, 1_000_000).unwrap();
    let mut sections: Vec<f64> = seeds.iter().map(|p| p.s).collect();
    sections.dedup();
    // lambda = R s on a circle: valleys at s = (2n + 1) pi / (2 omega R).
    let count = (omega * big * std::f64::consts::PI / std::f64::consts::PI + 0.5).floor() as usize;
    assert_eq!(sections.len(), count);
    for (n, s) in sections.iter().enumerate() {
        let want = (2 * n + 1) as f64 * std::f64::consts::PI / (2.0 * omega * big);
        assert!((s - want).abs() < 1e-10, "section {n}: {s} vs {want}");
        assert!((omega * surface.arc_length.value(*s)).cos().abs() < 1e-9);
    }
}

#[test]
fn bad_spacing_and_degenerate_surfaces_are_errors() {
    let surface = Surface::new(config(1.3, 0.2, ""), "torus.toml", &Torus).unwrap();
    for delta in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            seed_surface(&surface, &Torus, delta, 10),
            Err(SeedingError::BadDelta(_))
        ));
    }
    // Too many seeds: the advice names a delta that was tried, and it does fit.
    let Err(SeedingError::TooMany {
        delta: 0.001,
        limit: 1000,
        advice,
    }) = seed_surface(&surface, &Torus, 0.001, 1000)
    else {
        panic!("not refused")
    };
    let advised: f64 = advice
        .strip_prefix("delta = ")
        .and_then(|a| a.strip_suffix(" fits"))
        .unwrap_or_else(|| panic!("{advice}"))
        .parse()
        .unwrap();
    let seeds = seed_surface(&surface, &Torus, advised, 1000).unwrap();
    assert!(seeds.len() <= 1000 && seeds.len() > 100, "{}", seeds.len());
    // A zero tube radius is refused when the config is read; built directly, the collapsed
    // surface is still caught by seeding.
    let mut collapsed = config(1.3, 0.2, "");
    collapsed
        .parameters
        .tables
        .insert("r0".into(), vec![0.0; 3]);
    let flat = Surface::new(collapsed, "torus.toml", &Torus).unwrap();
    let e = seed_surface(&flat, &Torus, 0.01, 1000).unwrap_err();
    assert!(
        matches!(e, SeedingError::Degenerate { which: "G22", .. }),
        "{e}"
    );
}

#[test]
fn seeds_read_from_csv_with_line_numbers_in_errors() {
    let surface = Surface::new(config(1.3, 0.2, ""), "torus.toml", &Torus).unwrap();
    let read = |text: &str| read_seeds_csv(&surface, text, "seeds.csv");
    let seeds = read("s,theta\n0.1, 0.2\n\n# a comment\n0.3,-0.4\n").unwrap();
    assert_eq!(seeds.len(), 2);
    assert_eq!((seeds[1].s, seeds[1].theta), (0.3, -0.4));
    let e = read("s,theta\n0.1,0.2\n0.3\n").unwrap_err().to_string();
    assert_eq!(e, "seeds.csv:3: expected two fields `s,theta`, found 1");
    let e = read("0.1,abc\n").unwrap_err().to_string();
    assert_eq!(e, "seeds.csv:1: theta `abc` is not a finite number");
    // The torus config runs s over [0, pi] and theta over [-1, 2].
    let e = read("s,theta\n0.1,0.2\n3.5,0.0\n").unwrap_err().to_string();
    assert!(
        e.starts_with("seeds.csv:3: s = 3.5 is off the surface"),
        "{e}"
    );
    let e = read("0.1,2.5\n").unwrap_err().to_string();
    assert!(
        e.starts_with("seeds.csv:1: theta = 2.5 is off the surface"),
        "{e}"
    ); // An empty file, a header alone, comments and blank lines alone: no seeds, an error.
    for empty in ["", "s,theta\n", "# nothing\n\n", "s,theta\n# none\n\n"] {
        let e = read(empty).unwrap_err();
        assert_eq!(
            e,
            SeedingError::NoSeeds {
                file: "seeds.csv".into()
            },
            "{empty:?}"
        );
        assert!(e
            .to_string()
            .starts_with("seeds.csv: no seeds: expected lines `s,theta`"));
    }
}

#[test]
fn too_many_valleys_are_refused_with_a_wavenumber_that_fits() {
    // Valleys at lambda = (2n + 1) pi / (2 omega) along lambda = R s, s in [0, pi]: about
    // omega R valleys (counted here by hand), each seeded at least once whatever delta.
    let (big, omega, limit) = (1.3, 2000.0, 1000);
    let ribs = |w: f64| format!("[ribs]\nheight = 0.0\nwavenumber = {w:?}\nsharpness = 4\n");
    let surface = Surface::new(config(big, 0.2, &ribs(omega)), "torus.toml", &Torus).unwrap();
    let valleys = (omega * big + 0.5).floor();
    assert!(valleys > limit as f64);
    let Err(SeedingError::TooMany { advice, .. }) = seed_surface(&surface, &Torus, 10.0, limit)
    else {
        panic!("not refused")
    };
    assert!(
        advice.contains(&format!("puts {valleys} valley cross-sections"))
            && advice.contains("a larger delta does not help"),
        "{advice}"
    );
    let most: f64 = advice
        .rsplit("at most ")
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|e| panic!("{advice}: {e}"));
    let fits = Surface::new(config(big, 0.2, &ribs(most)), "torus.toml", &Torus).unwrap();
    let seeds = seed_surface(&fits, &Torus, 10.0, limit).unwrap();
    assert!(
        seeds.len() <= limit && seeds.len() > limit / 4,
        "{}",
        seeds.len()
    );
}
