//! The figures as a reader sees them, checked on their pixels and text: the rim keeps its
//! shape in top views, legends stand beside the data, maps are filled, legend counts match
//! the printed table, ticks never read "-0", error bars are one binomial standard error,
//! trajectories are split at reflections, and the shaded surface is a picture of the surface.

use std::path::Path;

use image::{Rgb, RgbImage};
use peristome::loaded::Loaded;
use peristome::mesh::Mesh;
use peristome::plot::render::{rasterize, Camera};
use peristome::plot::style::{field_colour, LINES, OUTCOME_COLOURS};

use crate::support::cli::{assert_success, peristome, scratch};

fn png(path: &Path) -> RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

fn rgb(c: plotters::style::RGBColor) -> Rgb<u8> {
    Rgb([c.0, c.1, c.2])
}

/// The longest run of consecutive indices in `hits` (sorted, distinct): (first, last).
fn longest_run(hits: &[u32]) -> (u32, u32) {
    let (mut best, mut start) = ((hits[0], hits[0]), hits[0]);
    for w in hits.windows(2) {
        if w[1] != w[0] + 1 {
            start = w[1];
        }
        if w[1] - start > best.1 - best.0 {
            best = (start, w[1]);
        }
    }
    best
}

/// The extents in x and y of the whole surface (both halves), from a fine mesh.
fn surface_extents(preset: &str) -> (f64, f64) {
    let loaded = Loaded::from_path(Some(Path::new(preset))).unwrap();
    let (surface, _) = loaded.surface().unwrap();
    let mesh = Mesh::new(&surface, loaded.kernels(), 400, 120, 0.5);
    let span = |i: usize| {
        let lo = mesh.points.iter().map(|p| p[i]).fold(f64::MAX, f64::min);
        let hi = mesh.points.iter().map(|p| p[i]).fold(f64::MIN, f64::max);
        hi - lo
    };
    (span(0), span(1))
}

