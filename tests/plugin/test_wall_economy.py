"""The wall economy (``fix pfsph/wall/active``, ``inputs/sliding_drop.lmp -var economy yes``).

With the economy only wall atoms within reach of the fluid are binned, listed and sent as ghosts
(``atom_modify first active``, ``neigh_modify include active``, ``comm_modify group active``; the
fix rewrites which wall atoms belong to group ``active`` on every rebuild).  The fluid must not
notice:

* (a) a drop landing on and sliding down a 24 x 12 h wall (16,810 wall particles, 555 fluid, 500
  steps of the real deck): fluid positions and velocities with and without the economy agree to
  1e-10, for the constant-density wall (calibrated set) and the summed wall (the paper's set).
  Why this wall tests the mechanism although it is small: the drop moves (it lands, then slides
  downhill), the lists are rebuilt every ~10 steps, and at every rebuild most of the wall is left
  out while wall atoms join and (constant wall) leave the active group (the test asserts all of
  it from the deck's WALL ECONOMY line); a larger wall would only add inactive atoms.  The
  summed wall's active zone reaches 2.1 h + up to 1.1 h of cell beyond the drop, too far for
  atoms to leave it on this wall in 500 steps: there the test asks only that atoms join;
* (b) forces, densities and pressures of every fluid particle after ``run 0`` agree to 1e-12
  (and the densities of the wall atoms next to the fluid, summed wall); a negative control,
  the economy's three LAMMPS commands without the fix, loses the fluid-wall pairs and fails the
  same comparison by far;
* (c) 2 MPI ranks with the economy give the 1-rank trajectory to 1e-10 (the box splits in x
  through the drop: fluid atoms on one rank activate wall atoms on the other, starting from a data
  file, when there are no ghost atoms yet);
* (d) every input error of the fix stops the run with its message;
* (e) the wall store (``store yes``, ``-var wallstore yes``): wall atoms far from the fluid leave
  LAMMPS's atom arrays and come back before the fluid reaches them.  The same 500 steps agree with
  the run without the economy to 1e-10 for both walls, while atoms really go into the store and
  come back during the run (the deck's WALL ECONOMY line); 2 MPI ranks give the 1-rank trajectory;
  a restart file written mid-run holds every wall atom and a run resumed from it gives the
  uninterrupted run's positions; write_data after a run holds every atom; the store's input
  errors.  Negative controls: a wall that keeps only the atoms within reach of the drop at the
  start (what a store that never gave atoms back would leave) fails the trajectory comparison by
  far, and a restart file read without the stored atoms would fail the ID check.

Full-precision positions come from the deck's restart file at the last step (the deck's dump has
8 digits), written out by a two-line reader deck (``tests/decks/read_restart.lmp``).  The step-0 runs
are ``tests/decks/step0.lmp`` with ``wall_economy_step0.lmp``; the input errors break
``tests/decks/wall_economy_errors.lmp`` one piece at a time through ``-var``.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import STEP0, compare_fluid, deck, model, read_dump, run_lammps

from pfsph import scene
from pfsph.decks import find_deck, include_path
from pfsph.params import S_SF_FOR_PAPER_THETA

DECK = find_deck("sliding_drop.lmp")
TOL_TRAJECTORY = 1e-10
TOL_FORCES = 1e-12
STEPS = 500

# the drop lands (s_sf and the landing gravity ramp), settles briefly, then slides downhill at 90 deg
# under g = 0.02, about 180 times the paper's, so that it moves in 500 steps
SLIDE = {"alpha": 90, "g": 0.02, "mu": 0.03, "eq": 10, "land": 50, "settle": 40, "hold": 0,
         "tilt": 50, "steps": 350, "every": 50, "restart_every": STEPS}
BOX = (24.0, 12.0)

ECONOMY_RE = re.compile(r"^WALL ECONOMY: (\d+) of (\d+) wall atoms active at the end, reach (\S+) h; "
                        r"(\d+) rebuilds, (\d+) wall atoms joined and (\d+) left", re.M)
SETUP_RE = re.compile(r"^fix pfsph/wall/active: wall density (\w+), reach (\S+): (\d+) of (\d+) wall atoms",
                      re.M)
STORE_RE = re.compile(r"; (\d+) went into the wall store and (\d+) came back \((\d+) as the fluid neared "
                      r"them\), at most (\d+) stored at once", re.M)
DONE_RE = re.compile(r"^SLIDING DONE at step (\d+) .*x_cm = (\S+) h", re.M)

READ_RESTART = deck("read_restart.lmp")


@pytest.fixture(scope="module")
def slide_data(tmp_path_factory):
    """A lattice drop of R = 1.5 h resting on a flat 24 x 12 h wall."""
    path = tmp_path_factory.mktemp("scene") / "slide.data"
    scene.place_droplet(scene.flat_wall(*BOX), scene.droplet(radius=1.5)).write(path)
    return path


def run_slide(folder, data, economy, params="calibrated", nprocs=1, wallstore="no", **more):
    """The deck for 500 steps; returns (log text, fluid-and-wall frame of the last step)."""
    variables = {**SLIDE, "data": data, "economy": economy, "wallstore": wallstore,
                 "params": include_path(params), "inputs": DECK.parent, **more}
    run = run_lammps(DECK.read_text(), folder, nprocs=nprocs, vars=variables, name="slide.lmp",
                     timeout=300)
    return run.log, read_restart(folder, f"slide.{STEPS}.restart")


def read_restart(folder, name):
    """Every atom of a restart file, at full precision."""
    restart = folder / name
    assert restart.is_file(), f"no restart file {name}"
    out = f"{restart.stem}.txt"
    run_lammps(READ_RESTART, folder, vars={"restart": restart.name, "out": out})
    return read_dump(folder / out)


# ----------------------------------------------------------------------------- (a) trajectories

@pytest.fixture(scope="module", params=["calibrated", "paper"])
def slide_pair(request, slide_data, tmp_path_factory):
    """The same 500 steps with and without the economy, and with the economy and the wall store,
    for one model set."""
    base = tmp_path_factory.mktemp(f"slide-{request.param}")
    yes = run_slide(base / "yes", slide_data, "yes", request.param)
    no = run_slide(base / "no", slide_data, "no", request.param)
    store = run_slide(base / "store", slide_data, "yes", request.param, wallstore="yes")
    return request.param, yes, no, store


@pytest.mark.slow
def test_trajectories_agree_with_and_without_the_economy(slide_pair):
    params, (log_yes, last_yes), (log_no, last_no), _ = slide_pair
    pos, vel = compare_fluid(last_yes, last_no)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (params, pos, vel)
    # the two runs also passed the same simulated time (the time step adapts to the fluid)
    t_yes = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_yes).group(1))
    t_no = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_no).group(1))
    assert t_yes == pytest.approx(t_no, rel=TOL_TRAJECTORY)
    assert ECONOMY_RE.search(log_no) is None  # economy = no really ran without it
    assert STORE_RE.search(log_yes).groups() == ("0", "0", "0", "0")  # wallstore = no: nothing stored


@pytest.mark.slow
def test_the_drop_moves_lists_are_rebuilt_and_wall_atoms_switch(slide_pair):
    params, (log_yes, last_yes), _, _ = slide_pair
    setup = SETUP_RE.search(log_yes)
    end = ECONOMY_RE.search(log_yes)
    assert setup and end, "the deck printed no wall economy lines"
    assert setup.group(1) == ("constant" if params == "calibrated" else "summed")
    active_end, nwall, reach, rebuilds, joined, left = (float(g) for g in end.groups())
    active_start = int(setup.group(3))
    assert nwall == np.count_nonzero(last_yes["type"] == 2)
    # reach = cutoff + skin (the decks' 0.1 h, inputs/start_or_resume.lmp), one more support for the
    # summed wall
    assert reach == pytest.approx(1.1 if params == "calibrated" else 2.1)
    assert rebuilds >= 30
    assert joined > active_start  # wall atoms joined after the first setup
    if params == "calibrated":
        # and others left behind the drop; the summed wall's reach (2.1 h) is too long for that
        # on this wall in 500 steps
        assert left > 0
        assert active_end < 0.4 * nwall  # most of the wall stayed out of the lists
    else:
        assert active_end < 0.9 * nwall
    # the drop slid downhill (+x) from the box centre
    x_end = float(DONE_RE.search(log_yes).group(2))
    assert x_end - BOX[0] / 2 > 0.4


# ----------------------------------------------------------------------------- (b) step-0 forces

#: the fluid-wall strength of the step-0 runs: the calibrated s_sf for the paper's 80 degrees
S_SF = S_SF_FOR_PAPER_THETA[80.0]
#: tests/decks/step0.lmp's setup: -var mode yes (the economy), cut (its three commands alone), no
STEP0_SETUP = deck("wall_economy_step0.lmp")


@pytest.fixture(scope="module")
def step0_data(tmp_path_factory):
    """A drop of R = 1.2 h resting on a 12 x 10 h wall."""
    path = tmp_path_factory.mktemp("step0") / "drop.data"
    scene.place_droplet(scene.flat_wall(12.0, 10.0), scene.droplet(radius=1.2)).write(path)
    return path


def step0_box(data):
    """Periodic box lengths in x and y of a data file."""
    text = data.read_text()
    lx = [float(v) for v in re.search(r"^(\S+) (\S+) xlo xhi", text, re.M).groups()]
    ly = [float(v) for v in re.search(r"^(\S+) (\S+) ylo yhi", text, re.M).groups()]
    return lx[1] - lx[0], ly[1] - ly[0]


def wall_near_fluid(frame, box, h=1.0):
    """Wall atoms closer than h to a fluid atom (minimum image in x and y)."""
    pos = frame.vec("x", "y", "z")
    fluid, wall = pos[frame["type"] == 1], pos[frame["type"] == 2]
    near = np.zeros(len(wall), bool)
    for p in fluid:
        d = wall - p
        for k in (0, 1):
            d[:, k] -= box[k] * np.round(d[:, k] / box[k])
        near |= (d**2).sum(axis=1) < h * h
    out = np.zeros(len(pos), bool)
    out[np.flatnonzero(frame["type"] == 2)[near]] = True
    return out


def step0(folder, data, params, mode, nprocs=1):
    run_lammps(STEP0, folder, nprocs=nprocs,
               vars={"ssf": S_SF, "setup": STEP0_SETUP, "mode": mode, "data": data, **model(params)})
    return read_dump(folder / "forces.txt")


@pytest.mark.parametrize("params", ["calibrated", "paper"])
def test_step0_forces_and_densities_agree(tmp_path, step0_data, params):
    ref = step0(tmp_path / "no", step0_data, params, "no")
    eco = step0(tmp_path / "yes", step0_data, params, "yes")
    cut = step0(tmp_path / "cut", step0_data, params, "cut")
    fluid = ref["type"] == 1
    fscale = max(np.abs(ref[k][fluid]).max() for k in ("fx", "fy", "fz"))

    def errors(other, rows):
        force = max(np.abs(other[k][rows] - ref[k][rows]).max() for k in ("fx", "fy", "fz")) / fscale
        rho = np.abs(other["f_dens[1]"][rows] - ref["f_dens[1]"][rows]).max() / np.abs(ref["f_dens[1]"][rows]).max()
        pressure = np.abs(other["f_dens[2]"][rows] - ref["f_dens[2]"][rows]).max() / \
            np.abs(ref["f_dens[2]"][rows]).max()
        return force, rho, pressure

    assert max(errors(eco, fluid)) < TOL_FORCES
    # the wall atoms within h of the fluid, whose densities the fluid uses: equal too
    near = wall_near_fluid(ref, step0_box(step0_data))
    assert np.count_nonzero(near) > 100
    assert np.abs(eco["f_dens[1]"][near] - ref["f_dens[1]"][near]).max() < TOL_FORCES * ref["f_dens[1]"].max()
    # negative control: the include/first/comm commands alone drop the fluid-wall pairs
    force, rho, _ = errors(cut, fluid)
    assert force > 1e-3 and rho > 1e-3


def test_constant_wall_keeps_its_density_outside_the_lists(tmp_path, step0_data):
    """Inactive constant-density wall atoms report the constant density and its pressure."""
    ref = step0(tmp_path / "no", step0_data, "calibrated", "no")
    eco = step0(tmp_path / "yes", step0_data, "calibrated", "yes")
    wall = ref["type"] == 2
    for col in ("f_dens[1]", "f_dens[2]"):
        assert np.array_equal(eco[col][wall], ref[col][wall])


# ----------------------------------------------------------------------------- (c) 2 ranks

def test_two_ranks_with_the_economy_equal_one(tmp_path, slide_data):
    log1, one = run_slide(tmp_path / "one", slide_data, "yes")
    log2, two = run_slide(tmp_path / "two", slide_data, "yes", nprocs=2)
    assert re.search(r"2 by 1 by 1 MPI processor grid", log2)
    pos, vel = compare_fluid(two, one)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (pos, vel)
    # the active sets are the same (a global grid): the same count at the end
    assert ECONOMY_RE.search(log1).group(1) == ECONOMY_RE.search(log2).group(1)


def test_step0_two_ranks_summed_wall(tmp_path, step0_data):
    ref = step0(tmp_path / "no", step0_data, "paper", "no")
    two = step0(tmp_path / "two", step0_data, "paper", "yes", nprocs=2)
    fluid = ref["type"] == 1
    fscale = max(np.abs(ref[k][fluid]).max() for k in ("fx", "fy", "fz"))
    assert max(np.abs(two[k][fluid] - ref[k][fluid]).max() for k in ("fx", "fy", "fz")) < TOL_FORCES * fscale


# ----------------------------------------------------------------------------- (d) errors

ERRDECK = deck("wall_economy_errors.lmp")

# deck variables -> the message of the first ERROR line (every default gives the working deck)
ERRORS = [
    ({"fix": "wall pfsph/wall/active"}, "expected 'fix ID WALLGROUP pfsph/wall/active FLUIDGROUP"),
    ({"fix": "wall pfsph/wall/active drop"}, "fluid group 'drop' does not exist"),
    ({"fix": "wall pfsph/wall/active wall"}, "the fluid group 'wall' is the wall group"),
    ({"fix": "all pfsph/wall/active fluid"}, "the wall group cannot be 'all'"),
    ({"fix": "wall pfsph/wall/active fluid margin -1"}, "margin must be a finite number >= 0, not -1"),
    ({"fix": "wall pfsph/wall/active fluid margin"}, "keyword margin needs a value"),
    ({"fix": "wall pfsph/wall/active fluid sort -5"}, "sort must be >= 0 steps (0: no sorting), not -5"),
    ({"fix": "wall pfsph/wall/active fluid sort"}, "keyword sort needs a value"),
    ({"fix": "wall pfsph/wall/active fluid skin 0.1"}, "Unknown fix pfsph/wall/active keyword 'skin'"),
    ({"fix2": "yes"}, "Only one fix pfsph/wall/active"),
    # the fix before the others, so that its init() speaks first
    ({"pair": "zero", "fixat": "before"}, "Fix pfsph/wall/active requires pair_style pfsph"),
    ({"economy": "no"}, "needs 'atom_modify first GROUP'"),
    ({"first": "fluid"}, "the atom_modify first group 'fluid' must be a group of its own"),
    ({"include": "no"}, "needs 'neigh_modify include active'"),
    ({"commgroup": "no"}, "needs 'comm_modify group active'"),
    ({"active": "id 1"}, "atoms outside the wall group wall are not in the atom_modify first group"),
    ({"fix": "other pfsph/wall/active wall"}, "are in both the wall group other and the fluid group wall"),
    ({"nve": "all"}, "fix nve (nve) moves"),
]


def run_error_deck(tmp_path, data, nprocs=1, check=True, **change):
    """The error deck with the deck variables ``change`` on ``data`` (calibrated set)."""
    return run_lammps(ERRDECK, tmp_path, nprocs=nprocs, vars={"data": data, **model("calibrated"), **change},
                      check=check)


@pytest.fixture(scope="module")
def error_data(tmp_path_factory):
    path = tmp_path_factory.mktemp("errors") / "drop.data"
    scene.place_droplet(scene.flat_wall(6.0, 6.0), scene.droplet(radius=1.0)).write(path)
    return path


def test_the_good_error_deck_runs(tmp_path, error_data):
    """The deck the error cases break runs as it is (each error below comes from one change)."""
    run = run_error_deck(tmp_path, error_data)
    assert SETUP_RE.search(run.log)


def assert_first_error(tmp_path, error_data, change, message):
    """The error deck with ``change`` fails, and its first ERROR line holds ``message``."""
    run = run_error_deck(tmp_path, error_data, check=False, **change)
    assert run.returncode != 0
    errors = [ln for ln in run.output.splitlines() if ln.startswith("ERROR")]
    assert errors and message in errors[0], errors[:1]


@pytest.mark.parametrize("change, message", ERRORS, ids=[m[:40] for _, m in ERRORS])
def test_errors(tmp_path, error_data, change, message):
    assert_first_error(tmp_path, error_data, change, message)


def test_triclinic_box_is_refused(tmp_path, error_data):
    run = run_error_deck(tmp_path, error_data, check=False, triclinic="yes")
    assert run.returncode != 0 and "requires an orthogonal simulation box" in run.output


def test_deck_refuses_an_unknown_economy(tmp_path, slide_data):
    variables = {**SLIDE, "data": slide_data, "economy": "maybe", "params": include_path("calibrated"),
                 "inputs": DECK.parent}
    run = run_lammps(DECK.read_text(), tmp_path, vars=variables, check=False)
    assert run.returncode != 0 and "ERROR: economy must be yes or no, not maybe" in run.output


# ----------------------------------------------------------------------------- (e) the wall store

def wall_ids(frame):
    return np.sort(frame["id"][frame["type"] == 2])


def data_ids(path, atom_type):
    """IDs of the atoms of one type in a data file (Atoms section)."""
    lines = path.read_text().splitlines()
    start = next(k for k, ln in enumerate(lines) if ln.startswith("Atoms"))
    ids = []
    for ln in lines[start + 2:]:
        words = ln.split()
        if not words:
            break
        if int(words[1]) == atom_type:
            ids.append(int(words[0]))
    return np.sort(np.array(ids))


def trim_wall(data, out, radius):
    """The data file without the wall atoms farther than `radius` (in x, y) from the box centre,
    where the drop sits: the wall a store would leave if it never gave atoms back."""
    lines = data.read_text().splitlines()
    start = next(k for k, ln in enumerate(lines) if ln.startswith("Atoms"))
    kept, k = [], start + 2
    while k < len(lines) and lines[k].split():
        w = lines[k].split()
        far = np.hypot(float(w[2]) - BOX[0] / 2, float(w[3]) - BOX[1] / 2) > radius
        if not (int(w[1]) == 2 and far):
            kept.append(lines[k])
        k += 1
    head = [re.sub(r"^\d+ atoms$", f"{len(kept)} atoms", ln) for ln in lines[:start + 2]]
    out.write_text("\n".join(head + kept + lines[k:]) + "\n")
    return out


@pytest.mark.slow
def test_trajectories_agree_with_the_wall_store(slide_pair, slide_data, tmp_path):
    params, _, (log_no, last_no), (log_st, last_st) = slide_pair
    pos, vel = compare_fluid(last_st, last_no)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (params, pos, vel)
    t_st = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_st).group(1))
    t_no = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_no).group(1))
    assert t_st == pytest.approx(t_no, rel=TOL_TRAJECTORY)
    # atoms went into the store and came back during the run, not only at the ends of the runs
    nwall = int(ECONOMY_RE.search(log_st).group(2))
    stored, back, neared, peak = (int(g) for g in STORE_RE.search(log_st).groups())
    assert stored > 0 and back == stored and neared > 0, (stored, back, neared)
    assert 0.3 * nwall < peak < nwall
    # LAMMPS held fewer atoms during the run; the restart file of the last step holds them all
    atoms = [int(row.split()[3]) for row in re.findall(r"^\s+\d+\s+\S+\s+\S+\s+\d+\s+.*$", log_st, re.M)]
    assert min(atoms) < len(last_no["id"])
    assert np.array_equal(wall_ids(last_st), wall_ids(last_no))
    # negative control: without the wall atoms the drop reaches only during the run (those
    # farther than 2 h from its axis at the start) the same comparison fails by far
    trimmed = trim_wall(slide_data, tmp_path / "trimmed.data", 2.0)
    _, last_cut = run_slide(tmp_path / "cut", trimmed, "no", params)
    a, b = (last_cut["type"] == 1), (last_no["type"] == 1)
    assert np.array_equal(last_cut["id"][a], last_no["id"][b])
    pos = max(np.abs(last_cut[k][a] - last_no[k][b]).max() for k in "xyz") / max(np.abs(last_no[k][b]).max() for k in "xyz")
    assert pos > 1e-6, pos


@pytest.mark.slow
def test_two_ranks_with_the_wall_store_equal_one(slide_pair, slide_data, tmp_path):
    params, _, _, (log1, one) = slide_pair
    log2, two = run_slide(tmp_path / "two", slide_data, "yes", params, nprocs=2, wallstore="yes")
    assert re.search(r"2 by 1 by 1 MPI processor grid", log2)
    pos, vel = compare_fluid(two, one)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (pos, vel)
    assert int(STORE_RE.search(log2).group(3)) > 0
    assert np.array_equal(wall_ids(two), wall_ids(one))


def test_a_run_resumed_with_the_wall_store_follows_the_uninterrupted_one(tmp_path, slide_data):
    """Restart files every 250 steps: the one of step 250 holds every wall atom, and the run
    resumed from it ends where the uninterrupted run ends (both with the store)."""
    # inviscid: with viscosity a restart is no exact continuation even without the store (the setup
    # of a run uses full-step velocities, tests/plugin/test_restart_adapt.py)
    log_a, last_a = run_slide(tmp_path, slide_data, "yes", wallstore="yes", restart_every=250, mu=0.0)
    mid = read_restart(tmp_path, "slide.250.restart")
    assert np.array_equal(wall_ids(mid), data_ids(slide_data, 2))
    # at step 200 (thermo) LAMMPS held only part of the wall: a file of the held atoms would fail
    held = re.search(r"^\s+200\s+\S+\s+\S+\s+(\d+)\s", log_a, re.M)
    assert int(held.group(1)) < len(mid["id"])
    variables = {**SLIDE, "data": slide_data, "economy": "yes", "wallstore": "yes", "restart_every": 250, "mu": 0.0,
                 "params": include_path("calibrated"), "inputs": DECK.parent, "restart": "slide.250.restart",
                 "prefix": "resumed"}
    resumed = run_lammps(DECK.read_text(), tmp_path, vars=variables, name="resume.lmp", timeout=300)
    assert "sliding drop: start at step 250" in resumed.log
    last_b = read_restart(tmp_path, f"resumed.{STEPS}.restart")
    pos, vel = compare_fluid(last_b, last_a)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (pos, vel)
    assert np.array_equal(wall_ids(last_b), data_ids(slide_data, 2))
    assert int(STORE_RE.search(resumed.log).group(1)) > 0


#: the error deck run for 20 steps with thermo every 5 (step, atoms, stored atoms), then write_data after.data
STORE_RUN = {"steps": 20, "thermo": "yes", "write": "yes"}


def test_write_data_after_a_run_with_the_wall_store_holds_every_atom(tmp_path, slide_data):
    run = run_error_deck(tmp_path, slide_data, **STORE_RUN, fix="wall pfsph/wall/active fluid store yes keep other")
    rows = [ln.split() for ln in run.log.splitlines() if re.match(r"^\s+(5|10|15)\s+\d+\s+\d+\s*$", ln)]
    total = len(data_ids(slide_data, 1)) + len(data_ids(slide_data, 2))
    # keep other (= the whole wall): nothing is stored
    assert rows and all(int(r[1]) == total and int(r[2]) == 0 for r in rows)
    run = run_error_deck(tmp_path, slide_data, **STORE_RUN, fix="wall pfsph/wall/active fluid store yes")
    rows = [ln.split() for ln in run.log.splitlines() if re.match(r"^\s+(5|10|15)\s+\d+\s+\d+\s*$", ln)]
    assert rows and all(int(r[1]) + int(r[2]) == total and int(r[2]) > 0 for r in rows)
    after = tmp_path / "after.data"
    assert re.search(rf"^{total} atoms$", after.read_text(), re.M)
    for atom_type in (1, 2):
        assert np.array_equal(data_ids(after, atom_type), data_ids(slide_data, atom_type))


def test_stored_atoms_come_back_after_the_sub_domains_moved(tmp_path, slide_data):
    """2 ranks, fix balance moving the cut in x during the run: stored atoms whose position another
    rank owns by the end come back there (sent to all ranks, created by the owner)."""
    # the weight makes the atoms at x < 6 h heavy: at the setup, with the whole wall held, the cut
    # goes to low x; once the wall there is stored it goes back towards 12 h, and the stored atoms
    # between the two cuts then belong to the other rank
    # (-var balance yes: variable w atom 1+20*(x<6), fix balance ... weight var w out cuts.txt)
    run = run_error_deck(tmp_path, slide_data, nprocs=2, **STORE_RUN, fix="wall pfsph/wall/active fluid store yes",
                         balance="yes")
    assert re.search(r"2 by 1 by 1 MPI processor grid", run.log)
    # the x of node 2 (the cut) in every frame of fix balance's mesh file
    lines = (tmp_path / "cuts.txt").read_text().splitlines()
    cuts = [float(lines[k + 2].split()[2]) for k, ln in enumerate(lines) if ln.startswith("ITEM: NODES")]
    after = tmp_path / "after.data"
    for atom_type in (1, 2):
        assert np.array_equal(data_ids(after, atom_type), data_ids(slide_data, atom_type))
    assert len(cuts) >= 2 and cuts[0] < 6.0 and max(cuts) - cuts[0] > 4.0, cuts


def test_the_wall_store_needs_the_setup_of_each_run(tmp_path, slide_data):
    run = run_error_deck(tmp_path, slide_data, check=False, steps=5, again="yes",
                         fix="wall pfsph/wall/active fluid store yes")
    assert run.returncode != 0 and "'run ... pre no' is not possible" in run.output


STORE_ERRORS = [
    ({"fix": "wall pfsph/wall/active fluid store maybe"}, "store must be yes or no, not 'maybe'"),
    ({"fix": "wall pfsph/wall/active fluid store"}, "keyword store needs a value"),
    ({"fix": "wall pfsph/wall/active fluid store yes keep nowhere"}, "keep group 'nowhere' does not exist"),
    ({"fix": "wall pfsph/wall/active fluid store yes keep"}, "keyword keep needs a group"),
    ({"fix": "wall pfsph/wall/active fluid keep other"}, "keep other needs store yes"),
    ({"fix": "wall pfsph/wall/active fluid store yes", "deform": "yes"},
     "store yes needs a box that no fix deform changes"),
]


@pytest.mark.parametrize("change, message", STORE_ERRORS, ids=[m[:40] for _, m in STORE_ERRORS])
def test_wall_store_errors(tmp_path, error_data, change, message):
    assert_first_error(tmp_path, error_data, change, message)


def test_the_stability_scan_reads_a_wall_store_log():
    """With the store the Atoms column counts held atoms: its falls are no lost atoms there."""
    from pfsph.lammps_log import scan_log_text

    table = ("   Step          Time          Atoms   \n         0   0   17365\n        50   1.0   4384\n"
             "Loop time of 1.0 on 1 procs for 50 steps with 17365 atoms\n")
    assert scan_log_text(table).lost == ["step 50: Atoms fell from 17365 to 4384"]
    store = "fix pfsph/wall/active: store yes: wall atoms far from the fluid leave the atom arrays\n"
    assert scan_log_text(store + table).lost == []


def test_deck_refuses_an_unknown_wallstore(tmp_path, slide_data):
    variables = {**SLIDE, "data": slide_data, "wallstore": "maybe", "params": include_path("calibrated"),
                 "inputs": DECK.parent}
    run = run_lammps(DECK.read_text(), tmp_path, vars=variables, check=False)
    assert run.returncode != 0 and "ERROR: wallstore must be yes or no, not maybe" in run.output


# ----------------------------------------------------------------------------- the measurement driver

LOG = """Loop time of 2.5 on 1 procs for 200 steps with 472910 atoms

