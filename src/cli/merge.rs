//! `peristome merge`: joins the folders of `capture --shard K/N` runs into exactly the folder
//! one unsharded run writes: rows back in seed order, counts, percentages and A_in recomputed,
//! after checking the shards belong to one run and cover it once.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context};
use peristome_runtime::{Counts, Outcome, Seed};

use super::capture::{draw_maps, print_summary, write_files, Summary, CSV_HEADER};
use super::input::{load, out_dir};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The shards' output folders (each with capture.csv and capture.json).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Where to write the merged capture.csv, capture.json and maps.
    #[arg(long)]
    pub out: PathBuf,
    /// Print the merged summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// One shard as read back.
struct Shard {
    dir: PathBuf,
    summary: Summary,
    /// (index, row text, seed, outcome)
    rows: Vec<(usize, String, Seed, Outcome)>,
}

fn read_shard(dir: &Path) -> anyhow::Result<Shard> {
    let json_path = dir.join("capture.json");
    let summary: Summary = serde_json::from_str(
        &std::fs::read_to_string(&json_path)
            .with_context(|| format!("cannot read {}", json_path.display()))?,
    )
    .with_context(|| format!("{} is not a capture summary", json_path.display()))?;
    let csv_path = dir.join("capture.csv");
    let text = std::fs::read_to_string(&csv_path)
        .with_context(|| format!("cannot read {}", csv_path.display()))?;
    let mut lines = text.lines();
    ensure!(
        lines.next() == Some(CSV_HEADER),
        "{}: line 1 is not the capture header `{CSV_HEADER}`",
        csv_path.display()
    );
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let bad = |what: &str| anyhow::anyhow!("{}:{}: {what}", csv_path.display(), i + 2);
        let fields: Vec<&str> = line.split(',').collect();
        ensure!(fields.len() == 12, bad("expected 12 fields"));
        let index: usize = fields[0]
            .parse()
            .map_err(|_| bad("the index is not a whole number"))?;
        let number = |k: usize| fields[k].parse::<f64>().map_err(|_| bad("not a number"));
        let seed = Seed {
            s: number(1)?,
            theta: number(2)?,
        };
        let outcome = Outcome::ALL
            .into_iter()
            .find(|o| o.name() == fields[3])
            .ok_or_else(|| bad("unknown outcome"))?;
        rows.push((index, line.to_string(), seed, outcome));
    }
    ensure!(
        rows.len() == summary.seeds,
        "{}: {} rows but the summary counts {} seeds",
        csv_path.display(),
        rows.len(),
        summary.seeds
    );
    Ok(Shard {
        dir: dir.to_path_buf(),
        summary,
        rows,
    })
}

/// The parts of a summary every shard of one run shares.
fn run_identity(s: &Summary) -> impl PartialEq + std::fmt::Debug {
    (
        s.config.clone(),
        s.name.clone(),
        s.model_hash.clone(),
        s.version.clone(),
        s.seeds_total,
        s.delta.map(f64::to_bits),
        s.area.to_bits(),
        s.area_error.to_bits(),
        s.rtol.to_bits(),
        s.atol.to_bits(),
        s.t_max.to_bits(),
    )
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let shards: Vec<Shard> = args
        .shards
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<_, _>>()?;
    let first = &shards[0].summary;
    let mut numbers = BTreeMap::new();
    let mut total_of = None;
    for shard in &shards {
        ensure!(
            run_identity(&shard.summary) == run_identity(first),
            "{} is from another run than {} (config, model, settings or seeds differ)",
            shard.dir.display(),
            shards[0].dir.display()
        );
        let Some(label) = &shard.summary.shard else {
            bail!("{} holds a whole run, not a shard", shard.dir.display());
        };
        let (k, n) = label
            .split_once('/')
            .and_then(|(k, n)| Some((k.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
            .with_context(|| format!("{}: shard `{label}` is not K/N", shard.dir.display()))?;
        ensure!(
            total_of.is_none_or(|t| t == n),
            "{} is shard {label}, but others are of {} shards",
            shard.dir.display(),
            total_of.unwrap_or(n)
        );
        total_of = Some(n);
        if let Some(other) = numbers.insert(k, &shard.dir) {
            bail!(
                "shard {k}/{n} appears twice: {} and {}",
                other.display(),
                shard.dir.display()
            );
        }
    }
    let n = total_of.expect("at least one shard");
    let missing: Vec<String> = (1..=n)
        .filter(|k| !numbers.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    ensure!(missing.is_empty(), "missing shards: {}", missing.join(", "));
    let mut rows: Vec<&(usize, String, Seed, Outcome)> =
        shards.iter().flat_map(|s| s.rows.iter()).collect();
    rows.sort_by_key(|r| r.0);
    for (expected, row) in rows.iter().enumerate() {
        ensure!(
            row.0 == expected,
            "seed {expected} is missing or repeated in the shards"
        );
    }
    ensure!(
        rows.len() == first.seeds_total,
        "the shards hold {} of {} seeds",
        rows.len(),
        first.seeds_total
    );
    let mut counts = Counts::default();
    for row in &rows {
        match row.3 {
            Outcome::In => counts.fell_in += 1,
            Outcome::Out => counts.fell_out += 1,
            Outcome::Retained => counts.retained += 1,
            Outcome::Failed => counts.failed += 1,
        }
    }
    let mut merged = first.clone();
    merged.shard = None;
    merged.seeds = rows.len();
    merged.rhs_evaluations = shards.iter().map(|s| s.summary.rhs_evaluations).sum();
    merged.set_counts(&counts);
    let dir = out_dir(&args.out)?;
    let text: Vec<String> = rows.iter().map(|r| r.1.clone()).collect();
    // One set: the CSV, the summary and the maps replace the earlier ones together.
    let set = peristome::output::OneSet::begin();
    write_files(&dir, &text, &merged)?;
    // The maps need the surface: from the config the shards name, if it is the same model.
    match load(Some(Path::new(&merged.config))) {
        Ok(loaded) if loaded.model_hash() == merged.model_hash => {
            let (surface, _) = loaded.surface()?;
            let outcomes: Vec<(Seed, Outcome)> = rows.iter().map(|r| (r.2, r.3)).collect();
            draw_maps(&dir, &surface, &outcomes, &merged)?;
        }
        _ => eprintln!(
            "note: {} is not here (or has changed), so the maps were not drawn",
            merged.config
        ),
    }
    set.commit(super::input::interrupted)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&merged)?);
    } else {
        print_summary(&merged);
    }
    Ok(())
}
