#!/usr/bin/env bash
# The sweep on a real Slurm cluster (docs/cluster.md, "Slurm"): a single-node cluster of
# Debian's slurmctld, slurmd and munge, started here on the loopback with a slurm.conf and a
# munge key of its own in a temporary folder, and stopped again whatever happens.
#
#   tests/slurm/cluster.sh BRIDGEPOUND SOURCE_DIR     (ctest: slurm_cluster, label slurm)
#
# 1. srun -n 2 --mpi=pmix writes the results.csv of one process, byte for byte, and the
#    summary's line on ranks and threads is the one docs/cluster.md shows.
# 2. The job script of docs/cluster.md, taken from the docs (one node, its CPUs), submitted
#    with sbatch, killed by scancel --signal=KILL mid-run and submitted again: it resumes
#    and its results.csv is an uninterrupted run's, byte for byte.
# 3. A task that dies (BRIDGEPOUND_TEST_MPI_KILL_AFTER): --kill-on-bad-exit ends the step,
#    srun fails, rank 0 says once how to resume.
# Exit status 77 (ctest: skipped, with the reason printed) where it cannot run: not root
# (slurmd starts tasks as their user), or the packages missing.
set -euo pipefail
if [ $# -ne 2 ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
bin="$(realpath "$1")"
src="$(realpath "$2")"

skip() {
  echo "SKIPPED: $*"
  exit 77
}
[ "$(id -u)" = 0 ] || skip "not root: slurmd and munged run as root"
for tool in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd /usr/bin/sbatch /usr/bin/srun /usr/bin/scancel \
            /usr/bin/squeue /usr/bin/sinfo; do
  [ -x "$tool" ] || skip "$tool is not installed (./quickstart installs slurmctld, slurmd, slurm-client and munge)"
done

work="$(mktemp -d /tmp/bridgepound-slurm.XXXXXX)"
chmod 755 "$work"
cleanup() {
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munged.pid"; do
    [ -s "$pid_file" ] && kill "$(cat "$pid_file")" 2>/dev/null || true
  done
  sleep 0.5
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munged.pid"; do
    [ -s "$pid_file" ] && kill -9 "$(cat "$pid_file")" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() {
  echo "FAILED: $*" >&2
  for log in "$work"/log/*.log; do
    echo "---- $log (last lines)" >&2
    tail -n 15 "$log" >&2 || true
  done
  exit 1
}

# Two free ports on the loopback (nothing answers a connection to them).
free_port() {
  local p
  for _ in $(seq 1 100); do
    p=$((20000 + RANDOM % 20000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      echo "$p"
      return
    fi
  done
  fail "no free port found"
}
ctld_port="$(free_port)"
slurmd_port="$(free_port)"
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))

mkdir -p "$work/state" "$work/spool" "$work/log" "$work/jobs"
head -c 1024 /dev/urandom >"$work/munge.key"
chmod 400 "$work/munge.key"
/usr/sbin/munged --force --socket="$work/munge.socket" --key-file="$work/munge.key" \
  --log-file="$work/log/munged.log" --pid-file="$work/munged.pid" --seed-file="$work/munged.seed" ||
  fail "munged did not start"

# The node as slurmd sees it (its name, sockets, cores and threads), reached on 127.0.0.1.
node_line="$(/usr/sbin/slurmd -C | head -n 1 | sed 's/ RealMemory=[0-9]*//')"
node="$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$node_line")"
cpus="$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node_line")"
[ -n "$node" ] && [ -n "$cpus" ] || fail "slurmd -C gave no node: $node_line"
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
# A single-node cluster for bridgepound's tests (tests/slurm/cluster.sh).
ClusterName=bridgepound-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
# The job script's --cpu-bind=cores needs task/affinity; cons_tres hands out cores.
TaskPlugin=task/affinity
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
$node_line NodeAddr=127.0.0.1 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
srun --mpi=list 2>&1 | grep -q pmix || skip "this Slurm has no PMIx plugin (srun --mpi=list: $(srun --mpi=list 2>&1 | tr '\n' ' '))"
/usr/sbin/slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
/usr/sbin/slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 1 60); do
  [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %t)" = idle ] || fail "the node did not become idle: $(sinfo 2>&1)"
echo "== a single-node Slurm cluster: node $node, $cpus CPUs, slurmctld on 127.0.0.1:$ctld_port"

# ---- 1. srun -n 2 against one process ---------------------------------------------------
cd "$work/jobs"
study="$src/examples/scaling-study.toml"
"$bin" sweep "$study" --out one >/dev/null
srun -n 2 --mpi=pmix --kill-on-bad-exit=1 "$bin" sweep "$study" --out two >srun.out 2>&1 ||
  { cat srun.out; fail "srun -n 2 --mpi=pmix bridgepound sweep failed"; }