Performance: 1.0 tau/day
80.0% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.0        | 1.25       | 1.5        |   0.0 | 50.00
Neigh   | 0.1        | 0.1        | 0.1        |   0.0 |  4.00
Comm    | 0.05       | 0.05       | 0.05       |   0.0 |  2.00
Output  | 0.0        | 0.0        | 0.0        |   0.0 |  0.00
Modify  | 1.0        | 1.0        | 1.0        |   0.0 | 40.00
Other   |            | 0.1        |            |       |  4.00

Neighbor list builds = 11
WALL ECONOMY: 1651 of 471975 wall atoms active at the end, reach 1.2 h; 12 rebuilds, 1900 wall atoms joined and 249 left the active group
"""


def test_driver_reads_the_log():
    from pfsph import bench_wall

    got = bench_wall.parse_log(LOG)
    assert got["loop_s"] == 2.5 and got["steps"] == 200 and got["cpu_pct"] == 80.0
    assert got["pair_s"] == 1.25 and got["modify_s"] == 1.0 and got["other_s"] == 0.1
    assert got["builds"] == 11 and got["active_wall"] == 1651


def test_driver_shares_are_taken_within_rounds(tmp_path):
    """share = (t_wall - t_free) / t_wall per round, median over rounds; speed-up no / yes."""
    from pfsph import bench_wall

    rows = []
    for rnd, (no, yes, free) in enumerate([(50.0, 5.0, 4.0), (60.0, 6.0, 4.5), (55.0, 4.4, 4.4)]):
        for variant, ms in (("no", no), ("yes", yes), ("free", free)):
            rows.append({"set": "size", "radius": "1.77", "lx": "128", "ly": "64", "fluid": "935",
                         "wall": "471975" if variant != "free" else "0", "variant": variant, "round": str(rnd),
                         "ms_per_step": str(ms), "cpu_pct": "50.0", "builds": "10", "active_wall": "1651"})
    (row,) = bench_wall.summarise(rows)
    assert row["share_yes"]["median"] == pytest.approx(0.2)  # rounds: 0.2, 0.25, 0.0
    assert row["share_yes"]["min"] == pytest.approx(0.0) and row["share_yes"]["max"] == pytest.approx(0.25)
    assert row["speedup"]["median"] == pytest.approx(10.0)
    # the CPU basis scales every run by its CPU share: equal shares here
    assert bench_wall.summarise(rows, "cpu")[0]["ms"]["no"]["median"] == pytest.approx(27.5)
    assert row["share_store"] is None and row["speedup_store"] is None
    # the store variant: its share and the economy / store ratio, within rounds
    for rnd, ms in enumerate((4.0, 5.0, 4.4)):
        rows.append({**rows[3 * rnd + 1], "variant": "store", "ms_per_step": str(ms)})
    (row,) = bench_wall.summarise(rows)
    assert row["share_store"]["median"] == pytest.approx(0.0)  # rounds: 0.0, 0.1, 0.0
    assert row["speedup_store"]["median"] == pytest.approx(1.2)  # 5 / 4, 6 / 5, 4.4 / 4.4
    assert "economy + store" in bench_wall.format_table([row])
    assert bench_wall.parse_log(LOG + "; 1 went into the wall store and 1 came back (0 as the fluid neared "
                                "them), at most 468131 stored at once\n")["stored_peak"] == 468131
    path = tmp_path / "w.csv"
    bench_wall.write_rows(path, rows, bench_wall.CSV_FIELDS)
    assert bench_wall.main(["--plot-only", str(path), "--plot", str(tmp_path / "w.png")]) == 0
    assert (tmp_path / "w.png").stat().st_size > 1000
