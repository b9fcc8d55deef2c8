//! The runtime's kernel trait implemented by the generated models: the only place where
//! generated code and the runtime meet.

use peristome_runtime::{
    Constant, Input, Interface, Lanes, Metric, MetricLanes, Normal, Position, SurfaceKernels,
    Tangents, TangentsLanes,
};

use crate::generated;

/// The instruction sets every dispatched generated kernel is compiled for, widest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InstructionSet {
    /// AVX-512 F and VL: 32 vector registers, so the kernel spills less.
    Avx512,
    /// AVX2: three-operand instructions, 256-bit lanes.
    Avx2,
    /// The target's baseline (SSE2 on x86-64; every other architecture).
    Baseline,
}

impl InstructionSet {
    /// Every set, widest first.
    pub const ALL: [InstructionSet; 3] = [
        InstructionSet::Avx512,
        InstructionSet::Avx2,
        InstructionSet::Baseline,
    ];

    /// The widest this CPU has, detected once per process.
    #[inline]
    pub fn of_this_cpu() -> InstructionSet {
        static WIDEST: std::sync::OnceLock<InstructionSet> = std::sync::OnceLock::new();
        *WIDEST.get_or_init(|| {
            let widest = Self::ALL.into_iter().find(|set| set.runs_here());
            widest.unwrap_or(InstructionSet::Baseline)
        })
    }

