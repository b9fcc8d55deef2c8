//! Measures the ODE crates diffsol and differential-equations against a hand-rolled
//! Dormand-Prince 5(4) on a point mass sliding on a torus (rtol 1e-10, t in [0, 200]), for the
//! runtime's choice of integrator. Run: `cargo run --release -- 200` in this folder (it is not a
//! workspace member). Written by a survey session; results are in the issue notes.

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Instant;

const RR: f64 = 0.2; // tube radius r
const RC: f64 = 1.3; // centre radius R
const G: f64 = 1.0;
const TMAX: f64 = 200.0;
const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;
const TH_IN: f64 = -1.3;
const TH_OUT: f64 = 2.4;

static EVALS: AtomicU64 = AtomicU64::new(0);

#[inline(always)]
fn rhs(y: &[f64], dy: &mut [f64]) {
    EVALS.fetch_add(1, Relaxed);
    let (st, ct) = y[1].sin_cos();
    let d = RC - RR * ct;
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = -2.0 * RR * st * y[3] * y[2] / d;
    dy[3] = (d * st * y[2] * y[2] - G * ct) / RR;
}

fn energy(y: &[f64]) -> f64 {
    let d = RC - RR * y[1].cos();
    0.5 * (d * d * y[2] * y[2] + RR * RR * y[3] * y[3]) + G * RR * (y[1].sin() - 1.0)
}

fn y0(theta0: f64) -> [f64; 4] {
    [1.0, theta0, 0.1, 0.0]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

// ---------------- baseline: hand-rolled Dormand-Prince 5(4) ----------------
mod dp5 {
    use super::*;
    const C2: f64 = 1.0 / 5.0;
    const C3: f64 = 3.0 / 10.0;
    const C4: f64 = 4.0 / 5.0;
    const C5: f64 = 8.0 / 9.0;
    const A21: f64 = 1.0 / 5.0;
    const A31: f64 = 3.0 / 40.0;
    const A32: f64 = 9.0 / 40.0;
    const A41: f64 = 44.0 / 45.0;
    const A42: f64 = -56.0 / 15.0;
    const A43: f64 = 32.0 / 9.0;
    const A51: f64 = 19372.0 / 6561.0;
    const A52: f64 = -25360.0 / 2187.0;
    const A53: f64 = 64448.0 / 6561.0;
    const A54: f64 = -212.0 / 729.0;
    const A61: f64 = 9017.0 / 3168.0;
    const A62: f64 = -355.0 / 33.0;
    const A63: f64 = 46732.0 / 5247.0;
    const A64: f64 = 49.0 / 176.0;
    const A65: f64 = -5103.0 / 18656.0;
    const B1: f64 = 35.0 / 384.0;
    const B3: f64 = 500.0 / 1113.0;
    const B4: f64 = 125.0 / 192.0;
    const B5: f64 = -2187.0 / 6784.0;
    const B6: f64 = 11.0 / 84.0;
    // error coefficients b - bhat
    const E1: f64 = 71.0 / 57600.0;
    const E3: f64 = -71.0 / 16695.0;
    const E4: f64 = 71.0 / 1920.0;
    const E5: f64 = -17253.0 / 339200.0;
    const E6: f64 = 22.0 / 525.0;
    const E7: f64 = -1.0 / 40.0;
    const N: usize = 4;

    pub struct Out {
        pub y: [f64; 4],
        pub accepted: u64,
        pub rejected: u64,
    }

    pub fn solve(y0: [f64; 4], t_end: f64) -> Out {
        let mut t = 0.0;
        let mut y = y0;
        let mut k1 = [0.0; N];
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut yt = [0.0; N];
        let mut ynew = [0.0; N];
        rhs(&y, &mut k1);
        // Hairer's initial step guess
        let sc = |i: usize, y: &[f64; N]| ATOL + RTOL * y[i].abs();
        let d0 = (0..N).map(|i| (y[i] / sc(i, &y)).powi(2)).sum::<f64>().sqrt() / 2.0;
        let d1 = (0..N).map(|i| (k1[i] / sc(i, &y)).powi(2)).sum::<f64>().sqrt() / 2.0;
        let mut h = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let (mut acc, mut rej) = (0u64, 0u64);
        let mut last_rejected = false;
        while t < t_end {
            if t + h > t_end {
                h = t_end - t;
            }
            for i in 0..N { yt[i] = y[i] + h * A21 * k1[i]; }
            rhs(&yt, &mut k2);
            for i in 0..N { yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]); }
            rhs(&yt, &mut k3);
            for i in 0..N { yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]); }
            rhs(&yt, &mut k4);
            for i in 0..N { yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]); }
            rhs(&yt, &mut k5);
            for i in 0..N { yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]); }
            rhs(&yt, &mut k6);
            for i in 0..N { ynew[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]); }
            rhs(&ynew, &mut k7);
            let mut err = 0.0;
            for i in 0..N {
                let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let s = ATOL + RTOL * y[i].abs().max(ynew[i].abs());
                err += (e / s) * (e / s);
            }
            let err = (err / N as f64).sqrt();
            let mut fac = 0.9 * err.powf(-0.2);
            fac = fac.clamp(0.2, 10.0);
            if err <= 1.0 {
                t += h;
                y = ynew;
                k1 = k7; // FSAL
                acc += 1;
                if last_rejected { fac = fac.min(1.0); }
                last_rejected = false;
            } else {
                rej += 1;
                last_rejected = true;
            }
            h *= fac;
            let _ = (C2, C3, C4, C5);
        }
        Out { y, accepted: acc, rejected: rej }
    }
}

