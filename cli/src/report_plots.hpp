// The matplotlib script of `hjtab report` (run with /usr/bin/python3 on report.json): one PNG per
// figure, drawn only from the numbers in report.json, so every figure is machine-readable there.
#pragma once

namespace hjtab::cli {

inline constexpr const char* kReportPlotScript = R"PY(
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

r = json.load(open(sys.argv[1]))
out = sys.argv[2]

def save(fig, name):
    fig.tight_layout()
    fig.savefig(out + "/" + name, dpi=90)
    plt.close(fig)

s = r.get("value_slice")
if s and s.get("values"):
    fig, ax = plt.subplots(figsize=(5, 7))
    x, y, v = np.array(s["x"]), np.array(s["y"]), np.array(s["values"])
    cs = ax.contour(x, y, v, levels=20, cmap="viridis")
    ax.clabel(cs, fontsize=6)
    for key, color, label in (("cloud_switching", "tab:orange", "switching reference"),
                              ("cloud_eps", "tab:red", "A_eps")):
        p = np.array(s.get(key, []))
        if len(p):
            ax.plot(p[:, 0], p[:, 1], ".", ms=2, color=color, label=label)
    ax.plot([s["state"][0]], [s["state"][1]], "k*", ms=10, label="state")
    ax.set_xlabel(s["axes"][0]); ax.set_ylabel(s["axes"][1]); ax.set_aspect("equal")
    ax.set_title("V isolines, attainable set at Delta = %g s" % s["horizon"])
    ax.legend(fontsize=7, loc="lower left")
    save(fig, "fig_value_attainable.png")

rows = r.get("attainable", {}).get("rows", [])
if rows:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for lv in sorted({q["levels"] for q in rows}):
        q = sorted([q for q in rows if q["levels"] == lv], key=lambda q: q["horizon"])
        h = [e["horizon"] for e in q]
        l, = a1.loglog(h, [e["hausdorff"] for e in q], "o-", label="d_H, %d controls" % q[0]["alphabet_size"])
        a1.loglog(h, [e["bound"] for e in q], "--", color=l.get_color())
    a1.set_xlabel("Delta [s]"); a1.set_ylabel("distance"); a1.set_title("Hausdorff distance (solid) vs Prop. 2 bound (dashed)")
    a1.legend(fontsize=7)
    for hz in sorted({q["horizon"] for q in rows}):
        q = sorted([q for q in rows if q["horizon"] == hz], key=lambda q: q["alphabet_size"])
        n = [e["alphabet_size"] for e in q]
        l, = a2.loglog(n, [e["hausdorff"] for e in q], "o-", label="Delta = %g" % hz)
        a2.loglog(n, [e["bound"] for e in q], "--", color=l.get_color())
    a2.set_xlabel("alphabet size |Omega_eps|"); a2.set_title("vs alphabet size"); a2.legend(fontsize=7)
    save(fig, "fig_hausdorff.png")

def hist(ax, h, key, label):
    e = np.array(h["edges"])
    ax.stairs(np.array(h[key]), e, label=label, fill=False)

sits = r.get("interpolation", {}).get("situations", [])
if sits:
    fig, ax = plt.subplots(figsize=(6, 4))
    for q in sits:
        hist(ax, q["histogram"], "multilinear", "multilinear, situation %d" % q["situation"])
        hist(ax, q["histogram"], "simplex", "Prop. 3 simplex, situation %d" % q["situation"])
    ax.set_yscale("log"); ax.set_xlabel("|V_table(x) - V_fine(x)|"); ax.set_ylabel("points")
    ax.set_title("interpolation error at random points"); ax.legend(fontsize=7)
    save(fig, "fig_interpolation.png")

comp = r.get("compression", {}).get("situations", [])
if comp:
    fig, ax = plt.subplots(figsize=(6, 4))
    for q in comp:
        hist(ax, q["histogram"], "points", "situation %d" % q["situation"])
    ax.axvline(max(q["tolerance"] for q in comp), color="k", ls="--", label="tolerance")
    ax.set_xlabel("|interp(decoded) - interp(raw)|"); ax.set_ylabel("points"); ax.set_yscale("log")
    ax.set_title("compression error at random points"); ax.legend(fontsize=7)
    save(fig, "fig_compression.png")

conv = r.get("convergence", {}).get("situations", [])
if any(q["residuals"] for q in conv):
    fig, ax = plt.subplots(figsize=(6, 4))
    for q in conv:
        if q["residuals"]:
            ax.semilogy(range(1, len(q["residuals"]) + 1), q["residuals"], label="situation %d" % q["situation"])
    ax.set_xlabel("sweep"); ax.set_ylabel("sup-norm change"); ax.set_title("solver convergence")
    ax.legend(fontsize=7)
    save(fig, "fig_convergence.png")

cl = r.get("closed_loop", {})
if cl.get("rows"):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    rows = sorted(cl["rows"], key=lambda q: q["delta"])
    d = [q["delta"] for q in rows]
    per = {g["delta"]: g["runs"] for g in cl["runs"]}
    for i in range(cl["starts"]):  # one thin line per start
        a1.semilogx(d, [per[x][i]["ratio"] if per[x][i]["reached"] else np.nan for x in d], "-", color="0.7", lw=0.8)
    a1.semilogx(d, [q["mean_ratio"] for q in rows], "o-", color="tab:blue", label="mean over starts")
    a1.axhline(1.0, color="k", ls="--", lw=0.8, label="V(x0)")
    a1.set_xlabel("Delta [s]"); a1.set_ylabel("sum J_k / V(x0)"); a1.set_title("Prop. 1 (i): closed-loop cost")
    a1.legend(fontsize=7)
    worst = max(range(cl["starts"]), key=lambda i: per[d[-1]][i]["ratio"] or 0)  # at the largest Delta
    for x in d:  # that start: per-step cost and value drop per second of the step
        run = per[x][worst]
        t = np.arange(len(run["step_costs"])) * x
        l, = a2.plot(t, np.array(run["value_drops"]) / x, "-", lw=0.8, label="V drop / Delta, Delta = %g" % x)
        a2.plot(t, np.array(run["step_costs"]) / x, ".", ms=3, color=l.get_color())
    a2.set_xlabel("t [s]"); a2.set_ylabel("per second of the step")
    a2.set_title("Prop. 1 (ii), start %d: J_k (dots), V(x_k) - V(x_k+1) (lines)" % worst, fontsize=9)
    a2.legend(fontsize=6)
    save(fig, "fig_closed_loop.png")

def pick(q, a, b):
    o = q.get(a)
    return o.get(b) if isinstance(o, dict) else None

for q in r.get("budget", {}).get("situations", []):  # one budget figure per situation
    comp = "compression_file" if q.get("compression_file") else "compression_study"
    cb = "measured_max_error" if comp == "compression_file" else "node_max"
    bars = [("solve (est.)", pick(q, "solve", "estimate"), "tab:blue"),
            ("interp. multilinear", pick(q, "interpolation", "multilinear_max"), "tab:orange"),
            ("interp. simplex", pick(q, "interpolation", "simplex_max"), "tab:orange"),
            ("compression bound", pick(q, comp, "tolerance"), "tab:green"),
            ("compression measured", pick(q, comp, cb), "tab:green"),
            ("att. set Prop. 2 bound", pick(q, "attainable", "bound"), "tab:red"),
            ("att. set d_H measured", pick(q, "attainable", "hausdorff"), "tab:red")]
    if q.get("decision") and comp != "compression_file":  # the tolerance the decision row compressed at
        bars.insert(5, ("compression bound (decisions)", q["decision"].get("compressed_tolerance"), "tab:olive"))
    fig, ax = plt.subplots(figsize=(8, 4))
    shown = [b[1] for b in bars if isinstance(b[1], (int, float)) and b[1] > 0]
    floor = min(shown) / 10 if shown else 1e-12
    for i, (label, v, color) in enumerate(bars):
        ok = isinstance(v, (int, float)) and v > 0
        ax.bar(i, v if ok else floor, color=color if ok else "none", edgecolor=color,
               hatch=None if ok else "//", alpha=1.0 if "bound" not in label else 0.5)
        ax.text(i, v if ok else floor, ("%.2g" % v) if ok else ("0" if v == 0 else "n/a"),
                ha="center", va="bottom", fontsize=7)
    ax.set_yscale("log")
    ax.set_ylim(floor, (max(shown) if shown else 1.0) * 30)  # room for the decision box above
    ax.set_xticks(range(len(bars)))
    ax.set_xticklabels([b[0] for b in bars], rotation=25, ha="right", fontsize=7)
    ax.set_ylabel("max error (V units; att. set: state distance)")
    lines = []
    for p in (q.get("decision") or {}).get("pairs", []):
        if p.get("rate") is not None:
            lines.append("%s/%s: %d changes (%.1f%%), max |dJ| %.2g" %
                         (p["a"], p["b"], p["changed"], 100 * p["rate"], p["dj_max"]))
    if lines:
        ax.text(0.99, 0.98, "AS-MPC argmin, %d states\n" % q["decision"]["states_used"] + "\n".join(lines),
                transform=ax.transAxes, ha="right", va="top", fontsize=7,
                bbox=dict(facecolor="white", alpha=0.8, edgecolor="0.7"))
    ax.set_title("error budget, situation %d (parameters %s)" % (q["situation"], q.get("parameters")), fontsize=9)
    save(fig, "fig_budget_s%d.png" % q["situation"])
)PY";

}  // namespace hjtab::cli
