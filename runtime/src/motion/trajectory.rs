//! One trajectory of a point mass released at rest on the frictionless surface: DOP853 steps,
//! boundary crossings located on each step's dense
//! output, reflections at the ends, and an ending that says why it stopped.

use crate::motion::boundary::{Boundary, State};
use crate::motion::crossing::{first_crossing, StepEnds};
use crate::motion::reflection::reflect;
use crate::ode::dop853::{Dop853, Step};
use crate::surface::config::Dynamics;
use crate::surface::jets::Surface;
use crate::surface::kernel::{SurfaceKernels, MAX_INPUTS};

/// A starting point on the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seed {
    pub s: f64,
    pub theta: f64,
}

/// Integration settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub rtol: f64,
    pub atol: f64,
    /// A trajectory still on the surface at t_max is retained.
    pub t_max: f64,
    /// A trajectory reflected more often than this is retained.
    pub max_reflections: u32,
    /// A trajectory needing more accepted steps than this fails.
    pub max_steps: u32,
}

impl Settings {
    /// The settings of a model config's `[dynamics]` table.
    pub fn from_dynamics(dynamics: &Dynamics) -> Settings {
        Settings {
            rtol: dynamics.rtol,
            atol: dynamics.atol,
            t_max: dynamics.t_max,
            max_reflections: dynamics.max_reflections,
            max_steps: dynamics.max_steps,
        }
    }
}

/// The four outcomes of SI 2C.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Outcome {
    In,
    Out,
    Retained,
    Failed,
}

impl Outcome {
    pub const ALL: [Outcome; 4] = [
        Outcome::In,
        Outcome::Out,
        Outcome::Retained,
        Outcome::Failed,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Outcome::In => "in",
            Outcome::Out => "out",
            Outcome::Retained => "retained",
            Outcome::Failed => "failed",
        }
    }
}

/// Why a trajectory stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// Reached theta = theta1(s).
    FellIn,
    /// Reached theta = theta2(s).
    FellOut,
    /// Still on the surface at t_max.
    TimeLimit,
    /// Reflected more than `max_reflections` times.
    ReflectionLimit,
    /// More than `max_steps` accepted steps.
    StepLimit,
    /// The step size fell below what f64 resolves at this t.
    StepUnderflow,
    /// The state or its derivative stopped being finite (or steps shrank to nothing against a
    /// region where they are not).
    NonFinite,
    /// A panic inside the trajectory (caught by the batch runner).
    Panic(String),
    /// Not run: the batch was interrupted first.
    Interrupted,
}

impl Ending {
    pub fn outcome(&self) -> Outcome {
        match self {
            Ending::FellIn => Outcome::In,
            Ending::FellOut => Outcome::Out,
            Ending::TimeLimit | Ending::ReflectionLimit => Outcome::Retained,
            _ => Outcome::Failed,
        }
    }

    /// A short human-readable reason.
    pub fn reason(&self) -> String {
        match self {
            Ending::FellIn => "reached the inside edge theta1".into(),
            Ending::FellOut => "reached the outside edge theta2".into(),
            Ending::TimeLimit => "still on the surface at t_max".into(),
            Ending::ReflectionLimit => "too many reflections at the symmetry plane".into(),
            Ending::StepLimit => "too many integrator steps".into(),
            Ending::StepUnderflow => "step size underflow".into(),
            Ending::NonFinite => "non-finite state".into(),
            Ending::Panic(msg) => format!("panic: {msg}"),
            Ending::Interrupted => "not run: interrupted".into(),
        }
    }
}

/// What happened to one seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub seed: Seed,
    pub ending: Ending,
    /// The time of the ending.
    pub time: f64,
    /// The state at the ending.
    pub end: State,
    /// The end point in Cartesian coordinates.
    pub end_point: [f64; 3],
    /// The energy at release and at the ending.
    pub energy_start: f64,
    pub energy_end: f64,
    pub reflections: u32,
    pub accepted_steps: u32,
    pub rejected_steps: u32,
    pub rhs_evaluations: u64,
}

impl Trajectory {
    pub fn outcome(&self) -> Outcome {
        self.ending.outcome()
    }
}

/// The right-hand side y' = (s', theta', s'', theta'') of one point mass, with its own jets
/// (the constant inputs filled once).
pub(crate) struct PointMass<'a> {
    surface: &'a Surface,
    kernels: &'a dyn SurfaceKernels,
    jets: [f64; MAX_INPUTS],
}

