//! Triangle meshes of the whole peristome (the computed right half and its mirror image across
//! the symmetry plane x = 0) with per-vertex fields, written as OBJ, PLY or legacy VTK for
//! ParaView, MeshLab or Blender.

use std::fmt::Write as _;

use peristome_runtime::{Outcome, Surface, SurfaceKernels};

/// A mesh on an n_s x n_theta grid of (s, theta) per half.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub n_s: usize,
    pub n_theta: usize,
    /// Vertices, right half first (grid order: s slowest), then the mirrored half.
    pub points: Vec<[f64; 3]>,
    /// The (s, theta) of each vertex (the same for a vertex and its mirror image).
    pub coordinates: Vec<(f64, f64)>,
    pub triangles: Vec<[usize; 3]>,
    /// Named per-vertex scalar fields.
    pub fields: Vec<(String, Vec<f64>)>,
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
    /// Samples both halves of `surface`; theta runs from theta1(s) to theta2(s) at each s.
    /// Fields: the dry-friction ratio F/N and `stable` (1 where F/N < mu).
    pub fn new(
        surface: &Surface,
        kernels: &dyn SurfaceKernels,
        n_s: usize,
        n_theta: usize,
        mu: f64,
    ) -> Mesh {
        let (n_s, n_theta) = (n_s.max(2), n_theta.max(2));
        let (s1, sn) = (surface.s1(), surface.sn());
        let mut jets = vec![0.0; surface.len()];
        let mut points = Vec::with_capacity(2 * n_s * n_theta);
        let mut coordinates = Vec::with_capacity(2 * n_s * n_theta);
        let mut friction = Vec::with_capacity(2 * n_s * n_theta);
        for i in 0..n_s {
            let s = s1 + (sn - s1) * i as f64 / (n_s - 1) as f64;
            surface.fill(s, &mut jets);
            let (t1, t2) = surface.edges(s);
            for j in 0..n_theta {
                let theta = t1 + (t2 - t1) * j as f64 / (n_theta - 1) as f64;
                points.push(kernels.position(&jets, s, theta).cartesian);
                coordinates.push((s, theta));
                friction.push(kernels.normal(&jets, s, theta).friction);
            }
        }
        let half = points.len();
        for k in 0..half {
            let [x, y, z] = points[k];
            points.push([-x, y, z]);
            coordinates.push(coordinates[k]);
            friction.push(friction[k]);
        }
        let mut triangles = Vec::with_capacity(4 * (n_s - 1) * (n_theta - 1));
        let at = |i: usize, j: usize| i * n_theta + j;
        for i in 0..n_s - 1 {
            for j in 0..n_theta - 1 {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
                // The mirror image reverses orientation: swap two vertices to keep the normals
                // on the same side of the surface.
                triangles.push([half + a, half + c, half + b]);
                triangles.push([half + a, half + d, half + c]);
            }
        }
        let stable = friction
            .iter()
            .map(|f| if *f < mu { 1.0 } else { 0.0 })
            .collect();
        Mesh {
            n_s,
            n_theta,
            points,
            coordinates,
            triangles,
            fields: vec![
                ("friction_ratio".into(), friction),
                ("stable".into(), stable),
            ],
        }
    }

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
            right_half.len() * 2,
            self.points.len(),
            "one value per right-half vertex"
        );
        let mut values = right_half.to_vec();
        values.extend_from_slice(right_half);
        self.fields.push((name.to_string(), values));
    }

    /// Wavefront OBJ with vertex colours (blue at `lo`, white, red at `hi` and above) from the
    /// field `name` (grey when there is no such field); faces 1-based.
    pub fn to_obj(&self, name: &str, lo: f64, hi: f64) -> String {
        let mut out = format!("# peristome surface mesh (both halves), coloured by {name}\n");
        let field = self.field(name);
        for (k, [x, y, z]) in self.points.iter().enumerate() {
            let [r, g, b] = field.map_or([0.7; 3], |v| colour(v[k], lo, hi));
            let _ = writeln!(out, "v {x} {y} {z} {r:.4} {g:.4} {b:.4}");
        }
        for [a, b, c] in &self.triangles {
            let _ = writeln!(out, "f {} {} {}", a + 1, b + 1, c + 1);
        }
        out
    }

    /// ASCII PLY with every field as a vertex property.
    pub fn to_ply(&self) -> String {
        let mut out = String::from("ply\nformat ascii 1.0\ncomment peristome surface mesh\n");
        let _ = writeln!(out, "element vertex {}", self.points.len());
        out.push_str("property double x\nproperty double y\nproperty double z\n");
        for (name, _) in &self.fields {
            let _ = writeln!(out, "property double {name}");
        }
        let _ = writeln!(out, "element face {}", self.triangles.len());
        out.push_str("property list uchar int vertex_indices\nend_header\n");
        for (k, [x, y, z]) in self.points.iter().enumerate() {
            let _ = write!(out, "{x} {y} {z}");
            for (_, values) in &self.fields {
                let _ = write!(out, " {}", ply_number(values[k]));
            }
            out.push('\n');
        }
        for [a, b, c] in &self.triangles {
            let _ = writeln!(out, "3 {a} {b} {c}");
        }
        out
    }

    /// Legacy VTK polydata with every field as point data.
    pub fn to_vtk(&self) -> String {
        let mut out = String::from(
            "# vtk DataFile Version 3.0\nperistome surface mesh\nASCII\nDATASET POLYDATA\n",
        );
        let _ = writeln!(out, "POINTS {} double", self.points.len());
        for [x, y, z] in &self.points {
            let _ = writeln!(out, "{x} {y} {z}");
        }
        let _ = writeln!(
            out,
            "POLYGONS {} {}",
            self.triangles.len(),
            4 * self.triangles.len()
        );
        for [a, b, c] in &self.triangles {
            let _ = writeln!(out, "3 {a} {b} {c}");
        }
        let _ = writeln!(out, "POINT_DATA {}", self.points.len());
        for (name, values) in &self.fields {
            let _ = writeln!(out, "SCALARS {name} double 1\nLOOKUP_TABLE default");
            for v in values {
                let _ = writeln!(out, "{}", ply_number(*v));
            }
        }
        out
    }
}

/// Non-finite values (F/N where the normal is horizontal) as a large number readers accept.
fn ply_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "1e300".to_string()
    }
}

/// A blue-white-red ramp.
fn colour(value: f64, lo: f64, hi: f64) -> [f64; 3] {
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
