#!/bin/bash
# Slurm job for a pfsph run with a from-source LAMMPS and Open MPI.
#   sbatch cluster/pfsph.slurm                  (edit the paths below first)
#   sbatch --export=ALL,DECK=my.lmp cluster/pfsph.slurm
#SBATCH --job-name=pfsph
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=pfsph-%j.out

set -euo pipefail
# where cluster/build-lammps-openmpi.sh (or your own build) put LAMMPS and the plugin
LAMMPS_PREFIX="${LAMMPS_PREFIX:-/var/cache/pfsph/lammps-4Feb2025-openmpi/install}"
PFSPH_PLUGIN="${PFSPH_PLUGIN:-$HOME/pfsph/build/openmpi-plugin-4Feb2025/pfsphplugin.so}"
DECK="${DECK:-inputs/drop_balance.lmp}"

# module load openmpi          # on a cluster: the Open MPI LAMMPS was built with
export OMP_NUM_THREADS=1

# the plugin build: load the plugin from the command line (-var load ...);
# an in-tree lmp (styles compiled in) needs no load line, drop the -var
srun --mpi=pmix "$LAMMPS_PREFIX/bin/lmp" -in "$DECK" -nocite \
  -var load "plugin load $PFSPH_PLUGIN" -var bal dynamic -var steps 2000
# without srun's PMIx support: mpirun -np "$SLURM_NTASKS" "$LAMMPS_PREFIX/bin/lmp" ...
