"""pfsph: pairwise-force SPH (Tartakovsky & Meakin; Kordilla et al. 2013) for LAMMPS."""

__version__ = "0.1.0"
