#!/usr/bin/env bash
# Real SLURM test of the workflow (issue 7).
#
# Installs Debian's slurmctld, slurmd and munge (apt-get, if missing), writes a one-node slurm.conf for this
# host, starts munged, slurmctld and slurmd as root daemons with their state under a temp dir, runs the
# small configuration (config/test.yaml, target results/rqa/experiment.nc) through Snakemake's SLURM
# executor with profiles/slurm, runs the same configuration locally in a second copy, and checks that the
# two experiment cubes hold identical numbers. The daemons are always stopped (by their PIDs) on exit.
#
# Needs: root, apt-get (Debian 12), the project's venv (default: <repo>/.venv, or $BEARINGRQA_VENV).
# Usage: tests/slurm/run_slurm_test.sh        (exit 0 = passed). Keep the temp dir: KEEP_SLURM_TMP=1.
# SLURM_CUBE_OUT=PATH: no local run; the SLURM run's cube is copied to PATH for the caller to compare
# (tests/test_slurm.py compares it with the tests' shared small run, tests/slurm/compare_cubes.py).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
VENV="${BEARINGRQA_VENV:-$REPO/.venv}"
PY="$VENV/bin/python"
SNAKEMAKE="$VENV/bin/snakemake"
TARGET="results/rqa/experiment.nc"
T0=$(date +%s)
log() { echo "[slurm-test +$(( $(date +%s) - T0 ))s] $*"; }

[[ $(id -u) -eq 0 ]] || { echo "run_slurm_test.sh: needs root (starts slurmctld/slurmd/munged)" >&2; exit 2; }
[[ -x "$SNAKEMAKE" ]] || { echo "run_slurm_test.sh: no snakemake in $VENV" >&2; exit 2; }
"$PY" -c "import snakemake_executor_plugin_slurm" \
    || { echo "run_slurm_test.sh: snakemake-executor-plugin-slurm not installed in $VENV" >&2; exit 2; }

# ---- 1. packages ---------------------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v rsync >/dev/null; then
    log "installing slurmctld slurmd slurm-client munge rsync (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge rsync >/dev/null
fi

