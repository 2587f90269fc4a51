#!/usr/bin/env bash
# Slurm for real (CTest label slurm): a one-node Slurm on this machine runs a small
# sweep's job array with `sbatch --wait`; `taskff collect` then gives the same sweep.csv
# (time column aside) as `taskff sweep --jobs 2`.
#
#   tests/slurm_test.sh TASKFF SOURCE_DIR
#
# It starts munged, slurmctld and slurmd as root with a slurm.conf generated in a
# temporary folder (localhost, 2 CPUs, ports of its own, proctrack/linuxproc,
# task/none), and stops them at the end. If Slurm cannot run here (not root, packages
# missing, a daemon that does not come up), it prints why with the daemons' messages
# and exits 77, which CTest reports as skipped, never as passed.
set -uo pipefail
taskff=$1 src=$2
work=$(mktemp -d /tmp/taskff_slurm.XXXXXX)
export SLURM_CONF=$work/slurm.conf

# The daemons are stopped at exit, whatever happened; the folder goes once they are.
pids=()
cleanup() {
  local rc=$?
  scontrol shutdown > /dev/null 2>&1 || true
  for pidfile in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [ -f "$pidfile" ] && pids+=("$(cat "$pidfile")")
  done
  for _ in $(seq 1 20); do
    alive=0
    for p in "${pids[@]}"; do kill "$p" 2> /dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.25
  done
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null; done
  [ "$rc" = 0 ] && rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
daemon_logs() {
  for f in "$work"/*.log; do
    [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }
  done
}
skip() {
  echo "SKIPPED: $*"
  daemon_logs
  exit 77
}
fail() {
  echo "FAILED: $*"
  daemon_logs
  exit 1
}

[ "$(id -u)" -eq 0 ] || skip "starting slurmd needs root"
for p in munged slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$p" > /dev/null || skip "$p is missing: tools/setup.sh installs slurm-wlm and munge"
done

# munge with a key and socket of its own.
mkdir -p "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 700 "$work/munge" && chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge/seed" \
  || skip "munged did not start"

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool"
cat > "$SLURM_CONF" << CONF
ClusterName=taskfftest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN
PartitionName=taskff Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld || skip "slurmctld did not start"
slurmd || skip "slurmd did not start"
for _ in $(seq 1 60); do
  state=$(sinfo -h -N -o %t 2> /dev/null | head -n 1)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || skip "the node did not come up (sinfo: '${state:-nothing}')"
echo "slurm: node $host idle"

sweep=("$src/scenes/fig5_ls.json" --grid learner.options.rho=1e-7,1e-6 --seeds 1-2 --set tasks.count=10
  --set heldout.count=5 --set "heldout.at=[5]" --cache "$work/cache")
"$taskff" sweep "${sweep[@]}" --out "$work/local" --jobs 2 > "$work/local.out" 2>&1 || fail "sweep --jobs 2: $(cat "$work/local.out")"
"$taskff" sweep "${sweep[@]}" --out "$work/slurm" --plan > /dev/null || fail "sweep --plan"
# The resource lines are the user's to edit: this node has no 2G per CPU to spare in tests.
sed -i 's/^#SBATCH --mem=2G/#SBATCH --mem=500M/' "$work/slurm/slurm.sbatch"
timeout 600 sbatch --wait "$work/slurm/slurm.sbatch" || fail "sbatch --wait failed: $(cat "$work"/slurm/slurm-*.out 2> /dev/null)"
"$taskff" collect "$work/slurm" || fail "collect after Slurm: $(cat "$work/slurm/sweep.md")"
strip_time() { sed 's/,[^,]*$//' "$1"; }
if ! diff <(strip_time "$work/local/sweep.csv") <(strip_time "$work/slurm/sweep.csv"); then
  fail "the Slurm sweep's sweep.csv differs from the --jobs 2 one"
fi
echo "slurm: 4 cells by a job array, sweep.csv identical to --jobs 2 (time aside)"

# A bench's job list (every arm's cells in one array), collected into the scorecard: on a
# protocol of one arm of the analytic plant, its baselines stored first by the program.
mkdir -p "$work/protocol"
cp "$src/scenes/illustrative.json" "$work/protocol/arm.json"
cat > "$work/protocol/protocol.json" << PROTOCOL
{"format": "taskff-bench-protocol", "name": "tiny", "version": 1, "seeds": [1, 2], "heldout": 5,
 "checkpoints": [0, 5, 10], "budgets": [5, 10], "refine": 2,
 "arms": [{"name": "flat", "scene": "arm.json",
           "baselines": [{"label": "zero", "name": "zero"},
                         {"label": "ceiling", "name": "ceiling", "options": {}}]}]}
PROTOCOL
bench=(bench --protocol "$work/protocol/protocol.json" --cache "$work/cache")
"$taskff" "${bench[@]}" --store --out "$work/bench_store" --jobs 2 > "$work/bench_store.out" 2>&1 \
  || fail "bench --store: $(cat "$work/bench_store.out")"
"$taskff" "${bench[@]}" --learner '{"name": "zero", "label": "mine"}' --plan --out "$work/bench" \
  > /dev/null || fail "bench --plan"
sed -i 's/^#SBATCH --mem=2G/#SBATCH --mem=500M/' "$work/bench/slurm.sbatch"
timeout 600 sbatch --wait "$work/bench/slurm.sbatch" || fail "sbatch --wait of the bench failed"
"$taskff" collect "$work/bench" > "$work/bench.out" 2>&1 || fail "collect of the bench: $(cat "$work/bench.out")"
grep -q "^pair,flat,within 10 learning runs,zero,1," "$work/bench/scorecard.csv" \
  || fail "the bench's scorecard does not pair zero with its stored self: $(cat "$work/bench/scorecard.csv")"
echo "slurm: a bench's job array collected into its scorecard"
exit 0
