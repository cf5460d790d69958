#!/bin/bash
# Strong scaling of `hjtab build --decompose` on this machine: one process, then 1 and 2 MPI
# ranks (one OpenMP thread each), max RSS per rank, halo statistics. docs/benchmarks.md.
# Usage: [SOLVERS="sl ls"] benchmarks/compare/mpi_scaling.sh [build dir] [nx] [npsi] [ls horizon]
set -euo pipefail
BUILD=${1:-build}
NX=${2:-400}
NPSI=${3:-128}
LS_TIME=${4:-0.05}  # level-set horizon: the step count grows with the resolution
HJTAB=$(realpath "$BUILD/cli/hjtab")
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
MPI="mpiexec --oversubscribe --allow-run-as-root -x OMP_NUM_THREADS=1"

# Dubins car, finite horizon (5 backward steps, 3 turn rates): every step is one halo exchange.
cat > "$DIR/sl.toml" <<SPEC
[model]
name = "dubins"
v = 1.0
wmax = 1.0
[grid]
axes = [ { name = "x", lo = -2.0, hi = 2.0, n = $NX }, { name = "y", lo = -2.0, hi = 2.0, n = $NX },
         { name = "psi", lo = 0.0, hi = 6.283185307179586, n = $NPSI, periodic = true } ]
[problem]
kind = "finite_horizon"
horizon = 0.05
q_terminal = [1.0, 1.0, 0.0]
[solver_options]
controls = [3]
SPEC

# air3D, WENO5 + RK3 to a short horizon: 3 halo exchanges a step.
cat > "$DIR/ls.toml" <<SPEC
solver = "levelset"
[grid]
axes = [ { name = "x", lo = -6.0, hi = 20.0, n = $NX }, { name = "y", lo = -10.0, hi = 10.0, n = $NX },
         { name = "psi", lo = 0.0, hi = 6.283185307179586, n = $NPSI, periodic = true } ]
[levelset]
model = "air3d"
final_time = $LS_TIME
target = { shape = "cylinder", center = [0.0, 0.0, 0.0], radius = 5.0, ignore = ["psi"] }
SPEC

echo "grid $NX x $NX x $NPSI = $((NX * NX * NPSI)) nodes; $(nproc) cores; uptime: $(uptime)"
for solver in ${SOLVERS:-sl ls}; do
  for flag in "" "--decompose"; do
    echo "== $solver: one process (no MPI) $flag, 1 thread"
    OMP_NUM_THREADS=1 /usr/bin/time -f "wall %e s, user CPU %U s, max RSS %M KB" "$HJTAB" build "$DIR/$solver.toml" \
      -o "$DIR/a.hjt" $flag 2>&1 | grep -v "^situation .*iteration"
  done
  for n in 1 2; do
    echo "== $solver: mpiexec -n $n --decompose, 1 thread a rank; uptime: $(uptime)"
    /usr/bin/time -f "mpiexec wall %e s" $MPI -n $n /usr/bin/time -f "rank: user CPU %U s, max RSS %M KB" \
      "$HJTAB" build "$DIR/$solver.toml" -o "$DIR/b$n.hjt" --decompose 2>&1 | grep -v "^situation"
  done
done
