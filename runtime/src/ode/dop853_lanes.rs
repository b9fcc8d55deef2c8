//! The twelve stages of a DOP853 step for [`LANES`] integrators at once, each lane with its own
//! state and step size: the right-hand side is evaluated for all lanes together (one vectorised
//! kernel call instead of one a lane), and every lane performs the IEEE operations of
//! [`Dop853::step`] in the same order, so its step is the scalar one's to the bit. Everything
//! between steps (limits, events, reflections, the dense output) stays with each lane's own
//! [`Dop853`].

use crate::ode::dop853::{Dop853, Judgement, State, Step};
use crate::ode::dop853_tableau::{A, B, BH, ER};
use crate::surface::kernel::{Lanes, LANES};

/// A state of every lane, component-major: `[component][lane]`.
pub type StateLanes = [Lanes; 4];

/// `y + h sum_j c_j k_j` per lane, term by term in stage order, skipping zero coefficients:
/// per lane the operations of the scalar `axpy` (`out += (h c) k`), in its order.
#[inline(always)]
fn axpy_lanes(y: &StateLanes, h: &Lanes, coefficients: &[f64], k: &[StateLanes]) -> StateLanes {
    let mut out = *y;
    for (c, kj) in coefficients.iter().zip(k) {
        if *c != 0.0 {
            for i in 0..4 {
                for l in 0..LANES {
                    out[i][l] += h[l] * c * kj[i][l];
                }
            }
        }
    }
    out
}

/// Attempts one step of size `h()` on every lane that holds an integrator, as
/// [`Dop853::step`] would on each. `rhs` evaluates f for all lanes at once; lanes without an
/// integrator are given a copy of an occupied lane's state, and their results are dropped.
/// Returns each occupied lane's [`Step`].
///
/// Compiled a second time for AVX2 and run in it where the CPU has it (the runtime crate is
/// built for the target's baseline, where a register holds two lanes): element-wise
/// arithmetic gives the same bits in either.
pub fn step_lanes(
    solvers: [Option<&mut Dop853>; LANES],
    rhs: &mut impl FnMut(&StateLanes) -> StateLanes,
) -> [Option<Step>; LANES] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        /// # Safety
        /// The CPU must run AVX2.
        #[target_feature(enable = "avx2")]
        unsafe fn in_avx2(
            solvers: [Option<&mut Dop853>; LANES],
            rhs: &mut impl FnMut(&StateLanes) -> StateLanes,
        ) -> [Option<Step>; LANES] {
            step_lanes_inlined(solvers, rhs)
        }
        // SAFETY: checked just above.
        return unsafe { in_avx2(solvers, rhs) };
    }
    step_lanes_inlined(solvers, rhs)
}

/// The body of [`step_lanes`], inlined into each instruction set's copy.
#[inline(always)]
fn step_lanes_inlined(
    solvers: [Option<&mut Dop853>; LANES],
    rhs: &mut impl FnMut(&StateLanes) -> StateLanes,
) -> [Option<Step>; LANES] {
    let mut solvers = solvers;
    let Some(filler) = solvers.iter().position(Option::is_some) else {
        return [None; LANES];
    };
    // Gather: each lane's state, derivative and step size, an occupied lane's for the empty.
    let mut y = [[0.0; LANES]; 4];
    let mut k = [[[0.0; LANES]; 4]; 13];
    let mut h = [0.0; LANES];
    for l in 0..LANES {
        let from = if solvers[l].is_some() { l } else { filler };
        let solver = solvers[from].as_deref().expect("an occupied lane");
        let (yl, fl, hl) = solver.step_start();
        for i in 0..4 {
            y[i][l] = yl[i];
            k[0][i][l] = fl[i];
        }
        h[l] = hl;
    }
    macro_rules! stages {
        ($($i:literal)*) => {$(
            let stage = axpy_lanes(&y, &h, &A[$i][..$i], &k[..$i]);
            k[$i] = rhs(&stage);
        )*};
    }
    stages!(1 2 3 4 5 6 7 8 9 10 11);
    let y_new = axpy_lanes(&y, &h, &B, &k[..12]);
    // The error sums of every lane together: per lane `judge`'s sums, term by term.
    let mut sums = [[[0.0; LANES]; 2]; 4];
    for (i, sums) in sums.iter_mut().enumerate() {
        for (j, kj) in k[..12].iter().enumerate() {
            for l in 0..LANES {
                sums[0][l] += ER[j] * kj[i][l];
                sums[1][l] += (B[j] - BH[j]) * kj[i][l];
            }
        }
    }
    // Scatter the stages and judge each lane's step.
    let mut judgements = [None; LANES];
    for (l, solver) in solvers.iter_mut().enumerate() {
        let Some(solver) = solver.as_deref_mut() else {
            continue;
        };
        let stages: [State; 12] = std::array::from_fn(|j| std::array::from_fn(|i| k[j][i][l]));
        solver.set_stages(&stages);
        let y_lane: State = std::array::from_fn(|i| y_new[i][l]);
        let lane_sums: [[f64; 2]; 4] = std::array::from_fn(|i| [sums[i][0][l], sums[i][1][l]]);
        judgements[l] = Some((solver.judge_from(&y_lane, &lane_sums), y_lane));
    }
    // f at the new state of the accepted lanes, together; the others get an accepted lane's.
    let mut steps = [None; LANES];
    let accepted = |j: &Option<(Judgement, State)>| matches!(j, Some((Judgement::Accept(_), _)));
    let Some(filler) = judgements.iter().position(accepted) else {
        for (step, judgement) in steps.iter_mut().zip(&judgements) {
            if let Some((Judgement::Done(done), _)) = judgement {
                *step = Some(*done);
            }
        }
        return steps;
    };
    let mut at = [[0.0; LANES]; 4];
    for l in 0..LANES {
        let from = if accepted(&judgements[l]) { l } else { filler };
        let (_, y_lane) = judgements[from].expect("an accepted lane");
        for i in 0..4 {
            at[i][l] = y_lane[i];
        }
    }
    let f_new = rhs(&at);
    for (l, solver) in solvers.iter_mut().enumerate() {
        let (Some(solver), Some((judgement, y_lane))) = (solver.as_deref_mut(), judgements[l])
        else {
            continue;
        };
        steps[l] = Some(match judgement {
            Judgement::Accept(h_new) => {
                solver.accept(y_lane, h_new, std::array::from_fn(|i| f_new[i][l]))
            }
            Judgement::Done(done) => done,
        });
    }
    steps
}
