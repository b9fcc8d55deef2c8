//! Many trajectories at once: [`LANES`] trajectories advanced together, their steps taken by the
//! lane-batched DOP853 (one vectorised right-hand side for all lanes), each lane refilled with
//! the next seed when its trajectory ends, the scheme of ensemble ODE solvers on GPUs, on CPU
//! lanes. Each lane performs the scalar integrator's operations, so every trajectory equals
//! [`run_trajectory`]'s to the bit (tested on every preset).

use crate::motion::boundary::State;
use crate::motion::trajectory::{Integration, PointMass, Seed, Settings, Trajectory};
use crate::ode::dop853::Dop853;
use crate::ode::dop853_lanes::{step_lanes, StateLanes};
use crate::surface::jets::Surface;
use crate::surface::kernel::{Lanes, SurfaceKernels, LANES, MAX_INPUTS};

#[cfg(doc)]
use crate::motion::trajectory::run_trajectory;

/// The right-hand side of [`LANES`] point masses, with their jets (the constants filled once).
struct PointMassLanes<'a> {
    surface: &'a Surface,
    kernels: &'a dyn SurfaceKernels,
    jets: [Lanes; MAX_INPUTS],
}

impl<'a> PointMassLanes<'a> {
    fn new(surface: &'a Surface, kernels: &'a dyn SurfaceKernels) -> PointMassLanes<'a> {
        let mut jets = [[0.0; LANES]; MAX_INPUTS];
        surface.fill_constants_lanes(&mut jets[..surface.len()]);
        PointMassLanes {
            surface,
            kernels,
            jets,
        }
    }

    fn eval(&mut self, y: &StateLanes) -> StateLanes {
        let jets = &mut self.jets[..self.surface.len()];
        self.surface.fill_varying_lanes(y[0], jets);
        let [sdd, thetadd] = self.kernels.accel_lanes(jets, y[0], y[1], y[2], y[3]);
        [y[2], y[3], sdd, thetadd]
    }
}

/// The right-hand sides the starts of the next seeds ask for (f at the seed, and at
/// [`Dop853::starting_probe`]), evaluated [`LANES`] seeds at a time: a start one seed at a time
/// would take two scalar evaluations each. Looked up by the state's bits, so that anything
/// else (a start reflected on the plane) is evaluated as it comes.
struct StartsAhead {
    entries: Vec<(State, State)>,
    /// The first seed not evaluated ahead yet.
    next: usize,
}

impl StartsAhead {
    fn new() -> StartsAhead {
        StartsAhead {
            entries: Vec::with_capacity(2 * LANES),
            next: 0,
        }
    }

    /// Makes sure seed `index` is evaluated ahead, with the [`LANES`] - 1 after it.
    fn reach(
        &mut self,
        index: usize,
        seeds: &[Seed],
        settings: &Settings,
        batched: &mut impl FnMut(&StateLanes) -> StateLanes,
    ) {
        if index < self.next {
            return;
        }
        let first = index;
        let count = LANES.min(seeds.len() - first);
        self.next = first + count;
        self.entries.clear();
        // Lanes past the last seed repeat it; their results are dropped.
        let y0: [State; LANES] = std::array::from_fn(|l| {
            let seed = seeds[first + l.min(count - 1)];
            [seed.s, seed.theta, 0.0, 0.0]
        });
        let f0 = by_lanes(&y0, batched);
        let probes: [State; LANES] = std::array::from_fn(|l| {
            let span = settings.t_max;
            Dop853::starting_probe(&y0[l], &f0[l], span, settings.rtol, settings.atol).0
        });
        let f1 = by_lanes(&probes, batched);
        for l in 0..count {
            self.entries.push((y0[l], f0[l]));
            self.entries.push((probes[l], f1[l]));
        }
    }

    /// f at `y` if it was evaluated ahead.
    fn get(&self, y: &State) -> Option<State> {
        let bits = |v: &State| v.map(f64::to_bits);
        self.entries
            .iter()
            .find(|(at, _)| bits(at) == bits(y))
            .map(|&(_, f)| f)
    }
}

/// `f` at [`LANES`] states, through the lanes.
fn by_lanes(
    y: &[State; LANES],
    batched: &mut impl FnMut(&StateLanes) -> StateLanes,
) -> [State; LANES] {
    let lanes: StateLanes = std::array::from_fn(|i| std::array::from_fn(|l| y[l][i]));
    let f = batched(&lanes);
    std::array::from_fn(|l| std::array::from_fn(|i| f[i][l]))
}

/// Runs `seeds` (released at rest), [`LANES`] at a time, and calls `finished(index, trajectory)`
/// for each as it ends, `index` into `seeds`. Before each seed starts, `start(index)` may
/// return an ending instead (the batch was interrupted). `surface` must pass
/// [`crate::check_inputs`].
pub(crate) fn run_in_lanes(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seeds: &[Seed],
    settings: &Settings,
    start: &mut dyn FnMut(usize) -> Option<Trajectory>,
    finished: &mut dyn FnMut(usize, Trajectory),
) {
    let mut scalar = PointMass::new(surface, kernels);
    let mut scalar = |y: &State| scalar.eval(y);
    let mut batched = PointMassLanes::new(surface, kernels);
    let mut batched = |y: &StateLanes| batched.eval(y);
    let mut lanes: [Option<(usize, Integration)>; LANES] = Default::default();
    let mut ahead = StartsAhead::new();
    let mut next = 0;
    loop {
        // Refill the empty lanes with the next seeds that do not end before their first step.
        for lane in lanes.iter_mut().filter(|lane| lane.is_none()) {
            while lane.is_none() && next < seeds.len() {
                let index = next;
                next += 1;
                if let Some(done) = start(index) {
                    finished(index, done);
                    continue;
                }
                let seed = seeds[index];
                let y0 = [seed.s, seed.theta, 0.0, 0.0];
                ahead.reach(index, seeds, settings, &mut batched);
                let mut rhs = |y: &State| ahead.get(y).unwrap_or_else(|| scalar(y));
                match Integration::start(surface, kernels, y0, settings, &mut rhs) {
                    Ok(integration) => *lane = Some((index, integration)),
                    Err(done) => finished(index, *done),
                }
            }
        }
        let occupied = lanes.iter().filter(|lane| lane.is_some()).count();
        if occupied == 0 {
            return;
        }
        if occupied == 1 && next == seeds.len() {
            // The last trajectory: on its own, a lane-batched step would cost [`LANES`].
            let lane = lanes.iter_mut().find_map(Option::take);
            let (index, mut integration) = lane.expect("one occupied lane");
            loop {
                let step = integration.solver.step(&mut scalar);
                if let Some(done) = integration.after_step(step, &mut scalar) {
                    finished(index, done);
                    break;
                }
            }
            continue;
        }
        let solvers = lanes.each_mut().map(|lane| {
            lane.as_mut()
                .map(|(_, integration)| &mut integration.solver)
        });
        let steps = step_lanes(solvers, &mut batched);
        for (lane, step) in lanes.iter_mut().zip(steps) {
            let (Some((index, integration)), Some(step)) = (lane.as_mut(), step) else {
                continue;
            };
            if let Some(done) = integration.after_step(step, &mut scalar) {
                finished(*index, done);
                *lane = None;
            }
        }
    }
}
