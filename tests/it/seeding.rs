//! Seeding the example preset with the generated peristome kernels.

use peristome::kernels::Peristome;
use peristome_runtime::{seed_surface, ModelConfig, Surface, SurfaceKernels};

#[test]
fn seeds_of_the_example_lie_on_the_surface_a_distance_delta_apart() {
    let (file, text) = peristome::presets::DEFAULT;
    let config = ModelConfig::parse(text, file).unwrap();
    let surface = Surface::new(config, file, &Peristome).unwrap();
    let delta = 0.02;
    let seeds = seed_surface(&surface, &Peristome, delta, 1_000_000).unwrap();
    assert!(seeds.len() > 500, "{} seeds", seeds.len());
    let mut jets = vec![0.0; surface.len()];
    for w in seeds.windows(2) {
        let (a, b) = (w[0], w[1]);
        surface.fill(a.s, &mut jets);
        let (t1, t2) = surface.edges(a.s);
        assert!(a.theta >= t1 - 1e-12 && a.theta <= t2 + 1e-12);
        if a.s == b.s {
            // Neighbours on a cross-section: the arc between them is delta to first order.
            let p = |t: f64| Peristome.position(&jets, a.s, t).cartesian;
            let (pa, pb) = (p(a.theta), p(b.theta));
            let chord =
                ((pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2) + (pa[2] - pb[2]).powi(2))
                    .sqrt();
            assert!(
                (chord - delta).abs() < 0.05 * delta,
                "chord {chord} at s = {}",
                a.s
            );
        }
    }
}

#[test]
fn measures_of_the_example_bound_every_width() {
    let (file, text) = peristome::presets::DEFAULT;
    let config = ModelConfig::parse(text, file).unwrap();
    let surface = Surface::new(config, file, &Peristome).unwrap();
    let m = peristome_runtime::measures(&surface, &Peristome, 65);
    let mut jets = vec![0.0; surface.len()];
    for i in 0..=500 {
        let s = std::f64::consts::PI * i as f64 / 500.0;
        let w = peristome_runtime::width(&surface, &Peristome, s, &mut jets);
        assert!(
            w >= m.min_width - 1e-12 && w <= m.max_width + 1e-12,
            "W({s}) = {w}, {m:?}"
        );
    }
    // y(s) = -1.5 cos(s): L = 3.
    assert!((m.length - 3.0).abs() < 1e-14);
    assert!(m.flaring > 1.0 && m.tilt == 0.5);
}

#[test]
fn ribbed_surfaces_are_seeded_where_the_rib_profile_is_lowest() {
    use peristome_runtime::{seed_surface_in, Valleys};
    let (file, text) = peristome::presets::DEFAULT;
    for (m, valleys, lowest) in [
        (1, Valleys::True, -1.0),
        (4, Valleys::True, 0.0),
        (40, Valleys::True, 0.0),
        (1, Valleys::Reference, 0.0),
    ] {
        let ribbed =
            format!("{text}\n[ribs]\nheight = 0.004\nwavenumber = 30.0\nsharpness = {m}\n");
        let config = ModelConfig::parse(&ribbed, file).unwrap();
        let surface = Surface::new(config, file, &Peristome).unwrap();
        let seeds = seed_surface_in(&surface, &Peristome, 0.1, 1_000_000, valleys).unwrap();
        let mut sections: Vec<f64> = seeds.iter().map(|s| s.s).collect();
        sections.dedup();
        assert!(
            sections.len() > 10,
            "m = {m}: {} cross-sections",
            sections.len()
        );
        for s in sections {
            // The rib term's factor cos(omega lambda)^m at the seeded cross-section, lowest
            // there: -1 for odd m, 0 for even m (the reference's rule puts odd m at 0).
            let c = (30.0 * surface.arc_length.value(s)).cos();
            let profile = c.powi(m);
            assert!(
                (profile - lowest).abs() < 1e-6,
                "m = {m}, {valleys:?}: cos^m = {profile} at s = {s}"
            );
        }
    }
}