impl<'a> PointMass<'a> {
    pub(crate) fn new(surface: &'a Surface, kernels: &'a dyn SurfaceKernels) -> PointMass<'a> {
        assert!(
            surface.len() <= MAX_INPUTS,
            "check_inputs must accept the surface before integration"
        );
        let mut jets = [0.0; MAX_INPUTS];
        surface.fill_constants(&mut jets[..surface.len()]);
        PointMass {
            surface,
            kernels,
            jets,
        }
    }

    pub(crate) fn eval(&mut self, y: &State) -> State {
        let jets = &mut self.jets[..self.surface.len()];
        let [sdd, thetadd] = self.kernels.rhs(self.surface, jets, y[0], y[1], y[2], y[3]);
        [y[2], y[3], sdd, thetadd]
    }
}

/// A model whose kernels read more inputs than the step loop holds.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the surface model reads {0} inputs; the integrator holds at most {MAX_INPUTS}")]
pub struct TooManyInputs(pub usize);

/// Checks that `surface` fits the integrator's step loop.
pub fn check_inputs(surface: &Surface) -> Result<(), TooManyInputs> {
    if surface.len() > MAX_INPUTS {
        return Err(TooManyInputs(surface.len()));
    }
    Ok(())
}

/// Fills the jets at s and calls `f` with them.
fn with_jets<R>(surface: &Surface, s: f64, f: impl FnOnce(&[f64]) -> R) -> R {
    let mut jets = [0.0; MAX_INPUTS];
    let jets = &mut jets[..surface.len()];
    surface.fill(s, jets);
    f(jets)
}

fn energy(surface: &Surface, kernels: &dyn SurfaceKernels, y: &State) -> f64 {
    with_jets(surface, y[0], |jets| {
        kernels.energy(jets, y[0], y[1], y[2], y[3])
    })
}

/// Integrates the mass released at rest at `seed` until it leaves the surface or a limit is
/// reached. `surface` must pass [`check_inputs`].
pub fn run_trajectory(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    seed: Seed,
    settings: &Settings,
) -> Trajectory {
    run_from(surface, kernels, [seed.s, seed.theta, 0.0, 0.0], settings)
}

/// [`run_trajectory`] from any state (s, theta, s', theta').
pub fn run_from(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    y0: State,
    settings: &Settings,
) -> Trajectory {
    integrate(surface, kernels, y0, settings, None)
}

/// [`run_from`], also returning the path sampled every `dt` on the dense output (with the
/// start, every reflection and the end), for plots and CSV output.
pub fn run_recorded(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    y0: State,
    settings: &Settings,
    dt: f64,
) -> (Trajectory, Vec<(f64, State)>) {
    let mut path = vec![(0.0, y0)];
    let dt = if dt > 0.0 { dt } else { settings.t_max };
    let trajectory = integrate(surface, kernels, y0, settings, Some((dt, &mut path)));
    path.push((trajectory.time, trajectory.end));
    (trajectory, path)
}

fn integrate(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    y0: State,
    settings: &Settings,
    record: Option<(f64, &mut Vec<(f64, State)>)>,
) -> Trajectory {
    let mut rhs = PointMass::new(surface, kernels);
    let mut rhs = |y: &State| rhs.eval(y);
    let mut integration = match Integration::start(surface, kernels, y0, settings, &mut rhs) {
        Ok(integration) => integration,
        Err(done) => return *done,
    };
    integration.record = record;
    loop {
        let step = integration.solver.step(&mut rhs);
        if let Some(done) = integration.after_step(step, &mut rhs) {
            return done;
        }
    }
}

