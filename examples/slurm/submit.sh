#!/bin/bash
# Submit a campaign as a Slurm job array of SHARDS tasks plus a merge job that runs after
# all of them succeed. Prints the two job ids.
#   ASCENT=/path/to/ascent ./submit.sh MISSION RUNS SHARDS OUT [SEED]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mission=$(realpath "$1"); runs=$2; shards=$3; out=$(realpath -m "$4"); seed=${5:-1}
mkdir -p "$out"
export MISSION="$mission" RUNS="$runs" OUT="$out" SEED="$seed" ASCENT="${ASCENT:-$(command -v ascent)}"
array=$(sbatch --parsable --chdir="$out" --array=0-$((shards - 1)) --export=ALL "$here/campaign.sbatch")
merge=$(sbatch --parsable --chdir="$out" --dependency=afterok:"$array" --export=ALL "$here/merge.sbatch")
echo "$array $merge"