cmp one/results.csv two/results.csv || fail "srun -n 2: results.csv differs from one process's"
grep -E '^  2 MPI rank\(s\), [0-9]+ thread\(s\) on rank 0; [0-9]+ rows from the other ranks in [0-9]+ chunks' srun.out \
  >/dev/null || { cat srun.out; fail "srun -n 2: no summary line on ranks and threads as docs/cluster.md shows"; }
echo "srun -n 2 --mpi=pmix: results.csv identical to one process's ($(($(wc -l <one/results.csv) - 1)) rows)"
echo "  $(grep 'MPI rank(s)' srun.out | sed 's/^ *//')"

# ---- 2. the docs' job script: submitted, killed, submitted again -------------------------
# The script as docs/cluster.md prints it (the indented block after "### Slurm"), on one node
# with its CPUs; `bridgepound` on PATH; study.toml: 200 000 analyses of model 1.
awk '/^### Slurm/ {on = 1; next} on && /^    #!\/bin\/bash/ {code = 1} code && /^[^ ]/ {exit}
     code {sub(/^    /, ""); print}' "$src/docs/cluster.md" >job.sh
grep -q 'srun --mpi=pmix' job.sh || fail "no job script with srun --mpi=pmix found in docs/cluster.md"
sed -i -e 's/^#SBATCH --nodes=.*/#SBATCH --nodes=1/' -e "s/^#SBATCH --cpus-per-task=.*/#SBATCH --cpus-per-task=$cpus/" job.sh
mkdir -p bin && ln -sf "$bin" bin/bridgepound
cp "$src/examples/two-span-overcrossing.toml" .
cat >study.toml <<'EOF'
bridge = "two-span-overcrossing.toml"
models = [1]
motions = ["builtin:synthetic"]
duration = 10.0
[vary]
"abutments.stiffness" = { log = [1.0e7, 1.0e9], points = 400 }
"abutments.restitution" = { linear = [0.3, 0.9], points = 500 }
[set]
"analysis.dt" = 0.005
EOF
"$bin" sweep study.toml --out reference >/dev/null
export PATH="$work/jobs/bin:$PATH"
job_state() { squeue -h -j "$1" -o %T 2>/dev/null || true; }
wait_gone() {
  for _ in $(seq 1 240); do
    [ -z "$(job_state "$1")" ] && return 0
    sleep 0.5
  done
  fail "job $1 did not end: $(job_state "$1")"
}
job="$(sbatch --parsable job.sh)"
journal="results/.pounding-study.sweep-journal"
for _ in $(seq 1 600); do
  [ -s "$journal" ] && [ "$(wc -l <"$journal")" -gt 1000 ] && break
  [ -z "$(job_state "$job")" ] && fail "job $job ended before it could be killed: $(cat pounding-study-*.log)"
  sleep 0.1
done
scancel --signal=KILL "$job"
wait_gone "$job"
[ ! -e results/pounding-study/results.csv ] || fail "the killed job left a results.csv"
killed_rows=$(($(wc -l <"$journal") - 1))
job2="$(sbatch --parsable job.sh)"
wait_gone "$job2"
grep -q 'already finished' pounding-study-"$job2".log ||
  { cat pounding-study-"$job2".log; fail "the job submitted again did not resume"; }
cmp reference/results.csv results/pounding-study/results.csv ||
  fail "the resumed job's results.csv differs from an uninterrupted run's"
echo "docs' job script: job $job killed by scancel --signal=KILL with about $killed_rows rows journaled;"
echo "  job $job2 resumed ($(grep -o '[0-9]* cases already finished' pounding-study-"$job2".log)), results.csv identical"
echo "  to an uninterrupted run's ($(($(wc -l <reference/results.csv) - 1)) rows)"

# ---- 3. a task that dies ---------------------------------------------------------------
set +e
BRIDGEPOUND_TEST_MPI_KILL_AFTER=20 srun -n 2 --mpi=pmix --kill-on-bad-exit=1 "$bin" sweep "$study" --out dies \
  >dies.out 2>&1
rc=$?
set -e
[ "$rc" -ne 0 ] || { cat dies.out; fail "a task killed mid-sweep: srun exited 0"; }
grep -q 'task 1: Killed' dies.out || { cat dies.out; fail "srun did not report the killed task"; }
[ "$(grep -c -- '--resume` continues it' dies.out)" = 1 ] ||
  { cat dies.out; fail "rank 0 did not say once how to resume"; }
[ ! -e dies/results.csv ] || fail "a failed step left a results.csv"
echo "a task killed mid-sweep: srun exits $rc, the step ended (--kill-on-bad-exit), rank 0 says once how to resume"
