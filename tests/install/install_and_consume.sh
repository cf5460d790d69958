#!/usr/bin/env bash
# install_and_consume.sh BUILD_DIR CONSUMER_SRC HJTAB [EXAMPLE_SRC]: the installed package serves C
# programs; with EXAMPLE_SRC the embedded AS-MPC example is built both ways and flown too.
set -euo pipefail
build=$1 src=$2 hjtab=$3 example=${4:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
"$hjtab" sample -o "$work/t.hjt" --speeds 2 >/dev/null
expect=$(printf '0,0\n' | "$hjtab" query "$work/t.hjt" --points -)

cmake -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/cmake-build" >/dev/null
got=$("$work/cmake-build/consumer" "$work/t.hjt" 0 0)
[ "$got" = "$expect" ] || { echo "find_package consumer printed '$got', hjtab query '$expect'"; exit 1; }

export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig"
cc -std=c99 -Wall -Werror "$src/main.c" -o "$work/pc-consumer" \
  $(pkg-config --cflags hjtab-runtime) "$work/prefix/lib/libhjtab_runtime.a" $(pkg-config --libs-only-l --static hjtab-runtime | sed 's/-lhjtab_runtime//')
got=$("$work/pc-consumer" "$work/t.hjt" 0 0)
[ "$got" = "$expect" ] || { echo "pkg-config consumer printed '$got', hjtab query '$expect'"; exit 1; }
cc -std=c99 "$src/main.c" -o "$work/pc-shared" $(pkg-config --cflags --libs hjtab-runtime)
got=$(LD_LIBRARY_PATH="$work/prefix/lib" "$work/pc-shared" "$work/t.hjt" 0 0)
[ "$got" = "$expect" ] || { echo "shared-library consumer printed '$got', hjtab query '$expect'"; exit 1; }
echo "installed package: find_package, pkg-config static and shared consumers agree with hjtab query ($expect)"

[ -n "$example" ] || exit 0
# The embedded example: a closed loop on the sample table (V = time to a disk at speed 2; the
# vehicle is the integrator2d cloud at its default speed 1, so the flown time is distance / 1).
"$hjtab" cloud "$work/t.hjt" -o "$work/c.hjt" --model integrator2d --horizon 0.1 --levels 2,32 >/dev/null
cmake -S "$example" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/example-build" >/dev/null
a=$("$work/example-build/embedded_asmpc" "$work/c.hjt" 0.5 1.0)
cc -std=c99 -Wall -Werror "$example/main.c" -o "$work/pc-example" \
  $(pkg-config --cflags hjtab-runtime) "$work/prefix/lib/libhjtab_runtime.a" $(pkg-config --libs-only-l --static hjtab-runtime | sed 's/-lhjtab_runtime//') -lm
b=$("$work/pc-example" "$work/c.hjt" 0.5 1.0)
[ "$a" = "$b" ] || { echo "embedded example: find_package build printed '$a', pkg-config build '$b'"; exit 1; }
# Exact minimum time from (0.5, 1) to the disk around (2, 8), radius 0.3, at speed 1;
# a step of length dt at heading error <= pi/31 (32 headings over [-pi, pi]) at distance d gains at
# least dt cos(pi/31) - dt^2 / (2 d): summed, T* / cos(pi/31) + dt (last step) + dt/2 ln(d0 / r).
bound=$(awk 'BEGIN { d = sqrt(1.5^2 + 7^2); t = d - 0.3;
  printf "%.6f %.6f", t, t / cos(3.14159265/31) + 0.1 + 0.05 * log(d / 0.3) }')
set -- $a
[ "$2" = 1 ] || { echo "embedded example did not reach the target: $a"; exit 1; }
awk -v t="$6" -v b="$bound" 'BEGIN { split(b, q, " "); if (t < q[1] - 1e-9 || t > q[2]) exit 1 }' ||
  { echo "embedded example time $6 outside the bounds [$bound]"; exit 1; }
echo "embedded example: find_package and pkg-config builds agree ($a), time within [$bound]"