#[test]
fn capture_maps_keep_the_rims_shape_are_filled_and_count_seeds_once() {
    let dir = scratch("figures-capture");
    let out = peristome()
        .args(["capture", "elliptic", "--delta", "0.05", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("capture.json")).unwrap()).unwrap();
    // Seen from above, the outcome-coloured cells span the surface's true extents: the width
    // over the height of their bounding box in pixels is the rim's x extent over its y extent.
    let top = png(&dir.join("capture-top.png"));
    // In and out (this surface has no other outcome; the grey of "failed" is also a shade of
    // anti-aliased text).
    let outcome = |p: &Rgb<u8>| OUTCOME_COLOURS[..2].iter().any(|c| rgb(*c) == *p);
    let mut columns: Vec<u32> = (0..top.width())
        .filter(|&x| (0..top.height()).any(|y| outcome(top.get_pixel(x, y))))
        .collect();
    columns.dedup();
    // The legend's patches are outcome-coloured too, to the right of the map and apart from it.
    let (x0, x1) = longest_run(&columns);
    assert!(
        columns.iter().any(|&x| x > x1 + 10),
        "no legend beside the map"
    );
    let rows: Vec<u32> = (0..top.height())
        .filter(|&y| (x0..=x1).any(|x| outcome(top.get_pixel(x, y))))
        .collect();
    let (y0, y1) = longest_run(&rows);
    let drawn = (x1 - x0 + 1) as f64 / (y1 - y0 + 1) as f64;
    let (dx, dy) = surface_extents("elliptic");
    assert!(
        (drawn / (dx / dy) - 1.0).abs() < 0.03,
        "top view aspect {drawn:.4} ({x0}..{x1} by {y0}..{y1} px), the rim's {:.4}",
        dx / dy
    );
    // Filled: across the middle of the map, no background between the first and the last
    // cell on each side of the opening (only cells and the rim's edge lines).
    let y = (y0 + y1) / 2;
    let row: Vec<u32> = (x0..=x1)
        .filter(|&x| outcome(top.get_pixel(x, y)))
        .collect();
    let left = longest_run(&row);
    let white = (left.0..=left.1)
        .filter(|&x| *top.get_pixel(x, y) == Rgb([255, 255, 255]))
        .count();
    assert_eq!(white, 0, "gaps between the cells of the map");
    assert!(
        left.1 - left.0 > 20,
        "the rim is {} px wide",
        left.1 - left.0
    );
    // The legend counts seeds as the table does, not the cells of both halves.
    let svg = std::fs::read_to_string(dir.join("capture-top.svg")).unwrap();
    let texts: Vec<&str> = svg
        .split('>')
        .filter_map(|t| t.split('<').next())
        .map(str::trim)
        .collect();
    for (name, key) in [("in", "fell_in"), ("out", "fell_out")] {
        let n = summary[key].as_u64().unwrap();
        assert!(n > 0);
        let entry = format!("{name} ({n})");
        assert!(texts.contains(&entry.as_str()), "legend lacks {entry}");
        assert!(!texts.contains(&format!("{name} ({})", 2 * n).as_str()));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn line_plots_have_the_legend_beside_the_data_and_binomial_error_bars() {
    let dir = scratch("figures-sweep");
    let out = peristome()
        .args([
            "sweep", "--param", "mu", "--from", "0.2", "--to", "1", "--steps", "3", "--delta",
            "0.1", "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let image = png(&dir.join("sweep.png"));
    // The plotting area ends at the rightmost pixel of its horizontal grid lines (rows with a
    // long run of the grid's grey; anti-aliased text has none); the legend's line of the
    // first series (Okabe-Ito blue) lies to the right of it.
    let grid = Rgb([205, 205, 205]);
    let edge = (0..image.height())
        .filter(|&y| {
            (0..image.width())
                .filter(|&x| *image.get_pixel(x, y) == grid)
                .count()
                > 200
        })
        .filter_map(|y| {
            (0..image.width())
                .filter(|&x| *image.get_pixel(x, y) == grid)
                .max()
        })
        .max()
        .unwrap();
    assert!(edge < image.width() - 150, "the plot reaches x = {edge}");
    let blue = rgb(LINES[0]);
    let legend: Vec<u32> = (edge + 1..image.width())
        .filter(|&x| (0..image.height()).any(|y| *image.get_pixel(x, y) == blue))
        .collect();
    assert!(legend.len() > 20, "no legend right of the plotting area");
    // The error bars are one binomial standard error of each step's fall-in fraction, as
    // the SVG draws them: checked here from the CSV's counts by the formula itself.
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap_or(f64::NAN)) // the `param` column is a word
        .collect();
    let (seeds, percent_in) = (row[col("seeds")], row[col("percent_in")]);
    let p = (percent_in * seeds / 100.0).round() / seeds;
    let by_hand = 100.0 * (p * (1.0 - p) / seeds).sqrt();
    assert!(by_hand > 0.5, "{by_hand}");
    let written = row[col("percent_in_error")];
    assert!((written - by_hand).abs() < 1e-12, "{written} vs {by_hand}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_reflected_trajectory_is_split_and_drawn_on_the_half_it_runs_on() {
    use peristome::study::trajectory::{pieces, record, top_pieces};
    let loaded = Loaded::from_path(None).unwrap();
    let recorded = record(&loaded, [0.05, 0.5, -2.0, 0.0], 0.01).unwrap();
    assert_eq!(recorded.trajectory.reflections, 1);
    let (surface, _) = loaded.surface().unwrap();
    let split = pieces(&recorded.samples, surface.s1(), surface.sn());
    assert_eq!(split.len(), 2);
    // The pieces meet at the plane: the first ends where the second starts, at s = s1.
    let (a, b) = (split[0], split[1]);
    assert_eq!(a.last().unwrap().state[0], surface.s1());
    assert_eq!(a.last().unwrap().t, b.first().unwrap().t);
    assert_eq!(a.len() + b.len(), recorded.samples.len() + 1);
    // Seen from above the path crosses x = 0 instead of turning back (no V): x > 0 before
    // the reflection, x < 0 after it, and no jump where the pieces meet.
    let top = top_pieces(&split);
    assert!(top[0].iter().all(|p| p.0 >= -1e-12));
    assert!(top[1].iter().all(|p| p.0 <= 1e-12));
    assert!(top[1].last().unwrap().0 < -0.05);
    let (end, start) = (top[0].last().unwrap(), top[1].first().unwrap());
    assert!((end.0 - start.0).abs() < 1e-12 && (end.1 - start.1).abs() < 1e-12);
    // The command draws both pieces in their own colours.
    let dir = scratch("figures-trajectory");
    let out = peristome()
        .args([
            "trajectory",
            "--s",
            "0.05",
            "--theta",
            "0.5",
            "--sdot",
            "-2",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let image = png(&dir.join("trajectory-top.png"));
    for colour in [LINES[0], LINES[5]] {
        assert!(
            image.pixels().filter(|p| **p == rgb(colour)).count() > 50,
            "{colour:?} missing"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_rendered_top_view_is_the_surface_with_its_opening_and_true_proportions() {
    let loaded = Loaded::from_path(Some(Path::new("elliptic"))).unwrap();
    let (surface, _) = loaded.surface().unwrap();
    let mesh = Mesh::new(&surface, loaded.kernels(), 121, 41, 0.5);
    let lo = mesh.points.iter().map(|p| p[2]).fold(f64::MAX, f64::min);
    let hi = mesh.points.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
    let colours: Vec<_> = mesh
        .points
        .iter()
        .map(|p| field_colour((p[2] - lo) / (hi - lo)))
        .collect();
    let (w, h) = (400u32, 400u32);
    let buffer = rasterize(&mesh, &colours, false, &Camera::views()[0], (w, h));
    let image = RgbImage::from_raw(w, h, buffer).unwrap();
    let white = Rgb([255, 255, 255]);
    // The opening of the pitcher is at the centre; the rim is drawn around it.
    assert_eq!(*image.get_pixel(w / 2, h / 2), white);
    let drawn: Vec<(u32, u32)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| *image.get_pixel(x, y) != white)
        .collect();
    assert!(drawn.len() > 20_000, "{} pixels drawn", drawn.len());
    let x0 = drawn.iter().map(|p| p.0).min().unwrap();
    let x1 = drawn.iter().map(|p| p.0).max().unwrap();
    let y0 = drawn.iter().map(|p| p.1).min().unwrap();
    let y1 = drawn.iter().map(|p| p.1).max().unwrap();
    let (dx, dy) = surface_extents("elliptic");
    let ratio = (x1 - x0 + 1) as f64 / (y1 - y0 + 1) as f64;
    assert!(
        (ratio / (dx / dy) - 1.0).abs() < 0.02,
        "{ratio} against {}",
        dx / dy
    );
    // Symmetric across x = 0: the mirror half is drawn (left and right columns alike).
    let left = drawn.iter().filter(|p| p.0 < w / 2).count() as f64;
    let right = drawn.iter().filter(|p| p.0 >= w / 2).count() as f64;
    assert!((left / right - 1.0).abs() < 0.03, "{left} against {right}");
    // Shaded: many distinct colours.
    let mut distinct: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert!(distinct.len() > 1000, "{} colours", distinct.len());
}

#[test]
fn surface_writes_its_picture_and_refuses_outcome_colours_without_capture() {
    let dir = scratch("figures-surface");
    let out = peristome()
        .args(["surface", "--grid", "61", "21", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    let image = png(&dir.join("surface.png"));
    assert_eq!(image.dimensions(), (1200, 900));
    let mut distinct: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert!(distinct.len() > 1000, "{} colours", distinct.len());
    let out = peristome()
        .args(["surface", "--colour-by", "outcome", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let message = String::from_utf8_lossy(&out.stderr);
    assert!(message.contains("--capture"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_friction_maps_colour_bar_says_where_it_clips() {
    let dir = scratch("figures-stability");
    let out = peristome()
        .args(["stability", "--mu", "0.5", "--grid", "41", "15", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success(&out);
    // F/N exceeds 2 mu = 1 near the inside edge, where the rim is steep: the bar ends in an
    // arrow in the colour of its top, and says what the arrow means.
    let svg = std::fs::read_to_string(dir.join("stability-top.svg")).unwrap();
    assert!(svg.contains("arrow: ≥ 2 mu = 1"), "no clipping note");
    let top = field_colour(1.0);
    let hex = format!("#{:02X}{:02X}{:02X}", top.0, top.1, top.2);
    // The arrow is the last polygon drawn: a triangle in the top colour.
    let arrow = svg.rsplit("<polygon").next().unwrap();
    let arrow = &arrow[..arrow.find("/>").unwrap()];
    assert!(arrow.contains(&format!("fill=\"{hex}\"")), "{arrow}");
    let points = arrow.split("points=\"").nth(1).unwrap();
    let points = &points[..points.find('"').unwrap()];
    assert_eq!(points.split_whitespace().count(), 3, "{arrow}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn neighbouring_seeds_with_one_outcome_share_a_cell_up_to_the_run_limit() {
    use peristome::plot::rim::seed_cells;
    let loaded = Loaded::from_path(None).unwrap();
    let (surface, _) = loaded.surface().unwrap();
    let seeds: Vec<(f64, f64)> =
        peristome_runtime::seed_surface(&surface, loaded.kernels(), 0.1, 100_000)
            .unwrap()
            .iter()
            .map(|s| (s.s, s.theta))
            .collect();
    // The cross-sections' lengths, counted here from the seeds' s.
    let mut lengths: Vec<usize> = Vec::new();
    for (k, seed) in seeds.iter().enumerate() {
        if k > 0 && seeds[k - 1].0 == seed.0 {
            *lengths.last_mut().unwrap() += 1;
        } else {
            lengths.push(1);
        }
    }
    let one = vec![0; seeds.len()];
    let whole = seed_cells(&surface, &seeds, &one, usize::MAX).unwrap();
    assert_eq!(whole.len(), lengths.len());
    let short = seed_cells(&surface, &seeds, &one, 3).unwrap();
    assert_eq!(
        short.len(),
        lengths.iter().map(|n| n.div_ceil(3)).sum::<usize>()
    );
    // Alternating outcomes: one cell a seed, each starting at its own seed.
    let alternating: Vec<usize> = (0..seeds.len()).map(|k| k % 2).collect();
    let cells = seed_cells(&surface, &seeds, &alternating, usize::MAX).unwrap();
    assert_eq!(cells.len(), seeds.len());
    assert!(cells.iter().enumerate().all(|(k, c)| c.1 == k));
}
