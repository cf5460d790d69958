"""Writes arrays the way users' tools do, for hjtab to load: np.save (C/Fortran, f4/f8, v1-3),
np.savez, h5py, and scipy.io.savemat in helperOC's layout (data, tau, g with cell bdry).

Usage: write_theirs.py DIR. Also writes expected.f64 (the 7x5 values, C order, float64).
"""
import sys

import h5py
import numpy as np
import scipy.io

d = sys.argv[1]
x = np.linspace(-1.0, 2.0, 7)
y = np.arange(5) * 2 * np.pi / 5
X, Y = np.meshgrid(x, y, indexing="ij")
V = np.sin(X) * np.cos(Y) + X * Y / 3.0
V.astype("<f8").tofile(f"{d}/expected.f64")

np.save(f"{d}/c.npy", V)
np.save(f"{d}/f.npy", np.asfortranarray(V))
np.save(f"{d}/s.npy", V.astype(np.float32))
for version in [(1, 0), (2, 0), (3, 0)]:
    with open(f"{d}/v{version[0]}.npy", "wb") as fh:
        np.lib.format.write_array(fh, V, version=version)
# grid_max the last node also on the periodic axis, as helperOC's createGrid stores g.max
last = 4 * 2 * np.pi / 5
np.savez(f"{d}/u.npz", V=V, grid_min=np.array([-1.0, 0.0]), grid_max=np.array([2.0, last]),
         grid_n=np.array([7, 5]), grid_periodic=np.array([False, True]))
# the other convention (grid_max = the period end): refused with both readings
np.savez(f"{d}/end.npz", V=V, grid_min=np.array([-1.0, 0.0]), grid_max=np.array([2.0, 2 * np.pi]),
         grid_periodic=np.array([False, True]))
np.savez_compressed(f"{d}/one.npz", values=V)
with h5py.File(f"{d}/u.h5", "w") as f:
    ds = f.create_dataset("value", data=V, chunks=(7, 5), compression="gzip")
    f.attrs["grid_min"] = [-1.0, 0.0]
    f.attrs["grid_max"] = [2.0, last]
    f.attrs["grid_periodic"] = [0, 1]
with h5py.File(f"{d}/end.h5", "w") as f:
    f.create_dataset("value", data=V)
    f.attrs["grid_min"] = [-1.0, 0.0]
    f.attrs["grid_max"] = [2.0, 2 * np.pi]
    f.attrs["grid_periodic"] = [0, 1]
# helperOC: g.max of a periodic dimension is its last node; data(:,:,k) at tau(k).
dx = np.array([[0.5], [2 * np.pi / 5]])
g = {"dim": 2.0, "min": np.array([[-1.0], [0.0]]), "max": np.array([[2.0], [4 * 2 * np.pi / 5]]),
     "N": np.array([[7.0], [5.0]]), "dx": dx,
     "bdry": np.array([["addGhostExtrapolate"], ["addGhostPeriodic"]], dtype=object),
     "vs": np.array([[x.reshape(-1, 1)], [y.reshape(-1, 1)]], dtype=object)}
scipy.io.savemat(f"{d}/u.mat", {"data": np.stack([V, 2 * V], axis=-1), "tau": np.array([[0.0, 0.5]]), "g": g})
print("OK")
