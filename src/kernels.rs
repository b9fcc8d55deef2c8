//! The runtime's kernel trait implemented by the generated models: the only place where
//! generated code and the runtime meet.

use peristome_runtime::{Metric, Normal, Position, SurfaceKernels, Tangents};

use crate::generated;

/// Implements [`SurfaceKernels`] for a generated module (all surface modules share one shape).
macro_rules! surface_kernels {
    ($ty:ident, $module:ident) => {
        #[doc = concat!("The kernels generated from `models/", stringify!($module), ".model`.")]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct $ty;

        impl $ty {
            fn jets(jets: &[f64]) -> generated::$module::Jets {
                let fields = jets
                    .try_into()
                    .expect("the runtime fills one value per input");
                generated::$module::Jets::from_fields(fields)
            }
        }

        impl SurfaceKernels for $ty {
            fn inputs(&self) -> &'static [&'static str] {
                generated::$module::INPUT_FIELDS
            }

            fn position(&self, jets: &[f64], s: f64, theta: f64) -> Position {
                let p = generated::$module::position(&Self::jets(jets), s, theta);
                Position {
                    frame: [p.p_t, p.p_n, p.p_b],
                    cartesian: [p.x, p.y, p.z],
                }
            }

            fn tangents(&self, jets: &[f64], s: f64, theta: f64) -> Tangents {
                let t = generated::$module::tangents(&Self::jets(jets), s, theta);
                Tangents {
                    ps: [t.ps_t, t.ps_n, t.ps_b],
                    pt: [t.pt_t, t.pt_n, t.pt_b],
                }
            }

            fn metric(&self, jets: &[f64], s: f64, theta: f64) -> Metric {
                let m = generated::$module::metric(&Self::jets(jets), s, theta);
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
                let a = generated::$module::accel(&Self::jets(jets), s, theta, sdot, thetadot);
                [a.sdd, a.thetadd]
            }

            fn energy(&self, jets: &[f64], s: f64, theta: f64, sdot: f64, thetadot: f64) -> f64 {
                generated::$module::energy(&Self::jets(jets), s, theta, sdot, thetadot).e
            }
        }
    };
}

surface_kernels!(Peristome, peristome);
surface_kernels!(Torus, torus);
