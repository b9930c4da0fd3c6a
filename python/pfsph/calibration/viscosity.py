"""The shear viscosity of fluctuating pfsph from decaying shear waves: the campaign ``viscosity``.

    pfsph campaign viscosity smoke|laptop

Each case runs ``inputs/shear_wave.lmp`` (a periodic bulk of the calibrated set melted at the start
temperature 0.01 and held by the pair style's noise at T, then a transverse wave v_x = A sin(2 pi z/Lz)) and
fits its decay with :func:`pfsph.analysis.viscosity.fit_shear_wave`: the Maxwell fluid's viscous part mu, its
elastic modulus G and relaxation time tau, the zero-frequency viscosity eta0 = mu + G tau, and the Newtonian
reading eta_exp of the early decay, each against the input mu of the pair style (docs/model.md §12).  The
cases are the noise temperature T, the seed (the method's spread) and, at one T, the wavelength and the
amplitude (how the number moves with the setup).  One row per case, with its cost (``core_s``, ``wall_s``).
"""

from __future__ import annotations

from pfsph.calibration import copy_deck, inputs_var
from pfsph.campaign import Timer, children_cpu_seconds, cores

SIZES = ("smoke", "laptop")
DECKS = ("shear_wave.lmp",)
#: the deck's setup (inputs/shear_wave.lmp defaults)
SETUP = {"mu": 1.0, "width": 3.0, "length": 8.0, "A": 0.02, "vinit": 0.01, "eq": 2000, "steps": 1500,
         "every": 10}
TEMPERATURES = (3e-4, 1e-3, 3e-3)
SEEDS = (1, 2, 3)
CASES = {
    **{f"wave_T{T:g}_seed{seed}": {"T": T, "seed": seed} for T in TEMPERATURES for seed in SEEDS},
    # the setup at T = 3e-4: a longer wave, a smaller amplitude, a longer hold before the wave
    "wave_T0.0003_seed1_length12": {"T": 3e-4, "seed": 1, "length": 12.0, "steps": 3000},
    "wave_T0.0003_seed1_A0.01": {"T": 3e-4, "seed": 1, "A": 0.01},
    "wave_T0.0003_seed1_eq6000": {"T": 3e-4, "seed": 1, "eq": 6000},
}
#: CI: a small box, briefly (the chain, not the number)
SMOKE = {"wave_T0.003_seed1_smoke": {"T": 3e-3, "seed": 1, "width": 2.0, "length": 5.0, "eq": 200,
                                     "steps": 400}}


def cases(size: str) -> dict:
    """``{name: setup}``: T, seed and the deck's setup with its defaults filled in."""
    return {name: {**SETUP, **case} for name, case in (SMOKE if size == "smoke" else CASES).items()}


def run_case(size: str, name: str, work, table) -> None:
    from pfsph.analysis.viscosity import analyse
    from pfsph.run import run_deck

    setup = cases(size)[name]
    deck = copy_deck("shear_wave.lmp", work)
    cpu0 = children_cpu_seconds()
    with Timer() as t:
        run_deck(deck, work, variables={**setup, **inputs_var(deck.name), "prefix": "wave"}, timeout=7200)
    result = analyse(work / "wave.amp.txt", work / "log.lammps")
    row = {"name": name, **setup, **{k: v for k, v in result.items() if k not in setup},
           "core_s": round(children_cpu_seconds() - cpu0, 3), "wall_s": t.seconds, "cores": cores()}
    table.append(row)
    print(name, {k: row[k] for k in ("eta0_over_mu", "eta_exp_over_mu", "G", "tau", "core_s")}, flush=True)
