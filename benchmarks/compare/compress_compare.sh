#!/usr/bin/env bash
# Ratio, measured error and time of every hjtab codec at eps = 1e-2, 1e-3, 1e-4 of the range, side
# by side with the zfp command-line tool (fixed accuracy) and zstd, on the closed-form 101x101x64
# tables of benchmarks/make_fields (min-time with kinks, smooth). Usage: compress_compare.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/benchmarks/make_fields" "$work" 101 101 64 > /dev/null
range() { /usr/bin/python3 -c "import numpy as n; v=n.fromfile('$1'); print(v.max()-v.min())"; }
printf '%-9s %-6s %-10s %10s %9s %11s %11s %8s %8s\n' table eps codec bytes ratio max_error tolerance enc_s dec_s
for table in min_time smooth; do
  raw=$work/$table.f64
  r=$(range "$raw")
  for rel in 1e-2 1e-3 1e-4; do
    for codec in tiled blockq zfp tt lossless; do
      line=$("$build/cli/hjtab" compress "$work/$table.hjt" -o "$work/out.hjt" --tol "$rel" --relative --codec "$codec" | sed -n 2p)
      read -r _ c rawb bytes ratio err tol enc dec <<< "$line"
      printf '%-9s %-6s %-10s %10s %9s %11s %11s %8s %8s\n' "$table" "$rel" "$c" "$bytes" "$ratio" "$err" "$tol" "$enc" "$dec"
    done
    tol=$(/usr/bin/python3 -c "print($rel*$r)")
    t0=$(date +%s.%N)
    zfp -i "$raw" -z "$work/z.zfp" -o "$work/z.out" -d -3 64 101 101 -a "$tol" 2> /dev/null
    t1=$(date +%s.%N)
    zb=$(stat -c %s "$work/z.zfp")
    zerr=$(/usr/bin/python3 -c "import numpy as n; print(abs(n.fromfile('$raw')-n.fromfile('$work/z.out')).max())")
    printf '%-9s %-6s %-10s %10s %9.2f %11.4g %11.4g %8.3f %8s\n' "$table" "$rel" zfp-cli "$zb" \
      "$(/usr/bin/python3 -c "print($(stat -c %s "$raw")/$zb)")" "$zerr" "$tol" "$(/usr/bin/python3 -c "print($t1-$t0)")" "(both)"
  done
  for level in 3 19; do
    t0=$(date +%s.%N)
    zb=$(zstd -q -"$level" -c "$raw" | wc -c)
    t1=$(date +%s.%N)
    printf '%-9s %-6s %-10s %10s %9.2f %11s %11s %8.3f %8s\n' "$table" 0 "zstd-$level" "$zb" \
      "$(/usr/bin/python3 -c "print($(stat -c %s "$raw")/$zb)")" 0 0 "$(/usr/bin/python3 -c "print($t1-$t0)")" -
  done
done
