//! `peristome merge`: joins the folders of `capture --shard K/N` runs into exactly the folder
//! one unsharded run writes (see [`peristome::study::merge`]).

use std::path::{Path, PathBuf};

use peristome::study::capture::{draw_maps, write_files};
use peristome::study::merge::{merge, read_shard, Shard};

use super::capture::print_summary;
use super::input::{load, out_dir, print_written};
use super::options::Format;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The shards' output folders (each with capture.csv and capture.json).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Where to write the merged capture.csv, capture.json and maps.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub format: Format,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let shards: Vec<Shard> = args
        .shards
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<_, _>>()?;
    let (merged, rows) = merge(&shards)?;
    let dir = out_dir(&args.out)?;
    // One set: the CSV, the summary and the maps replace the earlier ones together.
    let set = peristome::output::OneSet::begin();
    let mut written = write_files(&dir, &merged, &rows)?.to_vec();
    // The maps need the surface: from the config the shards name, if it is the same model.
    match load(Some(Path::new(&merged.config))) {
        Ok(loaded)
            if loaded.model_hash() == merged.model_hash
                && loaded.config_hash() == merged.config_hash =>
        {
            let (surface, _) = loaded.surface()?;
            written.extend(draw_maps(&dir, &surface, loaded.kernels(), &rows, &merged)?);
        }
        _ => eprintln!(
            "note: {} is not here (or has changed), so the maps were not drawn",
            merged.config
        ),
    }
    set.commit(super::input::interrupted)?;
    if args.format.json {
        println!("{}", serde_json::to_string_pretty(&merged)?);
    } else {
        print_summary(&merged);
        print_written(&written, 5);
    }
    Ok(())
}