// ---------------- differential-equations ----------------
mod de {
    use super::*;
    use differential_equations::prelude::*;

    pub struct Torus;
    impl ODE<f64, [f64; 4]> for Torus {
        fn diff(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
            rhs(y, dydt);
        }
    }
    /// theta leaves (-1.3, 2.4): product is negative outside. Terminal, both directions.
    pub struct ThetaEdges;
    impl Event<f64, [f64; 4]> for ThetaEdges {
        fn config(&self) -> EventConfig {
            EventConfig::default().terminal()
        }
        fn event(&self, _t: f64, y: &[f64; 4]) -> f64 {
            (y[1] - TH_IN) * (TH_OUT - y[1])
        }
    }
    /// Solout that only remembers the last point (no per-step Vec push).
    pub struct LastOnly(pub f64, pub [f64; 4]);
    impl Solout<f64, [f64; 4]> for LastOnly {
        fn solout<I>(&mut self, t: f64, _tp: f64, y: &[f64; 4], _yp: &[f64; 4], _i: &mut I,
                     _s: &mut Solution<f64, [f64; 4]>) -> ControlFlag<f64, [f64; 4]>
        where I: Interpolation<f64, [f64; 4]> + ?Sized {
            self.0 = t;
            self.1 = *y;
            if (TMAX - t).abs() < 1e-9 { _s.push(t, *y); }
            ControlFlag::Continue
        }
    }

