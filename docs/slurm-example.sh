#!/bin/bash
# hjtab on a Slurm cluster (docs/cluster.md). Submit with: sbatch docs/slurm-example.sh
# Two jobs in one script: a catalogue of situations over ranks, then one large grid split
# into slabs. Adjust the partition, the module names and the paths to your site.
#SBATCH --job-name=hjtab-build
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8          # MPI ranks per node
#SBATCH --cpus-per-task=8            # OpenMP threads per rank
#SBATCH --mem-per-cpu=3G
#SBATCH --time=04:00:00
#SBATCH --output=hjtab-%j.log

set -euo pipefail
module load openmpi 2>/dev/null || true   # site-specific; hjtab must be built against this MPI

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK}
export OMP_PROC_BIND=close OMP_PLACES=cores
HJTAB=${HJTAB:-$HOME/hjtab/build/cli/hjtab}
WORK=${WORK:-$PWD}                     # a shared file system: OUT.parts/ and OUT.hjt go here

# 1. Hundreds of typified situations: rank 0 hands them out, every rank solves them. Run again
#    with --resume after a time limit or a failure: finished situations are kept in OUT.parts/.
srun --mpi=pmix "$HJTAB" build "$WORK/catalogue.toml" -o "$WORK/catalogue.hjt" --resume

# 2. One grid too large for a node: slabs along the first grid axis, halo exchange every sweep
#    or Runge-Kutta stage. Put the longest axis first; it needs >= ranks x halo nodes.
srun --mpi=pmix "$HJTAB" build "$WORK/large.toml" -o "$WORK/large.hjt" --decompose
