//! Legacy VTK polydata: points, triangles, normals and every field as point data (categorical
//! fields as `int`; legacy VTK has no comments, so their codes are in the title line).

use std::fmt::Write as _;

use super::{categories, finite_number, Mesh};

pub(super) fn write(mesh: &Mesh) -> String {
    // The second line is the only free text legacy VTK has: the codes of categorical fields.
    let codes: Vec<String> = mesh
        .fields
        .iter()
        .filter_map(|(name, _)| categories(name).map(|c| format!("{name}: {}", c.join(", "))))
        .collect();
    let title = if codes.is_empty() {
        "peristome surface mesh".to_string()
    } else {
        format!("peristome surface mesh; {}", codes.join("; "))
    };
    let mut out = format!("# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA\n");
    let _ = writeln!(out, "POINTS {} double", mesh.points.len());
    for [x, y, z] in &mesh.points {
        let _ = writeln!(out, "{x} {y} {z}");
    }
    let _ = writeln!(
        out,
        "POLYGONS {} {}",
        mesh.triangles.len(),
        4 * mesh.triangles.len()
    );
    for [a, b, c] in &mesh.triangles {
        let _ = writeln!(out, "3 {a} {b} {c}");
    }
    let _ = writeln!(out, "POINT_DATA {}", mesh.points.len());
    out.push_str("NORMALS normals double\n");
    for [x, y, z] in &mesh.normals {
        let _ = writeln!(out, "{x} {y} {z}");
    }
    for (name, values) in &mesh.fields {
        if categories(name).is_some() {
            let _ = writeln!(out, "SCALARS {name} int 1\nLOOKUP_TABLE default");
            for v in values {
                let _ = writeln!(out, "{}", *v as i64);
            }
        } else {
            let _ = writeln!(out, "SCALARS {name} double 1\nLOOKUP_TABLE default");
            for v in values {
                let _ = writeln!(out, "{}", finite_number(*v));
            }
        }
    }
    out
}
