//! The meshes `surface` writes: unit normals that agree with the triangles, both halves welded
//! on the symmetry plane, categorical fields as integers with their codes explained, every
//! outcome its own colour, a .glb that the `gltf` crate reads back with the right counts, and
//! rows in s fine enough for every tooth of a toothed rim.

use std::collections::HashSet;

use peristome::loaded::Loaded;
use peristome::mesh::{Mesh, MAX_MESH_VERTICES};

use crate::support;
use support::cli::{assert_success, peristome, scratch};
use support::surface::{cross, dot};

fn loaded(name: &str) -> Loaded {
    Loaded::from_path(Some(std::path::Path::new(name))).unwrap()
}

fn mesh_of(name: &str, n_s: usize, n_theta: usize) -> Mesh {
    let loaded = loaded(name);
    let (surface, _) = loaded.surface().unwrap();
    Mesh::resolving_ribs(&surface, loaded.kernels(), n_s, n_theta, 0.5).unwrap()
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = dot(v, v).sqrt();
    v.map(|c| c / n)
}

#[test]
fn normals_are_unit_and_agree_with_the_faces() {
    for name in ["example", "flared", "toothed", "torus"] {
        let mesh = mesh_of(name, 61, 21);
        assert_eq!(mesh.normals.len(), mesh.points.len(), "{name}");
        for n in &mesh.normals {
            assert!((dot(*n, *n).sqrt() - 1.0).abs() < 1e-12, "{name}: {n:?}");
        }
        // The face normal from the triangle's own corners (an independent route: no kernel)
        // against the mean of its vertex normals: the same side everywhere, nearly the same
        // direction on most faces (grid-scale ribs bend the rest).
        let mut close = 0;
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|k| mesh.points[k]);
            let face = unit(cross(
                [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
            ));
            let mean = unit(t.iter().fold([0.0; 3], |m, &k| {
                let n = mesh.normals[k];
                [m[0] + n[0], m[1] + n[1], m[2] + n[2]]
            }));
            let agree = dot(face, mean);
            assert!(
                agree > 0.3,
                "{name}: face {t:?} against its normals {agree}"
            );
            close += usize::from(agree > 0.99);
        }
        assert!(
            close as f64 > 0.95 * mesh.triangles.len() as f64,
            "{name}: {close} of {} faces within 8 degrees of their normals",
            mesh.triangles.len()
        );
    }
}

#[test]
fn the_halves_are_welded_on_the_symmetry_plane() {
    let mesh = mesh_of("example", 121, 41);
    // Both ends of the example's rim lie on x = 0: 2 x 41 vertices shared, none repeated.
    assert_eq!(mesh.points.len(), 2 * 121 * 41 - 2 * 41);
    let key = |p: &[f64; 3]| p.map(|c| (c * 1e9).round() as i64);
    let mut seen = HashSet::new();
    for p in &mesh.points {
        assert!(seen.insert(key(p)), "vertex {p:?} twice");
    }
    let on_plane = mesh.points.iter().filter(|p| p[0].abs() < 1e-9).count();
    assert_eq!(on_plane, 2 * 41);
    // Every vertex is used, and each mirrored one is the mirror image of its source.
    let used: HashSet<usize> = mesh.triangles.iter().flatten().copied().collect();
    assert_eq!(used.len(), mesh.points.len());
    for (k, &source) in mesh.source.iter().enumerate().skip(mesh.right_half) {
        let ([x, y, z], [a, b, c]) = (mesh.points[k], mesh.points[source]);
        assert_eq!((x, y, z), (-a, b, c));
    }
}

#[test]
fn every_tooth_of_a_toothed_rim_gets_several_vertices() {
    // The toothed preset: an ellipse a = 1, b = 1.5 (lambda by an independent quadrature),
    // wavenumber 30, sharpness 40 (even: a tooth at every omega lambda = k pi).
    let mesh = mesh_of("toothed", 121, 11);
    let zero = support::surface::Wave::constant(0.0);
    let ellipse = support::surface::Surface {
        a: 1.0,
        b: 1.5,
        phi: 0.0,
        h2: zero,
        r0: zero,
        f: zero,
        varphi: zero,
        theta_rot: zero,
        eps: 0.0,
        omega: 0.0,
        m: 1.0,
        g: 1.0,
    };
    let rows: Vec<f64> = (0..mesh.n_s)
        .map(|i| mesh.coordinates[i * mesh.n_theta].0)
        .collect();
    let crest = |s: f64| (30.0 * ellipse.lambda(s)).cos().powi(40);
    let total = 30.0 * ellipse.lambda(std::f64::consts::PI);
    let teeth = (total / std::f64::consts::PI).floor() as usize;
    assert!(teeth > 30, "{teeth}");
    for k in 1..teeth {
        // Rows within the half-height of tooth k.
        let near = rows
            .iter()
            .filter(|&&s| {
                let u = 30.0 * ellipse.lambda(s);
                (u / std::f64::consts::PI).round() as usize == k && crest(s) >= 0.5
            })
            .count();
        assert!(near >= 3, "tooth {k} has {near} rows");
    }
    // At the default 121 rows the teeth would have had one or two, or none.
    assert!(mesh.n_s > 1000, "{}", mesh.n_s);
}

