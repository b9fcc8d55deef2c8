#!/usr/bin/env bash
# Runs `peristome capture` as a Slurm job array of N shards, then merges them into one result.
#
#   scripts/slurm-capture.sh CONFIG OUT_DIR [N_SHARDS] [extra capture flags...]
#
# CONFIG is a config file or a preset name, as for `peristome capture`. Submits an array job
# (one shard per task, `capture --shard K/N --out OUT_DIR/shard-K`) and a merge job that starts
# when every shard has succeeded and is cancelled if one fails (`--kill-on-invalid-dep=yes`).
# The merge writes OUT_DIR/merged, byte for byte what one unsharded
# `peristome capture CONFIG --out OUT_DIR/merged` (run from the same folder) would write.
# Logs: OUT_DIR/shard-K.log and OUT_DIR/merge.log; the job scripts: OUT_DIR/slurm/.
#
# Assumes a filesystem shared by the submitting host and the compute nodes: the jobs run in
# the current folder (relative paths mean the same there), read CONFIG, run the binary and
# write OUT_DIR at the same paths.
#
# Before submitting, it checks the binary, the arguments and the config by running
# `peristome capture CONFIG [flags] --shard N/N --check` here (it seeds the surface, integrates
# nothing).
#
# Environment:
#   PERISTOME_BIN   the binary (default: target/release/peristome of this repository; build it
#                   with `cargo build --release`)
#   CPUS_PER_TASK   CPUs (threads) per shard (default: 4, or fewer to fit the partition's
#                   smallest node)
#   TIME_LIMIT      per job (default 01:00:00); at the limit Slurm sends SIGTERM, and the
#                   shard stops cleanly with exit status 130
#   PARTITION       the partition (default: the cluster's default)
set -euo pipefail

usage="usage: $0 CONFIG OUT_DIR [N_SHARDS] [capture flags...]"
die() { echo "slurm-capture: $*" >&2; exit 1; }
[ $# -ge 2 ] || die "$usage"
config=$1
out=$2
shards=${3:-16}
shift $(( $# < 3 ? $# : 3 ))

[[ $shards =~ ^[1-9][0-9]*$ ]] || die "N_SHARDS must be a whole number >= 1, got '$shards'"
for flag in "$@"; do
    case $flag in
        --out|--out=*|--shard|--shard=*|--json|--check)
            die "$flag is set by this script; give only the flags of the run itself" ;;
    esac
done
case $out in
    *%*|*\\*) die "OUT_DIR must not contain % or \\ (Slurm reads them in log file names): '$out'" ;;
esac

repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${PERISTOME_BIN:-$repo/target/release/peristome}
[ -x "$bin" ] || die "no binary at $bin: build it first (cargo build --release) or set PERISTOME_BIN"
case $bin in /*) ;; *) bin=$PWD/$bin ;; esac

# The config, the flags and the shard count, checked before anything is submitted.
"$bin" --quiet capture "$config" "$@" --shard "$shards/$shards" --check >/dev/null \
    || die "the run would fail (see above); nothing submitted"
command -v sbatch >/dev/null || die "sbatch is not on PATH (a single-node cluster: bash scripts/slurm-up.sh)"
sinfo -h >/dev/null 2>&1 \
    || die "no Slurm controller answers (sinfo failed; a single-node cluster: bash scripts/slurm-up.sh)"

mkdir -p "$out/slurm" || die "cannot create $out"
out=$(cd "$out" && pwd)
probe="$out/slurm/.writable-$$"
: >"$probe" 2>/dev/null || die "cannot write into $out"
rm -f "$probe"

# CPUs per shard: what the user set, else 4 or the smallest node's CPUs if fewer.
partition=()
[ -z "${PARTITION:-}" ] || partition=(--partition="$PARTITION")
if [ -n "${CPUS_PER_TASK:-}" ]; then
    cpus=$CPUS_PER_TASK
    [[ $cpus =~ ^[1-9][0-9]*$ ]] || die "CPUS_PER_TASK must be a whole number >= 1, got '$cpus'"
else
    if [ -n "${PARTITION:-}" ]; then
        node_cpus=$(sinfo -h -p "$PARTITION" -o %c)
    else
        # The default partition is marked with `*`.
        node_cpus=$(sinfo -h -o '%P %c' | awk '$1 ~ /\*$/ { print $2 }')
        [ -n "$node_cpus" ] || node_cpus=$(sinfo -h -o %c)
    fi
    smallest=$(tr -c '0-9\n' '\n' <<<"$node_cpus" | grep -E '^[0-9]+$' | sort -n | head -n1 || true)
    [ -n "$smallest" ] || die "sinfo shows no nodes${PARTITION:+ in partition $PARTITION}"
    cpus=$(( smallest < 4 ? smallest : 4 ))
fi

# The job scripts, every word quoted for the shell with printf %q.
quoted() { printf ' %q' "$@"; }
shard_job=$out/slurm/shard.sbatch
merge_job=$out/slurm/merge.sbatch
{
    echo '#!/usr/bin/env bash'
    echo "# Written by scripts/slurm-capture.sh: shard \$SLURM_ARRAY_TASK_ID of $shards."
    echo 'set -euo pipefail'
    echo 'export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}'
    echo "exec$(quoted "$bin" --quiet capture "$config" "$@")" \
        "--shard \"\$SLURM_ARRAY_TASK_ID/$shards\"" \
        "--out$(quoted "$out")/shard-\"\$SLURM_ARRAY_TASK_ID\""
} >"$shard_job"
dirs=()
for k in $(seq 1 "$shards"); do dirs+=("$out/shard-$k"); done
{
    echo '#!/usr/bin/env bash'
    echo "# Written by scripts/slurm-capture.sh: merges the $shards shards."
    echo 'set -euo pipefail'
    echo "exec$(quoted "$bin" --quiet merge "${dirs[@]}" --out "$out/merged")"
} >"$merge_job"
chmod +x "$shard_job" "$merge_job"

array=$(sbatch --parsable "${partition[@]}" --job-name=peristome-capture --array="1-$shards" \
    --cpus-per-task="$cpus" --time="${TIME_LIMIT:-01:00:00}" --chdir="$PWD" \
    --output="$out/shard-%a.log" "$shard_job")
array=${array%%;*}
merge=$(sbatch --parsable "${partition[@]}" --job-name=peristome-merge --cpus-per-task=1 \
    --time="${TIME_LIMIT:-01:00:00}" --chdir="$PWD" \
    --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --output="$out/merge.log" "$merge_job")
merge=${merge%%;*}
echo "submitted array job $array ($shards shards, $cpus CPUs each) and merge job $merge;" \
    "results in $out/merged"
