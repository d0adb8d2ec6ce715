#!/bin/bash
# Bring up a one-node Slurm on localhost (munged, slurmctld, slurmd, all under a temp
# directory, on ports of their own), submit a 4-task array of a small campaign plus its
# merge job (examples/slurm/submit.sh), wait for them (bounded), and stop the daemons it
# started. Run by tests/cli_slurm.rs (ASCENT_SLURM_TEST=1, set by .ci/run).
#   tests/slurm/run.sh ASCENT_BINARY OUT_DIR RUNS SEED
# Exits 0 when the merge job wrote OUT_DIR/merged/rows.jsonl; the caller compares rows.
set -euo pipefail
ascent=$(realpath "$1"); out=$(realpath -m "$2"); runs=${3:-8}; seed=${4:-1}
root=$(cd "$(dirname "$0")/../.." && pwd)
timeout_s=${ASCENT_SLURM_TIMEOUT:-600}

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    echo "installing slurm-wlm and munge" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq slurm-wlm munge >/dev/null
fi

t=$(mktemp -d /tmp/ascent-slurm.XXXXXX)
chmod 700 "$t"
pids=()
cleanup() {
    # Only the daemons this script started, by their process ids.
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
    if [ "${ASCENT_SLURM_KEEP:-0}" != 1 ]; then rm -rf "$t"; fi
}
trap cleanup EXIT
fail() {
    echo "slurm test: $*" >&2
    for f in "$t"/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }; done
    exit 1
}

# munge: a fresh key and a socket of our own.
mkdir -p "$t/munge"
chmod 700 "$t/munge"
dd if=/dev/urandom of="$t/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$t/munge/munge.key"
sock="$t/munge/munge.socket"
munged --foreground --force --key-file="$t/munge/munge.key" --socket="$sock" \
    --pid-file="$t/munge/munged.pid" --log-file="$t/munged.log" --seed-file="$t/munge/seed" \
    >>"$t/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || fail "munged did not start"

host=$(hostname -s)
mkdir -p "$t/state" "$t/spool"
cat > "$t/slurm.conf" <<CONF
ClusterName=ascent-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16917
SlurmdPort=16918
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$t/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >>"$t/slurmctld.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
scontrol ping 2>/dev/null | grep -q UP || fail "slurmctld did not come up"
slurmd -D -N localhost -f "$SLURM_CONF" >>"$t/slurmd.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
    case "$state" in idle*|mixed*|allocated*) break ;; esac
    sleep 0.2
done
case "$state" in idle*|mixed*|allocated*) ;; *) fail "node localhost not idle (state '$state')" ;; esac

rm -rf "$out"
mkdir -p "$out"
read -r array merge < <(ASCENT="$ascent" "$root/examples/slurm/submit.sh" \
    "$root/examples/slurm/ch6-m1-dispersed.toml" "$runs" 4 "$out" "$seed")
echo "submitted array job $array and merge job $merge" >&2
deadline=$((SECONDS + timeout_s))
while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
    if [ $SECONDS -ge $deadline ]; then
        scancel "$array" "$merge" 2>/dev/null || true
        squeue >&2 || true
        fail "jobs still queued or running after $timeout_s s"
    fi
    sleep 1
done
[ -s "$out/merged/rows.jsonl" ] || {
    for f in "$out"/*.out; do [ -f "$f" ] && { echo "--- $f" >&2; cat "$f" >&2; }; done
    fail "the merge job wrote no merged rows"
}
echo "merged $(wc -l <"$out/merged/rows.jsonl") rows in $out/merged" >&2