#[test]
fn an_absurd_mesh_is_refused_before_it_is_built() {
    let mut loaded = loaded("toothed");
    loaded.config.ribs.as_mut().unwrap().wavenumber = 3e4;
    let (surface, _) = loaded.surface().unwrap();
    let err = Mesh::resolving_ribs(&surface, loaded.kernels(), 121, 41, 0.5).unwrap_err();
    let text = format!("{err:#}");
    assert!(
        text.contains("wavenumber 30000")
            && text.contains(&MAX_MESH_VERTICES.to_string())
            && text.contains("--grid"),
        "{text}"
    );
}

/// The whitespace-separated numbers of each line of `text` from `start` for `count` lines.
fn table(text: &str, start: usize, count: usize) -> Vec<Vec<&str>> {
    text.lines()
        .skip(start)
        .take(count)
        .map(|l| l.split_whitespace().collect())
        .collect()
}

#[test]
fn surface_files_have_integer_categories_outcome_colours_and_a_glb_that_loads() {
    let dir = scratch("mesh");
    let out = peristome()
        .args([
            "surface",
            "example",
            "--capture",
            "--grid",
            "31",
            "9",
            "--quiet",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    // PLY: categorical fields as uchar, their codes in comments, whole numbers in the rows.
    let ply = std::fs::read_to_string(dir.join("surface.ply")).unwrap();
    let header: Vec<&str> = ply.lines().take_while(|l| *l != "end_header").collect();
    for line in [
        "property double nx",
        "property double friction_ratio",
        "property uchar stable",
        "property uchar outcome",
        "comment outcome: 0 in (reached the inside edge theta1), 1 out (reached the outside \
         edge theta2), 2 retained (t_max or the reflection limit), 3 failed (non-finite \
         state, step underflow, step limit)",
    ] {
        assert!(header.contains(&line), "missing `{line}` in {header:#?}");
    }
    let vertices: usize = header
        .iter()
        .find_map(|l| l.strip_prefix("element vertex "))
        .unwrap()
        .parse()
        .unwrap();
    let faces: usize = header
        .iter()
        .find_map(|l| l.strip_prefix("element face "))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(vertices, 2 * 31 * 9 - 2 * 9);
    let rows = table(&ply, header.len() + 1, vertices);
    let outcomes: Vec<u8> = rows.iter().map(|r| r[8].parse::<u8>().unwrap()).collect();
    for r in &rows {
        assert!(r[7] == "0" || r[7] == "1", "stable {}", r[7]);
        let n: Vec<f64> = r[3..6].iter().map(|v| v.parse().unwrap()).collect();
        assert!((n.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-12);
    }
    assert!(outcomes.iter().all(|&o| o <= 3));
    assert!(
        outcomes.contains(&0) && outcomes.contains(&1),
        "{outcomes:?}"
    );
    // VTK: the same as int point data, with normals.
    let vtk = std::fs::read_to_string(dir.join("surface.vtk")).unwrap();
    assert!(vtk.contains("SCALARS outcome int 1") && vtk.contains("SCALARS stable int 1"));
    assert!(vtk.contains(&format!("POINT_DATA {vertices}\nNORMALS normals double")));
    // OBJ: the colour of a vertex is a function of its outcome, a different one for each.
    let obj = std::fs::read_to_string(dir.join("surface.obj")).unwrap();
    let colours: Vec<&str> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| l.splitn(4, ' ').nth(3).unwrap())
        .collect();
    assert_eq!(colours.len(), vertices);
    assert_eq!(
        obj.lines().filter(|l| l.starts_with("vn ")).count(),
        vertices
    );
    let mut colour_of = std::collections::HashMap::new();
    for (code, colour) in outcomes.iter().zip(&colours) {
        assert_eq!(
            *colour_of.entry(*code).or_insert(*colour),
            *colour,
            "outcome {code}"
        );
    }
    let distinct: HashSet<&&str> = colour_of.values().collect();
    assert_eq!(distinct.len(), colour_of.len(), "{colour_of:?}");
    for k in 0..4 {
        // The header names each outcome's colour, retained and failed too.
        assert!(obj.contains(&format!(": outcome {k} ")), "{k}");
    }
    // glTF: parsed and validated by the gltf crate, the same counts and positions.
    let glb = std::fs::read(dir.join("surface.glb")).unwrap();
    let gltf = gltf::Gltf::from_slice(&glb).expect("a valid .glb");
    let blob = gltf.blob.as_deref().expect("a binary chunk");
    let mesh = gltf.meshes().next().unwrap();
    let primitive = mesh.primitives().next().unwrap();
    assert_eq!(primitive.mode(), gltf::mesh::Mode::Triangles);
    let reader = primitive.reader(|_| Some(blob));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
    let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(positions.len(), vertices);
    assert_eq!(normals.len(), vertices);
    assert_eq!(indices.len(), 3 * faces);
    for (p, r) in positions.iter().zip(&rows) {
        for k in 0..3 {
            assert_eq!(p[k], r[k].parse::<f64>().unwrap() as f32);
        }
    }
    let names: Vec<String> = primitive
        .attributes()
        .map(|(semantic, _)| semantic.to_string())
        .collect();
    for name in ["_OUTCOME", "_STABLE", "_FRICTION_RATIO", "COLOR_0"] {
        assert!(names.iter().any(|n| n == name), "{name} in {names:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
