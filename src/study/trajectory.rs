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
