//! The index page of `peristome reproduce`: a caption for each figure, written from the
//! numbers of the run beside what the reference says, as Markdown and HTML.

use super::*;

/// What the index says about the run as a whole.
pub(super) struct Header {
    pub(super) config: String,
    /// The hashes, the build, delta and the tolerances of every study here.
    pub(super) provenance: Provenance,
    /// The command line of this run.
    pub(super) command: String,
    pub(super) timings: Vec<(&'static str, f64)>,
}

pub(super) fn first_last<T>(items: &[T]) -> (&T, &T) {
    (&items[0], &items[items.len() - 1])
}

/// The sentence on error bars of a capture figure: what they are, and their size at the
/// first and last step of `rows`.
fn error_bars(rows: &[&Row]) -> String {
    let (a, b) = first_last(rows);
    format!(
        "Error bars: one binomial standard error, 100 sqrt(p (1 - p) / n) for a fraction p of \
         the step's own n seeds (+- {:.2} points on the fall-in at the first step, +- {:.2} at \
         the last); they leave out the discretisation error of the seed lattice.",
        a.percent_in_error, b.percent_in_error
    )
}

pub(super) fn surface_figure(label: &str, mu: f64) -> Figure {
    Figure {
        title: "The surface: four views, coloured by F/N".into(),
        image: "surface/surface.png".into(),
        vector: false,
        caption: format!(
            "Not a figure of the reference: the surface of {label}, both halves, in the views of \
             the reference's photographs of pitchers (from above, from the side, from the front \
             and an oblique 3/4 view), shaded (Lambert light with some ambient), coloured by the \
             dry-friction ratio F/N = sqrt(1 - (e_z.n)^2) / |e_z.n| (SI 2B): a point is stable \
             at rest where F/N < mu = {mu}; the colour bar ends at 2 mu, and an arrow on it \
             marks the parts beyond. `peristome surface CONFIG --out DIR --colour-by \
             height|friction|stable|outcome` draws the same views."
        ),
        data: vec![],
    }
}

pub(super) fn flaring_figure(rows: &[Row], args: &Args) -> Figure {
    let (a, b) = first_last(rows);
    Figure {
        title: "Flaring: capture and stability against the flaring scale".into(),
        image: "flaring/sweep.png".into(),
        vector: true,
        caption: format!(
            "The flaring study of the main text's Fig. 3 (the supplementary text numbers no \
             figure for it): the flaring scale beta (f -> beta f, SI 1A) from 0 to {} in \
             {} steps, seeds every delta = {}. W2/W1 goes from {:.3} to {:.3} and the area A from \
             {:.4} to {:.4}. Fall-in: {:.2}% -> {:.2}% of the seeds; fall-out: {:.2}% -> {:.2}%; \
             retained {:.2}% -> {:.2}%. Stable at rest (mu = {}): {:.2}% -> {:.2}% of the area \
             (a quadrature, no error bar). {}",
            args.flaring_to,
            rows.len(),
            args.seeding.delta,
            a.flaring,
            b.flaring,
            a.area,
            b.area,
            a.percent_in,
            b.percent_in,
            a.percent_out,
            b.percent_out,
            a.percent_retained,
            b.percent_retained,
            a.mu,
            100.0 * a.stable_fraction,
            100.0 * b.stable_fraction,
            error_bars(&rows.iter().collect::<Vec<_>>()),
        ),
        data: vec!["flaring/sweep.csv".into(), "flaring/sweep.json".into()],
    }
}

/// What the reference reports for a panel, as a test of our shapes, or None where it says
/// nothing specific.
pub(super) fn reference_expectation(
    beta_g: f64,
    beta_c: f64,
) -> Option<(&'static str, &'static [Shape])> {
    match (beta_g, beta_c) {
        (0.2, 1.0) => Some(("falls", &[Shape::Falls])),
        (1.0, 1.0) => Some((
            "has an interior maximum for most c_g",
            &[Shape::InteriorMaximum],
        )),
        (2.5, 1.0) => Some(("falls first, then rises sharply", &[Shape::InteriorMinimum])),
        (_, 0.2) => Some(("rises for almost every c_g", &[Shape::Rises])),
        (_, 2.5) => Some(("falls", &[Shape::Falls])),
        _ => None,
    }
}

pub(super) fn energy_figure(verdicts: &[Verdict], rows: &[Row]) -> Figure {
    let (a, b) = first_last(rows);
    let mut caption = format!(
        "The reference's Fig. S5: net energy dE = c_g A_in^beta_g - A^beta_c (SI eq. 18, \
         c_c = 1) against W2/W1 from {:.3} to {:.3}, for beta_g, beta_c in {{{}}} in its 3 x 3 \
         layout and c_g from {} to {} (one line each, no error bars: dE is a function of A_in, \
         whose error the flaring figure shows). Each panel's trend (a least-squares quadratic unless every step \
         rises or falls; A_in is counted from about a thousand seeds and jitters by a seed or \
         two), with what the reference says of it:",
        a.flaring,
        b.flaring,
        BETAS.map(|b| b.to_string()).join(", "),
        GAINS[0],
        GAINS[GAINS.len() - 1],
    );
    for &beta_g in &BETAS {
        for &beta_c in &BETAS {
            let panel: Vec<&Verdict> = verdicts
                .iter()
                .filter(|v| v.beta_g == beta_g && v.beta_c == beta_c)
                .collect();
            let shapes = describe_gains(&panel);
            write!(caption, " (beta_g = {beta_g}, beta_c = {beta_c}): {shapes}").expect("string");
            if let Some((said, expected)) = reference_expectation(beta_g, beta_c) {
                let agree = panel.iter().filter(|v| expected.contains(&v.shape)).count();
                write!(
                    caption,
                    "; the reference: {said} (here {agree} of {} gains)",
                    panel.len()
                )
                .expect("string");
            }
            caption.push('.');
        }
    }
    Figure {
        title: "Energetics of flaring: dE against W2/W1 (the reference's Fig. S5)".into(),
        image: "energy/energy.png".into(),
        vector: true,
        caption,
        data: vec!["energy/energy.csv".into(), "energy/energy.json".into()],
    }
}

/// "falls for every c_g", or the gains grouped by shape.
pub(super) fn describe_gains(panel: &[&Verdict]) -> String {
    let mut groups: Vec<(Shape, Vec<f64>)> = Vec::new();
    for v in panel {
        match groups.iter_mut().find(|(s, _)| *s == v.shape) {
            Some((_, gains)) => gains.push(v.c_g),
            None => groups.push((v.shape, vec![v.c_g])),
        }
    }
    if let [(shape, _)] = groups.as_slice() {
        return format!("{} for every c_g", shape.describe());
    }
    groups
        .iter()
        .map(|(shape, gains)| {
            let gains: Vec<String> = gains.iter().map(f64::to_string).collect();
            format!("{} for c_g = {}", shape.describe(), gains.join(", "))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub(super) fn ribs_figure(steps: &[Step], args: &Args) -> Figure {
    let seeding = match args.seeding.valleys() {
        peristome_runtime::Valleys::True => {
            "seeds only in the valleys of the rib profile cos(omega lambda)^m: on the \
             cross-sections omega lambda(s) = (2n + 1) pi / 2 for even m, where it is 0, and \
             omega lambda(s) = (2n + 1) pi for m = 1, where it is -1 (the reference prints \
             (2n + 1) pi / 2 for every m, which for m = 1 is halfway up the flanks; \
             `--valleys reference` uses that)"
        }
        peristome_runtime::Valleys::Reference => {
            "seeds only on the cross-sections omega lambda(s) = (2n + 1) pi / 2 as the \
             reference prints it (SI 2A; the valleys of cos^m for even m, and for m = 1 the \
             flanks, where the ribs add nothing to the radius)"
        }
    };
    let mut caption = format!(
        "The ribs and teeth of the main text's Fig. 5 (SI 1A and 2C; the supplementary text \
         numbers no figure for them): the rib height eps from 0 to {} in {} steps at \
         wavenumber {}, {seeding}. Left: fall-in fraction, with error bars of one binomial \
         standard error from each step's seeds (+- {:.2} to +- {:.2} points; the families' \
         bars are moved a little apart along eps so that they do not hide each other); middle: \
         the area A(eps) of the ribbed surface; right: dE = 1.5 A_in - A(eps), where A_in is \
         the fall-in fraction times the smooth surface's area (SI 2C).",
        args.ribs_to,
        args.ribs_steps,
        args.wavenumber,
        steps
            .iter()
            .map(|s| s.row.percent_in_error)
            .fold(f64::INFINITY, f64::min),
        steps
            .iter()
            .map(|s| s.row.percent_in_error)
            .fold(0.0, f64::max),
    );
    for (name, m) in FAMILIES {
        let family: Vec<&Row> = steps
            .iter()
            .filter(|s| s.sharpness == m)
            .map(|s| &s.row)
            .collect();
        let (a, b) = first_last(&family);
        let de =
            |r: &Row| peristome::energy::net_energy(r.area_in, r.surface_area, 1.5, 1.0, 1.0, 1.0);
        write!(
            caption,
            " {name}: fall-in {:.2}% -> {:.2}%, A {:.4} -> {:.4}, dE {:.4} -> {:.4}.",
            a.percent_in,
            b.percent_in,
            a.surface_area,
            b.surface_area,
            de(a),
            de(b)
        )
        .expect("string");
    }
    Figure {
        title: "Ribs and teeth: fall-in, area and dE against the rib height".into(),
        image: "ribs/ribs.png".into(),
        vector: true,
        caption,
        data: vec!["ribs/ribs.csv".into(), "ribs/ribs.json".into()],
    }
}

pub(super) fn prey_figures() -> anyhow::Result<Vec<Figure>> {
    let alpha = FRAC_PI_4;
    let best = Prey::new(alpha, rho_star(alpha))?;
    Ok(vec![
        Figure {
            title: "Finite-sized prey (a): critical inclination against friction".into(),
            image: "prey/prey-theta-c.png".into(),
            vector: true,
            caption: format!(
                "Panel (a) of the reference's Fig. S7: theta_c against mu (SI eqs. 23-25 as corrected in src/prey.rs) for alpha = pi/4 \
                 at the optimal size rho* = {:.4}, beside a point mass (tan theta_c = mu). The \
                 prey slips at smaller inclinations than a point mass below mu_c = {:.4}; at \
                 this size mu_c equals the wedging threshold mu_w = {:.4}, so there is no \
                 tumbling window: above it the prey is wedged and holds at every inclination.",
                best.rho,
                best.mu_c(),
                best.mu_wedge()
            ),
            data: vec!["prey/prey-theta-c.csv".into()],
        },
        Figure {
            title: "Finite-sized prey (b): efficiency over size and leg angle".into(),
            image: "prey/prey-efficiency.png".into(),
            vector: true,
            caption: format!(
                "Panel (b) of the reference's Fig. S7: the efficiency f(alpha, rho) (SI eq. 28) over the domain rho tan(alpha) <= 1, \
                 with the path of the optimal size rho*(alpha) (eq. 26). rho*(pi/4) = {:.4} \
                 (sqrt(1 - 1/sqrt 2) = {:.4}).",
                rho_star(alpha),
                (1.0 - 1.0 / 2f64.sqrt()).sqrt()
            ),
            data: vec!["prey/prey-efficiency.csv".into()],
        },
        Figure {
            title: "Finite-sized prey (c): the gain of the optimal size".into(),
            image: "prey/prey-gain.png".into(),
            vector: true,
            caption: format!(
                "Panel (c) of the reference's Fig. S7: the relative gain G(alpha) = 1 - theta_c(alpha, rho*) / mu for mu << 1: {:.2}% \
                 at alpha = pi/4 (3 - 2 sqrt 2 = {:.2}%), falling to 0 at alpha = pi/2.",
                100.0 * gain(alpha),
                100.0 * (3.0 - 2.0 * 2f64.sqrt())
            ),
            data: vec!["prey/prey-gain.csv".into()],
        },
    ])
}

pub(super) fn markdown(header: &Header, figures: &[Figure]) -> String {
    let mut md = String::from("# peristome: the studies' figures\n\n");
    write_header(&mut md, header, |s| format!("`{}`", s.replace('`', "'")));
    for (i, f) in figures.iter().enumerate() {
        let svg = f.image.replace(".png", ".svg");
        let data: Vec<String> = f.data.iter().map(|d| format!("[{d}]({d})")).collect();
        let mut links = Vec::new();
        if f.vector {
            links.push(format!("Vector: [{svg}]({svg})."));
        }
        if !data.is_empty() {
            links.push(format!("Data: {}.", data.join(", ")));
        }
        write!(
            md,
            "\n## {}. {}\n\n![{}]({})\n\n{}\n",
            i + 1,
            f.title,
            f.title,
            f.image,
            f.caption,
        )
        .expect("string");
        if !links.is_empty() {
            write!(md, "\n{}\n", links.join(" ")).expect("string");
        }
    }
    md
}

pub(super) fn html(header: &Header, figures: &[Figure]) -> String {
    let mut page = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>peristome: the studies' figures</title>\n<style>body{max-width:70em;margin:auto;\
         font-family:sans-serif;line-height:1.4}img{max-width:100%}figure{margin:2em 0}\
         figcaption{margin-top:.5em}</style>\n</head>\n<body>\n\
         <h1>peristome: the studies' figures</h1>\n",
    );
    page.push_str("<p>");
    write_header(&mut page, header, |s| format!("<code>{}</code>", escape(s)));
    page.push_str("</p>\n");
    for (i, f) in figures.iter().enumerate() {
        let svg = f.image.replace(".png", ".svg");
        let data: Vec<String> = f
            .data
            .iter()
            .map(|d| format!("<a href=\"{0}\">{0}</a>", escape(d)))
            .collect();
        let target = if f.vector { &svg } else { &f.image };
        let data = if data.is_empty() {
            String::new()
        } else {
            format!(" Data: {}.", data.join(", "))
        };
        write!(
            page,
            "<figure id=\"figure-{n}\">\n<h2>{n}. {title}</h2>\n<a href=\"{target}\"><img src=\"{img}\" \
             alt=\"{title}\"></a>\n<figcaption>{caption}{data}</figcaption>\n</figure>\n",
            n = i + 1,
            title = escape(&f.title),
            target = escape(target),
            img = escape(&f.image),
            caption = escape(&f.caption),
        )
        .expect("string");
    }
    page.push_str("</body>\n</html>\n");
    page
}

pub(super) fn write_header(out: &mut String, header: &Header, code: impl Fn(&str) -> String) {
    let timings: Vec<String> = header
        .timings
        .iter()
        .map(|(what, secs)| format!("{what} {secs:.1} s"))
        .collect();
    let p = &header.provenance;
    writeln!(
        out,
        "Config {} (hash {}), surface model {} (hash {}), peristome {} (commit {}); seeds every \
         delta = {}, rtol {:e}, atol {:e}, t_max {}, at most {} reflections and {} steps per \
         trajectory. Made by {}. Wall time: {}.",
        code(&header.config),
        p.config_hash,
        code(&p.model),
        p.model_hash,
        p.version,
        code(&p.commit),
        peristome::study::provenance::shown(&p.delta),
        p.rtol,
        p.atol,
        p.t_max,
        p.max_reflections,
        p.max_steps,
        code(&header.command),
        timings.join(", ")
    )
    .expect("string");
}

/// The five characters HTML gives meaning to.
pub(super) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn captions_are_escaped_in_html() {
        assert_eq!(escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
    }
}
