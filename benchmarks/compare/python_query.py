#!/usr/bin/python3
"""Python binding overheads on a 101 x 101 x 64 table (653k nodes): load, the values view, and
vectorised queries (1e6 states) through the runtime (loaded .hjt) and in memory, against a
numpy-only multilinear baseline (scipy RegularGridInterpolator). Best of 5, one thread.
Usage: PYTHONPATH=build/python /usr/bin/python3 benchmarks/compare/python_query.py"""
import os
import tempfile
import time

import numpy as np

import hjtab


def best(f, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    g = hjtab.Grid([hjtab.Axis("x", -5, 5, 101), hjtab.Axis("y", -5, 5, 101),
                    hjtab.Axis("psi", -np.pi, np.pi, 64, periodic=True)])
    X = g.states
    v = np.hypot(X[..., 0], X[..., 1]) + 0.3 * (1 - np.cos(X[..., 2]))
    t = hjtab.Table(g, v)
    rng = np.random.default_rng(0)
    pts = np.column_stack([rng.uniform(-5, 5, 10**6), rng.uniform(-5, 5, 10**6), rng.uniform(-np.pi, np.pi, 10**6)])
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "t.hjt")
        hjtab.save(t, path)
        mapped = hjtab.load(path)[0]
        rows = [
            ("hjtab.load (.hjt, 5.2 MB, checksums)", best(lambda: hjtab.load(path))),
            ("Table.values (view)", best(lambda: t.values)),
            ("np.copy(Table.values)", best(lambda: np.copy(t.values))),
            ("table(points), loaded .hjt (hjt_value)", best(lambda: mapped(pts))),
            ("table(points), in memory", best(lambda: t(pts))),
            ("table.grad(points), in memory", best(lambda: t.grad(pts))),
        ]
        try:
            from scipy.interpolate import RegularGridInterpolator
            r = RegularGridInterpolator(g.coordinate_vectors, v)  # no periodic wrap: inside points only
            inside = pts.copy()
            inside[:, 2] = np.clip(inside[:, 2], g.lo[2], g.coordinate_vectors[2][-1])
            rows.append(("scipy RegularGridInterpolator (linear)", best(lambda: r(inside))))
        except ImportError:
            pass
    for name, s in rows:
        per = f"{s / 1e6 * 1e9:8.1f} ns/point" if "points" in name or "scipy" in name else ""
        print(f"{name:44s} {s * 1e6:12.1f} us {per}")


if __name__ == "__main__":
    main()
