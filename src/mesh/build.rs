//! Sampling a surface into a [`Mesh`]: the grid (finer in s where ribs need it), positions and
//! oriented normals from the kernels, the mirror half welded on the plane x = 0.

use peristome_runtime::{Surface, SurfaceKernels};

use super::Mesh;

/// The largest mesh (vertices of both halves) a command builds: about 100 MB of PLY text.
pub const MAX_MESH_VERTICES: usize = 2_000_000;

/// Vertices across each rib's or tooth's crest (where cos(omega lambda)^m is above half its
/// peak), and per period of a sinusoidal rib at least.
const VERTICES_PER_CREST: f64 = 4.0;
const VERTICES_PER_PERIOD: f64 = 16.0;

/// The rows in s a mesh of `surface` needs so that each rib or tooth gets several vertices: at
/// least `n_s`, more on a ribbed surface (rib height > 0). A crest of cos(u)^m, u = omega
/// lambda, is above half its height for |u| < acos(2^(-1/m)); rows are spaced so that
/// [`VERTICES_PER_CREST`] fit in that width where the base curve is fastest (lambda grows
/// fastest in s).
pub fn ribbed_rows(surface: &Surface, n_s: usize) -> usize {
    let Some(ribs) = surface.config.ribs.as_ref() else {
        return n_s;
    };
    if ribs.height == 0.0 || ribs.wavenumber == 0.0 {
        return n_s;
    }
    let m = f64::from(ribs.sharpness.max(1));
    let crest = 2.0 * 2f64.powf(-1.0 / m).acos();
    let du = (crest / VERTICES_PER_CREST).min(std::f64::consts::TAU / VERTICES_PER_PERIOD);
    let (s1, sn) = (surface.s1(), surface.sn());
    let fastest = (0..=1024)
        .map(|i| surface.curve.speed(s1 + (sn - s1) * i as f64 / 1024.0))
        .fold(0.0, f64::max);
    let ds = du / (ribs.wavenumber.abs() * fastest);
    let needed = ((sn - s1) / ds).ceil();
    // Saturating: an absurd wavenumber gives a huge count, refused by the caller.
    if needed.is_finite() && needed < 1e12 {
        n_s.max(needed as usize + 1)
    } else {
        usize::MAX
    }
}

impl Mesh {
    /// Samples both halves of `surface` on exactly `n_s` rows in s (uniform from s1 to sn) and
    /// `n_theta` columns (theta1(s) to theta2(s) at each s). Fields: the dry-friction ratio
    /// F/N and `stable` (1 where F/N < mu).
    pub fn new(
        surface: &Surface,
        kernels: &dyn SurfaceKernels,
        n_s: usize,
        n_theta: usize,
        mu: f64,
    ) -> Mesh {
        let (n_s, n_theta) = (n_s.max(2), n_theta.max(2));
        let (s1, sn) = (surface.s1(), surface.sn());
        let right_half = n_s * n_theta;
        let mut jets = vec![0.0; surface.len()];
        let mut points = Vec::with_capacity(2 * right_half);
        let mut normals = Vec::with_capacity(2 * right_half);
        let mut coordinates = Vec::with_capacity(2 * right_half);
        let mut friction = Vec::with_capacity(2 * right_half);
        for i in 0..n_s {
            let s = s1 + (sn - s1) * i as f64 / (n_s - 1) as f64;
            surface.fill(s, &mut jets);
            let (t1, t2) = surface.edges(s);
            for j in 0..n_theta {
                let theta = t1 + (t2 - t1) * j as f64 / (n_theta - 1) as f64;
                points.push(kernels.position(&jets, s, theta).cartesian);
                normals.push(oriented_normal(kernels, &jets, s, theta));
                coordinates.push((s, theta));
                friction.push(kernels.normal(&jets, s, theta).friction);
            }
        }
        // A right-half vertex on the plane x = 0 (the ends s1 and sn of a rim whose base curve
        // starts and ends there) is its own mirror image: welded, not repeated.
        let extent = points.iter().flatten().map(|c| c.abs()).fold(0.0, f64::max);
        let on_plane = |p: &[f64; 3]| p[0].abs() <= 1e-12 * extent.max(1e-300);
        let mut source: Vec<usize> = (0..right_half).collect();
        let mut mirror = vec![0; right_half];
        for k in 0..right_half {
            if on_plane(&points[k]) {
                mirror[k] = k;
                continue;
            }
            mirror[k] = points.len();
            let ([x, y, z], [nx, ny, nz]) = (points[k], normals[k]);
            points.push([-x, y, z]);
            normals.push([-nx, ny, nz]);
            coordinates.push(coordinates[k]);
            friction.push(friction[k]);
            source.push(k);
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
                let [a, b, c, d] = [a, b, c, d].map(|k| mirror[k]);
                triangles.push([a, c, b]);
                triangles.push([a, d, c]);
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
            normals,
            coordinates,
            triangles,
            fields: vec![
                ("friction_ratio".into(), friction),
                ("stable".into(), stable),
            ],
            right_half,
            source,
        }
    }

    /// [`Mesh::new`] with at least `n_s` rows in s, more on a ribbed surface so that each rib
    /// or tooth gets several vertices ([`ribbed_rows`]); a mesh above [`MAX_MESH_VERTICES`] is
    /// refused before any is computed.
    pub fn resolving_ribs(
        surface: &Surface,
        kernels: &dyn SurfaceKernels,
        n_s: usize,
        n_theta: usize,
        mu: f64,
    ) -> anyhow::Result<Mesh> {
        let rows = ribbed_rows(surface, n_s.max(2));
        let vertices = rows.saturating_mul(n_theta.max(2)).saturating_mul(2);
        if vertices > MAX_MESH_VERTICES {
            let why = match surface.config.ribs.as_ref() {
                Some(r) if rows > n_s => format!(
                    " (the ribs, wavenumber {} and sharpness {}, need {rows} rows in s for \
                     several vertices per tooth)",
                    r.wavenumber, r.sharpness
                ),
                _ => String::new(),
            };
            anyhow::bail!(
                "a mesh of {rows} x {} points per half{why} would have {vertices} vertices, \
                 more than the {MAX_MESH_VERTICES} a mesh may have: lower N_THETA of --grid{}",
                n_theta.max(2),
                if rows > n_s {
                    ", or the ribs' wavenumber"
                } else {
                    " or N_S"
                }
            );
        }
        Ok(Mesh::new(surface, kernels, rows, n_theta, mu))
    }
}

/// The normal kernel's unit n at (s, theta) in Cartesian components, turned to the side of
/// P_s x P_theta so that every vertex agrees with the triangles' winding.
fn oriented_normal(kernels: &dyn SurfaceKernels, jets: &[f64], s: f64, theta: f64) -> [f64; 3] {
    let n = kernels.normal(jets, s, theta).n;
    let t = kernels.tangents(jets, s, theta);
    let (a, b) = (t.ps, t.pt);
    // The frame is orthonormal and right-handed, so the cross product of frame components
    // is the frame components of the cross product.
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let side = n[0] * cross[0] + n[1] * cross[1] + n[2] * cross[2];
    let n = if side < 0.0 { n.map(|c| -c) } else { n };
    let axes = kernels.axes(jets, s, theta);
    axes.map(|e| n[0] * e[0] + n[1] * e[1] + n[2] * e[2])
}
