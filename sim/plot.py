#!/usr/bin/python3
"""Plot of an `hjtab simulate` output folder: paths, true obstacles, detections, estimated circles
and safety circles (estimate + d_s), with the automaton's transitions marked. Writes DIR/plot.png."""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(d):
    traj = rows(f"{d}/trajectory.csv")
    events = rows(f"{d}/events.csv")
    obstacles = rows(f"{d}/obstacles.csv")
    detections = rows(f"{d}/detections.csv")
    summary = json.load(open(f"{d}/summary.json"))
    fig, ax = plt.subplots(figsize=(6, 9))
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple"]
    roles = {v["name"]: v.get("role") for v in summary.get("vehicles", [])}
    names = []
    for r in traj:
        if r["vehicle"] not in names:
            names.append(r["vehicle"])
    for k, n in enumerate(names):
        pts = [r for r in traj if r["vehicle"] == n]
        ax.plot([float(r["x"]) for r in pts], [float(r["y"]) for r in pts], color=colors[k % 4], lw=1.5, label=n)
        ax.plot(float(pts[0]["x"]), float(pts[0]["y"]), "o", color=colors[k % 4])
        if "aim_x" in pts[0] and roles.get(n) == "follower":
            # Followers: the reference actually steered to (slot moved out of known circles).
            ax.plot([float(r["aim_x"]) for r in pts], [float(r["aim_y"]) for r in pts], ":",
                    color=colors[k % 4], lw=0.6)
        for e in events:
            if e["vehicle"] != n:
                continue
            t = float(e["time"])
            near = min(pts, key=lambda r: abs(float(r["time"]) - t))
            ax.plot(float(near["x"]), float(near["y"]), "k.", ms=4)
            if e["to"] in ("avoiding", "passing", "going_around", "tracking", "obstacle_detected"):
                ax.annotate(f"{e['to']} t={t:.1f}", (float(near["x"]), float(near["y"])), fontsize=6)
    if detections:
        ax.plot([float(r["x"]) for r in detections], [float(r["y"]) for r in detections], ".", color="red",
                ms=1, label="range-finder hits")
    for o in obstacles:
        x, y, r = float(o["x"]), float(o["y"]), float(o["r"])
        if o["kind"] == "true":
            ax.add_patch(plt.Circle((x, y), r, color="gray", alpha=0.6))
            ax.annotate(o["name"], (x, y), ha="center", fontsize=8)
        elif o["kind"] == "estimated":
            ax.add_patch(plt.Circle((x, y), r, fill=False, color="black", lw=1))
        else:
            ax.add_patch(plt.Circle((x, y), r, fill=False, color="black", ls="--", lw=0.8))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(summary.get("title", ""), fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(f"{d}/plot.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