    pub struct MidCheck(pub std::rc::Rc<std::cell::Cell<f64>>, pub f64);
    impl Solout<f64, [f64; 4]> for MidCheck {
        fn solout<I>(&mut self, t: f64, tp: f64, _y: &[f64; 4], _yp: &[f64; 4], i: &mut I,
                     _s: &mut Solution<f64, [f64; 4]>) -> ControlFlag<f64, [f64; 4]>
        where I: Interpolation<f64, [f64; 4]> + ?Sized {
            if t > tp && t < 20.0 {
                let ym = i.interpolate(0.5 * (t + tp)).unwrap();
                let d = ((energy(&ym) - self.1) / self.1).abs();
                if d > self.0.get() { self.0.set(d); }
            }
            ControlFlag::Continue
        }
    }
    pub fn midcheck853(y0: [f64; 4]) -> f64 {
        let m = ExplicitRungeKutta::dop853().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let cell = std::rc::Rc::new(std::cell::Cell::new(0.0));
        let mc = MidCheck(cell.clone(), energy(&y0));
        let _ = IVP::ode(&Torus, 0.0, 20.0, y0).method(m).solout(mc).solve();
        cell.get()
    }
    pub fn midcheck(y0: [f64; 4]) -> f64 {
        let m = ExplicitRungeKutta::dopri5().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let cell = std::rc::Rc::new(std::cell::Cell::new(0.0));
        let mc = MidCheck(cell.clone(), energy(&y0));
        let _ = IVP::ode(&Torus, 0.0, 20.0, y0).method(m).solout(mc).solve();
        cell.get()
    }
    pub fn solve_default(y0: [f64; 4]) -> ([f64; 4], usize, usize, usize) {
        let m = ExplicitRungeKutta::dopri5().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let sol = IVP::ode(&Torus, 0.0, TMAX, y0).method(m).solve().unwrap();
        let (_, y) = sol.last().unwrap();
        (*y, sol.evals.function, sol.steps.accepted, sol.steps.rejected)
    }
    pub fn solve_last(y0: [f64; 4]) -> ([f64; 4], f64) {
        let m = ExplicitRungeKutta::dopri5().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let so = LastOnly(0.0, y0);
        let sol = IVP::ode(&Torus, 0.0, TMAX, y0).method(m).solout(so).solve().unwrap();
        // solout was moved; LastOnly records nothing, so use solver status only. Re-derive end
        // state by pushing it ourselves below.
        let (t, y) = sol.last().map(|(t, y)| (*t, *y)).unwrap_or((f64::NAN, [f64::NAN; 4]));
        (y, t)
    }
    pub fn solve_dop853(y0: [f64; 4]) -> ([f64; 4], usize, usize, usize) {
        let m = ExplicitRungeKutta::dop853().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let sol = IVP::ode(&Torus, 0.0, TMAX, y0).method(m).solve().unwrap();
        let (_, y) = sol.last().unwrap();
        (*y, sol.evals.function, sol.steps.accepted, sol.steps.rejected)
    }
    /// fall test: terminal event on theta edges, records only the event point (LastOnly not
    /// usable with .event(), so use the default solout + event).
    pub fn fall(y0: [f64; 4]) -> (bool, f64, [f64; 4], usize) {
        let m = ExplicitRungeKutta::dopri5().rtol(RTOL).atol(ATOL).max_steps(10_000_000);
        let sol = IVP::ode(&Torus, 0.0, TMAX, y0).event(&ThetaEdges).method(m).solve().unwrap();
        let interrupted = matches!(sol.status, Status::Interrupted);
        let (t, y) = sol.last().unwrap();
        (interrupted, *t, *y, sol.evals.function)
    }
}

// ---------------- diffsol ----------------
mod ds {
    use super::*;
    use diffsol::{NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason};

    pub fn solve(y0v: [f64; 4]) -> ([f64; 4], usize, usize) {
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .rtol(RTOL)
            .atol([ATOL; 4])
            .rhs(|x, _p, _t, dy| rhs(x, dy))
            .init(move |_p, _t, y| y.copy_from_slice(&y0v), 4)
            .build()
            .unwrap();
        let mut s = problem.tsit45().unwrap();
        s.config_mut().maximum_number_timesteps = 10_000_000;
        s.set_stop_time(TMAX).unwrap();
        loop {
            match s.step().unwrap() {
                OdeSolverStopReason::TstopReached => break,
                _ => {}
            }
        }
        let y = s.state().y;
        let st = s.get_statistics();
        ([y[0], y[1], y[2], y[3]], st.number_of_steps, st.number_of_error_test_failures)
    }

