// The matplotlib script of `hjtab trajectory` (run with /usr/bin/python3, as `hjtab report` runs
// its figures): the path in the first two axes over value isolines and the target, as SVG.
#pragma once

namespace hjtab::cli {

inline constexpr const char* kTrajectoryPlotScript = R"PY(
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

r = json.load(open(sys.argv[1]))
out = sys.argv[2]
path = np.array(r["path"])
fig, ax = plt.subplots(figsize=(6, 6))
s = r.get("slice")
if s:
    x, y = np.array(s["x"]), np.array(s["y"])
    cs = ax.contour(x, y, np.array(s["values"]), levels=20, cmap="viridis", linewidths=0.7)
    ax.clabel(cs, fontsize=6)
    if s.get("target"):
        t = np.array(s["target"])
        if t.min() < 0 < t.max():
            ax.contourf(x, y, t, levels=[t.min(), 0], colors=["tab:green"], alpha=0.35)
            ax.contour(x, y, t, levels=[0], colors=["tab:green"])
    ax.plot(path[:, 1], path[:, 2], "-", color="tab:red", lw=1.5, label="trajectory")
    ax.plot([path[0, 1]], [path[0, 2]], "ko", ms=5, label="start")
    ax.plot([path[-1, 1]], [path[-1, 2]], "k*", ms=9, label="end")
    ax.set_xlabel(r["axes"][0]); ax.set_ylabel(r["axes"][1]); ax.set_aspect("equal")
    ax.set_xlim(x[0], x[-1]); ax.set_ylim(y[0], y[-1])
else:
    ax.plot(path[:, 0], path[:, 1], "-", color="tab:red", label="trajectory")
    ax.set_xlabel("t"); ax.set_ylabel(r["axes"][0])
ax.set_title(r["title"], fontsize=9)
ax.legend(fontsize=7, loc="best")
fig.tight_layout()
fig.savefig(out, format="svg")
)PY";

}  // namespace hjtab::cli
