//! `peristome stability`: the dry-friction map (SI 2B). A point is stable at rest where
//! F/N = sqrt(1 - (e_z.n)^2) / |e_z.n| < mu; the stable fraction is area-weighted.

use peristome::format::{fixed, shortest};
use std::path::PathBuf;

use peristome::study::stability::{draw_maps, stability, StabilityReport};
use serde::Serialize;

use super::input::{out_dir, print_written, write_atomically};
use super::options::{ConfigArg, Format, MapArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    #[command(flatten)]
    pub map: MapArgs,
    /// Write stability.csv and the maps (PNG and SVG) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub format: Format,
}

/// The map's numbers and the files written.
#[derive(Debug, Serialize)]
struct Report {
    #[serde(flatten)]
    map: StabilityReport,
    files: Vec<String>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    let map = stability(&loaded, args.map.mu, args.map.grid[0], args.map.grid[1])?;
    let (grid, mu) = (&map.grid, map.report.mu);
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let dir = out_dir(dir)?;
        let mut table = csv::Writer::from_writer(Vec::new());
        table.write_record(["s", "theta", "x", "y", "z", "friction_ratio", "stable"])?;
        for g in grid {
            let (s, theta, [x, y, z], f) = (g.s, g.theta, g.point, g.friction_ratio);
            table.serialize((s, theta, x, y, z, f, u8::from(f < mu)))?;
        }
        let path = dir.join("stability.csv");
        write_atomically(&path, &table.into_inner()?)?;
        files.push(path.display().to_string());
        files.extend(
            draw_maps(&dir, &loaded, &map)?
                .iter()
                .map(|p| p.display().to_string()),
        );
    }
    let report = Report {
        map: map.report,
        files,
    };
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let r = &report.map;
        println!(
            "{} {}, config {}",
            loaded.label(),
            r.model_hash,
            r.config_hash
        );
        println!("  area A                 {}", fixed(r.area, 9));
        println!(
            "  stable at mu = {:<7} {} (+- {:.1e}), {:.2} % of A",
            shortest(r.mu),
            fixed(r.stable_area, 9),
            r.stable_area_error,
            100.0 * r.stable_fraction
        );
        println!(
            "  grid                   {} of {} points stable",
            r.grid_stable, r.grid_points
        );
        print_written(&report.files, 22);
    }
    Ok(())
}
