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
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from .errors import MissingFileError, ParameterError
from .params import NUMBER_DENSITY, s_sf_for_theta

#: the campaigns, in the order they are listed
CAMPAIGNS = ("critical", "sliding")


def fmt(value) -> str:
    """A parameter as it appears in paths and run names: ``2``, ``1.77``, ``0.035``."""
    return f"{float(value):g}"


def load_config(path) -> dict:
    """The campaign configuration (``config/config.yaml``)."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"campaign configuration {str(path)!r} does not exist")
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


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


def check_inclination(alpha) -> float:
    """An inclination in degrees, 0 < alpha <= 90 (a wall steeper than vertical is a ceiling)."""
    a = float(alpha)
    if not math.isfinite(a) or a <= 0.0:
        raise ParameterError(f"inclination alpha must be > 0 deg, got {alpha!r}")
    if a > 90.0:
        raise ParameterError(f"inclination alpha must be <= 90 deg (a vertical wall), got {alpha!r}")
    return a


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


def run_steps(campaign_config: dict) -> int:
    """Steps of one run at most: the stage lengths named in ``stages`` summed (an entry ``a*b`` is the
    product of two -var values, e.g. ``hold*maxchunks``), plus, with ``tilt``, the tilt of the critical
    drop: ``alpha_max / dalpha`` blocks of ``block`` steps."""
    v = campaign_config.get("vars", {})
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
        ``size``, ``throughput`` and, per campaign, ``runs``, ``steps_per_run``, ``wall_particles``,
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
        steps = run_steps(run_config(config, size, name))
        nw = wall_particles(c["box"], c.get("wall_thickness", 1.0))
        core_s = psteps = fsteps = 0.0
        longest = 0.0
        for run in runs:
            nf = fluid_particles(run.R)
            seconds = steps * (nf / float(tp["fluid"]) + nw / float(tp["wall"]))
            core_s += seconds
            longest = max(longest, seconds)
            psteps += steps * (nf + nw)
            fsteps += steps * nf
        out["campaigns"][name] = {"runs": len(runs), "steps_per_run": steps, "wall_particles": nw,
                                  "particle_steps": psteps, "fluid_particle_steps": fsteps,
                                  "core_hours": core_s / 3600.0, "max_run_core_hours": longest / 3600.0}
        total += core_s / 3600.0
    out["core_hours"] = total
    return out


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