# ---- 2. state dir, trap --------------------------------------------------------------------------------
WORK="$(mktemp -d /tmp/bearingrqa-slurm.XXXXXX)"
STATE="$WORK/state"
mkdir -p "$STATE"/{munge,ctld,spool,log}
PIDS=()
cleanup() {
    local rc=$?
    set +e
    if [[ -n "${SLURM_CONF:-}" ]] && command -v scancel >/dev/null; then timeout 10 scancel --user=root >/dev/null 2>&1; fi
    # stop in reverse start order: slurmd, slurmctld, munged
    for (( i=${#PIDS[@]}-1; i>=0; i-- )); do
        kill "${PIDS[i]}" 2>/dev/null
    done
    for pid in "${PIDS[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        kill -0 "$pid" 2>/dev/null && { echo "daemon $pid did not stop, killing" >&2; kill -9 "$pid" 2>/dev/null; }
    done
    [[ -n "${ETC_CONF_LINK:-}" ]] && rm -f "$ETC_CONF_LINK"
    local left=""
    for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && left="$left $pid"; done
    if [[ -n "$left" ]]; then echo "[slurm-test] daemons still running:$left" >&2; rc=1;
    else echo "[slurm-test] daemons stopped (pids ${PIDS[*]:-none})"; fi
    if (( rc != 0 )); then
        for f in "$STATE"/log/*.log; do [[ -f $f ]] && { echo "---- $f (tail)"; tail -n 20 "$f"; }; done
    fi
    if [[ "${KEEP_SLURM_TMP:-0}" == 1 || $rc -ne 0 ]]; then echo "[slurm-test] kept $WORK"; else rm -rf "$WORK"; fi
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- 3. munge ------------------------------------------------------------------------------------------
dd if=/dev/urandom of="$STATE/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$STATE/munge/munge.key"
chmod 0755 "$STATE/munge"
SOCKET="$STATE/munge/munge.socket"
munged --foreground --force --key-file="$STATE/munge/munge.key" --socket="$SOCKET" \
    --pid-file="$STATE/munge/munged.pid" --seed-file="$STATE/munge/munged.seed" \
    --log-file="$STATE/log/munged.log" >>"$STATE/log/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [[ -S "$SOCKET" ]] && break; sleep 0.2; done
[[ -S "$SOCKET" ]] || { echo "munged did not start" >&2; exit 1; }
log "munged pid ${PIDS[0]}"

# ---- 4. slurm.conf for this host ----------------------------------------------------------------------
HOST="$(hostname -s)"
CPUS="$(nproc)"
MEM_MB="$(free -m | awk '/^Mem:/ {print int($2 * 0.9)}')"
export SLURM_CONF="$STATE/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=bearingrqa-test
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
log "slurm.conf: node $HOST, $CPUS CPUs, $MEM_MB MB"
# Snakemake's jobstep plugin (0.6.1) removes SLURM_CONF from the environment of the `srun` it starts inside
# each job, so srun needs slurm.conf at the compiled-in default path: link ours there for the test's
# duration (removed on exit), and refuse to touch a real installation.
DEFAULT_CONF=/etc/slurm/slurm.conf
if [[ -e "$DEFAULT_CONF" || -L "$DEFAULT_CONF" ]]; then
    echo "run_slurm_test.sh: $DEFAULT_CONF exists (a configured SLURM host?); not touching it" >&2; exit 2
fi
mkdir -p /etc/slurm
ln -s "$SLURM_CONF" "$DEFAULT_CONF"
ETC_CONF_LINK="$DEFAULT_CONF"

slurmctld -D -i -f "$SLURM_CONF" >>"$STATE/log/slurmctld.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
slurmd -D -f "$SLURM_CONF" >>"$STATE/log/slurmd.out" 2>&1 &
PIDS+=($!)
log "slurmctld pid ${PIDS[1]}, slurmd pid ${PIDS[2]}"
state=""
for _ in $(seq 150); do
    state="$(sinfo -h -N -n "$HOST" -o %t 2>/dev/null || true)"
    [[ "$state" == idle ]] && break
    sleep 0.2
done
[[ "$state" == idle ]] || { echo "node $HOST not idle (state '$state')" >&2; sinfo -N -l >&2 || true; exit 1; }
log "sinfo: node $HOST idle"

# ---- 5. two copies of the repository: one for SLURM, one local -----------------------------------------
COPIES=(slurm local)
[[ -n "${SLURM_CUBE_OUT:-}" ]] && COPIES=(slurm)  # the caller has the local run
for copy in "${COPIES[@]}"; do
    rsync -a --delete --exclude results --exclude .snakemake --exclude logs --exclude .venv \
        "$REPO/" "$WORK/$copy/"
done
export PATH="$VENV/bin:$PATH"

# the cluster's granularity: one recording per batch job, packed into group jobs by the profile; the local run
# keeps the default (a bearing's recordings per job), so the comparison also shows batching changes no number
printf 'experiment:\n  batch: recording\n' > "$WORK/slurm/config/per_recording.yaml"
log "SLURM run: $TARGET (config/test.yaml, one recording per batch)"
# PYTHONPATH: the library of the checkout under test (its copies are the same files), so that both runs share its
# numba cache with the tests that run beside them instead of each compiling the kernels again.
# --cores: the width of a group job may not exceed this node's CPUs (the profile's 4 is for real nodes).
# timeout: a hung run must not hang CI; the trap still stops the daemons.
( cd "$WORK/slurm" && PYTHONPATH="$REPO/src" timeout --kill-after=20 "${SLURM_TEST_TIMEOUT_S:-480}" \
    "$SNAKEMAKE" "$TARGET" --cores "$CPUS" \
    --workflow-profile profiles/slurm --executor slurm \
    --slurm-status-command squeue --slurm-no-account --slurm-init-seconds-before-status-checks 2 \
    --slurm-logdir "$WORK/slurm/logs/slurm" --slurm-keep-successful-logs \
    --jobs 8 --latency-wait 10 --configfile config/test.yaml config/per_recording.yaml ) > "$WORK/slurm.log" 2>&1 \
    || { tail -n 60 "$WORK/slurm.log"; echo "SLURM run failed" >&2; exit 1; }
grep -E "sbatch call|Job [0-9]+ has been submitted" "$WORK/slurm.log" | tail -n 3 || true
SUBMITTED=$(grep -c "has been submitted with SLURM jobid" "$WORK/slurm.log" || true)
log "SLURM run done: $SUBMITTED SLURM jobs submitted"
(( SUBMITTED > 0 )) || { echo "no job went through SLURM" >&2; exit 1; }

if [[ -n "${SLURM_CUBE_OUT:-}" ]]; then  # the caller compares the SLURM cube with a local run of its own
    cp "$WORK/slurm/$TARGET" "$SLURM_CUBE_OUT"
    log "PASSED (SLURM run; its cube is $SLURM_CUBE_OUT, for the caller to compare)"
    exit 0
fi
log "local run: $TARGET (config/test.yaml)"
( cd "$WORK/local" && PYTHONPATH="$REPO/src" timeout --kill-after=20 "${SLURM_TEST_TIMEOUT_S:-480}" \
    "$SNAKEMAKE" "$TARGET" -j "$CPUS" \
    --configfile config/test.yaml ) > "$WORK/local.log" 2>&1 \
    || { tail -n 60 "$WORK/local.log"; echo "local run failed" >&2; exit 1; }
log "local run done"

# ---- 6. the two cubes must hold identical numbers ----------------------------------------------------
"$PY" "$REPO/tests/slurm/compare_cubes.py" "$WORK/slurm/$TARGET" "$WORK/local/$TARGET"
log "PASSED (SLURM == local)"
