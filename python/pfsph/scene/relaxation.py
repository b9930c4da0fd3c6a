"""The paper's pre-relaxation: randomly placed bulk fluid and the LAMMPS run that relaxes it.

* :func:`random_box`: fluid at random positions filling a periodic box;
* :func:`relaxation_deck`: a short LAMMPS deck that sets the parameters of
  ``inputs/relax_random_fluid.lmp`` (s = 0, g = 0, high viscosity, stop on the
  largest speed) and includes it.

:func:`pfsph.scene.carve_droplet` then cuts a drop out of the relaxed fluid.
"""

import numpy as np

from ..params import NUMBER_DENSITY
from ..decks import find_deck, include_path
from ..errors import check_positive
from .core import FLUID, Scene

#: The deck that relaxes a random start, in ``inputs/``.
RELAX_DECK = "relax_random_fluid.lmp"


def random_box(length, density=NUMBER_DENSITY, seed=0):
    """Randomly placed fluid filling a periodic box, the paper's initial state.

    Parameters
    ----------
    length : float or sequence of 3 floats
        Box edge(s), h.
    density : float, optional
        Number density, 1/h^3.
    seed : int, optional
        Seed of the placement.

    Returns
    -------
    Scene
        ``round(density * volume)`` fluid particles in the box ``[0, L]`` per axis.
    """
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (3,)).copy()
    for v in lengths:
        check_positive("box length", v)
    n = check_positive("density", density)
    count = int(round(n * np.prod(lengths)))
    rng = np.random.default_rng(seed)
    pos = rng.random((count, 3)) * lengths
    box = np.column_stack([np.zeros(3), lengths])
    meta = {"kind": "random-box", "parameters": {"lengths": lengths, "density": n}, "seed": seed}
    return Scene(pos, np.full(count, FLUID), box, metadata=meta, density=n)


def relaxation_deck(data_in, data_out, viscosity=1.0, v_stop=1.0e-4, max_steps=20000, check_every=100,
                    dt0=1.0e-3, mass=1.0, density=NUMBER_DENSITY):
    """LAMMPS input that relaxes randomly placed fluid the paper's way (section 2).

    Cohesion ``s = 0``, ``g = 0``, a periodic box and a high viscosity damp the
    spurious velocities of the random start; the run stops when the largest
    particle speed falls below ``v_stop`` (or after ``max_steps``) and writes the
    relaxed configuration.  The deck returned sets these parameters as ``index``
    variables and includes ``inputs/relax_random_fluid.lmp`` (by absolute path), whose
    header documents them; ``-var NAME VALUE`` on the ``lmp`` command line still
    overrides each.

    Parameters
    ----------
    data_in : str
        Data file to read (e.g. from ``random_box(...).write``), relative to the
        folder LAMMPS runs in.
    data_out : str
        Data file the deck writes at the end.
    viscosity : float, optional
        Relaxation viscosity mu (model units), higher than in production.
    v_stop : float, optional
        Largest particle speed at which relaxation is complete, h per time unit.
    max_steps : int, optional
        Upper bound on steps.
    check_every : int, optional
        Steps between checks of the stop criterion.
    dt0 : float, optional
        Initial time step before ``fix pfsph/dt`` adapts it, time units.
    mass : float, optional
        Particle mass, m; turns kinetic energy into speed.
    density : float, optional
        Rest density rho0 of the linear EOS used while relaxing, m/h^3 (the number
        density of the random box).  The van der Waals EOS is not used here: random
        placement puts local densities beyond its singularity.

    Returns
    -------
    str
        The deck text.
    """
    mu = check_positive("viscosity", viscosity)
    check_positive("v_stop", v_stop)
    variables = {
        "data_in": data_in,
        "data_out": data_out,
        "mu": f"{mu:g}",
        "v_stop": f"{v_stop:g}",
        "max_steps": int(max_steps),
        "check_every": int(check_every),
        "dt0": f"{dt0:g}",
        "mass": f"{mass:g}",
        "rho0": f"{density:g}",
        "params": include_path("calibrated").resolve(),
    }
    lines = [
        "# Pre-relaxation of randomly placed SPH fluid (Kordilla et al. 2013, section 2), written by",
        f"# pfsph.scene.relaxation_deck: this run's parameters, then the deck {RELAX_DECK}.",
    ]
    lines += [f"variable {name:11s} index {value}" for name, value in variables.items()]
    lines.append(f"include {find_deck(RELAX_DECK).resolve()}")
    return "\n".join(lines) + "\n"
