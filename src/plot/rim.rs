//! The geometry maps draw: the rim's edges seen from above (both halves) and the surface's
//! outline on (s, theta), the cell each seed stands for (seeds lie on cross-sections of
//! constant s), the quads of a grid, and cells carried from (s, theta) to the top view.

use peristome_runtime::{Surface, SurfaceKernels};

use plotters::style::RGBColor;

use super::maps::{Cell, Overlay};

/// Points along s for outlines.
const ALONG: usize = 240;

/// Where (s, theta) lies seen from above: (x, y) on the computed half.
pub fn top_point(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    jets: &mut [f64],
    (s, theta): (f64, f64),
) -> (f64, f64) {
    surface.fill(s, jets);
    let [x, y, _] = kernels.position(jets, s, theta).cartesian;
    (x, y)
}

/// The inside edge theta1(s) and the outside edge theta2(s) seen from above, each a closed
/// loop over both halves (the computed half, then its mirror image across x = 0).
pub fn top_edges(surface: &Surface, kernels: &dyn SurfaceKernels) -> Vec<Vec<(f64, f64)>> {
    let (s1, sn) = (surface.s1(), surface.sn());
    let mut jets = vec![0.0; surface.len()];
    (0..2)
        .map(|k| {
            let half: Vec<(f64, f64)> = (0..=ALONG)
                .map(|i| {
                    let s = s1 + (sn - s1) * i as f64 / ALONG as f64;
                    let (t1, t2) = surface.edges(s);
                    top_point(
                        surface,
                        kernels,
                        &mut jets,
                        (s, if k == 0 { t1 } else { t2 }),
                    )
                })
                .collect();
            let mirror = half.iter().rev().map(|&(x, y)| (-x, y));
            half.iter().copied().chain(mirror).collect()
        })
        .collect()
}

/// The rim's edges seen from above as named overlays: the inside edge (often hidden under
/// the lip, so drawn grey) and the outside edge.
pub fn top_outline(surface: &Surface, kernels: &dyn SurfaceKernels) -> Vec<Overlay> {
    let names = [
        ("inside edge", RGBColor(120, 120, 120)),
        ("outside edge", RGBColor(0, 0, 0)),
    ];
    top_edges(surface, kernels)
        .into_iter()
        .zip(names)
        .map(|(points, (name, colour))| Overlay::Outline {
            name: Some(name.into()),
            points,
            colour,
        })
        .collect()
}

/// The surface's outline on (s, theta) as an overlay (edges and ends, black).
pub fn domain_overlay(surface: &Surface) -> Overlay {
    Overlay::Outline {
        name: None,
        points: domain_outline(surface),
        colour: RGBColor(0, 0, 0),
    }
}

/// The boundary of the surface on (s, theta): theta1 along s, the proximal end, theta2 back,
/// the distal end.
pub fn domain_outline(surface: &Surface) -> Vec<(f64, f64)> {
    let (s1, sn) = (surface.s1(), surface.sn());
    let at = |i: usize| s1 + (sn - s1) * i as f64 / ALONG as f64;
    let mut out: Vec<(f64, f64)> = (0..=ALONG)
        .map(|i| (at(i), surface.edges(at(i)).0))
        .collect();
    out.extend((0..=ALONG).rev().map(|i| (at(i), surface.edges(at(i)).1)));
    out.extend(out.first().copied());
    out
}

/// A polygon on (s, theta) and the index of the first seed it stands for.
pub type SeedCell = (Vec<(f64, f64)>, usize);

