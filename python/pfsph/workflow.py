"""Grids and cost of the Snakemake campaigns of section 4 (``workflow/``, ``config/config.yaml``).

The campaigns (critical drops, §4.1; sliding drops, §4.2) are Snakemake workflows.  This module is what
the Snakefile and ``pfsph campaign estimate`` share: it reads ``config/config.yaml``, expands the grid
of one size (``smoke``, ``laptop``, ``paper``) into runs keyed by their physical parameters, and
estimates their cost in core-hours from a measured throughput.

A run is keyed by its physical parameters, which are also its folder:
``critical/R<R>_ssf<s_sf>`` and ``sliding/R<R>_ssf<s_sf>_a<alpha>_mu<mu>``, with R the drop radius (h),
s_sf the fluid-solid strength that stands for the static angle theta0 (:func:`pfsph.params.s_sf_for_theta`),
alpha the inclination (degrees) and mu the viscosity.  The numerical parameters (box, stage lengths) are
those of the size, whose name is the folder above: ``runs/inclined/<size>/critical/R2_ssf0.06/``.

Cost model: one step of a run of N_f fluid and N_w wall particles costs
``N_f / fluid + N_w / wall`` core-seconds, where ``fluid`` and ``wall`` are the throughputs
(particle-steps per second per core) of ``config["throughput"]``, measured with the decks (the
comments there); with a constant-density wall its wall-wall pairs are excluded, so a wall particle
costs almost nothing and the fluid sets the cost.  :func:`measured_throughput` reads the fluid
throughput of the finished runs from their results tables.

Sections 5 and 6 and Fig. 16 (prewetted walls, rough walls, the regime map) have sections of their own in
the configuration; :func:`wall_grid` expands them into :class:`WallRun` keyed by wall and parameters,
:func:`wall_estimate` prices them, :func:`regime_sources` lists the tables of the map.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from .errors import MissingFileError, ParameterError, check_inclination
from .params import NUMBER_DENSITY, s_sf_for_theta
from .scene.options import droplet_option_names

#: the campaigns, in the order they are listed
CAMPAIGNS = ("critical", "sliding")


def fmt(value) -> str:
    """A parameter as it appears in paths and run names: ``2``, ``1.77``, ``0.035``."""
    return f"{float(value):g}"


#: the JSON schema of the campaign configuration, beside the rules (``workflow/schemas/``)
SCHEMA = Path("workflow") / "schemas" / "config.schema.yaml"


def load_config(path) -> dict:
    """The campaign configuration (``config/config.yaml``), validated against :data:`SCHEMA` of its checkout."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"campaign configuration {str(path)!r} does not exist")
    with open(path, encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    schema = path.resolve().parent.parent / SCHEMA
    if schema.is_file():
        validate_config(config, schema, where=str(path))
    return config


def validate_config(config: dict, schema, where: str = "config/config.yaml") -> None:
    """A ParameterError naming the first value of ``config`` that the JSON schema ``schema`` refuses
    (``snakemake.utils.validate``, which the Snakefile runs too)."""
    import copy

    try:
        from snakemake.utils import validate
    except ImportError as exc:
        raise MissingFileError(f"checking {where} needs Snakemake: pip install '.[campaign]' ({exc})") from None
    try:
        validate(copy.deepcopy(config), str(schema), set_default=False)
    except Exception as exc:  # snakemake's WorkflowError around jsonschema's ValidationError
        cause = exc.__cause__ or exc.__context__ or exc
        message = getattr(cause, "message", None) or str(exc).strip().splitlines()[0]
        at = "/".join(str(p) for p in getattr(cause, "absolute_path", ())) or "(top)"
        raise ParameterError(f"{where}: {at}: {message} (the schema: {schema})") from None


def size_config(config: dict, size: str) -> dict:
    """The grids of one size; an unknown size is an error that lists the known ones."""
    sizes = config.get("sizes", {})
    if size not in sizes:
        raise ParameterError(f"unknown campaign size {size!r}: choose one of {', '.join(sizes)} "
                             "(the grids of config/config.yaml)")
    return sizes[size]


def run_config(config: dict, size: str, campaign: str) -> dict:
    """The settings of one campaign at one size: the campaign's (deck, stages, restart files) under the
    size's (grid, box, vars, resources)."""
    if campaign not in CAMPAIGNS:
        raise ParameterError(f"unknown campaign {campaign!r}: choose one of {', '.join(CAMPAIGNS)}")
    return {**config.get("campaigns", {}).get(campaign, {}), **(size_config(config, size).get(campaign) or {})}


@dataclass(frozen=True)
class Run:
    """One run of a campaign: its physical parameters (the key) and the size whose numerics it uses."""

    campaign: str
    size: str
    R: float
    theta0: float
    s_sf: float
    alpha: float | None = None
    mu: float | None = None

    @property
    def key(self) -> str:
        """The run's folder below ``<campaign>/``: its physical parameters."""
        key = f"R{fmt(self.R)}_ssf{fmt(self.s_sf)}"
        if self.campaign == "sliding":
            key += f"_a{fmt(self.alpha)}_mu{fmt(self.mu)}"
        return key

    @property
    def name(self) -> str:
        """``<campaign>/<key>``: the ``name`` column of the results table."""
        return f"{self.campaign}/{self.key}"


def grid(config: dict, size: str, campaign: str | None = None) -> list[Run]:
    """The runs of ``size`` (of one campaign, or of all), each theta0 mapped to its calibrated s_sf.

    Raises
    ------
    ParameterError
        For an unknown size or campaign, a radius <= 0, an inclination outside (0, 90] deg, a viscosity
        <= 0 or a theta0 without a calibrated s_sf.
    """
    sc = size_config(config, size)
    names = CAMPAIGNS if campaign is None else (campaign,)
    runs = []
    for name in names:
        if name not in CAMPAIGNS:
            raise ParameterError(f"unknown campaign {name!r}: choose one of {', '.join(CAMPAIGNS)}")
        c = sc.get(name)
        if not c:
            continue
        radii = [float(r) for r in c["radius"]]
        for r in radii:
            if not r > 0:
                raise ParameterError(f"{size}/{name}: drop radius must be > 0 h, got {r!r}")
        for theta in c["theta0"]:
            s_sf = s_sf_for_theta(theta)
            for r in radii:
                if name == "critical":
                    runs.append(Run(name, size, r, float(theta), s_sf))
                    continue
                for alpha in c["alpha"]:
                    for mu in c["mu"]:
                        if not float(mu) > 0:
                            raise ParameterError(f"{size}/{name}: viscosity mu must be > 0, got {mu!r}")
                        runs.append(Run(name, size, r, float(theta), s_sf, check_inclination(alpha), float(mu)))
    return runs


# ----------------------------------------------------------------------------- cost


def fluid_particles(radius: float, density: float = NUMBER_DENSITY) -> int:
    """Particles of a drop of radius ``radius`` (h) at number density ``density``."""
    return round(density * 4.0 / 3.0 * math.pi * radius ** 3)


def wall_particles(box, thickness: float, density: float = NUMBER_DENSITY) -> int:
    """Particles of the flat wall :func:`pfsph.scene.walls.flat_wall` builds under a ``box = (LX, LY)`` (h)
    of ``thickness`` (h): its columns times its layers."""
    from .scene.walls import column_grid

    nx, ny, _, _, az = column_grid(float(box[0]), float(box[1]), density)
    return nx * ny * (int(math.ceil(float(thickness) / az - 1e-9)) + 1)


def run_vars(campaign_config: dict, radius: float | None = None) -> dict:
    """The deck -var of one run of drop radius ``radius`` (h): the size's ``vars``, with those named in
    its ``scale_with_radius`` scaled as a power of the radius.

    ``scale_with_radius: {radius: R0, vars: {g: -2, steps: 2}}`` makes a resolution sequence at fixed
    dimensionless groups: ``g = g(R0) (R/R0)^-2`` keeps Bo (eq. 26) and Bo' (eq. 27) at their R0 values,
    and ``steps = steps(R0) (R/R0)^2`` keeps the run length in viscous times rho R^2 / mu.  A scaled
    value that is an integer at R0 (a step count) is rounded to an integer.

    Raises
    ------
    ParameterError
        For a malformed ``scale_with_radius``, a scaled name that is not among the ``vars`` or is not a
        number, or a non-positive radius.
    """
    v = dict(campaign_config.get("vars") or {})
    spec = campaign_config.get("scale_with_radius")
    if not spec:
        return v
    if not isinstance(spec, dict) or set(spec) != {"radius", "vars"} or not isinstance(spec["vars"], dict):
        raise ParameterError(f"scale_with_radius must be {{radius: R0, vars: {{name: exponent}}}}, got {spec!r}")
    r0 = float(spec["radius"])
    if not (math.isfinite(r0) and r0 > 0):
        raise ParameterError(f"scale_with_radius: the reference radius must be > 0 h, got {spec['radius']!r}")
    if radius is None:
        return v
    r = float(radius)
    if not (math.isfinite(r) and r > 0):
        raise ParameterError(f"drop radius must be > 0 h, got {radius!r}")
    for name, exponent in spec["vars"].items():
        if name not in v:
            raise ParameterError(f"scale_with_radius names {name!r}, which is not among the vars "
                                 f"({', '.join(sorted(v))})")
        value = v[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"scale_with_radius: var {name!r} must be a number to scale, got {value!r}")
        if isinstance(exponent, bool) or not isinstance(exponent, (int, float)):
            raise ParameterError(f"scale_with_radius: the exponent of {name!r} must be a number, got {exponent!r}")
        scaled = value * (r / r0) ** exponent
        v[name] = int(round(scaled)) if isinstance(value, int) else float(f"{scaled:.6g}")
    return v


def run_steps(campaign_config: dict, radius: float | None = None) -> int:
    """Steps of one run at most: the stage lengths named in ``stages`` summed (an entry ``a*b`` is the
    product of two -var values, e.g. ``hold*maxchunks``), plus, with ``tilt``, the tilt of the critical
    drop: ``alpha_max / dalpha`` blocks of ``block`` steps.  With ``radius``, the vars of that run
    (:func:`run_vars`)."""
    v = run_vars(campaign_config, radius)
    steps = 0
    for entry in campaign_config.get("stages", []):
        term = 1
        for name in str(entry).split("*"):
            term *= int(v[name.strip()])
        steps += term
    tilt = campaign_config.get("tilt")
    if tilt:
        steps += math.ceil(float(v[tilt["alpha_max"]]) / float(v[tilt["dalpha"]]) - 1e-9) * int(v[tilt["block"]])
    return steps


def estimate(config: dict, size: str, throughput: dict | None = None) -> dict:
    """Runs, particle-steps and core-hours of the campaigns of ``size``.

    Parameters
    ----------
    config : dict
        The campaign configuration.
    size : str
        ``smoke``, ``laptop``, ``paper`` (any size of the configuration).
    throughput : dict, optional
        ``fluid`` and ``wall`` particle-steps per second per core; default ``config["throughput"]``.

    Returns
    -------
    dict
        ``size``, ``throughput`` and, per campaign, ``runs``, ``steps_per_run`` (the longest run's, where
        ``scale_with_radius`` scales them), ``wall_particles``,
        ``particle_steps``, ``fluid_particle_steps``, ``core_hours``, ``max_run_core_hours``;
        ``core_hours`` in all.
    """
    tp = dict(throughput or config["throughput"])
    sc = size_config(config, size)
    out = {"size": size, "throughput": tp, "campaigns": {}}
    total = 0.0
    for name in CAMPAIGNS:
        c = sc.get(name)
        if not c:
            continue
        runs = grid(config, size, name)
        rc = run_config(config, size, name)
        most = max((run_steps(rc, run.R) for run in runs), default=run_steps(rc))
        nw = wall_particles(c["box"], c.get("wall_thickness", 1.0))
        core_s = psteps = fsteps = 0.0
        longest = 0.0
        rate = fluid_rate(tp, config["campaigns"][name]["deck"])
        for run in runs:
            nf = fluid_particles(run.R)
            steps = run_steps(rc, run.R)
            seconds = steps * (nf / rate + nw / float(tp["wall"]))
            core_s += seconds
            longest = max(longest, seconds)
            psteps += steps * (nf + nw)
            fsteps += steps * nf
        out["campaigns"][name] = {"runs": len(runs), "steps_per_run": most, "wall_particles": nw,
                                  "particle_steps": psteps, "fluid_particle_steps": fsteps,
                                  "core_hours": core_s / 3600.0, "max_run_core_hours": longest / 3600.0}
        total += core_s / 3600.0
    out["core_hours"] = total
    return out


def fluid_rate(throughput: dict, deck: str) -> float:
    """Fluid particle-steps per second per core of ``deck``: its own rate in ``fluid_by_deck``, else ``fluid``."""
    return float((throughput.get("fluid_by_deck") or {}).get(deck, throughput["fluid"]))


def measured_throughput(tables) -> dict | None:
    """Fluid particle-steps per second per core of the finished runs of results tables (columns
    ``fluid_particles``, ``steps_run`` or ``steps``, ``wall_s``, ``cores``): median, min, max and the
    number of runs; None if there is none."""
    rates = []
    for table in tables:
        with open(table, newline="", encoding="utf-8") as fh:
            for row in csv.DictReader(fh):
                try:
                    steps = float(row.get("steps_run") or row["steps"])
                    rate = float(row["fluid_particles"]) * steps / (float(row["wall_s"]) * float(row.get("cores") or 1))
                except (KeyError, TypeError, ValueError, ZeroDivisionError):
                    continue
                if math.isfinite(rate) and rate > 0:
                    rates.append(rate)
    if not rates:
        return None
    rates.sort()
    return {"runs": len(rates), "median": rates[len(rates) // 2], "min": rates[0], "max": rates[-1]}


# ----------------------------------------------------------------------------- sections 5, 6 and Fig. 16
#
# Sliding drops on prewetted walls (section 5, Figs. 13-15) and on rough walls (section 6, Figs. 17-18),
# and the regime map of Fig. 16 drawn from the tables.  Their configuration is a section of its own per
# campaign (``config["prewetted"]``, ``config["rough"]``, ``config["regime"]``), so that walls, parameter
# sets and s_sf can be added without code: a grid entry names a wall of the section's ``walls``, which
# gives its model set, the ``pfsph scene droplet`` options that build it and extra deck ``-var``.

#: the campaigns of sliding drops on walls other than the dry flat one, each a section of the config
WALL_CAMPAIGNS = ("prewetted", "rough")
#: the Snakemake target of each ``pfsph campaign`` that runs Snakemake
TARGETS = {"inclined": "all", "prewetted": "prewetted", "rough": "rough", "regime": "regime",
           "trailing-films": "trailing_films"}
#: ``pfsph scene droplet`` options the rules set themselves: a wall's ``scene`` must not
RULE_SCENE_OPTIONS = ("radius", "particles", "box", "lz", "thickness", "gap", "prewet", "out", "json")
#: deck -var the rules set themselves: a wall's ``vars`` must not
RULE_VARS = ("data", "params", "prefix", "restart")
#: an entry name: a folder name without underscores (they separate a scene's key from its radius)
ENTRY_NAME = r"[A-Za-z0-9][A-Za-z0-9.-]*"
#: the lowest static angle this model reaches (docs/calibration.md section 4.4): a drop of unknown
#: angle must fit the box as a cap of this angle
LOWEST_THETA = 30.0


def campaign_section(config: dict, campaign: str) -> dict:
    """The configuration section of a campaign of sections 5-6 or of the regime map."""
    if campaign not in WALL_CAMPAIGNS + ("regime",):
        raise ParameterError(f"unknown campaign {campaign!r}: choose one of {', '.join(WALL_CAMPAIGNS + ('regime',))}")
    section = config.get(campaign)
    if not isinstance(section, dict):
        raise ParameterError(f"config/config.yaml has no {campaign!r} section (the {campaign} campaign's grids)")
    return section


def wall_size_config(config: dict, campaign: str, size: str) -> dict:
    """The settings of one size of a campaign of sections 5-6 (or of the regime map): its section's
    deck, stages and restart files under the size's grid, box, vars and resources."""
    section = campaign_section(config, campaign)
    sizes = section.get("sizes", {})
    if size not in sizes:
        raise ParameterError(f"unknown campaign size {size!r} for {campaign}: choose one of {', '.join(sizes)} "
                             "(config/config.yaml)")
    common = {k: v for k, v in section.items() if k not in ("sizes", "walls")}
    return {**common, **(sizes[size] or {})}


def cap_base_radius(radius: float, theta_deg: float) -> float:
    """Contact radius of a spherical cap of the volume of a sphere of ``radius`` (h) at contact angle
    ``theta_deg``: the footprint of a drop at rest."""
    t = math.radians(float(theta_deg))
    return float(radius) * math.sin(t) * (4.0 / (2.0 - 3.0 * math.cos(t) + math.cos(t) ** 3)) ** (1.0 / 3.0)


@dataclass(frozen=True)
class WallRun:
    """One sliding drop of the prewetted or rough campaign: its wall and physical parameters (the key).

    ``entry`` names the grid entry (by default its wall), ``params`` the model set
    (``inputs/params_<params>.lmp``), ``prewet`` the film thickness T (h, 0 for a dry wall);
    ``scene`` and ``vars`` are the entry's ``pfsph scene droplet`` options and extra deck -var, as
    ``(name, value)`` pairs.
    """

    campaign: str
    size: str
    entry: str
    wall: str
    params: str
    R: float
    s_sf: float
    theta0: float | None
    alpha: float
    mu: float
    prewet: float = 0.0
    scene: tuple = ()
    vars: tuple = ()

    @property
    def scene_key(self) -> str:
        """The scene's file name below ``scenes/``: entry, film and radius."""
        return f"{self.entry}_T{fmt(self.prewet)}_R{fmt(self.R)}"

    @property
    def key(self) -> str:
        """The run's folder below ``<campaign>/<size>/``: entry, then film, R, s_sf, alpha, mu."""
        return f"{self.entry}/T{fmt(self.prewet)}_R{fmt(self.R)}_ssf{fmt(self.s_sf)}_a{fmt(self.alpha)}_mu{fmt(self.mu)}"

    @property
    def name(self) -> str:
        """``<campaign>/<key>``: the ``name`` column of the results table."""
        return f"{self.campaign}/{self.key}"

    @property
    def hurst(self) -> float | None:
        """The Hurst exponent of a rough wall (None for a flat one)."""
        value = dict(self.scene).get("hurst")
        return None if value is None else float(value)

    @property
    def model(self):
        """The model set (:class:`pfsph.params.ModelSet`)."""
        from .params import model_set

        return model_set(self.params)


def scene_arguments(options) -> list:
    """``pfsph scene droplet`` arguments of ``(name, value)`` pairs: ``--name value``; a true flag alone."""
    args = []
    for name, value in options:
        flag = "--" + str(name).replace("_", "-")
        if value is True:
            args.append(flag)
        elif value is False or value is None:
            continue
        elif isinstance(value, (list, tuple)):
            args += [flag, *(str(v) for v in value)]
        else:
            args += [flag, str(value)]
    return args


def _number_list(where, name, values, positive=True):
    values = values if isinstance(values, (list, tuple)) else [values]
    out = []
    for v in values:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ParameterError(f"{where}: {name} must be numbers, got {v!r}") from None
        if not math.isfinite(x) or (positive and not x > 0):
            raise ParameterError(f"{where}: {name} must be > 0, got {v!r}")
        out.append(x)
    if not out:
        raise ParameterError(f"{where}: {name} lists no value")
    return out


def _theta_of(wall: dict, params: str, s_sf: float):
    """The static angle that ``s_sf`` stands for on a wall: the calibrated set's mapping, else the wall's
    ``theta0`` table (its measured angles), else None."""
    from .params import theta_for_s_sf

    table = {float(k): v for k, v in (wall.get("theta0") or {}).items()}
    for k, v in table.items():
        if math.isclose(k, s_sf, abs_tol=1e-9):
            return None if v is None else float(v)
    return theta_for_s_sf(s_sf) if params == "calibrated" else None


def wall_grid(config: dict, campaign: str, size: str) -> list:
    """The runs of one size of the prewetted or rough campaign (:class:`WallRun`), in config order.

    Raises
    ------
    ParameterError
        For an unknown size, an entry naming an unknown wall or parameter set, a bad entry name, an
        option the rules set themselves, an unknown ``pfsph scene droplet`` option, theta0 without a
        calibrated s_sf, a radius, s_sf or viscosity <= 0, an inclination outside (0, 90] deg, a film
        thickness < 0 or above the film cut, a drop whose footprint does not fit the box, or two
        entries with the same runs.
    """
    import re

    from .params import model_set, s_sf_for_theta

    if campaign not in WALL_CAMPAIGNS:
        raise ParameterError(f"unknown campaign {campaign!r}: choose one of {', '.join(WALL_CAMPAIGNS)}")
    section = campaign_section(config, campaign)
    sc = wall_size_config(config, campaign, size)
    walls = section.get("walls") or {}
    where = f"{campaign}/{size}"
    box = _number_list(where, "box", sc.get("box", []))
    if len(box) != 2:
        raise ParameterError(f"{where}: box must be [LX, LY] in h, got {sc.get('box')!r}")
    film_cut = float((sc.get("analysis") or {}).get("film_height", 0.6))
    known_options = None
    runs, seen = [], {}
    entries = sc.get("grid")
    if not isinstance(entries, list) or not entries:
        raise ParameterError(f"{where}: grid must list entries ({{wall: NAME, s_sf: [...]}})")
    for n, entry in enumerate(entries):
        at = f"{where} grid entry {n + 1}"
        if not isinstance(entry, dict) or "wall" not in entry:
            raise ParameterError(f"{at}: an entry needs a wall (one of {', '.join(walls) or 'none defined'})")
        names = entry["wall"] if isinstance(entry["wall"], list) else [entry["wall"]]
        if "name" in entry and len(names) != 1:
            raise ParameterError(f"{at}: a name keys the runs of one wall, not of {names}")
        for wname in names:
            if wname not in walls:
                raise ParameterError(f"{at}: unknown wall {wname!r}: choose one of {', '.join(walls)} "
                                     f"(config/config.yaml {campaign}.walls)")
            wall = walls[wname] or {}
            params = str(wall.get("params", "calibrated"))
            try:
                model_set(params)
            except ParameterError as exc:
                raise ParameterError(f"{at}: wall {wname!r}: {exc}") from None
            label = str(entry.get("name", wname))
            if not re.fullmatch(ENTRY_NAME, label):
                raise ParameterError(f"{at}: name {label!r} must be letters, digits, dots and dashes "
                                     "(it is a folder name; no underscores)")
            scene = {**(wall.get("scene") or {}), **(entry.get("scene") or {})}
            variables = {**(wall.get("vars") or {}), **(entry.get("vars") or {})}
            for opt in scene:
                if opt in RULE_SCENE_OPTIONS:
                    raise ParameterError(f"{at}: scene option {opt!r} is set by the size (box, lz, "
                                         "wall_thickness, gap, prewet), not by a wall")
            if scene:
                known_options = known_options or droplet_option_names()
                unknown = sorted(set(scene) - known_options)
                if unknown:
                    raise ParameterError(f"{at}: wall {wname!r}: {', '.join(unknown)} is no option of pfsph scene "
                                         f"droplet (its options: {', '.join(sorted(known_options - set(RULE_SCENE_OPTIONS)))})")
            for var in variables:
                if var in RULE_VARS:
                    raise ParameterError(f"{at}: deck variable {var!r} is set by the workflow")
            if "s_sf" in entry:
                pairs = [(s, None) for s in _number_list(at, "s_sf", entry["s_sf"])]
            elif "theta0" in entry:
                if params != "calibrated":
                    raise ParameterError(f"{at}: theta0 maps to s_sf for the calibrated set only; give s_sf for "
                                         f"wall {wname!r} (params {params})")
                pairs = [(s_sf_for_theta(t), float(t)) for t in _number_list(at, "theta0", entry["theta0"])]
            else:
                raise ParameterError(f"{at}: give s_sf (or theta0, with the calibrated set)")
            radii = _number_list(at, "radius", entry.get("radius", sc.get("radius")))
            alphas = [check_inclination(a) for a in _number_list(at, "alpha", entry.get("alpha", sc.get("alpha")),
                                                                  positive=False)]
            mus = _number_list(at, "viscosity mu", entry.get("mu", sc.get("mu")))
            prewet = float(entry.get("prewet", sc.get("prewet", 0.0)) or 0.0)
            if not (math.isfinite(prewet) and prewet >= 0):
                raise ParameterError(f"{at}: prewet (film thickness T) must be >= 0 h, got {prewet!r}")
            if prewet >= film_cut:
                raise ParameterError(f"{at}: prewet T = {prewet:g} h reaches the film cut of the analysis "
                                     f"(film_height {film_cut:g} h): the film would count as drop; raise film_height")
            for s_sf, theta in pairs:
                theta = theta if theta is not None else _theta_of(wall, params, s_sf)
                for r in radii:
                    footprint = 2.0 * cap_base_radius(r, theta if theta is not None else LOWEST_THETA)
                    if footprint + 1.0 > min(box):
                        raise ParameterError(
                            f"{at}: a drop of R = {r:g} h at theta0 = {theta if theta is not None else LOWEST_THETA:g} "
                            f"deg rests on a footprint {footprint:.1f} h wide, which with the kernel support (1 h) "
                            f"does not fit the {box[0]:g} x {box[1]:g} h box")
                    for alpha in alphas:
                        for mu in mus:
                            run = WallRun(campaign, size, label, wname, params, r, s_sf, theta, alpha, mu, prewet,
                                          tuple(scene.items()), tuple(variables.items()))
                            if run.key in seen:
                                raise ParameterError(f"{at}: run {run.key} is also in grid entry {seen[run.key]}: "
                                                     "give one of them another name")
                            seen[run.key] = n + 1
                            runs.append(run)
    return runs


def film_particles(prewet: float, box, density: float = NUMBER_DENSITY) -> int:
    """Particles of a film of thickness ``prewet`` (h) on a ``box = (LX, LY)`` wall (:func:`pfsph.scene.prewet`)."""
    return round(density * float(prewet) * float(box[0]) * float(box[1]))


def wall_estimate(config: dict, campaign: str, size: str, throughput: dict | None = None) -> dict:
    """Runs, particle-steps and core-hours of one size of the prewetted or rough campaign.

    The fluid of a run is its drop and its film; its wall, the flat wall of the size's box and thickness,
    deeper by six rms heights on a rough wall (peak to valley of a Gaussian height field).  A wall whose
    density is summed (the paper's set, eq. 16) costs ``wall_summed`` particle-steps per second, its
    wall-wall pairs counted; a constant-density wall ``wall`` (they are excluded).

    Returns
    -------
    dict
        ``runs``, ``steps_per_run``, ``particle_steps``, ``fluid_particle_steps``, ``core_hours``,
        ``max_run_core_hours``.
    """
    tp = dict(throughput or config["throughput"])
    sc = wall_size_config(config, campaign, size)
    runs = wall_grid(config, campaign, size)
    steps = run_steps(sc)
    core_s = psteps = fsteps = longest = 0.0
    for run in runs:
        nf = fluid_particles(run.R) + film_particles(run.prewet, sc["box"])
        depth = float(sc.get("wall_thickness", 1.0)) + 6.0 * float(dict(run.scene).get("rms", 0.0) or 0.0)
        nw = wall_particles(sc["box"], depth)
        wall_rate = float(tp.get("wall_summed", tp["wall"])) if run.model.wall == "summed" else float(tp["wall"])
        seconds = steps * (nf / fluid_rate(tp, config[campaign]["deck"]) + nw / wall_rate)
        core_s += seconds
        longest = max(longest, seconds)
        psteps += steps * (nf + nw)
        fsteps += steps * nf
    return {"runs": len(runs), "steps_per_run": steps, "particle_steps": psteps, "fluid_particle_steps": fsteps,
            "core_hours": core_s / 3600.0, "max_run_core_hours": longest / 3600.0}


def regime_sources(config: dict, size: str) -> list:
    """The tables the regime map of ``size`` is drawn from: ``{"table": path, "optional": bool, ...}``."""
    sc = wall_size_config(config, "regime", size)
    sources = sc.get("sources")
    if not isinstance(sources, list) or not sources:
        raise ParameterError(f"regime/{size}: sources must list the tables of the map ({{table: PATH}})")
    out = []
    for n, src in enumerate(sources):
        if not isinstance(src, dict) or "table" not in src:
            raise ParameterError(f"regime/{size} source {n + 1}: needs a table (a results CSV, {{size}} for the size)")
        # a table of the results folder (config "results"), as every rule writes it: <results>/<campaign>/...
        table = str(Path(str(config.get("results", "results"))) / str(src["table"]).format(size=size))
        out.append({**src, "table": table, "optional": bool(src.get("optional", False))})
    return out


# ----------------------------------------------------------------------------- signals and locks

def make_sigterm_safe() -> bool:
    """Make Snakemake's SIGTERM handler safe to run at any moment; called by the Snakefile.

    Snakemake 9 (``JobScheduler.exit_gracefully``) answers SIGTERM, which Slurm's ``scancel`` and
    ``timeout`` send, by taking the scheduler's lock, a :class:`threading.Lock`, which is not reentrant.
    Python runs a signal handler in the main thread, between two bytecodes; when the signal comes while
    the main thread itself holds that lock (it does while it finishes a job and records it, and while it
    selects the next jobs), the handler waits for a lock its own thread will never release, and the
    campaign hangs.  Here the handler hands the same work to a new thread, which waits for the lock as
    any other thread does and gets it when the main thread lets go: the graceful stop Snakemake means,
    at any moment.  Returns False where Snakemake or its scheduler is not there (nothing to make safe).
    """
    import threading

    try:
        from snakemake.scheduling.job_scheduler import JobScheduler
    except ImportError:
        return False
    original = getattr(JobScheduler, "exit_gracefully", None)
    if original is None:
        return False
    if getattr(original, "pfsph_deferred", False):
        return True

    def exit_gracefully(self, *args):
        threading.Thread(target=original, args=(self, *args), name="pfsph-sigterm", daemon=True).start()

    exit_gracefully.pfsph_deferred = True
    exit_gracefully.__doc__ = original.__doc__
    JobScheduler.exit_gracefully = exit_gracefully
    return True


def running_snakemakes(directory) -> list[int]:
    """PIDs of the Snakemake processes whose ``--directory`` is ``directory`` (from /proc; Linux)."""
    directory = str(Path(directory).resolve())
    pids = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            argv = (proc / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        words = [a.decode(errors="replace") for a in argv if a]
        if not any(w == "snakemake" or w.endswith("/snakemake") for w in words):
            continue
        for k, word in enumerate(words[:-1]):
            if word in ("--directory", "-d") and str(Path(words[k + 1]).resolve()) == directory:
                pids.append(int(proc.name))
    return pids


def stale_locks(directory) -> list[Path]:
    """The Snakemake locks of ``directory`` that no running Snakemake holds (a killed campaign left them)."""
    locks = sorted((Path(directory) / ".snakemake" / "locks").glob("*.lock"))
    return locks if locks and not running_snakemakes(directory) else []

