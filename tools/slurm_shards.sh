#!/usr/bin/env bash
# tools/slurm_shards.sh — the documented Slurm job arrays of `helirig compare --shard` and
# `helirig robust --shard`, run for real on a single-node Slurm cluster, each merged output
# byte-compared with the unsharded run's.
#
#   tools/slurm_shards.sh [HELIRIG]        (or HELIRIG_BIN=…; run as root, on Debian)
#
# Needs Debian's slurm-wlm and munge (it installs nothing). If a Slurm controller answers
# (`scontrol ping`) its default partition is used; otherwise a private cluster is started and
# stopped again: munged on its own socket and key, slurmctld and slurmd (in the foreground, as
# children of this script, no systemd) from a slurm.conf written into a temporary directory,
# no cgroups. Without slurm-wlm it fails, unless HELIRIG_SLURM_OPTIONAL=1 (then it says so
# and exits 0). Knobs: HELIRIG_SLURM_SHARDS (2), HELIRIG_SLURM_SEEDS (2),
# HELIRIG_SLURM_SAMPLES (8), HELIRIG_SLURM_DURATION (seconds flown, 5), HELIRIG_SLURM_PORT
# (slurmctld's port of a private cluster, 16817; slurmd the next).
set -euo pipefail

say() { echo "slurm_shards: $*"; }
fail() {
    echo "slurm_shards: FAIL: $*" >&2
    exit 1
}

bin="${1:-${HELIRIG_BIN:-}}"
[ -n "$bin" ] || fail "no helirig binary: give its path as the argument or in HELIRIG_BIN"
[ -x "$bin" ] || fail "$bin is not an executable helirig binary"
bin="$(realpath "$bin")"

missing=()
for tool in slurmctld slurmd sbatch scontrol sinfo munged mungekey; do
    command -v "$tool" >/dev/null 2>&1 || missing+=("$tool")
done
if [ "${#missing[@]}" -gt 0 ]; then
    if [ "${HELIRIG_SLURM_OPTIONAL:-0}" = 1 ]; then
        say "SKIP: slurm-wlm/munge not installed (no ${missing[*]}); HELIRIG_SLURM_OPTIONAL=1"
        exit 0
    fi
    fail "slurm-wlm and munge are not installed (no ${missing[*]}): apt-get install slurm-wlm munge, or HELIRIG_SLURM_OPTIONAL=1 to skip"
fi

