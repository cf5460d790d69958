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
print("| ranks | decomposition | solver | compute a step | halo a rank a step | "
      "off-node a node a step | allreduce | network a node for comm < 10 % |")
print("|---|---|---|---|---|---|---|---|")
for ranks in (64, 1024):
    # Ranks of a node are neighbours: slabs put a run of ranks_per_node slabs on a node (2 of its
    # rank faces leave it); blocks in 3 axes put a 2 x 2 x 2 cube of ranks on it (24 of 48 leave).
    for split_axes, off_faces, name in ((1, 2, "slabs (axis 0, implemented)"),
                                        (3, 24, "blocks in 3 axes (model only)")):
        for solver, halo, t_interval, per_step in cases:
            face_bytes = halo * face * 8                    # one rank face, one direction
            rank_bytes = 2 * split_axes * face_bytes * per_step
            node_bytes = off_faces * face_bytes * per_step  # sent off the node a step
            t_step = t_interval * per_step
            allreduce = 2 * math.log2(ranks) * a.latency_us * 1e-6
            # comm <= 10 % of (compute + comm), exchanges not overlapped with compute
            budget = t_step / 9 - per_step * (2 * split_axes * a.latency_us * 1e-6) - allreduce
            print(f"| {ranks} | {name} | {solver} | {t_step:.3g} s | {rank_bytes / 1e6:.3g} MB | "
                  f"{node_bytes / 1e6:.3g} MB | {allreduce * 1e6:.0f} us | "
                  f"{node_bytes / budget / 1e9:.3g} GB/s |")
print(f"\nGrid at 64 ranks: {64 * local:.3g} nodes ({64 * local * 8 / 1e9:.0f} GB of values); "
      f"at 1024 ranks: {1024 * local:.3g} nodes ({1024 * local * 8 / 1e9:.0f} GB). Slabs need a "
      f"first axis of >= ranks x halo nodes: {64 * 3} / {1024 * 3} for the level set.")