    /// Whether this CPU (and its operating system) runs code compiled for the set.
    #[inline]
    pub fn runs_here(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            // rustc's `avx512f` implies AVX2 and FMA (and F16C, which nothing here uses):
            // detect what the version's code may use.
            InstructionSet::Avx512 => {
                std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            InstructionSet::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            InstructionSet::Baseline => true,
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The name printed by the benches.
    pub fn name(self) -> &'static str {
        match self {
            InstructionSet::Avx512 => "AVX-512",
            InstructionSet::Avx2 => "AVX2",
            InstructionSet::Baseline => "baseline",
        }
    }
}

/// Defines, inside an `impl` of a model's kernels, a generated kernel compiled in every
/// instruction set, and three functions over it: `$dispatched` (the widest set this CPU has),
/// `$with` (a given set, or `None` if this CPU lacks it) and `$unchecked`. `$body` calls the
/// generated kernel with the arguments and the `sincos::SinCos` named `$lanes` (in the AVX-512
/// copy `sincos::$wide`: `Avx512` for the lane kernels, whose batches fill 512-bit registers,
/// `Avx2` for the scalar ones, whose batches of a few values fit one 256-bit register and ran
/// slower in 512 bits); it is compiled once per set, inside that set's target features (the
/// jets are read there too, so that they go from the runtime's slice to registers unstored).
/// Rust never contracts `a * b + c` into a fused multiply-add (AVX-512 enables the
/// instruction, but only an explicit `mul_add` would use it, and the generated code has none),
/// and every `sincos` implementation performs the portable lanes' operations in their order,
/// so every version gives the same results to the bit.
///
/// With `fallbacks: speculative`, each set's copy runs `$body` over `sincos::Speculative` (no
/// call to libm in it) and, when an argument was outside the fast paths' ranges, runs it again
/// in a cold copy of that set with the fallbacks (`fallbacks: inline`, the default, has only
/// the latter): the same bits either way.
macro_rules! dispatch {
    (
        $module:ident,
        $(#[$doc:meta])*
        $dispatched:ident,
        $with:ident,
        $unchecked:ident,
        ($($arg:ident: $arg_type:ty),* $(,)?) -> $output:ty,
        avx512_sincos: $wide:ident,
        |$lanes:ident| $body:block
    ) => {
        dispatch!(
            $module,
            $(#[$doc])*
            $dispatched,
            $with,
            $unchecked,
            ($($arg: $arg_type),*) -> $output,
            avx512_sincos: $wide,
            fallbacks: inline,
            |$lanes| $body
        );
    };
    (
        $module:ident,
        $(#[$doc:meta])*
        $dispatched:ident,
        $with:ident,
        $unchecked:ident,
        ($($arg:ident: $arg_type:ty),* $(,)?) -> $output:ty,
        avx512_sincos: $wide:ident,
        fallbacks: $fallbacks:ident,
        |$lanes:ident| $body:block
    ) => {
        $(#[$doc])*
        #[inline]
        pub fn $dispatched($($arg: $arg_type),*) -> $output {
            let set = InstructionSet::of_this_cpu();
            // SAFETY: `of_this_cpu` returns a set this CPU runs.
            unsafe { Self::$unchecked(set, $($arg),*) }
        }

        #[doc = concat!(
            "[`Self::",
            stringify!($dispatched),
            "`] compiled for `set`, or `None` if this CPU lacks it (the same bits in every set)."
        )]
        #[inline]
        pub fn $with(set: InstructionSet, $($arg: $arg_type),*) -> Option<$output> {
            // SAFETY: checked by `runs_here` first.
            set.runs_here().then(|| unsafe { Self::$unchecked(set, $($arg),*) })
        }

        /// # Safety
        /// `set.runs_here()` must hold.
        #[inline]
        unsafe fn $unchecked(set: InstructionSet, $($arg: $arg_type),*) -> $output {
            use generated::$module::sincos;
            fn baseline($($arg: $arg_type),*) -> $output {
                dispatch!(@run $fallbacks, sincos::Baseline::default(), |$lanes| $body,
                    baseline_exact($($arg),*))
            }
            dispatch!(@exact $fallbacks, baseline_exact, (), ($($arg: $arg_type),*) -> $output,
                sincos::Baseline::default(), |$lanes| $body);
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f", enable = "avx512vl")]
                fn avx512($($arg: $arg_type),*) -> $output {
                    // SAFETY: compiled for AVX-512, run only where the CPU has it (the callers'
                    // promise). An exact copy (`speculative`) has the same features: a safe
                    // call.
                    dispatch!(@run $fallbacks, unsafe { sincos::$wide::new_unchecked() },
                        |$lanes| $body, avx512_exact($($arg),*))
                }
                dispatch!(@exact $fallbacks, avx512_exact,
                    (#[target_feature(enable = "avx512f", enable = "avx512vl")]),
                    ($($arg: $arg_type),*) -> $output,
                    // SAFETY: as in `avx512`.
                    unsafe { sincos::$wide::new_unchecked() }, |$lanes| $body);
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $arg_type),*) -> $output {
                    // SAFETY: compiled for AVX2, run only where the CPU has it (the callers'
                    // promise). An exact copy (`speculative`) has the same features: a safe
                    // call.
                    dispatch!(@run $fallbacks, unsafe { sincos::Avx2::new_unchecked() },
                        |$lanes| $body, avx2_exact($($arg),*))
                }
                dispatch!(@exact $fallbacks, avx2_exact, (#[target_feature(enable = "avx2")]),
                    ($($arg: $arg_type),*) -> $output,
                    // SAFETY: as in `avx2`.
                    unsafe { sincos::Avx2::new_unchecked() }, |$lanes| $body);
                match set {
                    // SAFETY: the caller promises the CPU runs AVX-512 F, VL, AVX2, FMA.
                    InstructionSet::Avx512 => unsafe { avx512($($arg),*) },
                    // SAFETY: the caller promises the CPU runs AVX2.
                    InstructionSet::Avx2 => unsafe { avx2($($arg),*) },
                    InstructionSet::Baseline => baseline($($arg),*),
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                let _ = set; // Only the baseline exists here.
                baseline($($arg),*)
            }
        }
    };
    // One set's body: as it is, or speculated with a cold exact copy to fall back on.
    (@run inline, $set_lanes:expr, |$lanes:ident| $body:block, $exact:expr) => {{
        let $lanes = $set_lanes;
        $body
    }};
    // The exact copy runs the whole body again: what the speculative one wrote (the RHS's
    // jets, whose ellipse terms are the sine's fast path's) is written again, with the
    // fallbacks' values.
    (@run speculative, $set_lanes:expr, |$lanes:ident| $body:block, $exact:expr) => {{
        let in_range = std::cell::Cell::new(true);
        let out = {
            let $lanes = sincos::Speculative::new($set_lanes, &in_range);
            $body
        };
        if in_range.get() {
            out
        } else {
            $exact
        }
    }};
    // The cold copy with the fallbacks, for `speculative` only.
    (@exact inline, $($rest:tt)*) => {};
    (
        @exact speculative,
        $name:ident,
        ($($feature:tt)*),
        ($($arg:ident: $arg_type:ty),*) -> $output:ty,
        $set_lanes:expr,
        |$lanes:ident| $body:block
    ) => {
        #[cold]
        #[inline(never)]
        $($feature)*
        fn $name($($arg: $arg_type),*) -> $output {
            let $lanes = $set_lanes;
            $body
        }
    };
}

/// Implements [`SurfaceKernels`] for a generated module (all surface modules share one shape).
macro_rules! surface_kernels {
    ($ty:ident, $module:ident) => {
        #[doc = concat!("The kernels generated from `models/", stringify!($module), ".model`.")]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct $ty;

        impl $ty {
            fn fields(jets: &[f64]) -> &[f64; generated::$module::INPUT_FIELDS.len()] {
                jets.try_into()
                    .expect("the runtime fills one value per input")
            }

            fn jets(jets: &[f64]) -> generated::$module::Jets {
                generated::$module::Jets::from_fields(Self::fields(jets))
            }

            dispatch!(
                $module,
                /// The generated `accel` from the runtime's jets, in the widest instruction
                /// set this CPU has: what the integrator calls.
                dispatched_accel,
                accel_with,
                accel_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                    theta: f64,
                    sdot: f64,
                    thetadot: f64,
                ) -> generated::$module::Accel,
                avx512_sincos: Avx2,
                fallbacks: speculative,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::accel_using(lanes, &jets, s, theta, sdot, thetadot)
                }
            );

            dispatch!(
                $module,
                /// [`SurfaceKernels::rhs`]: the jets at s from `surface`, then the generated
                /// `accel`, both compiled for the widest instruction set this CPU has.
                dispatched_rhs,
                rhs_with,
                rhs_unchecked,
                (
                    surface: &peristome_runtime::Surface,
                    jets: &mut [f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                    theta: f64,
                    sdot: f64,
                    thetadot: f64,
                ) -> generated::$module::Accel,
                avx512_sincos: Avx2,
                fallbacks: speculative,
                |lanes| {
                    surface.fill_varying_using(lanes, s, jets);
                    let jets = generated::$module::Jets::from_fields(jets);
                    generated::$module::accel_using(lanes, &jets, s, theta, sdot, thetadot)
                }
            );

            dispatch!(
                $module,
                /// The generated `accel_lanes` (eight points at once, each lane `accel`'s bits
                /// at its point) in the widest instruction set this CPU has: what the batched
                /// integrator calls.
                dispatched_accel_lanes,
                accel_lanes_with,
                accel_lanes_unchecked,
                (
                    fields: &[Lanes; generated::$module::INPUT_FIELDS.len()],
                    s: Lanes,
                    theta: Lanes,
                    sdot: Lanes,
                    thetadot: Lanes,
                ) -> generated::$module::AccelLanes,
                avx512_sincos: Avx512,
                fallbacks: speculative,
                |lanes| {
                    use generated::$module::f64x8::F64x8;
                    let jets = generated::$module::JetsLanes::from_fields(fields);
                    generated::$module::accel_lanes_using(
                        lanes,
                        &jets,
                        F64x8(s),
                        F64x8(theta),
                        F64x8(sdot),
                        F64x8(thetadot),
                    )
                }
            );

            dispatch!(
                $module,
                /// The generated `metric` in the widest instruction set this CPU has (the
                /// same bits in every set): what the fold check and seeding call.
                dispatched_metric,
                metric_with,
                metric_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                    theta: f64,
                ) -> generated::$module::Metric,
                avx512_sincos: Avx2,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::metric_using(lanes, &jets, s, theta)
                }
            );

            dispatch!(
                $module,
                /// The generated `energy` in the widest instruction set this CPU has (the same
                /// bits in every set): each trajectory's energy at its start and end.
                dispatched_energy,
                energy_with,
                energy_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                    theta: f64,
                    sdot: f64,
                    thetadot: f64,
                ) -> generated::$module::Energy,
                avx512_sincos: Avx2,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::energy_using(lanes, &jets, s, theta, sdot, thetadot)
                }
            );