shards="${HELIRIG_SLURM_SHARDS:-2}"
seeds="${HELIRIG_SLURM_SEEDS:-2}"
samples="${HELIRIG_SLURM_SAMPLES:-8}"
duration="${HELIRIG_SLURM_DURATION:-5}"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/helirig-slurm.XXXXXX")"
chmod 755 "$tmp"
pids=()
cleanup() {
    local rc=$?
    # The daemons this script started, by their ids, slurmd first.
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill "${pids[i]}" 2>/dev/null || true
    done
    for pid in "${pids[@]}"; do
        wait "$pid" 2>/dev/null || true
    done
    rm -rf "$tmp"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Waits up to $1 s for the command after it to succeed.
wait_for() {
    local secs="$1"
    shift
    for ((t = 0; t < secs * 4; t++)); do
        if "$@" >/dev/null 2>&1; then return 0; fi
        sleep 0.25
    done
    return 1
}

ctld_up() { scontrol ping 2>/dev/null | grep -q 'is UP'; }

show_logs() {
    for log in "$tmp"/*.log; do
        [ -f "$log" ] && { echo "--- $log (last lines)"; tail -n 20 "$log"; }
    done >&2
}

start_cluster() {
    local host cpus conf
    host="$(hostname -s)"
    cpus="$(nproc)"
    mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
    chmod 711 "$tmp/munge"
    mungekey --create --keyfile="$tmp/munge/munge.key" >/dev/null
    munged --foreground --force --socket="$tmp/munge/munge.socket" \
        --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
        --seed-file="$tmp/munge/munged.seed" >"$tmp/munged.log" 2>&1 &
    pids+=("$!")
    wait_for 10 test -S "$tmp/munge/munge.socket" || { show_logs; fail "munged did not start"; }

    conf="$tmp/slurm.conf"
    cat >"$conf" <<EOF
ClusterName=helirig
SlurmctldHost=$host
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
SlurmctldPort=${HELIRIG_SLURM_PORT:-16817}
SlurmdPort=$((${HELIRIG_SLURM_PORT:-16817} + 1))
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$conf"
    slurmctld -D -c -f "$conf" >"$tmp/slurmctld.out" 2>&1 &
    pids+=("$!")
    wait_for 30 ctld_up || { show_logs; fail "slurmctld did not answer scontrol ping"; }
    slurmd -D -f "$conf" -N "$host" >"$tmp/slurmd.out" 2>&1 &
    pids+=("$!")
    say "started a single-node cluster: node $host, $cpus CPUs, partition debug"
}

node_idle() { sinfo -h -o '%T' | grep -Eq '^(idle|mixed)'; }

if ctld_up; then
    say "using the running Slurm cluster ($(scontrol ping | head -n 1))"
else
    start_cluster
fi
wait_for 60 node_idle || {
    sinfo >&2 || true
    show_logs
    fail "no Slurm node became idle within 60 s"
}

last=$((shards - 1))
# Runs one job array (the sbatch script in $2, its working directory $1) and waits for it.
run_array() {
    local dir="$1" script="$2" out rc=0
    out="$(sbatch --parsable --wait --array="0-$last" --chdir="$dir" \
        --output="$dir/task-%a.out" "$script" 2>&1)" || rc=$?
    if [ "$rc" -ne 0 ]; then
        for f in "$dir"/task-*.out; do
            [ -f "$f" ] && { echo "--- $(basename "$f")"; cat "$f"; }
        done >&2
        fail "job array of $(basename "$script") (job ${out%%;*}): sbatch --wait exited $rc, a task failed"
    fi
    say "job array ${out%%;*}: $shards tasks done ($(basename "$script"))"
}

# One verb's sharded run: the job array of `helirig $1 FLAGS… --shard I/N --results …` (as its
# doc's sbatch script), `helirig $1 merge`, and the unsharded run, whose --json reports must be
# the same bytes. $2 names what is split; the flags follow.
sharded() {
    local verb="$1" what="$2" dir="$tmp/$1" started=$SECONDS
    shift 2
    mkdir -p "$dir"
    cat >"$dir/$verb.sbatch" <<SBATCH
#!/bin/sh
#SBATCH --cpus-per-task=1
exec "$bin" $verb $* --jobs 1 \\
    --shard "\$SLURM_ARRAY_TASK_ID/$shards" --results "shard-\$SLURM_ARRAY_TASK_ID.json"
SBATCH
    run_array "$dir" "$dir/$verb.sbatch"
    (cd "$dir" && "$bin" "$verb" merge shard-*.json --json >merged.json 2>merge.err) ||
        { cat "$dir/merge.err" >&2; fail "helirig $verb merge failed"; }
    (cd "$dir" && "$bin" "$verb" "$@" --json >whole.json 2>whole.err) ||
        { cat "$dir/whole.err" >&2; fail "the unsharded helirig $verb failed"; }
    cmp -s "$dir/merged.json" "$dir/whole.json" ||
        fail "$verb: the merged report differs from the unsharded one ($(cmp "$dir/merged.json" "$dir/whole.json" 2>&1 || true))"
    say "$verb: $shards shards of $what merged byte for byte into the unsharded report ($(wc -c <"$dir/whole.json") bytes, $((SECONDS - started)) s)"
}

# As docs/compare.md and docs/robustness.md document them, smaller.
sharded compare "$seeds seeds" --engine inproc --seeds "$seeds" --duration "$duration"
sharded robust "$samples samples" --samples "$samples" --duration "$duration"
say "OK"
