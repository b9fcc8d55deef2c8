//! One trajectory from a given start, sampled evenly on the integrator's dense output, with
//! the point and energy at each sample (what `peristome trajectory` writes, and the Python
//! package's `Surface.trajectory`).

use peristome_runtime::{check_inputs, run_from, run_recorded, State, Trajectory};

use crate::loaded::Loaded;

/// One sample of a recorded trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// (s, theta, s', theta').
    pub state: State,
    /// P in Cartesian coordinates (x, y, z).
    pub point: [f64; 3],
    pub energy: f64,
}

/// The most samples a recorded trajectory keeps: about 120 bytes each in memory (the state
/// and the sample) and 150 in trajectory.csv, so 250 MB at most.
pub const MAX_SAMPLES: usize = 1_000_000;

/// A trajectory and its samples, every `dt` and at the end.
#[derive(Clone, Debug)]
pub struct Recorded {
    pub trajectory: Trajectory,
    pub samples: Vec<Sample>,
}

/// The trajectory of `loaded` from (s, theta) with velocity (sdot, thetadot), sampled every
/// `dt`. Fails when the start is off the surface or `dt` is not positive.
pub fn record(
    loaded: &Loaded,
    [s, theta, sdot, thetadot]: State,
    dt: f64,
) -> anyhow::Result<Recorded> {
    let (surface, settings) = loaded.surface()?;
    check_inputs(&surface)?;
    let (s1, sn) = (surface.s1(), surface.sn());
    anyhow::ensure!(
        (s1..=sn).contains(&s),
        "--s {s} is outside the surface: it runs from s1 = {s1} to sn = {sn}"
    );
    let (t1, t2) = surface.edges(s);
    anyhow::ensure!(
        (t1..=t2).contains(&theta),
        "--theta {theta} is outside the surface: at s = {s} it runs from theta1 = {t1} to \
         theta2 = {t2}"
    );
    anyhow::ensure!(
        dt > 0.0 && dt.is_finite(),
        "--dt must be positive, got {dt}"
    );
    let kernels = loaded.kernels();
    // The trajectory without samples first (cheap, and the same steps): its duration says how
    // many samples `dt` would keep, before any memory is spent on them.
    let bare = run_from(&surface, kernels, [s, theta, sdot, thetadot], &settings);
    let room = (MAX_SAMPLES - 2).saturating_sub(bare.reflections as usize);
    let wanted = bare.time / dt;
    if wanted > room as f64 {
        let enough = bare.time / room as f64;
        // Two significant digits, rounded up so that it fits.
        let scale = 10f64.powf(enough.log10().floor() - 1.0);
        let advised = (enough / scale).ceil() * scale;
        anyhow::bail!(
            "--dt {dt:e} would keep {wanted:.3e} samples of this trajectory (it lasts t = {}), more \
             than the {MAX_SAMPLES} that fit (about {} MB in memory and on disk): use --dt {advised:e} \
             or larger",
            bare.time,
            MAX_SAMPLES * 270 / 1_000_000
        );
    }
    let (trajectory, path) =
        run_recorded(&surface, kernels, [s, theta, sdot, thetadot], &settings, dt);
    let mut jets = vec![0.0; surface.len()];
    let samples = path
        .iter()
        .map(|&(t, state)| {
            let [s, theta, sd, td] = state;
            surface.fill(s, &mut jets);
            Sample {
                t,
                state,
                point: kernels.position(&jets, s, theta).cartesian,
                energy: kernels.energy(&jets, s, theta, sd, td),
            }
        })
        .collect();
    Ok(Recorded {
        trajectory,
        samples,
    })
}

/// The samples split at each reflection at the symmetry plane: the first piece runs on the
/// computed half, the next on its mirror image, and so on (a reflection in the model is the
/// mass crossing x = 0 into the other half). A reflection is the sample the integrator
/// records at the plane, with s exactly s1 or sn; it ends one piece and starts the next.
pub fn pieces(samples: &[Sample], s1: f64, sn: f64) -> Vec<&[Sample]> {
    let at_plane = |s: f64| s.to_bits() == s1.to_bits() || s.to_bits() == sn.to_bits();
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..samples.len().saturating_sub(1) {
        if at_plane(samples[k].state[0]) {
            out.push(&samples[start..=k]);
            start = k;
        }
    }
    out.push(&samples[start..]);
    out
}

