#!/bin/sh
# The Slurm executor for real (issue 13, ctest label cluster): a one-node Slurm cluster on this
# machine (munged, slurmctld -D and slurmd -D in the background, everything in a temp dir, no
# systemd), a small Cube-3 sweep run through it twice (sbatch --wait, and submit + --collect) and
# through GNU parallel, each compared with the local executor's results and images.
#   cluster_slurm.sh VRW
# Installs Debian's slurm-wlm and munge (and parallel) when missing and it runs as root; exits 77
# (skipped) when it cannot. The daemons are stopped on every exit.
set -eu
VRW=$(realpath "$1")

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null ||
  ! command -v parallel >/dev/null; then
  if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
    echo "cluster_slurm: slurm-wlm/munge/parallel missing and cannot apt-get them (not root): skipped"
    exit 77
  fi
  echo "cluster_slurm: installing slurm-wlm munge parallel"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge parallel \
    >/dev/null || {
    echo "cluster_slurm: apt-get install slurm-wlm munge parallel failed: skipped"
    exit 77
  }
fi
if [ "$(id -u)" != 0 ]; then
  echo "cluster_slurm: slurmd must run as root here: skipped"
  exit 77
fi

T=$(mktemp -d /tmp/vrw_slurm.XXXXXX)
chmod 755 "$T"  # munged wants every directory above its socket searchable by all
PIDS=""
ok=0
cleanup() {
  for p in $PIDS; do kill "$p" 2>/dev/null || true; done
  for p in $PIDS; do wait "$p" 2>/dev/null || true; done
  if [ $ok = 1 ]; then
    rm -rf "$T"
  else
    for f in "$T"/log/*.log; do
      [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }
    done
    echo "cluster_slurm: FAILED; logs and outputs kept in $T"
  fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() {
  echo "cluster_slurm: $*"
  exit 1
}
# wait_for SECONDS COMMAND...: polls until COMMAND succeeds.
wait_for() {
  n=$(($1 * 5))
  shift
  while ! "$@" >/dev/null 2>&1; do
    n=$((n - 1))
    [ $n -gt 0 ] || return 1
    sleep 0.2
  done
}

mkdir -p "$T/munge" "$T/log" "$T/state" "$T/spool"
chmod 755 "$T/munge"
mungekey -c -k "$T/munge/munge.key"
SOCK="$T/munge/munge.socket"
munged -F --socket="$SOCK" --key-file="$T/munge/munge.key" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/seed" >"$T/log/munged.out" 2>&1 &
PIDS="$!"
wait_for 20 sh -c "munge -n -S '$SOCK' | unmunge -S '$SOCK'" || fail "munged did not start"

# Two free TCP ports for slurmctld and slurmd (not the defaults: a real cluster may be here).
PORTS=$(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1", 0)) for x in s]
print(" ".join(str(x.getsockname()[1]) for x in s))')
CTLD_PORT=${PORTS% *}
SLURMD_PORT=${PORTS#* }
HOST=$(hostname -s)
CPUS=$(nproc)
export SLURM_CONF="$T/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=vrwtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=5
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=vrw Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
PIDS="$! $PIDS"
wait_for 30 scontrol ping || fail "slurmctld did not answer"
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$T/log/slurmd.out" 2>&1 &
PIDS="$! $PIDS"
wait_for 60 sh -c "sinfo -h -N -o %T | grep -q idle" || fail "the node did not come up idle: $(sinfo -h -N -o '%T %E')"

# Four Cube-3 points (pin level, 16^3, checked against the golden): bus width x clock, the frame
# rate, cycles and golden check as fields.
cat >"$T/spec.json" <<EOF
{"command": "cube3", "args": ["gen:ml:16"],
 "options": {"--size": "16x16", "--check": true},
 "axes": {"--bus-width": [4, 8], "--bus-mhz": [8, 12]},
 "fields": {"frame_rate_hz": "/frame/frame_rate_hz", "frame_cycles": "/frame/frame_cycles",
            "bit_exact": "/golden_check/bit_exact"}}
EOF
cd "$T"
"$VRW" sweep spec.json --out local --jobs 2 -q || fail "local sweep failed"

# 1. sbatch --wait: the command returns with the results gathered.
"$VRW" sweep spec.json --out wait --executor slurm --wait --jobs 2 -q || fail "slurm --wait sweep failed"
[ -s wait/slurm/job_id ] || fail "no job id written"
grep -q '^#SBATCH --array=0-3%2$' wait/slurm/sweep.sbatch || fail "the batch script has no 4-task array"
# 2. submit and return, wait for the array in the queue, then --collect.
"$VRW" sweep spec.json --out later --executor slurm >later.txt || fail "slurm submit failed"
grep -q "submitted Slurm job" later.txt || fail "no submission line: $(cat later.txt)"
JOB=$(cat later/slurm/job_id)
wait_for 120 sh -c "[ -z \"\$(squeue -h -j $JOB 2>/dev/null)\" ]" || fail "job $JOB did not finish"
"$VRW" sweep spec.json --out later --collect -q || fail "--collect failed"
# 3. GNU parallel (local ssh-less run; --sshlogin : is this machine).
"$VRW" sweep spec.json --out par --executor parallel --sshlogin : --jobs 2 -q || fail "parallel sweep failed"

[ "$(wc -l <local/results.csv)" = 5 ] || fail "local results.csv has not 4 rows"
[ "$(ls local/points/*/*.png | wc -l)" -ge 4 ] || fail "the local points wrote no images"
[ "$(grep -c ',ok,0,.*,true,$' local/results.csv)" = 4 ] || fail "local points not ok and bit-exact: $(cat local/results.csv)"
for d in wait later par; do
  cmp local/results.csv $d/results.csv || fail "$d/results.csv differs from the local executor's"
  for f in local/points/*/*.png; do
    cmp "$f" "$d/${f#local/}" || fail "$d: ${f#local/} differs from the local executor's"
  done
done
# The array's tasks really ran under Slurm: sacct is off, so look at the tasks' own files.
[ "$(ls wait/slurm/task_*.out | wc -l)" = 4 ] || fail "not 4 Slurm task logs"
ok=1
echo "cluster_slurm: 4 points through Slurm (wait and collect) and GNU parallel equal the local executor's"
