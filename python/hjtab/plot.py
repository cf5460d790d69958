"""Plots of hjtab tables and simulations with matplotlib; every function returns the Figure.

value_slice: a 2-D slice of a value function with its zero level and, given a Controller and a
state, the attainable set the controller scores from that state (the seed's Fig. 1).
trajectories / simulation: vehicle paths with obstacles and safety circles (Figs. 5-6).
"""
from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np


from matplotlib.figure import Figure
from matplotlib.patches import Circle

__all__ = ["value_slice", "trajectories", "simulation"]


def _axes(ax: Any, figsize: Tuple[float, float]) -> Tuple[Figure, Any]:
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize)  # no pyplot: no global state, works under any backend
    return fig, fig.add_subplot(1, 1, 1)


def value_slice(table: Any, axes: Tuple[int, int] = (0, 1), at: Optional[Sequence[float]] = None, *,
                state: Optional[Sequence[float]] = None, controller: Any = None, level: float = 0.0,
                levels: int = 20, ax: Any = None, cmap: str = "viridis",
                title: Optional[str] = None) -> Figure:
    """Filled contours of V over grid axes `axes` (node resolution), the level V = `level` in black.

    The other axes are held at `at` (one value per grid axis; default: `state`, else the middle of
    each axis). With a `controller` and a `state`, the attainable set from the state (the cloud
    the AS-MPC step scores) is drawn with the start and the chosen point z*.
    """
    grid = table.grid
    i, j = axes
    if not (0 <= i < grid.ndim and 0 <= j < grid.ndim and i != j):
        raise ValueError(f"axes: {axes} are not two different axes of a {grid.ndim}-axis grid")
    if at is None:
        at = list(state) if state is not None else [(a.lo + a.hi) / 2 for a in grid.axes]
    if len(at) != grid.ndim:
        raise ValueError(f"at: {len(at)} values, the grid has {grid.ndim} axes")
    xs, ys = grid.coordinate_vectors[i], grid.coordinate_vectors[j]
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    pts = np.tile(np.asarray(at, dtype=np.float64), (X.size, 1))
    pts[:, i], pts[:, j] = X.ravel(), Y.ravel()
    V = table(pts).reshape(X.shape)
    fig, ax = _axes(ax, (6, 5))
    cs = ax.contourf(X, Y, V, levels=levels, cmap=cmap)
    fig.colorbar(cs, ax=ax, label="V")
    lo, hi = float(V.min()), float(V.max())
    if lo <= level < hi:  # at a plateau's value (a target where V = 0) draw its edge
        at_level = level if level > lo else level + 1e-9 * (hi - lo)
        ax.contour(X, Y, V, levels=[at_level], colors="black", linewidths=1.5)
    if controller is not None and state is not None:
        cloud = controller.attainable(state)
        step = controller.step(state)
        ax.plot(cloud[:, i], cloud[:, j], ".", color="white", ms=3, label="attainable set")
        ax.plot(state[i], state[j], "o", color="red", label="state")
        ax.plot(step.predicted[i], step.predicted[j], "*", color="orange", ms=12, label="z*")
        ax.legend(fontsize=7, loc="upper right")
    names = grid.names
    ax.set_xlabel(names[i])
    ax.set_ylabel(names[j])
    ax.set_title(title if title is not None else f"V({names[i]}, {names[j]})", fontsize=9)
    return fig


Path = Union[np.ndarray, Sequence[Sequence[float]]]


def trajectories(paths: Union[Mapping[str, Path], Sequence[Path]],
                 obstacles: Iterable[Sequence[float]] = (), *, safety_distance: float = 0.0,
                 targets: Iterable[Sequence[float]] = (), ax: Any = None,
                 title: str = "") -> Figure:
    """Paths in the plane: each an (n, >=2) array of x, y (more columns ignored), by name or in a
    list; obstacles (x, y, radius) filled grey with their safety circle (radius + safety_distance)
    dashed; targets (x, y) or (x, y, radius) as crosses or circles."""
    named = dict(paths) if isinstance(paths, Mapping) else {f"vehicle {k}": p for k, p in enumerate(paths)}
    fig, ax = _axes(ax, (6, 8))
    for name, p in named.items():
        a = np.asarray(p, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] < 2:
            raise ValueError(f"paths['{name}']: shape {a.shape}, expected (n, 2) or more columns")
        line, = ax.plot(a[:, 0], a[:, 1], lw=1.5, label=name)
        ax.plot(a[0, 0], a[0, 1], "o", color=line.get_color())
    for o in obstacles:
        x, y, r = (float(v) for v in o)
        ax.add_patch(Circle((x, y), r, color="gray", alpha=0.6))
        if safety_distance > 0:
            ax.add_patch(Circle((x, y), r + safety_distance, fill=False, color="black",
                                                   ls="--", lw=0.8))
    for t in targets:
        if len(t) >= 3:
            ax.add_patch(Circle((t[0], t[1]), t[2], fill=False, color="green", lw=1.2))
        else:
            ax.plot(t[0], t[1], "x", color="green", ms=8)
    ax.set_aspect("equal")
    ax.margins(0.05)
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=9)
    if named:
        ax.legend(fontsize=7, loc="lower right")
    return fig


def _rows(path: str) -> list:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def simulation(folder: Union[str, "os.PathLike[str]"], ax: Any = None) -> Figure:
    """The output folder of `hjtab simulate`: paths, true obstacles, estimated circles and safety
    circles, range-finder detections (as sim/plot.py)."""
    d = os.fspath(folder)
    paths: Dict[str, list] = {}
    for r in _rows(os.path.join(d, "trajectory.csv")):
        paths.setdefault(r["vehicle"], []).append((float(r["x"]), float(r["y"])))
    obstacles = _rows(os.path.join(d, "obstacles.csv"))
    true = [(float(o["x"]), float(o["y"]), float(o["r"])) for o in obstacles if o["kind"] == "true"]
    title = ""
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            title = json.load(f).get("title", "")
    fig = trajectories(paths, true, ax=ax, title=title)
    ax = fig.axes[0]
    for o in obstacles:
        x, y, r = float(o["x"]), float(o["y"]), float(o["r"])
        if o["kind"] == "estimated":
            ax.add_patch(Circle((x, y), r, fill=False, color="black", lw=1))
        elif o["kind"] == "penalty":
            ax.add_patch(Circle((x, y), r, fill=False, color="black", ls="--", lw=0.8))
    det_path = os.path.join(d, "detections.csv")
    if os.path.exists(det_path):
        det = _rows(det_path)
        if det:
            ax.plot([float(r["x"]) for r in det], [float(r["y"]) for r in det], ".", color="red", ms=1,
                    label="range-finder hits")
    ax.autoscale_view()
    return fig