    pub fn midcheck(y0v: [f64; 4]) -> (f64, f64) {
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .rtol(RTOL).atol([ATOL; 4])
            .rhs(|x, _p, _t, dy| rhs(x, dy))
            .init(move |_p, _t, y| y.copy_from_slice(&y0v), 4)
            .build().unwrap();
        let mut s = problem.tsit45().unwrap();
        s.set_stop_time(20.0).unwrap();
        let e0 = energy(&y0v);
        let (mut worst_mid, mut worst_end) = (0.0f64, 0.0f64);
        let mut tp = 0.0;
        loop {
            let r = s.step().unwrap();
            let t = s.state().t;
            let ym = s.interpolate(0.5 * (t + tp)).unwrap();
            worst_mid = worst_mid.max(((energy(&[ym[0], ym[1], ym[2], ym[3]]) - e0) / e0).abs());
            let y = s.state().y;
            worst_end = worst_end.max(((energy(&[y[0], y[1], y[2], y[3]]) - e0) / e0).abs());
            tp = t;
            if let OdeSolverStopReason::TstopReached = r { break; }
        }
        (worst_mid, worst_end)
    }
    /// Full event set: theta edges (stop), s = 0 / pi (reflect sdot, continue).
    pub fn fall(y0v: [f64; 4]) -> (i32, f64, [f64; 4], usize, usize) {
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .rtol(RTOL)
            .atol([ATOL; 4])
            .rhs(|x, _p, _t, dy| rhs(x, dy))
            .init(move |_p, _t, y| y.copy_from_slice(&y0v), 4)
            .root(|x, _p, _t, g| {
                g[0] = x[1] - TH_IN;
                g[1] = x[1] - TH_OUT;
                g[2] = x[0];
                g[3] = x[0] - std::f64::consts::PI;
            }, 4)
            .build()
            .unwrap();
        let mut s = problem.tsit45().unwrap();
        s.config_mut().maximum_number_timesteps = 10_000_000;
        s.set_stop_time(TMAX).unwrap();
        let mut reflections = 0;
        loop {
            match s.step().unwrap() {
                OdeSolverStopReason::TstopReached => {
                    let y = s.state().y;
                    return (0, TMAX, [y[0], y[1], y[2], y[3]], reflections, s.get_statistics().number_of_steps);
                }
                OdeSolverStopReason::RootFound(t, idx) => {
                    s.state_mut_back(t).unwrap();
                    let y = s.state().y;
                    let yy = [y[0], y[1], y[2], y[3]];
                    match idx {
                        0 => return (-1, t, yy, reflections, s.get_statistics().number_of_steps),
                        1 => return (1, t, yy, reflections, s.get_statistics().number_of_steps),
                        _ => {
                            // reflect: sdot -> -sdot, continue from the event point
                            reflections += 1;
                            let mut st = s.state_mut();
                            st.y[2] = -st.y[2];
                            // dy must be consistent with the new y
                            let mut dy = [0.0; 4];
                            rhs(&[st.y[0], st.y[1], st.y[2], st.y[3]], &mut dy);
                            for i in 0..4 { st.dy[i] = dy[i]; }
                        }
                    }
                }
                OdeSolverStopReason::InternalTimestep => {}
            }
        }
    }
}

fn bench<F: FnMut()>(reps: usize, mut f: F) -> f64 {
    f(); // warm-up
    let mut v = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        f();
        v.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    median(v)
}

