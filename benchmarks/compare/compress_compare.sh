#!/usr/bin/env bash
# Ratio, measured error and encode/decode speed of every hjtab codec at eps = 1e-2, 1e-3, 1e-4 of
# each situation's value range, side by side with the zfp command-line tool (fixed accuracy, same
# eps) and zstd, on tables produced by `hjtab build`: the unicycle minimum-time table 101x101x64
# (benchmarks/compare/unicycle_101.toml) and the AUV table of examples/auv_currents.toml (12
# situations, 33x81x24). Usage: compress_compare.sh BUILD_DIR [WORK_DIR]
# The tables are built into WORK_DIR (default /tmp/hjtab-compress-compare) unless already there.
set -euo pipefail
build=${1:-build}
work=${2:-/tmp/hjtab-compress-compare}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
hjtab=$build/cli/hjtab
py=/usr/bin/python3
mkdir -p "$work"
[ -f "$work/unicycle101.hjt" ] || "$hjtab" build "$here/unicycle_101.toml" -o "$work/unicycle101.hjt" -q
[ -f "$work/auv.hjt" ] || "$hjtab" build "$root/examples/auv_currents.toml" -o "$work/auv.hjt" -q
now() { date +%s.%N; }
printf '%-10s %-6s %-10s %10s %9s %9s %9s %9s %9s\n' table eps codec bytes ratio err/eps enc_MB/s dec_MB/s note
for table in unicycle101 auv; do
  in=$work/$table.hjt
  # Raw float64 of every situation, its shape (zfp's x is the last axis) and value range.
  n=$("$hjtab" info "$in" | sed -n 's/^situations: //p')
  for ((s = 0; s < n; s++)); do
    "$hjtab" convert "$in" "$work/$table.$s.npy" --situation "$s" > /dev/null 2>&1
    $py -c "import numpy as n; v=n.load('$work/$table.$s.npy'); v.astype('<f8').tofile('$work/$table.$s.f64')
print(' '.join(map(str, v.shape[::-1])), v.max()-v.min())" > "$work/$table.$s.info"
  done
  raw_total=$(( $(stat -c %s "$work/$table.0.f64") * n ))
  for rel in 1e-2 1e-3 1e-4; do
    for codec in tiled tiled-plain blockq zfp tt lossless; do
      # tiled: the default layered layout; tiled-plain: independent 17x17x64 tiles
      if [ "$codec" = tiled-plain ]; then args=(--codec tiled --tiled-layout plain); else args=(--codec "$codec"); fi
      out=$("$hjtab" compress "$in" -o "$work/out.hjt" --tol "$rel" --relative "${args[@]}")
      # Per situation: max_error / tolerance (worst), enc and dec seconds (sums); then the total.
      echo "$out" | awk -v t="$table" -v r="$rel" -v c="$codec" -v raw="$raw_total" '
        NR > 1 && $1 ~ /^[0-9]+$/ { if ($7 > 0 && $6 / $7 > w) w = $6 / $7; enc += $8; dec += $9 }
        /^total:/ { bytes = $4 }
        END { printf "%-10s %-6s %-10s %10d %9.2f %9.3f %9.1f %9.1f\n", t, r, c, bytes, raw / bytes, w,
                     raw / 1e6 / enc, raw / 1e6 / dec }'
    done
    bytes=0 worst=0 t0=$(now)
    for ((s = 0; s < n; s++)); do
      read -r nx ny nz range < "$work/$table.$s.info"
      tol=$($py -c "print($rel * $range)")
      zfp -i "$work/$table.$s.f64" -z "$work/z.zfp" -o "$work/z.out" -d -3 "$nx" "$ny" "$nz" -a "$tol" 2> /dev/null
      bytes=$((bytes + $(stat -c %s "$work/z.zfp")))
      worst=$($py -c "import numpy as n; print(max($worst, abs(n.fromfile('$work/$table.$s.f64')-n.fromfile('$work/z.out')).max()/$tol))")
    done
    t1=$(now)
    printf '%-10s %-6s %-10s %10d %9.2f %9.3f %9s %9s %s\n' "$table" "$rel" zfp-cli "$bytes" \
      "$($py -c "print($raw_total/$bytes)")" "$worst" - - "enc+dec $($py -c "print(round($t1-$t0,3))") s incl. python"
  done
  cat "$work/$table".*.f64 > "$work/all.f64"
  for level in 3 19; do
    t0=$(now)
    zb=$(zstd -q -"$level" -c "$work/all.f64" | wc -c)
    t1=$(now)
    printf '%-10s %-6s %-10s %10d %9.2f %9s %9.1f %9s\n' "$table" 0 "zstd-$level" "$zb" \
      "$($py -c "print($raw_total/$zb)")" 0 "$($py -c "print($raw_total/1e6/($t1-$t0))")" -
  done
  rm -f "$work/$table".*.npy "$work/$table".*.f64 "$work/$table".*.info "$work/all.f64" "$work/z.zfp" "$work/z.out"
done
