//! The kernel trait: what the runtime needs from a generated surface model. Generated code
//! implements it (in the root crate); the runtime never sees generated code.

use crate::surface::jets::Surface;

/// The most kernel inputs a model may read (the jets live on the stack in the step loop).
pub const MAX_INPUTS: usize = 96;

/// How many trajectories the batched integrator advances together: the f64 lanes of one
/// AVX-512 register (two AVX2 ones), as many as the generated lane kernels take.
pub const LANES: usize = peristome_math::f64x8::LANES;

/// One value per lane.
pub type Lanes = [f64; LANES];

/// Position on the surface: components in the frame {T, N, B} and Cartesian (x, y, z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    pub frame: [f64; 3],
    pub cartesian: [f64; 3],
}

/// The tangent vectors P_s and P_theta (frame components).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents {
    pub ps: [f64; 3],
    pub pt: [f64; 3],
}

/// [`Tangents`] at [`LANES`] points at once: each component one value per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentsLanes {
    pub ps: [Lanes; 3],
    pub pt: [Lanes; 3],
}

/// The metric G_ij and the area element sqrt(det G).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metric {
    pub g11: f64,
    pub g12: f64,
    pub g22: f64,
    pub sqrt_det: f64,
}

/// [`Metric`] at [`LANES`] points at once: each field one value per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricLanes {
    pub g11: Lanes,
    pub g12: Lanes,
    pub g22: Lanes,
    pub sqrt_det: Lanes,
}

/// The unit normal (frame components), e_z . n and the dry-friction ratio F/N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normal {
    pub n: [f64; 3],
    pub ez_n: f64,
    pub friction: f64,
}

/// One input of a model's kernels, as the generator describes it: the runtime fills each from
/// the config by what it is, never by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Derivative `order` of the declared function `function` of s.
    Jet {
        function: &'static str,
        order: usize,
    },
    /// The arc length lambda of the base curve (x(s), y(s)) from s1.
    ArcLength,
    /// A declared scalar.
    Constant(&'static str),
    /// The sine of a declared scalar, computed once per surface.
    Sin(&'static str),
    /// The cosine of a declared scalar, computed once per surface.
    Cos(&'static str),
}

/// A scalar a model declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Constant {
    pub name: &'static str,
    /// Declared with `integer_parameter()`: only whole numbers.
    pub integer: bool,
}

/// What a model's kernels read ([`Interface::inputs`], in the order of the `jets` slices) and
/// what its file declares.
#[derive(Clone, Copy, Debug)]
pub struct Interface {
    /// The model's name: the stem of its file.
    pub name: &'static str,
    pub inputs: &'static [Input],
    /// The functions of s, in declaration order.
    pub functions: &'static [&'static str],
    /// The scalars, in declaration order.
    pub constants: &'static [Constant],
    /// (index into `inputs`, scalar): an input that no kernel reads while the scalar is 0, so
    /// that it need not be computed (the generator finds these by substituting 0).
    pub idle_when_zero: &'static [(usize, &'static str)],
}

impl Interface {
    /// Whether the model declares the function of s `name`.
    pub fn declares_function(&self, name: &str) -> bool {
        self.functions.contains(&name)
    }

    /// The declared scalar `name`.
    pub fn constant(&self, name: &str) -> Option<Constant> {
        self.constants.iter().copied().find(|c| c.name == name)
    }

    /// A model has ribs when it declares their height, wavenumber and sharpness (`eps`,
    /// `omega`, `m`, filled from a config's `[ribs]`).
    pub fn has_ribs(&self) -> bool {
        crate::surface::inputs::RIB_CONSTANTS
            .iter()
            .all(|name| self.constant(name).is_some())
    }
}

