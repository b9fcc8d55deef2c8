//! Joining the folders of sharded capture runs into exactly what one unsharded run writes:
//! rows back in seed order, counts, percentages and A_in recomputed, after checking that the
//! shards belong to one run and cover it once.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context};
use peristome_runtime::{Counts, Outcome};

use super::capture::{read_files, SeedRow, Summary};
use super::provenance::{first_difference, shown};

/// One shard's folder as read back.
#[derive(Clone, Debug)]
pub struct Shard {
    pub dir: PathBuf,
    pub summary: Summary,
    pub rows: Vec<SeedRow>,
}

/// Reads the capture files of the shard in `dir`.
pub fn read_shard(dir: &Path) -> anyhow::Result<Shard> {
    let (summary, rows) = read_files(dir)?;
    Ok(Shard {
        dir: dir.to_path_buf(),
        summary,
        rows,
    })
}

/// The parts of a summary every shard of one run shares, by key: its provenance, and what
/// the whole run's seeds and area are.
fn run_identity(s: &Summary) -> Vec<(&'static str, String)> {
    let mut fields = vec![("config", s.config.clone()), ("name", s.name.clone())];
    fields.extend(s.provenance().fields());
    fields.extend([
        ("seeds_total", s.seeds_total.to_string()),
        ("valleys", shown(&s.valleys)),
        ("area", format!("{:?}", s.area)),
        ("area_error", format!("{:?}", s.area_error)),
        ("ribbed", s.ribbed.to_string()),
    ]);
    fields
}

/// The summary and rows of the whole run that `shards` are the parts of.
pub fn merge(shards: &[Shard]) -> anyhow::Result<(Summary, Vec<SeedRow>)> {
    let first = &shards.first().context("no shard to merge")?.summary;
    let mut numbers = BTreeMap::new();
    let mut total_of = None;
    for shard in shards {
        if let Some(d) = first_difference(&run_identity(&shard.summary), &run_identity(first)) {
            bail!(
                "{} is from another run than {}: `{}` is {} in {} but {} in {} (shards of one \
                 run share the config, model, seeds, build and tolerances)",
                shard.dir.display(),
                shards[0].dir.display(),
                d.field,
                d.this,
                shard.dir.display(),
                d.other,
                shards[0].dir.display()
            );
        }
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
    let mut rows: Vec<SeedRow> = shards.iter().flat_map(|s| s.rows.iter().cloned()).collect();
    rows.sort_by_key(|r| r.index);
    for (expected, row) in rows.iter().enumerate() {
        ensure!(
            row.index == expected,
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
        match row.outcome {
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
    Ok((merged, rows))
}