fn main() {
    let reps: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(200);
    let yi = y0(0.3);
    let e0 = energy(&yi);
    println!("E0 = {e0:.15}");

    // counts / drift (one run each)
    EVALS.store(0, Relaxed);
    let b = dp5::solve(yi, TMAX);
    let b_ev = EVALS.swap(0, Relaxed);
    let (de_y, de_f, de_acc, de_rej) = de::solve_default(yi);
    let de_ev = EVALS.swap(0, Relaxed);
    let (de8_y, de8_f, de8_acc, de8_rej) = de::solve_dop853(yi);
    let de8_ev = EVALS.swap(0, Relaxed);
    let (ds_y, ds_steps, ds_rej) = ds::solve(yi);
    let ds_ev = EVALS.swap(0, Relaxed);
    let (del_y, del_t) = de::solve_last(yi);
    EVALS.store(0, Relaxed);
    let drift = |y: &[f64; 4]| ((energy(y) - e0) / e0).abs();
    println!("baseline dp5 : rhs={b_ev} acc={} rej={} drift={:.3e} y={:?}", b.accepted, b.rejected, drift(&b.y), b.y);
    println!("de dopri5    : rhs={de_ev} (lib says {de_f}) acc={de_acc} rej={de_rej} drift={:.3e} y={:?}", drift(&de_y), de_y);
    println!("de dopri5/last-only solout: t_end={del_t} drift={:.3e}", drift(&del_y));
    println!("de dop853    : rhs={de8_ev} (lib says {de8_f}) acc={de8_acc} rej={de8_rej} drift={:.3e} y={:?}", drift(&de8_y), de8_y);
    println!("diffsol tsit45: rhs={ds_ev} steps={ds_steps} errfail={ds_rej} drift={:.3e} y={:?}", drift(&ds_y), ds_y);

    // timing, interleaved per repetition block to share the noise
    let tb = bench(reps, || { std::hint::black_box(dp5::solve(std::hint::black_box(yi), TMAX)); });
    let tde = bench(reps, || { std::hint::black_box(de::solve_default(std::hint::black_box(yi))); });
    let tdel = bench(reps, || { std::hint::black_box(de::solve_last(std::hint::black_box(yi))); });
    let tde8 = bench(reps, || { std::hint::black_box(de::solve_dop853(std::hint::black_box(yi))); });
    let tds = bench(reps, || { std::hint::black_box(ds::solve(std::hint::black_box(yi))); });
    println!("median us/trajectory ({reps} reps): baseline {tb:.0}, de-dopri5 {tde:.0}, de-dopri5-lastonly {tdel:.0}, de-dop853 {tde8:.0}, diffsol-tsit45 {tds:.0}");

    println!("max rel energy error at step midpoints (interpolated), t<20: de-dopri5 {:.2e}; diffsol (mid, endpoints) {:?}", de::midcheck(yi), ds::midcheck(yi));
    println!("de dop853 midpoint energy err {:.2e}", de::midcheck853(yi));
    let yr = [0.05, 0.3, -0.1, 0.0];
    let (k, t3, y3, refl, st) = ds::fall(yr);
    println!("diffsol reflect test s0=0.05 sdot0=-0.1: kind={k} t={t3} refl={refl} steps={st} s={:.6} E-drift={:.2e}", y3[0], ((energy(&y3)-energy(&yr))/energy(&yr)).abs());
    // fall test
    let yf = y0(1.5);
    let (intr, t, y, f) = de::fall(yf);
    println!("de fall: interrupted={intr} t={t:.12} theta={:.9} s={:.6} rhs={f} E-drift={:.2e}", y[1], y[0], ((energy(&y) - energy(&yf)) / energy(&yf)).abs());
    let (k, t2, y2, refl, st) = ds::fall(yf);
    println!("diffsol fall: kind={k} (-1 in, +1 out) t={t2:.12} theta={:.9} s={:.6} reflections={refl} steps={st} E-drift={:.2e}", y2[1], y2[0], ((energy(&y2) - energy(&yf)) / energy(&yf)).abs());
    let tdef = bench(reps, || { std::hint::black_box(de::fall(std::hint::black_box(yf))); });
    let tdsf = bench(reps, || { std::hint::black_box(ds::fall(std::hint::black_box(yf))); });
    println!("median us fall: de {tdef:.1}, diffsol {tdsf:.1}");
}
