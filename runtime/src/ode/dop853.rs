//! DOP853: the explicit Runge-Kutta pair of order 8(5,3) by Dormand and Prince with Hairer's
//! step-size control and 7th-order dense output, for the 4-component point-mass state. The
//! dense-output stages are computed only when a step is interpolated (near a boundary).
// Hand-written: the `differential-equations` crate's DOP853 interpolant has errors of 1e-6 off
// the step midpoint at rtol 1e-10 (measured; see ARCHITECTURE.md), too coarse for events.

use crate::ode::dop853_tableau::{A, B, BH, D, ER};

/// The state of a point mass: (s, theta, s', theta').
pub type State = [f64; 4];

/// The outcome of one attempted step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    Accepted,
    Rejected,
    /// The error estimate or the new state was not finite too often: a trial step that strays
    /// where the right-hand side is not finite is retried 10 times shorter, up to
    /// [`NON_FINITE_RETRIES`] times over the whole integration.
    NonFinite,
}

/// The safety factor on the optimal step: Hairer's default is 0.9; 0.8 took 8% fewer step
/// attempts on the example preset at rtol 1e-10 (12,090 against 13,180: 19% of the steps were
/// rejected at 0.9, 6% at 0.8), with the same outcomes.
const SAFETY: f64 = 0.8;
/// How often, over one integration, a step with a non-finite result is retried 10 times shorter
/// (a wild trial step needs a few; a solution running into a non-finite region, ever more).
pub const NON_FINITE_RETRIES: u32 = 50;

/// Hairer's limits: a step grows by at most 6 and shrinks by at most 3 at a time.
const MAX_GROW: f64 = 6.0;
const MAX_SHRINK: f64 = 3.0;

/// What the error estimate made of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Judgement {
    /// Accepted, with the next step size; f at the new state is still to be evaluated.
    Accept(f64),
    /// Rejected or not finite: the step ends here.
    Done(Step),
}

/// An integrator over one autonomous system y' = f(y) with y in R^4.
#[derive(Clone, Debug)]
pub struct Dop853 {
    rtol: f64,
    atol: f64,
    /// The largest step (the length of the whole interval).
    h_max: f64,
    t: f64,
    y: State,
    /// f(y) at t (first-same-as-last).
    f: State,
    h: f64,
    t_prev: f64,
    y_prev: State,
    h_prev: f64,
    k: [State; 16],
    cont: [State; 8],
    dense_ready: bool,
    last_rejected: bool,
    evaluations: u64,
    non_finite_retries: u32,
}

/// y + h sum_j c_j k_j, term by term in stage order, skipping zero coefficients. Inlined
/// where the coefficients are constants (the stages of [`Dop853::step`]), so the zero tests
/// and the loop fold away; the operations and their order are the same either way.
#[inline(always)]
fn axpy(y: &State, h: f64, coefficients: &[f64], k: &[State]) -> State {
    let mut out = *y;
    for (c, kj) in coefficients.iter().zip(k) {
        if *c != 0.0 {
            for i in 0..4 {
                out[i] += h * c * kj[i];
            }
        }
    }
    out
}

impl Dop853 {
    /// Starts at (t0, y0) on [t0, t0 + span]; the first step is chosen as Hairer's `hinit` does.
    pub fn new(
        rhs: &mut impl FnMut(&State) -> State,
        t0: f64,
        y0: State,
        span: f64,
        rtol: f64,
        atol: f64,
    ) -> Dop853 {
        let mut solver = Dop853 {
            rtol,
            atol,
            h_max: span,
            t: t0,
            y: y0,
            f: rhs(&y0),
            h: 0.0,
            t_prev: t0,
            y_prev: y0,
            h_prev: 0.0,
            k: [[0.0; 4]; 16],
            cont: [[0.0; 4]; 8],
            dense_ready: false,
            last_rejected: false,
            evaluations: 1,
            non_finite_retries: 0,
        };
        solver.h = solver.initial_step(rhs);
        solver
    }

    /// Hairer's starting step: an explicit Euler probe of the second derivative.
    /// A trial that strayed into non-finite values: rejected, the next one ten times shorter,
    /// up to NON_FINITE_RETRIES times per trajectory.
    fn retry_shorter(&mut self, h: f64) -> Step {
        self.non_finite_retries += 1;
        if self.non_finite_retries > NON_FINITE_RETRIES {
            return Step::NonFinite;
        }
        self.h = h / 10.0;
        self.last_rejected = true;
        Step::Rejected
    }

