#!/usr/bin/env bash
# Strong scaling of `bridgepound sweep` over MPI ranks (docs/cluster.md): one study, run as one
# process and under mpirun with 1 and 2 ranks; every results.csv is checked against the
# one-process one, byte for byte. Prints a Markdown table (median of REPEATS runs).
#   bench/mpi_scaling.sh [BUILD_DIR] [STUDY] [REPEATS]
# On a shared machine run it alone, e.g. under the build lock:
#   flock /tmp/bridgepound-build.lock bench/mpi_scaling.sh build
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
study="$(realpath "${2:-examples/scaling-study.toml}")"
repeats="${3:-3}"
cli="$(realpath "$build/bridgepound")"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # harmless when not root
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

# run LABEL LAUNCHER OPTIONS: wall time (s, with mpirun's start) and the sweep's own time
run() {
  local label="$1" launcher="$2" options="$3"
  local walls=() sweeps=() stats=""
  for ((i = 0; i < repeats; i++)); do
    rm -rf out .out.sweep-journal
    local t0 t1
    t0=$(date +%s.%N)
    # shellcheck disable=SC2086  # the launcher's and the options' words
    $launcher "$cli" sweep "$study" --out out $options >log 2>err || { cat err >&2; exit 1; }
    t1=$(date +%s.%N)
    walls+=("$(awk "BEGIN {print $t1 - $t0}")")
    sweeps+=("$(sed -n 's/.* analyses in \([0-9.]*\) s$/\1/p' log)")
    stats="$(sed -n 's/^  \([0-9]* MPI rank.*\)$/\1/p' log)"
    if [ -f reference.csv ]; then
      cmp -s out/results.csv reference.csv || { echo "$label: results.csv differs from one process" >&2; exit 1; }
    else
      cp out/results.csv reference.csv
    fi
  done
  local wall sweep
  wall=$(printf '%s\n' "${walls[@]}" | median)
  sweep=$(printf '%s\n' "${sweeps[@]}" | median)
  printf '| %s | %.2f | %.2f | %s |\n' "$label" "$wall" "$sweep" "${stats:-}"
}

cases=$(( $(wc -l < <("$cli" sweep "$study" --out probe --jobs 2 >/dev/null && cat probe/results.csv)) - 1 ))
rm -rf probe
echo "$cases cases of $(basename "$study"), $(nproc) cores ($(lscpu | sed -n 's/^Model name: *//p')), median of $repeats"
echo
echo "| run | wall s | sweep s | rank 0 says |"
echo "|---|---|---|---|"
run "one process, --jobs 1" "" "--jobs 1"
run "one process, --jobs 2" "" "--jobs 2"
run "mpirun -np 1 (bound to 1 core: 1 thread)" "mpirun -np 1" ""
run "mpirun -np 2 (1 core, 1 thread each)" "mpirun -np 2" ""
run "mpirun -np 1 --bind-to none (2 threads)" "mpirun -np 1 --bind-to none" ""
run "mpirun -np 2 --bind-to none (2 threads each)" "mpirun -np 2 --bind-to none" ""