/// A generated surface model. `jets` holds the values of [`Interface::inputs`], in that order,
/// at the point's s.
pub trait SurfaceKernels: Sync {
    /// What the kernels read and what the model declares.
    fn interface(&self) -> &'static Interface;
    fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position;
    fn tangents(&self, jets: &[f64], s: f64, theta: f64) -> Tangents;
    /// The Cartesian axes e_x, e_y, e_z by their components in the model's frame: a frame
    /// vector `c` is `(c . e_x, c . e_y, c . e_z)` in Cartesian components.
    fn axes(&self, jets: &[f64], s: f64, theta: f64) -> [[f64; 3]; 3];
    fn metric(&self, jets: &[f64], s: f64, theta: f64) -> Metric;
    fn normal(&self, jets: &[f64], s: f64, theta: f64) -> Normal;
    /// (s'', theta'') of a point mass on the frictionless surface.
    fn accel(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> [f64; 2];

    /// One right-hand side of the equations of motion, as the integrator evaluates it:
    /// `surface`'s inputs that vary with s, at `s`, into `jets` (whose constant slots are filled
    /// already: [`Surface::fill_constants`]), then [`SurfaceKernels::accel`] there. The result
    /// must be `accel`'s to the bit. Generated models override this default with one function
    /// per instruction set that does both, so that the jets are computed in the accel's
    /// instruction set and reach it in registers.
    fn rhs(
        &self,
        surface: &Surface,
        jets: &mut [f64],
        s: f64,
        theta: f64,
        sdot: f64,
        thetadot: f64,
    ) -> [f64; 2] {
        surface.fill_varying(s, jets);
        self.accel(jets, s, theta, sdot, thetadot)
    }
    /// The energy E = (1/2) q'^T G q' + g P_z.
    fn energy(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> f64;

    /// [`SurfaceKernels::accel`] at [`LANES`] points at once: `jets[slot][lane]` holds input
    /// `slot` of lane `lane`'s point. Every lane's result must equal `accel`'s at that lane's
    /// point to the bit (the batched integrator's outcomes are the scalar one's). This default
    /// calls `accel` lane by lane; generated models override it with one vectorised kernel.
    fn accel_lanes(
        &self,
        jets: &[Lanes],
        s: Lanes,
        theta: Lanes,
        sdot: Lanes,
        thetadot: Lanes,
    ) -> [Lanes; 2] {
        assert!(jets.len() <= MAX_INPUTS, "at most MAX_INPUTS inputs");
        let mut scalar = [0.0; MAX_INPUTS];
        let scalar = &mut scalar[..jets.len()];
        let mut out = [[0.0; LANES]; 2];
        for lane in 0..LANES {
            for (value, lanes) in scalar.iter_mut().zip(jets) {
                *value = lanes[lane];
            }
            let [sdd, thetadd] =
                self.accel(scalar, s[lane], theta[lane], sdot[lane], thetadot[lane]);
            out[0][lane] = sdd;
            out[1][lane] = thetadd;
        }
        out
    }

    /// What [`SurfaceKernels::metric`] computes at `s` whatever theta is, into `free`, for
    /// [`SurfaceKernels::metric_lanes_from`] at the same `jets` and `s` (the area's quadrature
    /// and the fold check call the metric at many thetas of one s). This default writes
    /// nothing: the default `metric_lanes_from` needs nothing.
    fn metric_free_at_s(&self, jets: &[f64], s: f64, free: &mut Vec<f64>) {
        let _ = (jets, s);
        free.clear();
    }

    /// [`SurfaceKernels::metric`] at [`LANES`] values of theta at one s (`jets` that s's), from
    /// the values [`SurfaceKernels::metric_free_at_s`] wrote into `free` at the same `jets` and
    /// `s` (other values give a wrong metric): every lane must equal `metric`'s at
    /// `(s, theta[lane])` to the bit (the area's quadrature sums them as the scalar route
    /// would). This default calls `metric` lane by lane; generated models override it with one
    /// kernel over the eight thetas.
    fn metric_lanes_from(&self, jets: &[f64], s: f64, free: &[f64], theta: Lanes) -> MetricLanes {
        let _ = free;
        let mut out = MetricLanes {
            g11: [0.0; LANES],
            g12: [0.0; LANES],
            g22: [0.0; LANES],
            sqrt_det: [0.0; LANES],
        };
        for (lane, &theta) in theta.iter().enumerate() {
            let m = self.metric(jets, s, theta);
            out.g11[lane] = m.g11;
            out.g12[lane] = m.g12;
            out.g22[lane] = m.g22;
            out.sqrt_det[lane] = m.sqrt_det;
        }
        out
    }

    /// What [`SurfaceKernels::tangents`] computes at `s` whatever theta is, into `free`, for
    /// [`SurfaceKernels::tangents_lanes_from`] (as [`SurfaceKernels::metric_free_at_s`] for the
    /// metric). This default writes nothing.
    fn tangents_free_at_s(&self, jets: &[f64], s: f64, free: &mut Vec<f64>) {
        let _ = (jets, s);
        free.clear();
    }

    /// [`SurfaceKernels::tangents`] at [`LANES`] values of theta at one s, from the values
    /// [`SurfaceKernels::tangents_free_at_s`] wrote into `free` at the same `jets` and `s`:
    /// every lane must equal `tangents`'s at `(s, theta[lane])` to the bit (the fold check's
    /// verdict is the scalar one's). This default calls `tangents` lane by lane.
    fn tangents_lanes_from(
        &self,
        jets: &[f64],
        s: f64,
        free: &[f64],
        theta: Lanes,
    ) -> TangentsLanes {
        let _ = free;
        let mut out = TangentsLanes {
            ps: [[0.0; LANES]; 3],
            pt: [[0.0; LANES]; 3],
        };
        for (lane, &theta) in theta.iter().enumerate() {
            let t = self.tangents(jets, s, theta);
            for axis in 0..3 {
                out.ps[axis][lane] = t.ps[axis];
                out.pt[axis][lane] = t.pt[axis];
            }
        }
        out
    }
}