    /// The state at which [`Dop853::new`]'s starting step evaluates f a second time, from the
    /// start `y0` and `f0 = f(y0)` (so that a caller can evaluate it ahead, as the lanes do),
    /// and the step `h` it is at.
    pub fn starting_probe(y0: &State, f0: &State, span: f64, rtol: f64, atol: f64) -> (State, f64) {
        let scale: State = std::array::from_fn(|i| atol + rtol * y0[i].abs());
        let norm = |v: &State| {
            (0..4)
                .map(|i| (v[i] / scale[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let (dnf, dny) = (norm(f0).powi(2), norm(y0).powi(2));
        // Hairer's first guess, never below his 1e-6 for a zero state: a state near zero on the
        // scale of atol (a seed at s = 0, theta = 1.4e-16) gave 1.6e-19, below the underflow
        // bound at t = 0, while theta = 0 exactly took the 1e-6 branch and ran.
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            ((dny / dnf).sqrt() * 0.01).max(1e-6)
        };
        h = h.min(span);
        (std::array::from_fn(|i| y0[i] + h * f0[i]), h)
    }

    fn initial_step(&mut self, rhs: &mut impl FnMut(&State) -> State) -> f64 {
        let scale: State = std::array::from_fn(|i| self.atol + self.rtol * self.y[i].abs());
        let norm = |v: &State| {
            (0..4)
                .map(|i| (v[i] / scale[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let dnf = norm(&self.f).powi(2);
        let (probe, h) = Dop853::starting_probe(&self.y, &self.f, self.h_max, self.rtol, self.atol);
        let f1 = rhs(&probe);
        self.evaluations += 1;
        let change: State = std::array::from_fn(|i| f1[i] - self.f[i]);
        let der2 = norm(&change) / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        (100.0 * h).min(h1).min(self.h_max)
    }

    /// Restarts from a new state at time `t` (after a reflection), keeping the step size.
    pub fn restart(&mut self, rhs: &mut impl FnMut(&State) -> State, t: f64, y: State) {
        self.t = t;
        self.y = y;
        self.f = rhs(&y);
        self.evaluations += 1;
        self.y_prev = y;
        self.t_prev = self.t;
        self.h_prev = 0.0;
        self.dense_ready = false;
        self.last_rejected = false;
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &State {
        &self.y
    }
    /// f(y) at the current time.
    pub fn derivative(&self) -> &State {
        &self.f
    }
    /// The next step size.
    pub fn h(&self) -> f64 {
        self.h
    }
    pub fn set_h(&mut self, h: f64) {
        self.h = h;
    }
    /// Trial steps retried because their result was not finite.
    pub fn non_finite_retries(&self) -> u32 {
        self.non_finite_retries
    }
    /// Right-hand-side evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Attempts one step of size `h()`.
    pub fn step(&mut self, rhs: &mut impl FnMut(&State) -> State) -> Step {
        let h = self.h;
        self.k[0] = self.f;
        // Stage by stage with the stage number a constant, so that each row of A is known
        // where it is used (see `axpy`).
        macro_rules! stages {
            ($($i:literal)*) => {$(
                let stage = axpy(&self.y, h, &A[$i][..$i], &self.k[..$i]);
                self.k[$i] = rhs(&stage);
            )*};
        }
        stages!(1 2 3 4 5 6 7 8 9 10 11);
        let y_new = axpy(&self.y, h, &B, &self.k[..12]);
        match self.judge(&y_new) {
            Judgement::Accept(h_new) => {
                let f_new = rhs(&y_new);
                self.accept(y_new, h_new, f_new)
            }
            Judgement::Done(step) => step,
        }
    }

    /// The stages of a step computed elsewhere (the lane-batched step): `k[1..12]` of the
    /// step from the current state with step `h()`; `k[0]` is the current derivative.
    pub(crate) fn set_stages(&mut self, k: &[State; 12]) {
        self.k[..12].copy_from_slice(k);
    }

    /// The current state and its derivative, and the step size: what a step starts from.
    pub(crate) fn step_start(&self) -> (&State, &State, f64) {
        (&self.y, &self.f, self.h)
    }

    /// The error estimate and step-size control of a step whose twelve stages are in `k`
    /// and whose result is `y_new`: either the step is accepted (then f(y_new) is needed, and
    /// [`Dop853::accept`] finishes it) or it ends here.
    // Component loops index four parallel arrays (y, y_new, the stages): clearer than zips.
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn judge(&mut self, y_new: &State) -> Judgement {
        let mut sums = [[0.0; 2]; 4];
        for (i, sums) in sums.iter_mut().enumerate() {
            let (mut e5, mut e3) = (0.0, 0.0);
            for j in 0..12 {
                e5 += ER[j] * self.k[j][i];
                e3 += (B[j] - BH[j]) * self.k[j][i];
            }
            *sums = [e5, e3];
        }
        self.judge_from(y_new, &sums)
    }

    /// [`Dop853::judge`] from the stages' error sums of each component, `[e5, e3]`: the
    /// 5th-order estimate `sum_j ER_j k_j` and the 3rd-order `sum_j (B_j - BH_j) k_j`, each
    /// summed from 0 in stage order (the lanes compute them for all their integrators at once).
    pub(crate) fn judge_from(&mut self, y_new: &State, sums: &[[f64; 2]; 4]) -> Judgement {
        let h = self.h;
        self.evaluations += 11;
        let mut err = 0.0;
        let mut err2 = 0.0;
        for (i, &[e5, e3]) in sums.iter().enumerate() {
            let scale = self.atol + self.rtol * self.y[i].abs().max(y_new[i].abs());
            err += (e5 / scale).powi(2);
            err2 += (e3 / scale).powi(2);
        }
        let mut deno = err + 0.01 * err2;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err * (1.0 / (4.0 * deno)).sqrt();
        if !err.is_finite() || !y_new.iter().all(|v| v.is_finite()) {
            return Judgement::Done(self.retry_shorter(h));
        }
        let fac11 = err.powf(0.125);
        if err <= 1.0 {
            let fac = (fac11 / SAFETY).clamp(1.0 / MAX_GROW, MAX_SHRINK);
            let mut h_new = h / fac;
            if self.last_rejected {
                h_new = h_new.min(h);
            }
            self.last_rejected = false;
            Judgement::Accept(h_new)
        } else {
            self.h = h / (fac11 / SAFETY).min(MAX_SHRINK);
            self.last_rejected = true;
            Judgement::Done(Step::Rejected)
        }
    }

    /// Finishes an accepted step: `f_new` is f(y_new), `h_new` the step [`Dop853::judge`] chose.
    pub(crate) fn accept(&mut self, y_new: State, h_new: f64, f_new: State) -> Step {
        let h = self.h;
        self.evaluations += 1;
        if !f_new.iter().all(|v| v.is_finite()) {
            // The step lands where the right-hand side is not finite.
            return self.retry_shorter(h);
        }
        self.k[12] = f_new;
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.h_prev = h;
        self.t += h;
        self.y = y_new;
        self.f = f_new;
        self.h = h_new.min(self.h_max);
        self.dense_ready = false;
        Step::Accepted
    }

    /// The start of the last accepted step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// The state at `t` inside the last accepted step, from the 7th-order dense output.
    pub fn interpolate(&mut self, rhs: &mut impl FnMut(&State) -> State, t: f64) -> State {
        if self.h_prev == 0.0 {
            return self.y;
        }
        if !self.dense_ready {
            self.prepare_dense(rhs);
        }
        let s = (t - self.t_prev) / self.h_prev;
        let s1 = 1.0 - s;
        let c = &self.cont;
        std::array::from_fn(|i| {
            let conpar = c[4][i] + s * (c[5][i] + s1 * (c[6][i] + s * c[7][i]));
            c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * conpar)))
        })
    }

    /// The three extra stages and the coefficients of the dense-output polynomial.
    fn prepare_dense(&mut self, rhs: &mut impl FnMut(&State) -> State) {
        let h = self.h_prev;
        for i in 13..16 {
            let stage = axpy(&self.y_prev, h, &A[i][..i], &self.k[..i]);
            self.k[i] = rhs(&stage);
        }
        self.evaluations += 3;
        for i in 0..4 {
            let ydiff = self.y[i] - self.y_prev[i];
            let bspl = h * self.k[0][i] - ydiff;
            self.cont[0][i] = self.y_prev[i];
            self.cont[1][i] = ydiff;
            self.cont[2][i] = bspl;
            self.cont[3][i] = ydiff - h * self.k[12][i] - bspl;
            for (r, row) in D.iter().enumerate() {
                let sum: f64 = row.iter().zip(&self.k).map(|(d, k)| d * k[i]).sum();
                self.cont[4 + r][i] = h * sum;
            }
        }
        self.dense_ready = true;
    }
}

#[cfg(test)]
mod tests {
    use crate::ode::dop853_tableau::{A, B, BH, C, D, ER};

    #[test]
    fn the_tableau_is_consistent() {
        // Each stage's row sums to its node, the weights sum to one, the error weights to zero.
        for i in 1..16 {
            if i == 12 {
                continue;
            }
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-13, "row {i}: {row} vs {}", C[i]);
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-13);
        assert!((BH.iter().sum::<f64>() - 1.0).abs() < 1e-13);
        assert!(ER.iter().sum::<f64>().abs() < 1e-13);
        // The dense-output corrections vanish on constants.
        for row in &D {
            assert!(row.iter().sum::<f64>().abs() < 1e-10, "{row:?}");
        }
    }
}