/// The cells of the seeds on (s, theta), as polygons, when the seeds lie on cross-sections of
/// constant s with theta increasing along each (the lattice of SI 2A); `None` otherwise (seeds
/// read from a file, say). A seed's cell reaches halfway to the neighbouring cross-sections
/// and seeds, and to the surface's edges and ends at the outermost ones. Neighbours on a
/// cross-section with the same `group` (the same outcome, say) share one polygon, up to
/// `max_run` of them: the picture is the same, with far fewer polygons (seen from above a
/// long run would fold over itself where the rim curls under its lip, so views from above
/// keep runs short). Each polygon comes with the index of its first seed.
pub fn seed_cells(
    surface: &Surface,
    seeds: &[(f64, f64)],
    group: &[usize],
    max_run: usize,
) -> Option<Vec<SeedCell>> {
    // Columns: runs of equal s.
    let mut columns: Vec<std::ops::Range<usize>> = Vec::new();
    for (k, seed) in seeds.iter().enumerate() {
        match columns.last_mut() {
            Some(c) if seeds[c.start].0.to_bits() == seed.0.to_bits() => c.end = k + 1,
            _ => columns.push(k..k + 1),
        }
    }
    let sorted = |a: f64, b: f64| a < b;
    let lattice = columns.len() * 2 <= seeds.len().max(2)
        && columns
            .windows(2)
            .all(|w| sorted(seeds[w[0].start].0, seeds[w[1].start].0))
        && columns
            .iter()
            .all(|c| (c.start + 1..c.end).all(|k| sorted(seeds[k - 1].1, seeds[k].1)));
    if !lattice {
        return None;
    }
    let (s1, sn) = (surface.s1(), surface.sn());
    let column_s = |i: usize| seeds[columns[i].start].0;
    let mut cells = Vec::new();
    for (i, column) in columns.iter().enumerate() {
        let s = column_s(i);
        let s_lo = if i == 0 {
            s1
        } else {
            0.5 * (column_s(i - 1) + s)
        };
        let s_hi = if i + 1 == columns.len() {
            sn
        } else {
            0.5 * (s + column_s(i + 1))
        };
        let mut first = column.start;
        while first < column.end {
            let mut last = first;
            while last + 1 < column.end
                && group[last + 1] == group[first]
                && last + 1 - first < max_run.max(1)
            {
                last += 1;
            }
            // The run's lower and upper theta at a given s: halfway to the neighbours, or the
            // edge itself at the ends of the cross-section.
            let lower = |at: f64| {
                if first == column.start {
                    surface.edges(at).0
                } else {
                    0.5 * (seeds[first - 1].1 + seeds[first].1)
                }
            };
            let upper = |at: f64| {
                if last + 1 == column.end {
                    surface.edges(at).1
                } else {
                    0.5 * (seeds[last].1 + seeds[last + 1].1)
                }
            };
            let across = (3 * (last - first + 1)).clamp(3, 48);
            cells.push((quad(s_lo, s_hi, lower, upper, across), first));
            first = last + 1;
        }
    }
    Some(cells)
}

/// The polygon between s_lo and s_hi and between lower(s) and upper(s), its sides along s
/// divided in two and those across in `across` pieces, so that it keeps its shape when carried
/// to the top view.
fn quad(
    s_lo: f64,
    s_hi: f64,
    lower: impl Fn(f64) -> f64,
    upper: impl Fn(f64) -> f64,
    across: usize,
) -> Vec<(f64, f64)> {
    const ALONG_S: usize = 2;
    let mut out = Vec::with_capacity(2 * (ALONG_S + across));
    let along = |i: usize| s_lo + (s_hi - s_lo) * i as f64 / ALONG_S as f64;
    let at = |s: f64, j: usize| lower(s) + (upper(s) - lower(s)) * j as f64 / across as f64;
    out.extend((0..ALONG_S).map(|i| (along(i), lower(along(i)))));
    out.extend((0..across).map(|j| (s_hi, at(s_hi, j))));
    out.extend((0..ALONG_S).map(|i| (along(ALONG_S - i), upper(along(ALONG_S - i)))));
    out.extend((0..across).map(|j| (s_lo, at(s_lo, across - j))));
    out
}

/// A polygon on (s, theta) seen from above: on the computed half and mirrored (x -> -x),
/// with the mean height z of its corners (to draw lower cells first).
pub fn to_top(
    surface: &Surface,
    kernels: &dyn SurfaceKernels,
    jets: &mut [f64],
    polygon: &[(f64, f64)],
) -> ([Vec<(f64, f64)>; 2], f64) {
    let mut z = 0.0;
    let right: Vec<(f64, f64)> = polygon
        .iter()
        .map(|&(s, theta)| {
            surface.fill(s, jets);
            let [x, y, height] = kernels.position(jets, s, theta).cartesian;
            z += height;
            (x, y)
        })
        .collect();
    let left = right.iter().map(|&(x, y)| (-x, y)).collect();
    ([right, left], z / polygon.len().max(1) as f64)
}

/// Cells in the order a view from above paints them: the lowest first, so that where the
/// rim overhangs itself the part on top is what shows (the painter's algorithm).
pub fn painted_from_above(mut cells: Vec<(Cell, f64)>) -> Vec<Cell> {
    cells.sort_by(|a, b| a.1.total_cmp(&b.1));
    cells.into_iter().map(|(c, _)| c).collect()
}

/// The triangles of `mesh` as cells at the places `at` gives each vertex (its (x, y) seen from
/// above, or its (s, theta)), each with the mean of its corners' `values`; only the triangles
/// `keep` accepts.
pub fn mesh_cells(
    mesh: &crate::mesh::Mesh,
    values: &[f64],
    at: impl Fn(usize) -> (f64, f64),
    keep: impl Fn(&[usize; 3]) -> bool,
) -> Vec<Cell> {
    mesh.triangles
        .iter()
        .filter(|t| keep(t))
        .map(|t| Cell {
            polygon: t.iter().map(|&k| at(k)).collect(),
            value: t.iter().map(|&k| values[k]).sum::<f64>() / 3.0,
        })
        .collect()
}