            dispatch!(
                $module,
                /// The generated `metric_free_of_arg1` in the widest instruction set this CPU
                /// has: the area's quadrature calls it once per s.
                dispatched_metric_free,
                metric_free_with,
                metric_free_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                ) -> [f64; generated::$module::METRIC_FREE_OF_ARG1],
                avx512_sincos: Avx2,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::metric_free_of_arg1_using(lanes, &jets, s)
                }
            );

            dispatch!(
                $module,
                /// The generated `metric_lanes_of_arg1_from` (eight values of theta at one s,
                /// each lane `metric`'s bits) in the widest instruction set this CPU has.
                dispatched_metric_lanes_from,
                metric_lanes_from_with,
                metric_lanes_from_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    free: &[f64; generated::$module::METRIC_FREE_OF_ARG1],
                    s: f64,
                    theta: Lanes,
                ) -> generated::$module::MetricLanes,
                avx512_sincos: Avx512,
                |lanes| {
                    use generated::$module::f64x8::F64x8;
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::metric_lanes_of_arg1_from_using(lanes, &jets, free, s, F64x8(theta))
                }
            );

            dispatch!(
                $module,
                /// The generated `tangents_free_of_arg1` in the widest instruction set this CPU
                /// has: the fold check calls it once per cross-section.
                dispatched_tangents_free,
                tangents_free_with,
                tangents_free_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                ) -> [f64; generated::$module::TANGENTS_FREE_OF_ARG1],
                avx512_sincos: Avx2,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::tangents_free_of_arg1_using(lanes, &jets, s)
                }
            );

            dispatch!(
                $module,
                /// The generated `tangents_lanes_of_arg1_from` (eight values of theta at one s,
                /// each lane `tangents`'s bits) in the widest instruction set this CPU has.
                dispatched_tangents_lanes_from,
                tangents_lanes_from_with,
                tangents_lanes_from_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    free: &[f64; generated::$module::TANGENTS_FREE_OF_ARG1],
                    s: f64,
                    theta: Lanes,
                ) -> generated::$module::TangentsLanes,
                avx512_sincos: Avx512,
                |lanes| {
                    use generated::$module::f64x8::F64x8;
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::tangents_lanes_of_arg1_from_using(
                        lanes,
                        &jets,
                        free,
                        s,
                        F64x8(theta),
                    )
                }
            );

            dispatch!(
                $module,
                /// The generated `tangents` in the widest instruction set this CPU has (the
                /// same bits in every set).
                dispatched_tangents,
                tangents_with,
                tangents_unchecked,
                (
                    fields: &[f64; generated::$module::INPUT_FIELDS.len()],
                    s: f64,
                    theta: f64,
                ) -> generated::$module::Tangents,
                avx512_sincos: Avx2,
                |lanes| {
                    let jets = generated::$module::Jets::from_fields(fields);
                    generated::$module::tangents_using(lanes, &jets, s, theta)
                }
            );

        }

        impl SurfaceKernels for $ty {
            fn interface(&self) -> &'static Interface {
                use generated::$module::interface as generated_interface;
                const N_INPUTS: usize = generated_interface::INPUTS.len();
                const N_CONSTANTS: usize = generated_interface::CONSTANTS.len();
                const INPUTS: [Input; N_INPUTS] = {
                    let mut out = [Input::ArcLength; N_INPUTS];
                    let mut k = 0;
                    while k < N_INPUTS {
                        out[k] = match generated_interface::INPUTS[k] {
                            generated_interface::Input::Jet { function, order } => Input::Jet {
                                function,
                                order: order as usize,
                            },
                            generated_interface::Input::ArcLength => Input::ArcLength,
                            generated_interface::Input::Constant(name) => Input::Constant(name),
                            generated_interface::Input::Sin(name) => Input::Sin(name),
                            generated_interface::Input::Cos(name) => Input::Cos(name),
                        };
                        k += 1;
                    }
                    out
                };
                const CONSTANTS: [Constant; N_CONSTANTS] = {
                    let mut out = [Constant {
                        name: "",
                        integer: false,
                    }; N_CONSTANTS];
                    let mut k = 0;
                    while k < N_CONSTANTS {
                        let c = generated_interface::CONSTANTS[k];
                        out[k] = Constant {
                            name: c.name,
                            integer: c.integer,
                        };
                        k += 1;
                    }
                    out
                };
                const INTERFACE: Interface = Interface {
                    name: stringify!($module),
                    inputs: &INPUTS,
                    functions: generated_interface::FUNCTIONS,
                    constants: &CONSTANTS,
                    idle_when_zero: generated_interface::IDLE_WHEN_ZERO,
                };
                &INTERFACE
            }

            fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position {
                let p = generated::$module::position(&Self::jets(jets), s, theta);
                Position {
                    frame: [p.p_t, p.p_n, p.p_b],
                    cartesian: [p.x, p.y, p.z],
                }
            }

            fn tangents(&self, jets: &[f64], s: f64, theta: f64) -> Tangents {
                let t = Self::dispatched_tangents(Self::fields(jets), s, theta);
                Tangents {
                    ps: [t.ps_t, t.ps_n, t.ps_b],
                    pt: [t.pt_t, t.pt_n, t.pt_b],
                }
            }

            fn axes(&self, jets: &[f64], s: f64, theta: f64) -> [[f64; 3]; 3] {
                let a = generated::$module::axes(&Self::jets(jets), s, theta);
                [
                    [a.ex_t, a.ex_n, a.ex_b],
                    [a.ey_t, a.ey_n, a.ey_b],
                    [a.ez_t, a.ez_n, a.ez_b],
                ]
            }

            fn metric(&self, jets: &[f64], s: f64, theta: f64) -> Metric {
                let m = Self::dispatched_metric(Self::fields(jets), s, theta);
                Metric {
                    g11: m.g11,
                    g12: m.g12,
                    g22: m.g22,
                    sqrt_det: m.sqrt_det,
                }
            }

            fn normal(&self, jets: &[f64], s: f64, theta: f64) -> Normal {
                let n = generated::$module::normal(&Self::jets(jets), s, theta);
                Normal {
                    n: [n.n_t, n.n_n, n.n_b],
                    ez_n: n.ez_n,
                    friction: n.friction,
                }
            }

            fn accel(
                &self,
                jets: &[f64],
                s: f64,
                theta: f64,
                sdot: f64,
                thetadot: f64,
            ) -> [f64; 2] {
                let a = Self::dispatched_accel(Self::fields(jets), s, theta, sdot, thetadot);
                [a.sdd, a.thetadd]
            }

            fn rhs(
                &self,
                surface: &peristome_runtime::Surface,
                jets: &mut [f64],
                s: f64,
                theta: f64,
                sdot: f64,
                thetadot: f64,
            ) -> [f64; 2] {
                let fields = jets
                    .try_into()
                    .expect("the runtime fills one value per input");
                let a = Self::dispatched_rhs(surface, fields, s, theta, sdot, thetadot);
                [a.sdd, a.thetadd]
            }

            fn accel_lanes(
                &self,
                jets: &[Lanes],
                s: Lanes,
                theta: Lanes,
                sdot: Lanes,
                thetadot: Lanes,
            ) -> [Lanes; 2] {
                let fields = jets
                    .try_into()
                    .expect("the runtime fills one value per input in every lane");
                let a = Self::dispatched_accel_lanes(fields, s, theta, sdot, thetadot);
                [a.sdd.0, a.thetadd.0]
            }

            fn tangents_free_at_s(&self, jets: &[f64], s: f64, free: &mut Vec<f64>) {
                free.clear();
                free.extend_from_slice(&Self::dispatched_tangents_free(Self::fields(jets), s));
            }

            fn tangents_lanes_from(
                &self,
                jets: &[f64],
                s: f64,
                free: &[f64],
                theta: Lanes,
            ) -> TangentsLanes {
                let free = free.try_into().expect("the values tangents_free_at_s wrote");
                let t = Self::dispatched_tangents_lanes_from(Self::fields(jets), free, s, theta);
                TangentsLanes {
                    ps: [t.ps_t.0, t.ps_n.0, t.ps_b.0],
                    pt: [t.pt_t.0, t.pt_n.0, t.pt_b.0],
                }
            }

            fn metric_free_at_s(&self, jets: &[f64], s: f64, free: &mut Vec<f64>) {
                free.clear();
                free.extend_from_slice(&Self::dispatched_metric_free(Self::fields(jets), s));
            }

            fn metric_lanes_from(
                &self,
                jets: &[f64],
                s: f64,
                free: &[f64],
                theta: Lanes,
            ) -> MetricLanes {
                let free = free.try_into().expect("the values metric_free_at_s wrote");
                let m = Self::dispatched_metric_lanes_from(Self::fields(jets), free, s, theta);
                MetricLanes {
                    g11: m.g11.0,
                    g12: m.g12.0,
                    g22: m.g22.0,
                    sqrt_det: m.sqrt_det.0,
                }
            }

            fn energy(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> f64 {
                Self::dispatched_energy(Self::fields(jets), s, theta, sdot, thetadot).e
            }
        }
    };
}

// `surface_kernels!(Peristome, peristome);` and so on, one line per model file.
include!(concat!(env!("OUT_DIR"), "/kernels.rs"));
