//! A shaded picture of the surface itself: both halves of a mesh, coloured by a field,
//! lit by Lambert's law with a little ambient light, drawn with a z-buffer (two samples per
//! pixel each way, averaged) from the camera views of the reference's photographs (top, side,
//! front and an oblique 3/4 view), with a colour bar or a legend; PNG only (a raster in an
//! SVG would be the same pixels, only larger). A small rasteriser is written here because
//! plotters' 3D charts have neither a z-buffer nor lighting, and a 3D engine would be a large
//! dependency for four still views.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::maps::colour_bar;
use super::style::{self, field_colour, OUTCOME_COLOURS, STABLE_COLOURS};
use super::{draw_legend, failed, register_font, titled, Entry, Symbol};
use crate::mesh::Mesh;

/// What colours the surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colouring {
    /// The height z.
    Height,
    /// F/N, the bar up to 2 mu (an arrow where F/N goes beyond).
    FrictionRatio,
    /// Stable at rest (F/N < mu) or not.
    Stable,
    /// The outcome of a trajectory from each vertex (the mesh's `outcome` field).
    Outcome,
}

impl Colouring {
    pub fn name(self) -> &'static str {
        match self {
            Colouring::Height => "height",
            Colouring::FrictionRatio => "friction",
            Colouring::Stable => "stable",
            Colouring::Outcome => "outcome",
        }
    }
}

/// A camera looking at the origin from far away (orthographic): the screen's right and up
/// directions and the direction towards the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub name: &'static str,
    pub right: [f64; 3],
    pub up: [f64; 3],
    pub toward: [f64; 3],
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    if n > 0.0 {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        [0.0, 0.0, 1.0]
    }
}

impl Camera {
    /// Looking from azimuth `az` (from -y towards +x) and elevation `el` (radians), z up.
    pub fn from_angles(name: &'static str, az: f64, el: f64) -> Camera {
        let toward = [az.sin() * el.cos(), -az.cos() * el.cos(), el.sin()];
        let right = unit(cross([0.0, 0.0, 1.0], toward));
        let up = cross(toward, right);
        Camera {
            name,
            right,
            up,
            toward,
        }
    }

    /// The four views: from above (x right, y up), from the side (+x; y right, z up), from
    /// the front (-y, where s = s1 is; x right, z up), and from the front-right above.
    pub fn views() -> [Camera; 4] {
        [
            Camera {
                name: "top (from +z)",
                right: [1.0, 0.0, 0.0],
                up: [0.0, 1.0, 0.0],
                toward: [0.0, 0.0, 1.0],
            },
            Camera {
                name: "side (from +x)",
                right: [0.0, 1.0, 0.0],
                up: [0.0, 0.0, 1.0],
                toward: [1.0, 0.0, 0.0],
            },
            Camera {
                name: "front (from -y)",
                right: [1.0, 0.0, 0.0],
                up: [0.0, 0.0, 1.0],
                toward: [0.0, -1.0, 0.0],
            },
            Camera::from_angles(
                "oblique 3/4 (azimuth 45°, elevation 35°)",
                std::f64::consts::FRAC_PI_4,
                35f64.to_radians(),
            ),
        ]
    }

    fn project(&self, p: [f64; 3]) -> [f64; 3] {
        [dot(p, self.right), dot(p, self.up), dot(p, self.toward)]
    }
}

/// Per-vertex normals of `mesh`: the area-weighted sum of its triangles' normals.
pub fn vertex_normals(mesh: &Mesh) -> Vec<[f64; 3]> {
    let mut normals = vec![[0.0; 3]; mesh.points.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|k| mesh.points[k]);
        let n = cross(
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
        );
        for &k in t {
            for i in 0..3 {
                normals[k][i] += n[i];
            }
        }
    }
    normals.into_iter().map(unit).collect()
}

/// The colour of each vertex and whether the colouring is categorical (a face then takes one
/// colour, not a blend), with the bar or legend that explains it.
struct Palette {
    colours: Vec<RGBColor>,
    categorical: bool,
    key: Key,
}

enum Key {
    Bar {
        name: String,
        bounds: (f64, f64),
        upper: Option<String>,
        above: bool,
    },
    Legend(Vec<Entry>),
}

