"""Checks with numpy, h5py and scipy.io that hjtab's .npy/.npz/.h5/.mat hold the values and grid.

Usage: read_ours.py DIR. DIR holds expected_<k>.f64 (raw C-order float64), and a.npy, a_f.npy,
a.npz, a.h5, a.mat written by hjtab from a 5x4x6 set of 3 situations with parameter t.
Prints 'OK <checks>' and exits 0, or prints the first mismatch and exits 1.
"""
import sys

import h5py
import numpy as np
import scipy.io

d = sys.argv[1]
shape = (5, 4, 6)
lo, hi, n, per = [-1.5, 0.0, 0.0], [2.5, 10.0, 2 * np.pi], [5, 4, 6], [False, False, True]
last = [2.5, 10.0, 2 * np.pi * 5 / 6]  # grid_max: the last node also on a periodic axis (helperOC)
exp = [np.fromfile(f"{d}/expected_{k}.f64", dtype="<f8").reshape(shape) for k in range(3)]
checks = 0


def check(cond, what):
    global checks
    if not cond:
        print("MISMATCH:", what)
        sys.exit(1)
    checks += 1


def same(a, b):
    return a.shape == b.shape and np.array_equal(np.asarray(a).view(np.uint64), np.asarray(b).view(np.uint64))


a = np.load(f"{d}/a.npy")
check(a.dtype == np.float64 and a.flags.c_contiguous and same(a, exp[0]), "a.npy values")
af = np.load(f"{d}/a_f.npy")
check(af.flags.f_contiguous and same(np.ascontiguousarray(af), exp[0]), "a_f.npy fortran order values")

z = np.load(f"{d}/a.npz")
for k in range(3):
    check(same(z[f"value_{k}"], exp[k]), f"npz value_{k}")
check(list(z["grid_n"]) == n and list(z["grid_periodic"]) == per, "npz grid_n / grid_periodic")
check(np.array_equal(z["grid_min"], lo) and np.allclose(z["grid_max"], last, rtol=0, atol=1e-15),
      "npz grid_min / grid_max (last node)")
check(np.allclose(z["coord_0"], np.linspace(-1.5, 2.5, 5), rtol=0, atol=1e-15), "npz coord_0")
check(np.allclose(z["coord_2"], np.arange(6) * 2 * np.pi / 6, rtol=0, atol=1e-15), "npz coord_2 periodic")
check(np.array_equal(z["parameters"], [[0.0], [0.25], [0.5]]), "npz parameters")
import json
meta = json.loads(z["hjtab"].item().decode())
check(meta["axes"][2]["periodic"] is True and meta["parameter_names"] == ["t"], "npz hjtab description")

with h5py.File(f"{d}/a.h5", "r") as f:
    for k in range(3):
        ds = f[f"situation_{k}"]
        check(same(ds[...], exp[k]), f"h5 situation_{k}")
        check(ds.chunks is not None and ds.compression == "gzip", f"h5 situation_{k} chunked + gzip")
        check(np.array_equal(ds.attrs["parameters"], [0.25 * k]), f"h5 situation_{k} parameters")
    check(list(f.attrs["grid_n"]) == n and list(f.attrs["grid_periodic"]) == [0, 0, 1], "h5 grid attributes")
    check(np.allclose(f.attrs["grid_max"], last, rtol=0, atol=1e-15), "h5 grid_max (last node)")
    check(np.allclose(f["coord_1"][...], np.linspace(0, 10, 4), rtol=0, atol=1e-15), "h5 coord_1")

m = scipy.io.loadmat(f"{d}/a.mat", squeeze_me=False)
check(m["data"].shape == (5, 4, 6, 3), "mat data shape %s" % (m["data"].shape,))
for k in range(3):
    check(same(np.ascontiguousarray(m["data"][..., k]), exp[k]), f"mat data(:,:,:,{k + 1})")
check(np.array_equal(m["tau"].ravel(), [0.0, 0.25, 0.5]), "mat tau")
g = m["g"][0, 0]
check(int(g["dim"][0, 0]) == 3 and list(g["N"].ravel()) == n, "mat g.dim / g.N")
dx = 2 * np.pi / 6
check(np.array_equal(g["min"].ravel(), lo) and g["max"].ravel()[2] == 5 * dx and g["max"].ravel()[0] == 2.5, "mat g.min / g.max")
check(np.allclose(g["dx"].ravel(), [1.0, 10 / 3, dx], rtol=1e-15), "mat g.dx")
bdry = [str(g["bdry"][i, 0][0]) for i in range(3)]
check(bdry == ["addGhostExtrapolate", "addGhostExtrapolate", "addGhostPeriodic"], "mat g.bdry %s" % bdry)
check(np.allclose(g["vs"][2, 0].ravel(), np.arange(6) * dx, rtol=0, atol=1e-15), "mat g.vs{3}")
print("OK", checks)