/// One trajectory between its steps: everything the step loop keeps, so that the steps
/// themselves can be taken one at a time (by [`Dop853::step`], or by the lane-batched step
/// with other trajectories) while the events, reflections and limits stay here.
pub(crate) struct Integration<'a, 'r> {
    surface: &'a Surface,
    settings: &'a Settings,
    run: Run<'a>,
    pub(crate) solver: Dop853,
    /// Whether each boundary is armed (see [`Integration::start`]).
    armed: [bool; 4],
    /// The gaps and rates of the boundaries at the state the next step starts from.
    gaps_start: [(f64, f64); 4],
    interior_knots: &'a [f64],
    /// How far past a disarmed end the mass may drift (rounding) before it is reflected.
    plane_slack: f64,
    /// The step size the controller wanted before the pending step was shortened to land on
    /// a knot, if it was.
    shortened_from: Option<f64>,
    pub(crate) record: Option<(f64, &'r mut Vec<(f64, State)>)>,
}

impl<'a, 'r> Integration<'a, 'r> {
    /// Starts the mass at `y0`, ready for its first step, or its ending if it has one before.
    pub(crate) fn start(
        surface: &'a Surface,
        kernels: &'a dyn SurfaceKernels,
        y0: State,
        settings: &'a Settings,
        rhs: &mut impl FnMut(&State) -> State,
    ) -> Result<Integration<'a, 'r>, Box<Trajectory>> {
        let seed = Seed {
            s: y0[0],
            theta: y0[1],
        };
        let mut run = Run {
            surface,
            kernels,
            seed,
            energy_start: energy(surface, kernels, &y0),
            reflections: 0,
            accepted: 0,
            rejected: 0,
        };
        let mut solver = Dop853::new(rhs, 0.0, y0, settings.t_max, settings.rtol, settings.atol);
        // A reflecting end is armed once the mass has been strictly inside it at a step end,
        // so a seed on the plane, or a mass just reflected there, does not trigger it again at
        // once.
        let armed = Boundary::ALL.map(|b| !b.reflects() || b.gap(surface, &y0).0 > 0.0);
        // A start on the plane moving outward is reflected before the first step.
        let mut y0 = y0;
        for boundary in [Boundary::Distal, Boundary::Proximal] {
            let (gap, rate) = boundary.gap(surface, &y0);
            if gap <= 0.0 && rate < 0.0 {
                y0 = with_jets(surface, y0[0], |jets| reflect(kernels, jets, &y0));
                run.reflections += 1;
            }
        }
        if run.reflections > 0 {
            solver.restart(rhs, 0.0, y0);
        }
        let knots = &surface.config.parameters.s;
        let mut integration = Integration {
            surface,
            settings,
            run,
            solver,
            armed,
            gaps_start: gaps_at(surface, &y0),
            interior_knots: &knots[1..knots.len() - 1],
            plane_slack: 1e-12 * (surface.sn() - surface.s1()),
            shortened_from: None,
            record: None,
        };
        match integration.before_step() {
            // Boxed: an ending before the first step is rare, and a trajectory is large.
            Some(done) => Err(Box::new(done)),
            None => Ok(integration),
        }
    }

    /// The checks and the step size before a step; the ending if there is one instead.
    fn before_step(&mut self) -> Option<Trajectory> {
        let settings = self.settings;
        let solver = &mut self.solver;
        let (t0, y_start) = (solver.t(), *solver.y());
        if t0 >= settings.t_max {
            return Some(self.run.finish(solver, Ending::TimeLimit, t0, y_start));
        }
        if self.run.accepted >= settings.max_steps {
            return Some(self.run.finish(solver, Ending::StepLimit, t0, y_start));
        }
        let h = solver.h();
        if h.is_nan() || h <= 4.0 * f64::EPSILON * t0.abs().max(1.0) {
            // Steps shrunk by non-finite trials mean the solution runs into a region where
            // the right-hand side is not finite.
            let ending = if solver.non_finite_retries() > 0 {
                Ending::NonFinite
            } else {
                Ending::StepUnderflow
            };
            return Some(self.run.finish(solver, ending, t0, y_start));
        }
        if t0 + h > settings.t_max {
            solver.set_h(settings.t_max - t0);
        }
        // The parameter splines' second derivatives, which the equations of motion read, kink
        // at the knots: a step that ends near a knot keeps the kink out of the next steps'
        // interiors, where it would make the error estimate reject them.
        let proposed = solver.h();
        let to_knot = time_to_knot(self.interior_knots, &y_start, solver.derivative(), proposed);
        self.shortened_from = to_knot.map(|tau| {
            solver.set_h(tau);
            proposed
        });
        None
    }

