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
  summed wall's active zone reaches 2.2 h + up to 1.1 h of cell beyond the drop, too far for
  atoms to leave it on this wall in 500 steps: there the test asks only that atoms join;
* (b) forces, densities and pressures of every fluid particle after ``run 0`` agree to 1e-12
  (and the densities of the wall atoms next to the fluid, summed wall); a negative control,
  the economy's three LAMMPS commands without the fix, loses the fluid-wall pairs and fails the
  same comparison by far;
* (c) 2 MPI ranks with the economy give the 1-rank trajectory to 1e-10 (the box splits in x
  through the drop: fluid atoms on one rank activate wall atoms on the other, starting from a data
  file, when there are no ghost atoms yet);
* (d) every input error of the fix stops the run with its message.

Full-precision positions come from the deck's restart file at the last step (the deck's dump has
8 digits), written out by a two-line reader deck.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import read_dump, run_lammps, step0_deck

from pfsph import scene
from pfsph.params import include_path
from pfsph.run import find_deck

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
DONE_RE = re.compile(r"^SLIDING DONE at step (\d+) .*x_cm = (\S+) h", re.M)

READ_RESTART = """read_restart ${f}
write_dump all custom ${out} id type x y z ix iy iz vx vy vz modify format float %.17g sort id
"""


@pytest.fixture(scope="module")
def slide_data(tmp_path_factory):
    """A lattice drop of R = 1.5 h resting on a flat 24 x 12 h wall."""
    path = tmp_path_factory.mktemp("scene") / "slide.data"
    scene.place_droplet(scene.flat_wall(*BOX), scene.droplet(radius=1.5)).write(path)
    return path


def run_slide(folder, data, economy, params="calibrated", nprocs=1):
    """The deck for 500 steps; returns (log text, fluid-and-wall frame of the last step)."""
    variables = {**SLIDE, "data": data, "economy": economy, "params": include_path(params)}
    run = run_lammps(DECK.read_text(), folder, nprocs=nprocs, vars=variables, name="slide.lmp",
                     timeout=300)
    restart = folder / f"slide.{STEPS}.restart"
    assert restart.is_file(), f"no restart file at step {STEPS}"
    run_lammps(READ_RESTART, folder, vars={"f": restart.name, "out": "last.txt"}, name="read.lmp")
    return run.log, read_dump(folder / "last.txt")


def compare_fluid(a, b):
    """Largest |a - b| of fluid x, v over the largest |a| of each (image flags must be equal)."""
    fluid = a["type"] == 1
    assert np.array_equal(a["id"], b["id"]) and np.array_equal(a["type"], b["type"])
    for k in ("ix", "iy", "iz"):
        assert np.array_equal(a[k][fluid], b[k][fluid]), f"image flags {k} differ"
    pos = max(np.abs(a[k][fluid] - b[k][fluid]).max() for k in "xyz") / max(np.abs(a[k][fluid]).max() for k in "xyz")
    vel = max(np.abs(a[k][fluid] - b[k][fluid]).max() for k in ("vx", "vy", "vz")) / \
        max(np.abs(a[k][fluid]).max() for k in ("vx", "vy", "vz"))
    return pos, vel


# ----------------------------------------------------------------------------- (a) trajectories

@pytest.fixture(scope="module", params=["calibrated", "paper"])
def slide_pair(request, slide_data, tmp_path_factory):
    """The same 500 steps with and without the economy, for one model set."""
    base = tmp_path_factory.mktemp(f"slide-{request.param}")
    yes = run_slide(base / "yes", slide_data, "yes", request.param)
    no = run_slide(base / "no", slide_data, "no", request.param)
    return request.param, yes, no


