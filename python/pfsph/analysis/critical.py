"""Critical drops (Kordilla et al. 2013, section 4.1, eqs. 27-28, Figs. 6-7): the onsets of motion of the
advancing and receding contact lines of a drop on a wall whose inclination rises step by step, and the
contact angles there.

The run is ``inputs/critical_drop.lmp``; for one output prefix it leaves

* ``PREFIX.track`` -- one row per block of ``block`` steps (fix ave/time): step, alpha (deg), front and
  rear (largest and smallest unwrapped x of the contact band, h), xcm (unwrapped), zcm (above the wall
  top), nband (contact-band particles) and the stage (0 hold, 1 reference at alpha = 0, 2 tilt);
* ``PREFIX.onsets`` -- SETUP, RESUME, REFERENCE, NOISE, ONSET and END lines (also in the LAMMPS log);
* ``PREFIX.onset_advancing.dump``, ``PREFIX.onset_receding.dump`` -- frames from the first block over the
  threshold on, for the angles around the perimeter.

Onset of a contact line
    The displacement of the downhill front (advancing line) or of the uphill rear (receding line) from
    its reference (mean over the alpha = 0 blocks), both positive downhill, exceeds ``threshold`` in
    ``confirm`` consecutive blocks; the onset is the first of them (:func:`detect_onset`).  Its
    inclination alpha is an upper bound: motion set on during that block, at an inclination in
    ``(alpha - dalpha, alpha]``.
Critical state
    The paper measures "the receding and advancing contact angle ... when droplet movement of the receding
    and advancing contact line sets on, i.e., at the critical state", and ElSherbini & Jacobi's theta_max
    ~ theta_A, theta_min ~ theta_R hold for the drop on the verge of sliding.  Here
    ``theta_max`` is the largest angle around the perimeter at the advancing onset, ``theta_min`` the
    smallest at the receding onset, and the critical state -- the inclination of Bo' (eq. 27) -- is the
    later of the two onsets, when both contact lines move and the whole drop slides (in these runs the
    receding one, which sets on last).  ``theta_max`` measured on the frames of that later onset is given
    beside it (``theta_max_at_critical``).

Resumed runs append to the track, the onsets file and an onset dump being written; a resumed segment
replaces everything from its first step on (:func:`keep_last_segment`).  Lengths in h, angles in degrees.
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from MDAnalysis.analysis.results import Results

from ..errors import LogError, MissingFileError, ParameterError
from ..params import CALIBRATED, NUMBER_DENSITY, PAPER
from .dimensionless import bond_number_prime, compare_elsherbini_jacobi, elsherbini_jacobi_ratio

#: Columns of ``PREFIX.track``, in file order.
TRACK_COLUMNS = ("step", "alpha", "front", "rear", "xcm", "zcm", "nband", "stage")
#: Stage codes of the track.
STAGES = {"hold": 0, "ref": 1, "tilt": 2}
#: The two contact lines: which track column each follows.
LINES = {"advancing": "front", "receding": "rear"}
#: Uncertainty of one contact angle that the paper gives for Fig. 7, degrees.
PAPER_ANGLE_ERROR = 5.0


# ----------------------------------------------------------------------------- onset detection

@dataclass(frozen=True)
class Onset:
    """The onset of motion of one contact line on a track.

    Attributes
    ----------
    index : int
        Index of the first block over the threshold (in the arrays given to :func:`detect_onset`).
    step : int
        Its step.
    displacement : float
        Its displacement, h.
    confirmed : int
        Step of the block that confirmed it (the ``confirm``-th in a row over the threshold).
    """

    index: int
    step: int
    displacement: float
    confirmed: int


def detect_onset(steps, displacement, threshold, confirm=2):
    """First block of a run of ``confirm`` consecutive blocks whose displacement exceeds ``threshold``.

    A single noise spike over the threshold does not count (with ``confirm`` >= 2), and a drop that never
    moves has no onset: the result is None, not a number.  NaN displacements (blocks without contact-band
    particles) are never over the threshold.

    Parameters
    ----------
    steps : array_like of int
        Step of each block, increasing.
    displacement : array_like of float
        Displacement of the contact line from its reference, positive downhill, h.
    threshold : float
        Onset threshold, h (positive).
    confirm : int, optional
        Consecutive blocks over the threshold that make an onset (>= 1).

    Returns
    -------
    Onset or None
    """
    steps = np.asarray(steps)
    disp = np.asarray(displacement, dtype=float)
    if steps.ndim != 1 or steps.shape != disp.shape:
        raise ParameterError(f"steps and displacement need equal 1-D shapes, got {steps.shape} and {disp.shape}")
    thr = float(threshold)
    if not (math.isfinite(thr) and thr > 0):
        raise ParameterError(f"threshold must be a positive length (h), got {threshold!r}")
    if int(confirm) != confirm or confirm < 1:
        raise ParameterError(f"confirm must be an integer >= 1, got {confirm!r}")
    if steps.size > 1 and np.any(np.diff(steps) <= 0):
        raise ParameterError("steps must increase (read the track with read_track, which orders it)")
    over = np.nan_to_num(disp, nan=-np.inf) > thr
    run = 0
    for i, flag in enumerate(over):
        run = run + 1 if flag else 0
        if run == confirm:
            first = i - confirm + 1
            return Onset(index=first, step=int(steps[first]), displacement=float(disp[first]),
                         confirmed=int(steps[i]))
    return None


# ----------------------------------------------------------------------------- files

def keep_last_segment(steps):
    """Which entries of a file that resumed runs appended to are the valid ones.

    A resumed run starts again at its restart step; every entry of the killed run at that step or later
    is superseded, and so is any the resumed run did not reach again.  Entries are kept in file order
    while their steps increase; an entry whose step is not larger than the last kept one starts a new
    segment, and the kept entries at its step or later are dropped.

    Parameters
    ----------
    steps : sequence of int
        Step of each entry, in file order.

    Returns
    -------
    list of int
        Indices of the valid entries, with increasing steps.
    """
    kept = []
    for i, s in enumerate(steps):
        while kept and steps[kept[-1]] >= s:
            kept.pop()
        kept.append(i)
    return kept


@dataclass(frozen=True)
class Track:
    """The per-block track of a critical-drop run (``PREFIX.track``).

    Attributes
    ----------
    path : str
    step, stage : numpy.ndarray of int
    alpha : numpy.ndarray
        Inclination of the block, degrees.
    front, rear : numpy.ndarray
        Block-averaged front and rear of the contact band (unwrapped x), h; NaN where the band was empty.
    xcm, zcm : numpy.ndarray
        Centre of mass: unwrapped x, height above the wall top, h.
    nband : numpy.ndarray
        Mean number of contact-band particles.
    """

    path: str
    step: np.ndarray
    alpha: np.ndarray
    front: np.ndarray
    rear: np.ndarray
    xcm: np.ndarray
    zcm: np.ndarray
    nband: np.ndarray
    stage: np.ndarray

    def rows(self, stage):
        """Boolean mask of the blocks of ``stage`` (``"hold"``, ``"ref"`` or ``"tilt"``)."""
        if stage not in STAGES:
            raise ParameterError(f"unknown stage {stage!r}; choose one of {sorted(STAGES)}")
        return self.stage == STAGES[stage]

    def reference(self):
        """Reference front and rear (mean of the alpha = 0 blocks) and their block-to-block noise.

        Returns
        -------
        dict
            ``front0``, ``rear0``, ``front_std``, ``rear_std`` (standard deviation over the reference
            blocks), ``front_range``, ``rear_range`` (max - min), h, and ``blocks``.

        Raises
        ------
        LogError
            The track has no reference block (the run ended before tilting).
        """
        ref = self.rows("ref")
        n = int(np.count_nonzero(ref))
        if n == 0:
            raise LogError(f"track {self.path!r} has no reference blocks (stage 1, alpha = 0): the run ended "
                           "before it started tilting")
        f, r = self.front[ref], self.rear[ref]
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(r))):
            raise LogError(f"track {self.path!r}: a reference block has no contact-band particles "
                           "(the drop does not touch the wall)")
        return {"front0": float(f.mean()), "rear0": float(r.mean()),
                "front_std": float(f.std(ddof=1)) if n > 1 else float("nan"),
                "rear_std": float(r.std(ddof=1)) if n > 1 else float("nan"),
                "front_range": float(np.ptp(f)), "rear_range": float(np.ptp(r)), "blocks": n}


def _require(path, what):
    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"{what} {str(path)!r} does not exist (run inputs/critical_drop.lmp with "
                               "-var prefix PREFIX to make it)")
    return path


def read_track(path):
    """Read ``PREFIX.track``, the per-block output of ``inputs/critical_drop.lmp``.

    Comment lines (``#``, repeated by every resumed run) are skipped; of entries superseded by a resumed
    run only the last segment is kept (:func:`keep_last_segment`).  Front and rear of blocks without
    contact-band particles are NaN.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    Track

    Raises
    ------
    MissingFileError
        No such file.
    LogError
        A line that is not a row of :data:`TRACK_COLUMNS`, or no rows at all.
    """
    path = _require(path, "track file")
    rows = []
    with open(path, encoding="utf-8", errors="replace") as fh:
        for lineno, line in enumerate(fh, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            words = text.split()
            try:
                values = [float(w) for w in words]
            except ValueError:
                values = []
            if len(values) != len(TRACK_COLUMNS):
                raise LogError(f"track {str(path)!r}, line {lineno}: expected {len(TRACK_COLUMNS)} numbers "
                               f"({' '.join(TRACK_COLUMNS)}), got {text[:80]!r}")
            rows.append(values)
    if not rows:
        raise LogError(f"track {str(path)!r} has no rows: the run ended before its first block")
    table = np.asarray(rows)
    table = table[keep_last_segment(table[:, 0].tolist())]
    cols = dict(zip(TRACK_COLUMNS, table.T))
    empty = cols["nband"] < 1
    for name in ("front", "rear"):
        cols[name] = np.where(empty, np.nan, cols[name])
    return Track(path=str(path), step=cols["step"].astype(np.int64), stage=np.rint(cols["stage"]).astype(int),
                 **{k: cols[k] for k in ("alpha", "front", "rear", "xcm", "zcm", "nband")})


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_ONSET_RE = re.compile(rf"^ONSET (advancing|receding) step (\d+) alpha ({_NUMBER}) (?:front|rear) ({_NUMBER}) "
                       rf"disp ({_NUMBER}) confirmed (\d+)\s*$")
_RESUME_RE = re.compile(r"^RESUME step (\d+)\b")
_KEYED_RE = re.compile(r"^(SETUP|REFERENCE|NOISE|END) (.*)$")
_WARNING_RE = re.compile(r"^WARNING step (\d+): (.*)$")


def _pairs(text):
    words = text.split()
    out = {}
    for key, value in zip(words[::2], words[1::2]):
        try:
            out[key] = float(value)
        except ValueError:
            out[key] = value
    return out


def read_onsets(path):
    """Read the ONSET (and SETUP, REFERENCE, NOISE, END) lines of ``PREFIX.onsets`` or of a LAMMPS log.

    A RESUME line drops what the killed run recorded after the restart step (an onset confirmed later,
    a later END); of repeated lines the last counts.

    Parameters
    ----------
    path : str or Path
        ``PREFIX.onsets`` (the default) or a log of ``inputs/critical_drop.lmp``.

    Returns
    -------
    dict
        ``advancing`` and ``receding``: ``{"step", "alpha", "position", "displacement", "confirmed"}`` or
        None (no onset); ``setup``, ``reference``, ``noise``, ``end``: dicts of their key-value pairs, or
        None; ``resumed``: steps of the RESUME lines; ``warnings``: (step, text) of the deck's WARNING lines.

    Raises
    ------
    MissingFileError, LogError
        No such file; a file with none of these lines.
    """
    path = _require(path, "onsets file")
    out = {"advancing": None, "receding": None, "setup": None, "reference": None, "noise": None, "end": None,
           "resumed": [], "warnings": []}
    found = False
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            text = line.strip()
            m = _ONSET_RE.match(text)
            if m:
                found = True
                out[m.group(1)] = {"step": int(m.group(2)), "alpha": float(m.group(3)),
                                   "position": float(m.group(4)), "displacement": float(m.group(5)),
                                   "confirmed": int(m.group(6))}
                continue
            m = _RESUME_RE.match(text)
            if m:
                found = True
                at = int(m.group(1))
                out["resumed"].append(at)
                for kind in LINES:
                    if out[kind] is not None and out[kind]["confirmed"] > at:
                        out[kind] = None
                for key in ("reference", "noise", "end"):
                    if out[key] is not None and out[key].get("step", 0) > at:
                        out[key] = None
                out["warnings"] = [w for w in out["warnings"] if w[0] <= at]
                continue
            m = _WARNING_RE.match(text)
            if m:
                out["warnings"].append((int(m.group(1)), m.group(2)))
                continue
            m = _KEYED_RE.match(text)
            if m:
                found = True
                out[m.group(1).lower()] = _pairs(m.group(2))
    if not found:
        raise LogError(f"{str(path)!r} holds no SETUP/ONSET/END lines of inputs/critical_drop.lmp")
    return out


# ----------------------------------------------------------------------------- angles at the onsets

def dump_frames(universe):
    """Frame indices of an onset dump to analyze: the last segment of a dump a resumed run appended to."""
    steps = [int(ts.data["step"]) for ts in universe.trajectory]
    universe.trajectory[0]
    return keep_last_segment(steps), steps


def onset_angles(dump, **options):
    """Contact angles around the perimeter on the frames of one onset dump.

    Parameters
    ----------
    dump : str or Path
        ``PREFIX.onset_advancing.dump`` or ``PREFIX.onset_receding.dump``.
    **options
        Keyword arguments of :func:`pfsph.analysis.contact_angle.measure_contact_angle` (downhill along
        +x unless ``downhill_deg`` says otherwise).

    Returns
    -------
    dict
        For ``theta_max``, ``theta_min``, ``theta_advancing``, ``theta_receding``, ``theta_cap``:
        ``{"onset": first frame, "mean", "std" (frame scatter), "values"}``, degrees; ``steps``, ``frames``.
    """
    from .. import dumpio
    from .contact_angle import ContactAngle

    path = _require(dump, "onset dump")
    u = dumpio.open_dump(path)
    frames, steps = dump_frames(u)
    run = ContactAngle(u, **options).run(frames=frames)
    out = {"dump": str(path), "steps": [steps[i] for i in frames], "frames": len(frames)}
    for key in ("theta_max", "theta_min", "theta_advancing", "theta_receding", "theta_cap"):
        values = np.asarray(run.results[key], dtype=float)
        out[key] = {"onset": float(values[0]), "mean": float(values.mean()),
                    "std": float(values.std(ddof=1)) if values.size > 1 else 0.0, "values": values.tolist()}
    return out


# ----------------------------------------------------------------------------- one run

@dataclass
class CriticalDrop:
    """What one critical-drop run measured (:func:`critical_drop`); angles in degrees, lengths in h.

    Attributes
    ----------
    prefix : str
    n_fluid : int
        Fluid particles.
    radius : float
        R_eq = (3 N / (4 pi n))^(1/3), h.
    density, gravity, sigma : float
        rho, g and sigma of Bo' (model units).
    dalpha : float
        Inclination step, degrees: the uncertainty of an onset inclination (it lies in (alpha - dalpha,
        alpha]).
    threshold : float
        Onset threshold on the displacement, h; ``confirm`` blocks in a row.
    noise : dict
        Block-to-block scatter of front and rear at alpha = 0 (:meth:`Track.reference`).
    advancing, receding : dict or None
        Per contact line: ``step``, ``alpha``, ``alpha_lo`` (alpha - dalpha), ``displacement``,
        ``confirmed``, ``deck`` (the deck's ONSET line, or None) and ``angles`` (:func:`onset_angles` on
        its dump); None: no onset up to the largest inclination reached.
    critical : dict or None
        The critical state (the later onset): ``line``, ``alpha``, ``alpha_lo``, ``bo_prime``,
        ``bo_prime_lo``, ``theta_max`` / ``theta_min`` (mean, std), ``ratio``, ``ratio_err``,
        ``ratio_eq28`` (eq. 28 at Bo'), ``residual``, ``within_paper_error`` (±5 deg per angle, Fig. 7),
        ``theta_max_at_critical``, and the angles of the downhill and uphill sides themselves
        (``theta_downhill`` at the advancing onset, ``theta_uphill`` at the receding one, quadrant
        sections, and their ``ratio_sides``): where theta_max and theta_min lie elsewhere on the
        perimeter, the max/min ratio measures the scatter of the section fits rather than hysteresis.
        None unless both onsets were found.
    alpha_reached : float
        Largest inclination of the run, degrees.
    warnings : list of str
    """

    prefix: str
    n_fluid: int
    radius: float
    density: float
    gravity: float
    sigma: float
    s_sf: float | None
    dalpha: float
    threshold: float
    confirm: int
    noise: dict
    advancing: dict | None
    receding: dict | None
    critical: dict | None
    alpha_reached: float
    tilt_blocks: int
    warnings: list = field(default_factory=list)

    #: the units of the numbers of ``results.summary``
    UNITS = "lengths h, angles degrees, model units (h = m = 1)"

    @property
    def results(self) -> Results:
        """``results.summary``: the numbers of the run, JSON-ready, with ``units``, as every analysis has them.

        A critical-drop run is measured from the files its deck writes (the track, the ONSET lines, the
        dump at each onset), not frame by frame, so this is no :class:`~pfsph.analysis.base.DropAnalysis`;
        its numbers have the same shape.
        """
        return Results(summary={**asdict(self), "units": self.UNITS})


def _setup_value(setup, key, given, default, cast=float):
    if given is not None:
        return cast(given)
    if setup and key in setup:
        return cast(setup[key])
    return default


def critical_drop(prefix, log=None, threshold=None, confirm=None, gravity=None, sigma=None,
                  density=None, angles=True, **angle_options):
    """Onsets, critical angles and Bo' of one run of ``inputs/critical_drop.lmp``.

    The onsets are detected again on ``PREFIX.track`` with the run's threshold and confirmation count
    (from its SETUP line) unless given here, and compared with the deck's own ONSET lines (a difference
    is a warning; the deck's dumps belong to its onsets).

    Parameters
    ----------
    prefix : str or Path
        The run's ``-var prefix`` (with its folder): ``PREFIX.track``, ``PREFIX.onsets`` and the onset dumps.
    log : str or Path, optional
        Read the deck's SETUP/ONSET lines from this LAMMPS log instead of ``PREFIX.onsets``.
    threshold : float, optional
        Onset threshold, h (default: the run's ``-var onset``).
    confirm : int, optional
        Blocks in a row over the threshold (default: the run's ``-var confirm``).
    gravity, sigma, density : float, optional
        g, sigma, rho of Bo' (default: the run's, else pfsph.params: PAPER.g_critical,
        CALIBRATED.sigma, NUMBER_DENSITY).
    angles : bool, optional
        Measure the contact angles on the onset dumps (False: onsets and Bo' only).
    **angle_options
        Passed to :func:`pfsph.analysis.contact_angle.measure_contact_angle`.

    Returns
    -------
    CriticalDrop

    Raises
    ------
    MissingFileError
        The track, the onsets file (or ``log``) or the dump of an onset is missing.
    LogError
        A track without reference or tilt blocks, or unreadable files.
    """
    prefix = str(prefix)
    track = read_track(prefix + ".track")
    deck = read_onsets(log if log is not None else prefix + ".onsets")
    setup = deck["setup"]
    warnings = [f"deck, step {step}: {text}" for step, text in deck["warnings"]]
    if setup is None:
        warnings.append("no SETUP line: threshold, confirm, g, sigma and N from the defaults")
    thr = _setup_value(setup, "onset", threshold, 0.25)
    conf = _setup_value(setup, "confirm", confirm, 2, int)
    g = _setup_value(setup, "g", gravity, PAPER.g_critical)
    sig = _setup_value(setup, "sigma", sigma, CALIBRATED.sigma)
    rho = _setup_value(setup, "rho0", density, NUMBER_DENSITY)
    s_sf = _setup_value(setup, "s_sf", None, None)
    ref = track.reference()
    tilt = track.rows("tilt")
    if not np.any(tilt):
        raise LogError(f"track {track.path!r} has no tilt blocks (stage 2): the run ended before tilting")
    steps, alpha = track.step[tilt], track.alpha[tilt]
    dalpha = _setup_value(setup, "dalpha", None, float(alpha[0]))
    n_fluid = _setup_value(setup, "N", None, None, int)
    lines = {}
    for kind, column in LINES.items():
        disp = getattr(track, column)[tilt] - ref[f"{column}0"]
        found = detect_onset(steps, disp, thr, conf)
        mine = deck[kind]
        if found is None:
            if mine is not None:
                warnings.append(f"{kind}: the deck reports an onset at step {mine['step']}, the track none")
            lines[kind] = None
            continue
        entry = {"step": found.step, "alpha": float(alpha[found.index]),
                 "alpha_lo": float(alpha[found.index]) - dalpha, "displacement": found.displacement,
                 "confirmed": found.confirmed, "deck": mine}
        if mine is None or mine["step"] != found.step:
            warnings.append(f"{kind}: onset at step {found.step} on the track, "
                            f"{'none' if mine is None else 'step ' + str(mine['step'])} in the deck's ONSET lines")
        if angles:
            dump = f"{prefix}.onset_{kind}.dump"
            entry["angles"] = onset_angles(dump, **angle_options)
            first = entry["angles"]["steps"][0]
            if first != found.step:
                warnings.append(f"{kind}: {dump} starts at step {first}, the onset is at step {found.step}")
            if n_fluid is None:
                n_fluid = int(_fluid_count(dump))
        lines[kind] = entry
    if n_fluid is None:
        raise LogError("the fluid particle count is unknown: no SETUP line and no onset dump")
    radius = (3.0 * n_fluid / (4.0 * math.pi * rho)) ** (1.0 / 3.0)
    noise = {k: ref[k] for k in ("front_std", "rear_std", "front_range", "rear_range", "blocks")}
    if max(noise["front_std"], noise["rear_std"]) * 3.0 > thr:
        warnings.append(f"the threshold {thr} h is below 3 x the noise of the track at alpha = 0")
    critical = None
    if lines["advancing"] is not None and lines["receding"] is not None:
        critical = _critical_state(lines, rho, g, radius, sig, angles)
    return CriticalDrop(prefix=prefix, n_fluid=int(n_fluid), radius=float(radius), density=rho, gravity=g,
                        sigma=sig, s_sf=s_sf, dalpha=float(dalpha), threshold=thr, confirm=conf, noise=noise,
                        advancing=lines["advancing"], receding=lines["receding"], critical=critical,
                        alpha_reached=float(alpha.max()), tilt_blocks=int(np.count_nonzero(tilt)),
                        warnings=warnings)


def _fluid_count(dump):
    from .. import dumpio
    from .drop import FLUID_SELECTION

    return dumpio.open_dump(dump).select_atoms(FLUID_SELECTION).n_atoms


def _critical_state(lines, rho, g, radius, sigma, angles):
    """Bo' at the later onset, the angles of both onsets and eq. 28 beside their ratio."""
    later = max(lines, key=lambda k: (lines[k]["alpha"], lines[k]["step"]))
    on = lines[later]
    out = {"line": later, "step": on["step"], "alpha": on["alpha"], "alpha_lo": on["alpha_lo"],
           "bo_prime": float(bond_number_prime(rho, g, radius, sigma, on["alpha"])),
           "bo_prime_lo": float(bond_number_prime(rho, g, radius, sigma, on["alpha_lo"]))
           if on["alpha_lo"] > 0 else 0.0}
    out["bo_prime_err"] = out["bo_prime"] - out["bo_prime_lo"]
    out["ratio_eq28"] = float(elsherbini_jacobi_ratio(out["bo_prime"]))
    if not angles:
        return out
    tmax = lines["advancing"]["angles"]["theta_max"]
    tmin = lines["receding"]["angles"]["theta_min"]
    ratio = tmin["mean"] / tmax["mean"]
    ratio_err = ratio * math.hypot(tmin["std"] / tmin["mean"], tmax["std"] / tmax["mean"])
    paper = compare_elsherbini_jacobi(tmin["mean"], tmax["mean"], out["bo_prime"], PAPER_ANGLE_ERROR)
    out.update({
        "theta_max": {"mean": tmax["mean"], "std": tmax["std"], "onset": tmax["onset"]},
        "theta_min": {"mean": tmin["mean"], "std": tmin["std"], "onset": tmin["onset"]},
        "theta_max_at_critical": lines[later]["angles"]["theta_max"]["mean"],
        "theta_downhill": _mean_std(lines["advancing"]["angles"]["theta_advancing"]),
        "theta_uphill": _mean_std(lines["receding"]["angles"]["theta_receding"]),
        "ratio": ratio, "ratio_err": ratio_err,
        "ratio_err_paper": float(paper["ratio_err"][0]),
        "residual": ratio - out["ratio_eq28"],
        "within_paper_error": bool(paper["within_error"] == 1.0),
    })
    out["ratio_sides"] = out["theta_uphill"]["mean"] / out["theta_downhill"]["mean"]
    return out


def _mean_std(entry):
    return {"mean": entry["mean"], "std": entry["std"], "onset": entry["onset"]}