/// The pieces seen from above, each on the half it runs on: (x, y) on the computed half for
/// the first, mirrored (x -> -x) for the next, and so on; consecutive pieces meet on x = 0.
pub fn top_pieces(pieces: &[&[Sample]]) -> Vec<Vec<(f64, f64)>> {
    pieces
        .iter()
        .enumerate()
        .map(|(k, piece)| {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            piece
                .iter()
                .map(|p| (sign * p.point[0], p.point[1]))
                .collect()
        })
        .collect()
}

/// The figures of a recorded trajectory in `dir`: on (s, theta) inside the surface's outline,
/// and seen from above with equal scales, centred on the path, with the rim's edges around
/// it, the path in pieces between
/// reflections (drawn on the half it runs on), with its start and end; returns the files.
pub fn draw(
    dir: &std::path::Path,
    loaded: &Loaded,
    recorded: &Recorded,
    title: &str,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    use crate::plot::rim::{domain_overlay, top_outline};
    use crate::plot::style::{Marker, LINES};
    use crate::plot::{map, Fill, Labels, Map, Overlay};
    let (surface, _) = loaded.surface()?;
    let kernels = loaded.kernels();
    let halves = [
        ("path, computed half", LINES[0]),
        ("path, mirror half (reflected)", LINES[5]),
    ];
    let samples = &recorded.samples;
    let pieces = pieces(samples, surface.s1(), surface.sn());
    let ends = |at: fn(&Sample) -> (f64, f64), mirrored_end: bool| {
        let first = samples.first().map(at).unwrap_or_default();
        let mut last = samples.last().map(at).unwrap_or_default();
        if mirrored_end {
            last.0 = -last.0;
        }
        [
            Overlay::Point {
                name: "start".into(),
                at: first,
                colour: LINES[6],
                marker: Marker::Circle,
            },
            Overlay::Point {
                name: "end".into(),
                at: last,
                colour: LINES[1],
                marker: Marker::Square,
            },
        ]
    };
    let path = |points: Vec<(f64, f64)>, k: usize| {
        let (name, colour) = halves[k % 2];
        Overlay::Path {
            name: name.into(),
            points,
            colour,
        }
    };
    let mut on_surface = vec![domain_overlay(&surface)];
    for (k, piece) in pieces.iter().enumerate() {
        on_surface.push(path(
            piece.iter().map(|p| (p.state[0], p.state[1])).collect(),
            k,
        ));
    }
    on_surface.extend(ends(|p| (p.state[0], p.state[1]), false));
    let mut top: Vec<Overlay> = top_outline(&surface, kernels);
    for (k, piece) in pieces.iter().enumerate() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        top.push(path(
            piece
                .iter()
                .map(|p| (sign * p.point[0], p.point[1]))
                .collect(),
            k,
        ));
    }
    top.extend(ends(
        |p| (p.point[0], p.point[1]),
        pieces.len().is_multiple_of(2),
    ));
    // From above, the view is centred on the path, wide enough for the rim's edges around it
    // (a fifth of the rim's size at least): the whole rim would make most paths a speck.
    let span = |points: &mut dyn Iterator<Item = (f64, f64)>| {
        points.fold([f64::MAX, f64::MIN, f64::MAX, f64::MIN], |b, p| {
            [b[0].min(p.0), b[1].max(p.0), b[2].min(p.1), b[3].max(p.1)]
        })
    };
    let rim = span(&mut top.iter().flat_map(|o| match o {
        Overlay::Outline { points, .. } => points.clone(),
        _ => Vec::new(),
    }));
    let path_box = span(&mut top_pieces(&pieces).into_iter().flatten());
    let half = (0.6 * (path_box[1] - path_box[0]).max(path_box[3] - path_box[2]))
        .max(0.1 * (rim[1] - rim[0]).max(rim[3] - rim[2]));
    let centre = (
        0.5 * (path_box[0] + path_box[1]),
        0.5 * (path_box[2] + path_box[3]),
    );
    let focus = (
        (centre.0 - half, centre.0 + half),
        (centre.1 - half, centre.1 + half),
    );
    let no_cells = Fill::Categories(Vec::new());
    let mut files = Vec::new();
    files.extend(map(
        &dir.join("trajectory-s-theta"),
        &Map {
            labels: Labels {
                title,
                x: "s",
                y: "theta (rad)",
            },
            equal_aspect: false,
            focus: None,
            cells: Vec::new(),
            fill: no_cells.clone(),
            overlays: on_surface,
        },
    )?);
    files.extend(map(
        &dir.join("trajectory-top"),
        &Map {
            labels: Labels {
                title,
                x: "x",
                y: "y",
            },
            equal_aspect: true,
            focus: Some(focus),
            cells: Vec::new(),
            fill: no_cells,
            overlays: top,
        },
    )?);
    Ok(files)
}