def test_trajectories_agree_with_and_without_the_economy(slide_pair):
    params, (log_yes, last_yes), (log_no, last_no) = slide_pair
    pos, vel = compare_fluid(last_yes, last_no)
    assert pos < TOL_TRAJECTORY and vel < TOL_TRAJECTORY, (params, pos, vel)
    # the two runs also passed the same simulated time (the time step adapts to the fluid)
    t_yes = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_yes).group(1))
    t_no = float(re.search(r"SLIDING DONE at step \d+ time (\S+):", log_no).group(1))
    assert t_yes == pytest.approx(t_no, rel=TOL_TRAJECTORY)
    assert ECONOMY_RE.search(log_no) is None  # economy = no really ran without it


def test_the_drop_moves_lists_are_rebuilt_and_wall_atoms_switch(slide_pair):
    params, (log_yes, last_yes), _ = slide_pair
    setup = SETUP_RE.search(log_yes)
    end = ECONOMY_RE.search(log_yes)
    assert setup and end, "the deck printed no wall economy lines"
    assert setup.group(1) == ("constant" if params == "calibrated" else "summed")
    active_end, nwall, reach, rebuilds, joined, left = (float(g) for g in end.groups())
    active_start = int(setup.group(3))
    assert nwall == np.count_nonzero(last_yes["type"] == 2)
    # reach = cutoff + skin, one more support for the summed wall
    assert reach == pytest.approx(1.2 if params == "calibrated" else 2.2)
    assert rebuilds >= 30
    assert joined > active_start  # wall atoms joined after the first setup
    if params == "calibrated":
        # and others left behind the drop; the summed wall's reach (2.2 h) is too long for that
        # on this wall in 500 steps
        assert left > 0
        assert active_end < 0.4 * nwall  # most of the wall stayed out of the lists
    else:
        assert active_end < 0.9 * nwall
    # the drop slid downhill (+x) from the box centre
    x_end = float(DONE_RE.search(log_yes).group(2))
    assert x_end - BOX[0] / 2 > 0.4


# ----------------------------------------------------------------------------- (b) step-0 forces

STEP0 = step0_deck(0.035, extra="""if "${mode} != no" then &
  "group active union fluid" &
  "atom_modify first active" &
  "neigh_modify include active" &
  "comm_modify group active"
if "${mode} == yes" then "fix act wall pfsph/wall/active fluid"
""")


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
    run_lammps(STEP0, folder, nprocs=nprocs, vars={"data": data, "params": include_path(params), "mode": mode})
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

ERRDECK = """include ${params}
units lj
atom_style atomic
boundary p p m
read_data ${data}
comm_modify vel yes
group fluid type 1
group wall type 2
group other type 2
%(pair)s
%(first)s
%(dens)s
%(setup)s
%(fix)s
%(nve)s
run 0
"""

GOOD = {
    "pair": "pair_style pfsph 1.0\npair_coeff * * 0.05 0.1",
    "first": "",
    "dens": "fix dens all pfsph/density eos vdw ${kT} ${avdw} ${bvdw} scale ${scale} constant wall ${rhowall}",
    "setup": "group active union fluid\natom_modify first active\nneigh_modify include active\n"
             "comm_modify group active",
    "fix": "fix act wall pfsph/wall/active fluid",
    "nve": "fix nve fluid nve",
}

