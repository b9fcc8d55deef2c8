//! ASCII PLY: x, y, z, the normal nx, ny, nz and every field as vertex properties; categorical
//! fields as `uchar` codes whose meanings are header comments.

use std::fmt::Write as _;

use super::{categories, finite_number, Mesh};

pub(super) fn write(mesh: &Mesh) -> String {
    let mut out = String::from("ply\nformat ascii 1.0\ncomment peristome surface mesh\n");
    for (name, _) in &mesh.fields {
        if let Some(codes) = categories(name) {
            let _ = writeln!(out, "comment {name}: {}", codes.join(", "));
        }
    }
    let _ = writeln!(out, "element vertex {}", mesh.points.len());
    out.push_str("property double x\nproperty double y\nproperty double z\n");
    out.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    for (name, _) in &mesh.fields {
        let kind = if categories(name).is_some() {
            "uchar"
        } else {
            "double"
        };
        let _ = writeln!(out, "property {kind} {name}");
    }
    let _ = writeln!(out, "element face {}", mesh.triangles.len());
    out.push_str("property list uchar int vertex_indices\nend_header\n");
    let kinds: Vec<bool> = mesh
        .fields
        .iter()
        .map(|(name, _)| categories(name).is_some())
        .collect();
    for (k, ([x, y, z], [nx, ny, nz])) in mesh.points.iter().zip(&mesh.normals).enumerate() {
        let _ = write!(out, "{x} {y} {z} {nx} {ny} {nz}");
        for ((_, values), categorical) in mesh.fields.iter().zip(&kinds) {
            if *categorical {
                let _ = write!(out, " {}", values[k] as u8);
            } else {
                let _ = write!(out, " {}", finite_number(values[k]));
            }
        }
        out.push('\n');
    }
    for [a, b, c] in &mesh.triangles {
        let _ = writeln!(out, "3 {a} {b} {c}");
    }
    out
}
