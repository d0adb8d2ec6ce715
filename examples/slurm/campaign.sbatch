#!/bin/bash
# One shard of an `ascent montecarlo` campaign per array task (docs/campaigns.md).
# Submit with submit.sh, or by hand:
#   sbatch --array=0-15 --export=ALL,ASCENT=/path/to/ascent,MISSION=m.toml,RUNS=1000,OUT=/scratch/mc campaign.sbatch
# `--shard auto` reads the shard from SLURM_ARRAY_TASK_ID/_MIN/_MAX/_COUNT. A requeued task
# resumes its shard (--resume skips the runs already recorded).
#SBATCH --job-name=ascent-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=ascent-mc-%A_%a.out
set -uo pipefail
ASCENT=${ASCENT:-ascent}
: "${MISSION:?set MISSION to the mission file}" "${RUNS:?set RUNS}" "${OUT:?set OUT to the campaign directory}"
SEED=${SEED:-1}
MAX_SECONDS=${MAX_SECONDS:-300}
"$ASCENT" montecarlo "$MISSION" --runs "$RUNS" --seed "$SEED" --shard auto \
    -j "${SLURM_CPUS_PER_TASK:-1}" --max-seconds "$MAX_SECONDS" --resume --quiet \
    -o "$OUT/shard-$SLURM_ARRAY_TASK_ID"
rc=$?
# 3: the shard is complete but a run did not reach the orbit. That is a result, not a
# failed task, so the dependent merge (afterok) still runs.
if [ "$rc" -eq 3 ]; then exit 0; fi
exit "$rc"
