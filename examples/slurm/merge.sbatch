#!/bin/bash
# Merge the shards of a campaign once every array task has succeeded (submit.sh submits
# it with --dependency=afterok:<array job id>).
#SBATCH --job-name=ascent-mc-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=ascent-mc-merge-%j.out
set -uo pipefail
ASCENT=${ASCENT:-ascent}
: "${OUT:?set OUT to the campaign directory}"
"$ASCENT" merge "$OUT"/shard-* -o "$OUT/merged"
rc=$?
# 3: merged, and some run did not reach the orbit (a result); 1: runs missing.
if [ "$rc" -eq 3 ]; then exit 0; fi
exit "$rc"