fn palette(mesh: &Mesh, colouring: Colouring, mu: f64) -> anyhow::Result<Palette> {
    let field = |name: &str| {
        mesh.field(name)
            .ok_or_else(|| anyhow::anyhow!("the mesh has no `{name}` field to colour by"))
    };
    let categories = |values: &[f64], set: &[(&str, RGBColor)]| {
        let mut counts = vec![0usize; set.len()];
        let colours = values
            .iter()
            .map(|v| {
                let k = (*v as usize).min(set.len() - 1);
                counts[k] += 1;
                set[k].1
            })
            .collect();
        let entries = set
            .iter()
            .zip(counts)
            .filter(|(_, n)| *n > 0)
            .map(|((name, colour), _)| Entry {
                text: name.to_string(),
                colour: *colour,
                symbol: Symbol::Patch,
            })
            .collect();
        Palette {
            colours,
            categorical: true,
            key: Key::Legend(entries),
        }
    };
    Ok(match colouring {
        Colouring::Height => {
            let z: Vec<f64> = mesh.points.iter().map(|p| p[2]).collect();
            let lo = z.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let hi = if hi > lo { hi } else { lo + 1.0 };
            Palette {
                colours: z
                    .iter()
                    .map(|v| field_colour((v - lo) / (hi - lo)))
                    .collect(),
                categorical: false,
                key: Key::Bar {
                    name: "height z".into(),
                    bounds: (lo, hi),
                    upper: None,
                    above: false,
                },
            }
        }
        Colouring::FrictionRatio => {
            let values = field("friction_ratio")?;
            let hi = 2.0 * mu.max(0.05);
            Palette {
                colours: values.iter().map(|v| field_colour(v / hi)).collect(),
                categorical: false,
                key: Key::Bar {
                    name: "F/N".into(),
                    bounds: (0.0, hi),
                    upper: (mu >= 0.05).then(|| format!("2 mu = {hi}")),
                    above: values.iter().any(|v| !v.is_finite() || *v > hi),
                },
            }
        }
        Colouring::Stable => {
            let values = field("stable")?;
            let set = [
                ("slides at rest", STABLE_COLOURS[0]),
                ("stable at rest", STABLE_COLOURS[1]),
            ];
            categories(values, &set)
        }
        Colouring::Outcome => {
            let values = field("outcome").map_err(|_| {
                anyhow::anyhow!("colouring by outcome needs the outcomes: add --capture")
            })?;
            let names = ["falls in", "falls out", "retained", "failed"];
            let set: Vec<(&str, RGBColor)> = names.into_iter().zip(OUTCOME_COLOURS).collect();
            categories(values, &set)
        }
    })
}

/// The surface seen by `camera` in a `width` x `height` RGB buffer (white background),
/// scaled to fit with equal scales on both screen axes.
pub fn rasterize(
    mesh: &Mesh,
    colours: &[RGBColor],
    categorical: bool,
    camera: &Camera,
    (width, height): (u32, u32),
) -> Vec<u8> {
    const SUPER: usize = 2;
    let (w, h) = (width as usize * SUPER, height as usize * SUPER);
    let projected: Vec<[f64; 3]> = mesh.points.iter().map(|&p| camera.project(p)).collect();
    let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &projected {
        u0 = u0.min(p[0]);
        u1 = u1.max(p[0]);
        v0 = v0.min(p[1]);
        v1 = v1.max(p[1]);
    }
    let scale = 0.94 * (w as f64 / (u1 - u0).max(1e-12)).min(h as f64 / (v1 - v0).max(1e-12));
    let (uc, vc) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let screen: Vec<[f64; 3]> = projected
        .iter()
        .map(|p| {
            [
                0.5 * w as f64 + (p[0] - uc) * scale,
                0.5 * h as f64 - (p[1] - vc) * scale,
                p[2],
            ]
        })
        .collect();
    // Lambert's law, two-sided (both faces of the rim are seen), light from over the viewer's
    // left shoulder, with ambient light so that no face is black.
    let light = unit([
        camera.toward[0] + 0.5 * camera.up[0] - 0.4 * camera.right[0],
        camera.toward[1] + 0.5 * camera.up[1] - 0.4 * camera.right[1],
        camera.toward[2] + 0.5 * camera.up[2] - 0.4 * camera.right[2],
    ]);
    let shade: Vec<f64> = vertex_normals(mesh)
        .iter()
        .map(|n| 0.35 + 0.65 * dot(*n, light).abs())
        .collect();
    let mut depth = vec![f64::NEG_INFINITY; w * h];
    let mut pixels = vec![[1.0f64; 3]; w * h];
    let rgb = |c: RGBColor| [c.0 as f64 / 255.0, c.1 as f64 / 255.0, c.2 as f64 / 255.0];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|k| screen[k]);
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if area.abs() < 1e-12 {
            continue;
        }
        let face = if categorical {
            // The colour two corners share, else the first corner's.
            let [p, q, r] = t.map(|k| colours[k]);
            Some(if q == r { q } else { p })
        } else {
            None
        };
        let x0 = a[0].min(b[0]).min(c[0]).floor().max(0.0) as usize;
        let x1 = (a[0].max(b[0]).max(c[0]).ceil() as usize).min(w - 1);
        let y0 = a[1].min(b[1]).min(c[1]).floor().max(0.0) as usize;
        let y1 = (a[1].max(b[1]).max(c[1]).ceil() as usize).min(h - 1);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let wa = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) / area;
                let wb = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) / area;
                let wc = 1.0 - wa - wb;
                if wa < 0.0 || wb < 0.0 || wc < 0.0 {
                    continue;
                }
                let z = wa * a[2] + wb * b[2] + wc * c[2];
                let k = y * w + x;
                if z <= depth[k] {
                    continue;
                }
                depth[k] = z;
                let [ka, kb, kc] = *t;
                let light = wa * shade[ka] + wb * shade[kb] + wc * shade[kc];
                let base = match face {
                    Some(colour) => rgb(colour),
                    None => {
                        let [ca, cb, cc] = [ka, kb, kc].map(|k| rgb(colours[k]));
                        [0, 1, 2].map(|i| wa * ca[i] + wb * cb[i] + wc * cc[i])
                    }
                };
                pixels[k] = base.map(|v| (v * light).min(1.0));
            }
        }
    }
    // Average each SUPER x SUPER block into one pixel.
    let mut out = Vec::with_capacity(width as usize * height as usize * 3);
    for y in 0..height as usize {
        for x in 0..width as usize {
            let mut sum = [0.0; 3];
            for dy in 0..SUPER {
                for dx in 0..SUPER {
                    let p = pixels[(y * SUPER + dy) * w + x * SUPER + dx];
                    for i in 0..3 {
                        sum[i] += p[i];
                    }
                }
            }
            let n = (SUPER * SUPER) as f64;
            out.extend(sum.map(|v| (255.0 * v / n).round() as u8));
        }
    }
    out
}

