//! The four boundaries of the computed half-surface, each as a gap function of the state that
//! is positive on the surface: the inside edge theta = theta1(s) (fall in), the outside edge
//! theta = theta2(s) (fall out), and the two ends s = s1, s = sn on the symmetry plane.

use crate::surface::jets::Surface;

pub use crate::ode::dop853::State;

/// One boundary of the half-surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Boundary {
    /// theta = theta1(s): the mass falls into the pitcher.
    Inside,
    /// theta = theta2(s): the mass falls off the outside.
    Outside,
    /// s = s1, the distal end on the symmetry plane: the mass is reflected.
    Distal,
    /// s = sn, the proximal end on the symmetry plane: the mass is reflected.
    Proximal,
}

impl Boundary {
    pub const ALL: [Boundary; 4] = [
        Boundary::Inside,
        Boundary::Outside,
        Boundary::Distal,
        Boundary::Proximal,
    ];

    /// True for the ends, where a trajectory is mirrored and goes on.
    pub fn reflects(self) -> bool {
        matches!(self, Boundary::Distal | Boundary::Proximal)
    }

    /// The gap g (positive on the surface) and its rate dg/dt at state `y`.
    pub fn gap(self, surface: &Surface, y: &State) -> (f64, f64) {
        let [s, theta, sdot, thetadot] = *y;
        match self {
            Boundary::Inside => {
                let edge = surface.splines.theta1().jet(s);
                (theta - edge[0], thetadot - edge[1] * sdot)
            }
            Boundary::Outside => {
                let edge = surface.splines.theta2().jet(s);
                (edge[0] - theta, edge[1] * sdot - thetadot)
            }
            Boundary::Distal => (s - surface.s1(), sdot),
            Boundary::Proximal => (surface.sn() - s, -sdot),
        }
    }
}
