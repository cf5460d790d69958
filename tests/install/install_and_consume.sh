#!/usr/bin/env bash
# install_and_consume.sh BUILD_DIR CONSUMER_SRC HJTAB: the installed package serves C programs.
set -euo pipefail
build=$1 src=$2 hjtab=$3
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