ERRORS = [
    ({"fix": "fix act wall pfsph/wall/active"}, "expected 'fix ID WALLGROUP pfsph/wall/active FLUIDGROUP"),
    ({"fix": "fix act wall pfsph/wall/active drop"}, "fluid group 'drop' does not exist"),
    ({"fix": "fix act wall pfsph/wall/active wall"}, "the fluid group 'wall' is the wall group"),
    ({"fix": "fix act all pfsph/wall/active fluid"}, "the wall group cannot be 'all'"),
    ({"fix": "fix act wall pfsph/wall/active fluid margin -1"}, "margin must be a finite number >= 0, not -1"),
    ({"fix": "fix act wall pfsph/wall/active fluid margin"}, "keyword margin needs a value"),
    ({"fix": "fix act wall pfsph/wall/active fluid sort -5"}, "sort must be >= 0 steps (0: no sorting), not -5"),
    ({"fix": "fix act wall pfsph/wall/active fluid sort"}, "keyword sort needs a value"),
    ({"fix": "fix act wall pfsph/wall/active fluid skin 0.1"}, "Unknown fix pfsph/wall/active keyword 'skin'"),
    ({"fix": "fix act wall pfsph/wall/active fluid\nfix act2 wall pfsph/wall/active fluid"},
     "Only one fix pfsph/wall/active"),
    # the fix before the others, so that its init() speaks first
    ({"pair": "pair_style zero 1.0\npair_coeff * *", "first": "fix act wall pfsph/wall/active fluid", "fix": ""},
     "Fix pfsph/wall/active requires pair_style pfsph"),
    ({"setup": ""}, "needs 'atom_modify first GROUP'"),
    ({"setup": "atom_modify first fluid\nneigh_modify include fluid\ncomm_modify group fluid"},
     "the atom_modify first group 'fluid' must be a group of its own"),
    ({"setup": "group active union fluid\natom_modify first active\ncomm_modify group active"},
     "needs 'neigh_modify include active'"),
    ({"setup": "group active union fluid\natom_modify first active\nneigh_modify include active"},
     "needs 'comm_modify group active'"),
    ({"setup": "group active id 1\natom_modify first active\nneigh_modify include active\n"
               "comm_modify group active"}, "atoms outside the wall group wall are not in the atom_modify first group"),
    ({"fix": "fix act other pfsph/wall/active wall"}, "are in both the wall group other and the fluid group wall"),
    ({"nve": "fix nve all nve"}, "fix nve (nve) moves"),
]


def error_deck(**change):
    return ERRDECK % {**GOOD, **change}


@pytest.fixture(scope="module")
def error_data(tmp_path_factory):
    path = tmp_path_factory.mktemp("errors") / "drop.data"
    scene.place_droplet(scene.flat_wall(6.0, 6.0), scene.droplet(radius=1.0)).write(path)
    return path


def test_the_good_error_deck_runs(tmp_path, error_data):
    """The deck the error cases break runs as it is (each error below comes from one change)."""
    run = run_lammps(error_deck(), tmp_path, vars={"data": error_data, "params": include_path("calibrated")})
    assert SETUP_RE.search(run.log)


@pytest.mark.parametrize("change, message", ERRORS, ids=[m[:40] for _, m in ERRORS])
def test_errors(tmp_path, error_data, change, message):
    run = run_lammps(error_deck(**change), tmp_path, vars={"data": error_data, "params": include_path("calibrated")},
                     check=False)
    assert run.returncode != 0
    errors = [ln for ln in run.output.splitlines() if ln.startswith("ERROR")]
    assert errors and message in errors[0], errors[:1]


def test_triclinic_box_is_refused(tmp_path, error_data):
    deck = error_deck(setup=GOOD["setup"] + "\nchange_box all triclinic")
    run = run_lammps(deck, tmp_path, vars={"data": error_data, "params": include_path("calibrated")}, check=False)
    assert run.returncode != 0 and "requires an orthogonal simulation box" in run.output


def test_deck_refuses_an_unknown_economy(tmp_path, slide_data):
    variables = {**SLIDE, "data": slide_data, "economy": "maybe", "params": include_path("calibrated")}
    run = run_lammps(DECK.read_text(), tmp_path, vars=variables, check=False)
    assert run.returncode != 0 and "ERROR: economy must be yes or no, not maybe" in run.output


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
    path = tmp_path / "w.csv"
    bench_wall.write_rows(path, rows, bench_wall.CSV_FIELDS)
    assert bench_wall.main(["--plot-only", str(path), "--plot", str(tmp_path / "w.png")]) == 0
    assert (tmp_path / "w.png").stat().st_size > 1000
