#!/usr/bin/env bash
# The main job end to end: install, build, then `hjtab demo` (solve the default AUV TableSet under
# 12 currents, compress it with a verified bound, time AS-MPC steps, fly Figs. 5 and 6), and the
# sample table (closed-form minimum time, one situation per vehicle speed) inspected and queried.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout, so a fresh clone elsewhere reuses earlier builds.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
out=${1:-out}

./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target hjtab

mkdir -p "$out"
./build/cli/hjtab demo -o "$out/demo"
./build/cli/hjtab sample -o "$out/sample.hjt"
./build/cli/hjtab info "$out/sample.hjt"
printf 'x,y\n2.0,8.0\n2.0,5.0\n0.5,0.5\n3.9,9.9\n' > "$out/points.csv"
echo "values at $out/points.csv (situation 1, speed 1 m/s):"
./build/cli/hjtab query "$out/sample.hjt" --points "$out/points.csv" --situation 1
