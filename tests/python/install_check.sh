#!/usr/bin/env bash
# install_check.sh BUILD_DIR PYTHON REL_DIR HJTAB: `cmake --install` into a temporary prefix puts
# an importable hjtab package (extension, Python files, stubs) at PREFIX/REL_DIR/hjtab, which
# answers a query exactly as `hjtab query` does.
set -euo pipefail
build=$1 python=$2 rel=$3 hjtab=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
pkg="$work/prefix/$rel/hjtab"
for f in __init__.py __init__.pyi plot.py plot.pyi _progress.py py.typed; do
  [ -f "$pkg/$f" ] || { echo "missing $pkg/$f"; exit 1; }
done
ls "$pkg"/_hjtab*.so >/dev/null
"$hjtab" sample -o "$work/t.hjt" --speeds 2 >/dev/null
expect=$(printf '0.3,-0.7\n' | "$hjtab" query "$work/t.hjt" --points -)
got=$(cd "$work" && PYTHONPATH="$work/prefix/$rel" "$python" -c "
import hjtab, sys
assert hjtab.__file__.startswith('$work/prefix/'), hjtab.__file__
print('%.17g' % hjtab.load('t.hjt')[0]([0.3, -0.7]))")
[ "$got" = "$expect" ] || { echo "installed hjtab answered '$got', hjtab query '$expect'"; exit 1; }
echo "installed Python package at <prefix>/$rel/hjtab answers as hjtab query ($expect)"
