#!/usr/bin/env bash
# Runs `peristome capture` as a Slurm job array of N shards, then merges them into one result.
#
#   scripts/slurm-capture.sh CONFIG.toml OUT_DIR [N_SHARDS] [extra capture flags...]
#
# Submits an array job (one shard per task) and a merge job that starts when every shard has
# succeeded. Build first (`cargo build --release`); the binary is taken from target/release.
# Each task writes OUT_DIR/shard-K; the merge writes OUT_DIR/merged, byte for byte what one
# unsharded `peristome capture CONFIG.toml --out OUT_DIR/merged` would write.
set -euo pipefail

config=${1:?usage: $0 CONFIG.toml OUT_DIR [N_SHARDS] [capture flags...]}
out=${2:?usage: $0 CONFIG.toml OUT_DIR [N_SHARDS] [capture flags...]}
shards=${3:-16}
shift $(( $# < 3 ? $# : 3 ))
bin="$(cd "$(dirname "$0")/.." && pwd)/target/release/peristome"
[ -x "$bin" ] || { echo "build first: cargo build --release" >&2; exit 1; }
mkdir -p "$out"

array=$(sbatch --parsable --job-name=peristome-capture --array="1-$shards" \
    --cpus-per-task="${CPUS_PER_TASK:-4}" --time="${TIME_LIMIT:-01:00:00}" \
    --output="$out/shard-%a.log" \
    --wrap="RAYON_NUM_THREADS=\${SLURM_CPUS_PER_TASK} '$bin' --quiet capture '$config' $* \
        --shard \${SLURM_ARRAY_TASK_ID}/$shards --out '$out/shard-\${SLURM_ARRAY_TASK_ID}'")

dirs=$(for k in $(seq 1 "$shards"); do printf "'%s/shard-%s' " "$out" "$k"; done)
sbatch --job-name=peristome-merge --dependency="afterok:$array" --output="$out/merge.log" \
    --wrap="'$bin' merge $dirs --out '$out/merged'"
echo "submitted array job $array ($shards shards) and its merge; results in $out/merged"
