"""fix pfsph/check: every run-time detector fires on a deck built to trigger it.

Each test provokes one detector and asserts the message word for word where the
numbers can be known (atom ID, step, quantity, value), recomputing them from a
dump or the thermo output of the same run: a detector that named the wrong atom
or the wrong step fails here.  The last tests run inputs/sessile_drop.lmp, the
demo's deck, at smoke size with its checks on (silent), with a fluid particle
inside the wall (its leak monitor warns) and with the checks off.

Detectors and their decks (tests/decks/drop.lmp, a drop; tests/decks/check_leak.lmp, fluid
on a wall; each with a setup of tests/decks/check/ that provokes one detector):

* finite   an infinite force added to one atom at step 5 (fix addforce), an
           infinite velocity before the run; 1 and 2 MPI ranks
* density  the summed densities of a drop against a range they leave
* lost     an atom shot out of a box with fixed (f) boundaries, LAMMPS's own
           lost-atom check switched off
* leak     a fluid particle inside a wall, one pushed into it, a stepped wall
           (global against local top)
* dt       gravity ramped until fix pfsph/dt's step collapses; an absolute dt min
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import DECKS, REPO, deck, model, parse_thermo, read_dump_frames, run_lammps, write_data

from pfsph import params

SPACING = params.spacing()    # lattice spacing at the number density of the paper
CHECK = DECKS / "check"


def drop_run(tmp_path, setup, nprocs=1, check=False, timeout=120, **variables):
    """tests/decks/drop.lmp (the paper's set) with the setup ``check/<setup>.lmp`` and ``variables``."""
    return run_lammps(deck("drop.lmp"), tmp_path, nprocs=nprocs, check=check, timeout=timeout,
                      vars={**model("paper"), "setup": CHECK / f"{setup}.lmp", **variables})


def leak_run(tmp_path, setup, check=False, **variables):
    """tests/decks/check_leak.lmp (the paper's set) on tmp_path/scene.data with the setup ``check/<setup>.lmp``."""
    return run_lammps(deck("check_leak.lmp"), tmp_path, check=check,
                      vars={**model("paper"), "setup": CHECK / f"{setup}.lmp", **variables})


def check_messages(run):
    """The fix pfsph/check lines (ERROR or WARNING) of rank 0's screen output, without the source location."""
    found = re.findall(r"^((?:ERROR|WARNING): Fix pfsph/check: .*?)(?: \(\S+:\d+\))?$", run.stdout, re.M)
    return found


def failed(run):
    assert run.returncode != 0, "the run should have stopped"
    return check_messages(run)


# ---------------------------------------------------------------------------- finite


@pytest.mark.parametrize("nprocs", [1, 2])
def test_infinite_force_names_the_atom_the_step_and_the_force(tmp_path, nprocs):
    run = drop_run(tmp_path, "infinite_force", nprocs=nprocs, timeout=60)
    messages = failed(run)
    assert len(messages) == 1, run.stdout[-2000:]
    assert messages[0].startswith("ERROR: Fix pfsph/check: non-finite force f of atom 7 at step 5: (inf, ")
    assert messages[0].endswith("; 1 atom(s) of group all have a non-finite position, velocity or force")
    # the step is the one the force appeared at: thermo printed steps 0-4, and fix pfsph/dt,
    # which would stop at step 5 with a time step of 0, never saw it
    assert run.thermo()["Step"][-1] == 4
    assert "Fix pfsph/dt" not in run.stdout


def test_infinite_velocity_is_named_at_setup_before_fix_pfsph_dt_sees_it(tmp_path):
    # fix pfsph/dt is defined first: its setup would stop with "time step 0 ... |v|max = inf"
    run = drop_run(tmp_path, "infinite_velocity")
    assert failed(run) == [
        "ERROR: Fix pfsph/check: non-finite velocity v of atom 11 at step 0: (inf, 0, 0); "
        "1 atom(s) of group all have a non-finite position, velocity or force"
    ]
    assert "Fix pfsph/dt" not in run.stdout


@pytest.mark.parametrize("checked", [True, False])
def test_infinite_position_is_named_before_lammps_own_test(tmp_path, checked):
    """Without the check LAMMPS stops in Domain::pbc() at the setup, naming neither atom nor step."""
    run = drop_run(tmp_path, "infinite_position", checked="yes" if checked else "no")
    assert run.returncode != 0
    if not checked:
        assert "Non-numeric atom coords - simulation unstable" in run.output
        return
    messages = failed(run)
    assert len(messages) == 1
    assert messages[0].startswith("ERROR: Fix pfsph/check: non-finite position x of atom 5 at step 0: (inf, ")
    assert "Non-numeric" not in run.output


# ---------------------------------------------------------------------------- density


@pytest.mark.parametrize("bounds, extreme", [("0 39.0", np.argmax), ("30.0 100.0", np.argmin)])
def test_density_outside_the_range_names_the_farthest_atom(tmp_path, bounds, extreme):
    """The named atom is the one farthest outside, its density as fix pfsph/density has it."""
    lo, hi = (float(b) for b in bounds.split())
    run = drop_run(tmp_path, "density_range", lo=bounds.split()[0], hi=bounds.split()[1])
    frame = read_dump_frames(tmp_path / "rho.txt")[0]
    rho = frame["f_dens[1]"]
    outside = np.count_nonzero(~((rho > lo) & (rho < hi)))
    assert 0 < outside < len(rho)
    k = extreme(rho)
    assert failed(run) == [
        f"ERROR: Fix pfsph/check: density of atom {frame['id'][k]} at step 0 is {rho[k]:.8g}, outside "
        f"({lo:.8g}, {hi:.8g}), the range given to fix pfsph/check; {outside} atom(s) of group all outside"
    ]


def test_default_density_range_lets_a_dense_drop_run(tmp_path):
    """The default range is the vdW EOS's (0, scale/b = 51.0): a drop compressed to 50 runs silently."""
    run = drop_run(tmp_path, "density_default", check=True, steps=5, density=50.0)
    assert check_messages(run) == []
    assert run.thermo()["c_rmax"][0] > 49.5


# ---------------------------------------------------------------------------- lost


@pytest.mark.parametrize("nprocs", [1, 2])
def test_lost_atom_is_named_with_the_step_it_left(tmp_path, nprocs):
    run = drop_run(tmp_path, "lost", nprocs=nprocs, timeout=60, steps=60, boundary="f f f")
    messages = failed(run)
    natoms = int(run.thermo()["Atoms"][0])
    # the last step the atom was in the box; the check at the next step misses it
    last = read_dump_frames(tmp_path / "bad.txt")[-1]
    assert last.natoms == 1 and 6.0 - 0.25 < last["x"][0] < 6.0
    step = last.timestep + 1
    assert messages == [
        f"ERROR: Fix pfsph/check: 1 atom(s) of group all lost at step {step}: {natoms - 1} of the {natoms} "
        "at the setup of the run (step 0) are left; lost atom ID(s): 9"
    ]
    assert "Lost atoms" not in run.output


# ---------------------------------------------------------------------------- leak

def wall_scene(path, tops, lx=4.0, ly=4.0, extra=()):
    """Column wall on a SPACING grid, column tops from ``tops(x)``; a fluid block above it; extra fluid atoms.

    Returns (ids of the extra atoms, the highest wall z).
    """
    a = SPACING
    nx, ny = int(round(lx / a)), int(round(ly / a))
    ax, ay = lx / nx, ly / ny
    pos, types = [], []
    for i in range(nx):
        for j in range(ny):
            x, y = (i + 0.5) * ax, (j + 0.5) * ay
            top = tops(x)
            for k in range(int(round(top / a)) + 1):
                pos.append((x, y, top - k * a))
                types.append(2)
    zmax = max(p[2] for p in pos)
    # fluid: a 4 x 4 x 3 block above the middle of the wall
    for i in range(4):
        for j in range(4):
            for k in range(3):
                pos.append((lx / 2 + (i - 1.5) * a, ly / 2 + (j - 1.5) * a, zmax + (k + 1) * a))
                types.append(1)
    ids = []
    for p in extra:
        pos.append(p)
        types.append(1)
        ids.append(len(pos))
    write_data(path, pos, types, {1: 1.0, 2: 1.0}, [[0.0, lx], [0.0, ly], [-0.5, zmax + 4.0]])
    return ids, zmax


FLAT_TOP = 3 * SPACING


def test_fluid_inside_the_wall_is_named_with_its_depth(tmp_path):
    # between columns (x = y = a) and halfway between the third and fourth layers
    z = FLAT_TOP - 1.5 * SPACING
    (inside,), top = wall_scene(tmp_path / "scene.data", lambda x: FLAT_TOP, extra=[(SPACING, SPACING, z)])
    run = leak_run(tmp_path, "leak")
    depth = top - z
    assert failed(run) == [
        f"ERROR: Fix pfsph/check: atom {inside} of group fluid is {depth:.6g} below the top of wall group "
        f"wall at step 0 (z = {z:.8g}, wall top z = {top:.8g}); 1 atom(s) of group fluid more than depth "
        "0.2 below it"
    ]


def test_fluid_pushed_into_the_wall_is_warned_about_once(tmp_path):
    z0 = FLAT_TOP + SPACING
    (bullet,), top = wall_scene(tmp_path / "scene.data", lambda x: FLAT_TOP, extra=[(SPACING, SPACING, z0)])
    run = leak_run(tmp_path, "bullet", check=True, bullet=bullet, steps=60)
    messages = check_messages(run)
    # the atom stays inside for the rest of the run: one warning, at the first step it was 0.1 deep
    frames = read_dump_frames(tmp_path / "bullet.txt")
    deep = [fr for fr in frames if top - fr["z"][0] > 0.1]
    assert deep and deep[0].timestep > 0
    first = deep[0]
    assert messages == [
        f"WARNING: Fix pfsph/check: atom {bullet} of group fluid is {top - first['z'][0]:.6g} below the top of "
        f"wall group wall at step {first.timestep} (z = {first['z'][0]:.8g}, wall top z = {top:.8g}); 1 atom(s) "
        "of group fluid more than depth 0.1 below it"
    ]
    # the warning line splits the thermo table: read it without
    thermo = parse_thermo("\n".join(ln for ln in run.log.splitlines() if not ln.startswith("WARNING")))[-1]
    assert list(thermo["Step"]) == list(range(61))
    assert thermo["f_check[4]"][-1] == 1
    assert thermo["f_check[5]"][-1] == pytest.approx(top - frames[-1]["z"][0], rel=1e-9)


@pytest.mark.parametrize("zwall, fires", [("", "low"), ("zwall local 0.5", "high")])
def test_local_top_of_a_stepped_wall(tmp_path, zwall, fires):
    """Left half 3 layers high, right half 6: the global top misreads fluid above the low half as a leak."""
    low, high = FLAT_TOP, FLAT_TOP + 3 * SPACING

    def tops(x):
        return low if x < 4.0 else high

    above_low = (1.5, 2.0, low + 0.3)            # above the low half, 0.58 h below the high top
    inside_high = (6.0, 2.0, high - 0.4)         # inside the high half
    points = [above_low] if fires == "low" else [above_low, inside_high]
    ids, _ = wall_scene(tmp_path / "scene.data", tops, lx=8.0, extra=points)
    run = leak_run(tmp_path, "leak", leakkw=zwall)
    messages = failed(run)
    assert len(messages) == 1
    if fires == "low":
        assert messages[0].startswith(f"ERROR: Fix pfsph/check: atom {ids[0]} of group fluid is "
                                      f"{high - above_low[2]:.6g} below the top of wall group wall at step 0")
        assert f"wall top z = {high:.8g});" in messages[0]
    else:
        assert messages[0].startswith(f"ERROR: Fix pfsph/check: atom {ids[1]} of group fluid is "
                                      f"{0.4:.6g} below the top of wall group wall at step 0")
        assert f"wall top z = {high:.8g}, local);" in messages[0]


# ---------------------------------------------------------------------------- dt


def test_collapsing_time_step_is_named_with_its_step_and_limit(tmp_path):
    run = drop_run(tmp_path, "collapse", steps=200)
    messages = failed(run)
    thermo = run.thermo()
    dt = thermo["Dt"]
    threshold = 0.01 * dt[0]
    # the check at step m sees the dt fix pfsph/dt chose at the end of step m - 1
    below = np.flatnonzero(dt < threshold)
    assert below.size and below[0] == len(dt) - 1, "the run should stop at the step after dt fell"
    assert below[0] > 20, "dt should shrink over many steps"
    step = int(thermo["Step"][below[0]]) + 1
    assert len(messages) == 1
    assert messages[0].startswith(
        f"ERROR: Fix pfsph/check: time step collapsed at step {step}: dt = {dt[below[0]]:.6g} is below "
        f"{threshold:.6g} (dt collapse 0.01 x the first step's dt {dt[0]:.6g}); fix pfsph/dt's ")
    assert re.search(r"limit binds: atom \d+ has the (largest \|a\||largest c \+ \|v\|) of group all, ", messages[0])


def test_dt_min_is_an_absolute_floor(tmp_path):
    run = drop_run(tmp_path, "dt_min")
    assert failed(run) == [
        "ERROR: Fix pfsph/check: time step collapsed at step 1: dt = 0.001 is below 0.002 (dt min 0.002); "
        "fix pfsph/dt's dtmax limit binds"
    ]


# ---------------------------------------------------------------------------- the command


@pytest.mark.parametrize("args, message", [
    ("dt", "Fix pfsph/check dt requires fix pfsph/dt"),
    ("finite bogus", "Unknown fix pfsph/check keyword 'bogus'"),
    ("density 40 30", "Fix pfsph/check density range needs lo < hi, not 40 30"),
    ("leak nowall", "Fix pfsph/check leak: group 'nowall' does not exist"),
    ("action maybe", "Fix pfsph/check action must be error or warn, not 'maybe'"),
    ("dt collapse 2", "Fix pfsph/check dt collapse factor must lie in (0, 1), not 2"),
])
def test_bad_arguments_are_named(tmp_path, args, message):
    run = drop_run(tmp_path, "arguments", args=args)
    assert run.returncode != 0
    assert f"ERROR: {message}" in run.stdout


def test_warnings_come_once_per_new_count(tmp_path):
    """action warn: the same two atoms inside the wall give one warning in a run of 20 steps."""
    z = FLAT_TOP - 1.5 * SPACING
    ids, _ = wall_scene(tmp_path / "scene.data", lambda x: FLAT_TOP,
                        extra=[(SPACING, SPACING, z), (3 * SPACING, 3 * SPACING, z)])
    run = leak_run(tmp_path, "leak", check=True, leakkw="action warn", steps=20)
    messages = check_messages(run)
    assert len(messages) == 1 and messages[0].startswith(f"WARNING: Fix pfsph/check: atom {ids[0]} ")
    assert "; 2 atom(s) of group fluid more than depth 0.2 below it" in messages[0]


# ---------------------------------------------------------------------------- the sessile deck

#: the demo's sessile drop (pfsph demo) at smoke size: its parameters, fewer steps
SMOKE = {"slist": 0.06, "wall": "constant", "eq": 100, "ramp": 600, "settle": 300, "hold": 300,
         "maxchunks": 1, "every": 100, "prefix": "smoke"}


def sessile_scene(path, inside=False):
    """The demo's scene (R = 2 h on a 12 x 12 h wall); with ``inside``, one more fluid particle in the wall."""
    from pfsph import scene
    from pfsph.scene.core import FLUID, Scene

    wall = scene.flat_wall(12.0, 12.0, thickness=1.0, lz=10.0)
    placed = scene.place_droplet(wall, scene.droplet(radius=2.0, placement="lattice"), gap=0.5)
    if inside:
        # between columns, halfway between the second and third layers
        a = wall.metadata["parameters"]["layer_spacing"]
        nx, ny = wall.metadata["parameters"]["grid"]
        point = [[12.0 / nx, 12.0 / ny, wall.metadata["wall_top"] - 1.5 * a]]
        placed = Scene(np.vstack([placed.positions, point]), np.append(placed.types, FLUID), placed.box,
                       masses=placed.masses, surface=placed.surface, density=placed.density)
    placed.write(path)
    return placed


def sessile_run(tmp_path, **variables):
    deck = (REPO / "inputs" / "sessile_drop.lmp").read_text()
    params = {"params": REPO / "inputs" / "params_calibrated.lmp", "inputs": REPO / "inputs", "data": "sessile.data",
              **SMOKE, **variables}
    return run_lammps(deck, tmp_path, vars=params, check=False, timeout=300)


def test_sessile_deck_runs_with_its_checks_on_and_silent(tmp_path):
    sessile_scene(tmp_path / "sessile.data")
    run = sessile_run(tmp_path)
    run.check_returncode()
    # the deck's two check fixes ran (LAMMPS echoes the commands an if executes)
    assert re.search(r"^fix +check fluid pfsph/check finite density lost dt$", run.log, re.M)
    assert re.search(r"^fix +leakcheck fluid pfsph/check leak wall action warn$", run.log, re.M)
    assert check_messages(run) == []
    assert "STAGE END s_sf = 0.06" in run.log


@pytest.mark.parametrize("check", ["yes", "no"])
def test_sessile_deck_leak_monitor_warns_about_fluid_in_the_wall(tmp_path, check):
    placed = sessile_scene(tmp_path / "sessile.data", inside=True)
    run = sessile_run(tmp_path, check=check, eq=0, ramp=20, settle=20, hold=20)
    run.check_returncode()
    messages = check_messages(run)
    if check == "no":
        assert messages == []
        assert not re.search(r"^fix +(check|leakcheck) ", run.log, re.M)
        return
    assert len(messages) == 1
    assert messages[0].startswith(f"WARNING: Fix pfsph/check: atom {len(placed.types)} of group fluid is ")
    assert " below the top of wall group wall at step 0 " in messages[0]


def test_sessile_deck_rejects_a_bad_check_value(tmp_path):
    sessile_scene(tmp_path / "sessile.data")
    run = sessile_run(tmp_path, check="maybe")
    assert run.returncode != 0
    assert "ERROR: check = maybe: use yes or no" in run.stdout


def test_sessile_deck_passes_the_wall_repulsion_to_pair_coeff(tmp_path):
    """-var rep F0 -var rrep rc reach pair_coeff 1 2 (default: F0 = 0, off); a bad rc is named."""
    sessile_scene(tmp_path / "sessile.data")
    short = dict(eq=0, ramp=20, settle=20, hold=20, data=tmp_path / "sessile.data")
    run = sessile_run(tmp_path / "on", rep=10, rrep=0.25, **short)
    run.check_returncode()
    assert re.search(r"^pair_coeff +1 2 0\.0 1\.0 repulsion 10 0\.25$", run.log, re.M)
    assert "STAGE END s_sf = 0.06" in run.log
    default = sessile_run(tmp_path / "default", **short)
    default.check_returncode()
    assert re.search(r"^pair_coeff +1 2 0\.0 1\.0 repulsion 0 0\.25$", default.log, re.M)
    bad = sessile_run(tmp_path / "bad", rep=10, rrep=1.5, **short)
    assert bad.returncode != 0
    assert "repulsion cutoff rc must be in (0, h] = (0, 1] (a distance), not 1.5" in bad.output