/// The size of the picture.
pub const RENDER_SIZE: (u32, u32) = (1200, 900);
/// The width of the column of the colour bar or legend.
const KEY_WIDTH: u32 = 210;

/// Draws the four views of `mesh` coloured by `colouring` (F/N and the stable set at `mu`)
/// into `<stem>.png`, written whole or not at all; returns its path.
pub fn render_surface(
    stem: &Path,
    mesh: &Mesh,
    colouring: Colouring,
    mu: f64,
    title: &str,
) -> anyhow::Result<PathBuf> {
    register_font();
    let palette = palette(mesh, colouring, mu)?;
    let png = stem.with_extension("png");
    crate::output::write_with(&png, |part| {
        let root = BitMapBackend::new(part, RENDER_SIZE).into_drawing_area();
        draw(&root, mesh, &palette, title)?;
        root.present().map_err(failed)
    })?;
    Ok(png)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    mesh: &Mesh,
    palette: &Palette,
    title: &str,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(failed)?;
    let body = titled(root, title)?;
    let (w, _) = body.dim_in_pixel();
    let (views, key) = body.split_horizontally(w - KEY_WIDTH);
    for (area, camera) in views.split_evenly((2, 2)).iter().zip(Camera::views()) {
        let panel = area
            .titled(camera.name, ("sans-serif", style::PANEL_TITLE))
            .map_err(failed)?;
        let (pw, ph) = panel.dim_in_pixel();
        let (pw, ph) = (pw.saturating_sub(8).max(8), ph.saturating_sub(8).max(8));
        let buffer = rasterize(
            mesh,
            &palette.colours,
            palette.categorical,
            &camera,
            (pw, ph),
        );
        let image = BitMapElement::with_owned_buffer((4, 4), (pw, ph), buffer)
            .ok_or_else(|| anyhow::anyhow!("a view's buffer has the wrong size"))?;
        panel.draw(&image).map_err(failed)?;
    }
    match &palette.key {
        Key::Bar {
            name,
            bounds,
            upper,
            above,
        } => {
            let (_, h) = key.dim_in_pixel();
            let area = key
                .clone()
                .shrink((0, 40), (KEY_WIDTH, h.saturating_sub(80)));
            colour_bar(&area, name, *bounds, upper.as_deref(), (false, *above))?;
        }
        Key::Legend(entries) => draw_legend(&key, entries, style::LEGEND, 60)?,
    }
    Ok(())
}
