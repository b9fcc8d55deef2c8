//! Wavefront OBJ: vertices with colours (the common `v x y z r g b` extension), normals, and
//! faces 1-based, each corner with its normal (`f a//a ...`).

use std::fmt::Write as _;

use super::{categories, category_colour, Mesh};

pub(super) fn write(mesh: &Mesh, name: &str, lo: f64, hi: f64) -> String {
    let mut out = format!("# peristome surface mesh (both halves), coloured by {name}\n");
    if let Some(codes) = categories(name).filter(|_| mesh.field(name).is_some()) {
        for (k, meaning) in codes.iter().enumerate() {
            let [r, g, b] = category_colour(name, k as f64);
            let _ = writeln!(out, "# colour {r:.4} {g:.4} {b:.4}: {name} {meaning}");
        }
    } else if mesh.field(name).is_some() {
        let _ = writeln!(out, "# colours: blue at {lo}, white, red at {hi} and above");
    }
    let colours = mesh.colours(name, lo, hi);
    for ([x, y, z], [r, g, b]) in mesh.points.iter().zip(&colours) {
        let _ = writeln!(out, "v {x} {y} {z} {r:.4} {g:.4} {b:.4}");
    }
    for [x, y, z] in &mesh.normals {
        let _ = writeln!(out, "vn {x} {y} {z}");
    }
    for [a, b, c] in &mesh.triangles {
        let (a, b, c) = (a + 1, b + 1, c + 1);
        let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    out
}