    /// What follows a step taken from the state [`Integration::before_step`] left: the
    /// crossings inside it, a reflection, and the checks before the next; the ending if the
    /// trajectory has one. `rhs` evaluates the dense output's extra stages.
    pub(crate) fn after_step(
        &mut self,
        step: Step,
        rhs: &mut impl FnMut(&State) -> State,
    ) -> Option<Trajectory> {
        let (surface, settings) = (self.surface, self.settings);
        let t0 = self.solver.t_prev();
        match step {
            Step::Accepted => {
                self.run.accepted += 1;
                if let Some(proposed) = self.shortened_from {
                    // Resume the step size the controller wanted before the shortened step.
                    self.solver.set_h(self.solver.h().max(proposed));
                }
            }
            Step::Rejected => {
                self.run.rejected += 1;
                return self.before_step();
            }
            Step::NonFinite => {
                let (t, y) = (self.solver.t(), *self.solver.y());
                return Some(self.run.finish(&self.solver, Ending::NonFinite, t, y));
            }
        }
        let solver = &mut self.solver;
        let (t1, y_end) = (solver.t(), *solver.y());
        let gaps_end = gaps_at(surface, &y_end);
        // The earliest crossing of an armed boundary inside the step.
        let mut first: Option<(f64, Boundary)> = None;
        for (i, boundary) in Boundary::ALL.into_iter().enumerate() {
            // A disarmed end (just reflected from, or started on) fires only once the mass is
            // past it by more than the slack, which rounding on the plane never reaches.
            let shift = if self.armed[i] { 0.0 } else { self.plane_slack };
            let (g0, rate0) = self.gaps_start[i];
            let (g1, rate1) = gaps_end[i];
            let ends = StepEnds {
                t0,
                t1,
                g0: g0 + shift,
                rate0,
                g1: g1 + shift,
                rate1,
            };
            let hit = first_crossing(&ends, |t| {
                boundary.gap(surface, &solver.interpolate(rhs, t)).0 + shift
            });
            if let Some(t) = hit {
                if first.is_none_or(|(earliest, _)| t < earliest) {
                    first = Some((t, boundary));
                }
            }
        }
        if let Some((dt, path)) = self.record.as_mut() {
            // Samples at multiples of dt inside the step, up to the crossing if there is one.
            let until = first.map_or(t1, |(t, _)| t);
            let mut k = (t0 / *dt).floor() + 1.0;
            while k * *dt < until {
                path.push((k * *dt, solver.interpolate(rhs, k * *dt)));
                k += 1.0;
            }
        }
        let Some((te, boundary)) = first else {
            for (armed, gap) in self.armed.iter_mut().zip(&gaps_end) {
                *armed = *armed || gap.0 > 0.0;
            }
            self.gaps_start = gaps_end;
            return self.before_step();
        };
        let mut ye = solver.interpolate(rhs, te);
        match boundary {
            Boundary::Inside => Some(self.run.finish(solver, Ending::FellIn, te, ye)),
            Boundary::Outside => Some(self.run.finish(solver, Ending::FellOut, te, ye)),
            Boundary::Distal | Boundary::Proximal => {
                self.run.reflections += 1;
                if self.run.reflections > settings.max_reflections {
                    return Some(self.run.finish(solver, Ending::ReflectionLimit, te, ye));
                }
                ye[0] = if boundary == Boundary::Distal {
                    surface.s1()
                } else {
                    surface.sn()
                };
                if let Some((_, path)) = self.record.as_mut() {
                    path.push((te, ye));
                }
                let kernels = self.run.kernels;
                ye = with_jets(surface, ye[0], |jets| reflect(kernels, jets, &ye));
                solver.restart(rhs, te, ye);
                self.gaps_start = gaps_at(surface, &ye);
                let index = Boundary::ALL.iter().position(|b| *b == boundary);
                self.armed[index.expect("ALL lists every boundary")] = false;
                self.before_step()
            }
        }
    }
}

/// The gaps and rates of the four boundaries at `y`.
fn gaps_at(surface: &Surface, y: &State) -> [(f64, f64); 4] {
    Boundary::ALL.map(|b| b.gap(surface, y))
}

/// The time within `h` at which s, predicted to second order from the state and its
/// derivative, first reaches an interior knot (not one it starts on), or None.
fn time_to_knot(knots: &[f64], y: &State, f: &State, h: f64) -> Option<f64> {
    let (s, v, a) = (y[0], y[2], f[2]);
    let mut first: Option<f64> = None;
    for &k in knots {
        let d = k - s;
        if d.abs() <= 1e-12 * (1.0 + k.abs()) {
            continue;
        }
        // The smallest tau in (0, h] with v tau + a tau^2 / 2 = d, by tau = 2d / (v +- root),
        // which does not cancel when a is tiny.
        let disc = v * v + 2.0 * a * d;
        if disc < 0.0 {
            continue;
        }
        let root = disc.sqrt();
        let candidates = [2.0 * d / (v + root), 2.0 * d / (v - root)];
        for tau in candidates {
            if tau > 0.0 && tau <= h && first.is_none_or(|t| tau < t) {
                first = Some(tau);
            }
        }
    }
    first
}

/// Counters kept while a trajectory runs.
struct Run<'a> {
    surface: &'a Surface,
    kernels: &'a dyn SurfaceKernels,
    seed: Seed,
    energy_start: f64,
    reflections: u32,
    accepted: u32,
    rejected: u32,
}

impl Run<'_> {
    fn finish(&self, solver: &Dop853, ending: Ending, time: f64, end: State) -> Trajectory {
        let (end_point, energy_end) = if end.iter().all(|v| v.is_finite()) {
            with_jets(self.surface, end[0], |jets| {
                (
                    self.kernels.position(jets, end[0], end[1]).cartesian,
                    self.kernels.energy(jets, end[0], end[1], end[2], end[3]),
                )
            })
        } else {
            ([f64::NAN; 3], f64::NAN)
        };
        Trajectory {
            seed: self.seed,
            ending,
            time,
            end,
            end_point,
            energy_start: self.energy_start,
            energy_end,
            reflections: self.reflections,
            accepted_steps: self.accepted,
            rejected_steps: self.rejected,
            rhs_evaluations: solver.evaluations(),
        }
    }
}
