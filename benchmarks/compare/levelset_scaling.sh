#!/usr/bin/env bash
# 1- vs 2-thread air3D solves on a shared machine: each run starts only after a second in which
# both cores were at least MIN_IDLE % idle, and logs how busy the box was during the run.
# Usage: benchmarks/compare/levelset_scaling.sh BUILD_DIR ROUNDS [MIN_IDLE]  (prints CSV)
set -euo pipefail
bin="$1/benchmarks/levelset_benchmark"
rounds="${2:-5}"
min_idle="${3:-85}"
cpu() { awk '/^cpu /{print $2+$3+$4+$6+$7+$8, $5}' /proc/stat; }  # busy, idle jiffies
idle_pct() {  # idle share of all cores over the last $1 seconds
  read -r b0 i0 < <(cpu); sleep "$1"; read -r b1 i1 < <(cpu)
  echo $(( 100 * (i1 - i0) / (b1 - b0 + i1 - i0 + 1) ))
}
echo "scheme,threads,solve_s,idle_before_pct,busy_during_pct"
for ((r = 0; r < rounds; ++r)); do
  for scheme in 1 3; do
    for threads in 1 2; do
      until [ "$(idle_pct 1)" -ge "$min_idle" ]; do :; done
      read -r b0 i0 < <(cpu)
      out=$("$bin" --benchmark_filter="scheme:$scheme/big:0/threads:$threads/float:0" \
        --benchmark_repetitions=1 2>/dev/null | grep -m1 'real_time ' || true)
      read -r b1 i1 < <(cpu)
      busy=$(( 100 * (b1 - b0) / (b1 - b0 + i1 - i0 + 1) ))
      s=$(sed -n 's/.*solve_s=\([0-9.]*\).*/\1/p' <<<"$out")
      echo "$scheme,$threads,$s,$min_idle+,$busy"
    done
  done
done
