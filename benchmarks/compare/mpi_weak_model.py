#!/usr/bin/python3
"""Weak-scaling model of `hjtab build --decompose` for a 6D grid (docs/benchmarks.md).

Inputs are measured on this machine (benchmarks/compare/mpi_scaling.sh): the cost of one
node-control update (semi-Lagrangian) and of one node-stage (level set) on one core of a 3D
grid, the halo widths the solvers chose, and bytes per node. The 6D costs scale the 3D ones by
the stated factors (assumptions, not measurements). Prints, for 64 and 1024 ranks, the compute
time of a step, the halo bytes a rank sends, and the network bandwidth per node that keeps
communication below 10 % of a step.
"""
import argparse
import math

p = argparse.ArgumentParser()
p.add_argument("--sl-update-ns", type=float, required=True, help="3D SL ns per node-control update")
p.add_argument("--ls-stage-ns", type=float, required=True, help="3D level-set ns per node-stage")
p.add_argument("--m", type=int, default=16, help="nodes per axis of a rank's 6D block")
p.add_argument("--controls", type=int, default=27, help="SL control samples of the 6D model")
p.add_argument("--ranks-per-node", type=int, default=8)
p.add_argument("--threads", type=int, default=8, help="OpenMP threads a rank (perfect speed-up assumed)")
p.add_argument("--latency-us", type=float, default=2.0, help="one message's latency")
a = p.parse_args()

D = 6
local = a.m ** D                      # nodes a rank owns (weak scaling: constant)
face = a.m ** (D - 1)                 # nodes of one slab face of that block
# 6D per-node costs from 3D: the SL gather reads 2^6 instead of 2^3 corners (x8); the level set
# sweeps 6 axes instead of 3 (x2). Stated assumptions.
sl_update = a.sl_update_ns * 1e-9 * 8 / a.threads
ls_stage = a.ls_stage_ns * 1e-9 * 2 / a.threads
cases = [  # name, halo slabs, compute seconds of one exchange interval, exchanges per step
    ("semi-Lagrangian sweep", 1, local * a.controls * sl_update, 1),
    ("level-set RK3 step", 3, local * ls_stage, 3),
]
print(f"6D block of {a.m}^6 = {local:.3g} nodes a rank, {a.controls} SL controls, "
      f"{a.ranks_per_node} ranks of {a.threads} threads a node, latency {a.latency_us} us")
print("| ranks | decomposition | solver | compute a step | halo sent a rank a step | "
      "allreduce | bandwidth a node for comm < 10 % |")
print("|---|---|---|---|---|---|---|")
for ranks in (64, 1024):
    for split_axes, name in ((1, "slabs (axis 0, implemented)"), (3, "blocks in 3 axes (model only)")):
        for solver, halo, t_interval, per_step in cases:
            # Each split axis: two faces of `halo` slabs, sent both ways at once (sendrecv).
            bytes_interval = split_axes * 2 * halo * face * 8
            t_step = t_interval * per_step
            allreduce = 2 * math.log2(ranks) * a.latency_us * 1e-6
            budget = t_step / 9 - per_step * (2 * split_axes * a.latency_us * 1e-6) - allreduce
            rank_bw = bytes_interval * per_step / budget           # bytes/s a rank
            node_bw = rank_bw * a.ranks_per_node
            print(f"| {ranks} | {name} | {solver} | {t_step:.3g} s | "
                  f"{bytes_interval * per_step / 1e6:.3g} MB | {allreduce * 1e6:.0f} us | "
                  f"{node_bw / 1e9:.3g} GB/s |")
grid_nodes_64 = 64 * local
print(f"\nGrid at 64 ranks: {grid_nodes_64:.3g} nodes ({grid_nodes_64 * 8 / 1e9:.0f} GB of values); "
      f"at 1024 ranks: {1024 * local:.3g} nodes ({1024 * local * 8 / 1e9:.0f} GB). "
      f"Slabs need the first axis to have >= ranks x halo nodes: {64 * 3} / {1024 * 3} for the level set.")
