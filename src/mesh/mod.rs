//! Triangle meshes of the whole peristome (the computed right half and its mirror image across
//! the symmetry plane x = 0, welded where they meet) with unit vertex normals and per-vertex
//! fields, written as OBJ, PLY, legacy VTK or binary glTF for ParaView, MeshLab, Blender or a
//! web viewer. `build.rs` samples the surface; one file per format.

mod build;
mod glb;
mod obj;
mod ply;
mod vtk;

pub use build::{ribbed_rows, MAX_MESH_VERTICES};

use peristome_runtime::Outcome;

/// A mesh on an n_s x n_theta grid of (s, theta) per half.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub n_s: usize,
    pub n_theta: usize,
    /// Vertices: the right half first (grid order: s slowest, `right_half` of them), then the
    /// mirror images of those off the plane x = 0 (a vertex on the plane is both halves' own).
    pub points: Vec<[f64; 3]>,
    /// Unit normals: the normal kernel's n in Cartesian components, turned to the side of
    /// P_s x P_theta (the triangles' winding); mirrored with their vertices.
    pub normals: Vec<[f64; 3]>,
    /// The (s, theta) of each vertex (the same for a vertex and its mirror image).
    pub coordinates: Vec<(f64, f64)>,
    pub triangles: Vec<[usize; 3]>,
    /// Named per-vertex scalar fields (categorical ones, see [`CATEGORIES`], hold whole codes).
    pub fields: Vec<(String, Vec<f64>)>,
    /// How many vertices the right half has (`n_s * n_theta`).
    pub right_half: usize,
    /// For each vertex, the right-half vertex it is (itself) or mirrors.
    pub source: Vec<usize>,
}

/// The categorical fields: their codes and what each means (written into the files' headers).
pub const CATEGORIES: [(&str, &[&str]); 2] = [
    (
        "stable",
        &[
            "0 slides at rest (F/N >= mu)",
            "1 stable at rest (F/N < mu)",
        ],
    ),
    (
        "outcome",
        &[
            "0 in (reached the inside edge theta1)",
            "1 out (reached the outside edge theta2)",
            "2 retained (t_max or the reflection limit)",
            "3 failed (non-finite state, step underflow, step limit)",
        ],
    ),
];

/// The meanings of the codes of `name`'s values when it is a categorical field.
pub fn categories(name: &str) -> Option<&'static [&'static str]> {
    CATEGORIES.iter().find(|(n, _)| *n == name).map(|(_, c)| *c)
}

/// Outcome codes in mesh fields: in 0, out 1, retained 2, failed 3.
pub fn outcome_code(outcome: Outcome) -> f64 {
    match outcome {
        Outcome::In => 0.0,
        Outcome::Out => 1.0,
        Outcome::Retained => 2.0,
        Outcome::Failed => 3.0,
    }
}

impl Mesh {
    /// The values of the field `name`, one per vertex.
    pub fn field(&self, name: &str) -> Option<&[f64]> {
        self.fields
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// Adds a field with one value per vertex of the right half (mirrored to the left half).
    pub fn add_half_field(&mut self, name: &str, right_half: &[f64]) {
        assert_eq!(
            right_half.len(),
            self.right_half,
            "one value per right-half vertex"
        );
        let values = self.source.iter().map(|&k| right_half[k]).collect();
        self.fields.push((name.to_string(), values));
    }

    /// Wavefront OBJ with vertex colours and normals (see [`obj`]).
    pub fn to_obj(&self, name: &str, lo: f64, hi: f64) -> String {
        obj::write(self, name, lo, hi)
    }

    /// ASCII PLY with normals and every field as a vertex property (categorical ones as
    /// `uchar`, their codes explained in header comments).
    pub fn to_ply(&self) -> String {
        ply::write(self)
    }

    /// Legacy VTK polydata with normals and every field as point data (categorical ones as
    /// `int`).
    pub fn to_vtk(&self) -> String {
        vtk::write(self)
    }

    /// Binary glTF 2.0 (`.glb`): positions, normals, vertex colours by the field `name` as in
    /// OBJ, every field as an attribute `_NAME`, one indexed triangle list.
    pub fn to_glb(&self, name: &str, lo: f64, hi: f64) -> Vec<u8> {
        glb::write(self, name, lo, hi)
    }

    /// The colour of every vertex by the field `name`: a categorical field one colour per code
    /// ([`category_colour`]), another a blue-white-red ramp from `lo` to `hi`; grey without
    /// such a field.
    pub fn colours(&self, name: &str, lo: f64, hi: f64) -> Vec<[f64; 3]> {
        let Some(values) = self.field(name) else {
            return vec![[0.7; 3]; self.points.len()];
        };
        if categories(name).is_some() {
            values.iter().map(|&v| category_colour(name, v)).collect()
        } else {
            values.iter().map(|&v| ramp(v, lo, hi)).collect()
        }
    }
}

/// Each outcome its own colour (those of the capture maps), stable and sliding two more.
pub fn category_colour(name: &str, code: f64) -> [f64; 3] {
    let rgb = |c: plotters::style::RGBColor| [c.0, c.1, c.2].map(|v| f64::from(v) / 255.0);
    match (name, code as i64) {
        ("outcome", k @ 0..=3) => rgb(crate::plot::OUTCOME_COLOURS[k as usize]),
        // Okabe-Ito vermillion and bluish green.
        ("stable", 0) => [0.835, 0.369, 0.0],
        ("stable", 1) => [0.0, 0.620, 0.451],
        _ => [0.7; 3],
    }
}

/// A blue-white-red ramp.
fn ramp(value: f64, lo: f64, hi: f64) -> [f64; 3] {
    let t = if value.is_finite() && hi > lo {
        ((value - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    if t < 0.5 {
        let u = 2.0 * t;
        [u, u, 1.0]
    } else {
        let u = 2.0 * (1.0 - t);
        [1.0, u, u]
    }
}

/// Non-finite values (F/N where the normal is horizontal) as a large number readers accept.
fn finite_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "1e300".to_string()
    }
}
