"""Initial scenes for pfsph runs: drops, flat/rough/prewetted walls, LAMMPS data files.

Conventions (model units, h = m = 1):

* particle type 1 is fluid, type 2 is wall; every particle has mass 1 unless told;
* the box starts at the origin, is periodic in x and y, and the wall lies at the
  bottom in z (the LAMMPS deck chooses the z boundary);
* the default number density is the paper's ``n = 39.2`` per h^3, i.e. a mean
  particle spacing ``a = n**(-1/3) = 0.294 h``;
* walls are built from vertical columns of particles on an ``a``-spaced grid that
  tiles the periodic box exactly; a rough wall's columns end on the height field,
  and every wall is at least ``h`` thick below its lowest point so that a fluid
  particle sees a full kernel support of wall.

Inclined walls are never rotated: the paper tilts gravity instead (eq. 23), see
:func:`gravity_vector`.

Every :meth:`Scene.write` writes the LAMMPS data file and, beside it, a JSON
file with the parameters, seed, particle counts, measured properties and version.
"""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import DumpError, EmptyClusterError, ParameterError

FLUID = 1
WALL = 2
#: Number density of the paper, particles per h^3.
PAPER_DENSITY = 39.2
#: Kernel support in model units.
H = 1.0


def _version():
    try:
        from . import __version__

        return __version__
    except ImportError:
        return "unknown"


def _check_positive(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"{name} must be positive and finite, got {value!r}")
    return v


def spacing(density=PAPER_DENSITY):
    """Mean particle spacing ``a = n**(-1/3)`` (h) at number density ``density`` (1/h^3)."""
    return _check_positive("density", density) ** (-1.0 / 3.0)


@dataclass
class Scene:
    """Particles, box and provenance of an initial configuration.

    Parameters
    ----------
    positions : numpy.ndarray, shape (N, 3)
        Particle positions, h.
    types : numpy.ndarray, shape (N,)
        LAMMPS atom types (1 fluid, 2 wall).
    box : numpy.ndarray, shape (3, 2)
        Lower and upper box bounds per axis, h.
    masses : dict
        Mass per atom type, m.
    metadata : dict
        Parameters, seed, measured properties; written to the JSON file.
    surface : callable or None
        ``surface(x, y) -> z`` of the wall's top particles (h), if there is a wall.
    """

    positions: np.ndarray
    types: np.ndarray
    box: np.ndarray
    masses: dict = field(default_factory=lambda: {FLUID: 1.0, WALL: 1.0})
    metadata: dict = field(default_factory=dict)
    surface: object = None

    def __post_init__(self):
        self.positions = np.asarray(self.positions, dtype=float).reshape(-1, 3)
        self.types = np.asarray(self.types, dtype=int).reshape(-1)
        self.box = np.asarray(self.box, dtype=float).reshape(3, 2)
        if self.types.size != len(self.positions):
            raise ParameterError(
                f"{len(self.positions)} positions but {self.types.size} types"
            )

    @property
    def n_fluid(self):
        """Number of fluid (type 1) particles."""
        return int(np.count_nonzero(self.types == FLUID))

    @property
    def n_wall(self):
        """Number of wall (type 2) particles."""
        return int(np.count_nonzero(self.types == WALL))

    @property
    def lengths(self):
        """Box edge lengths (Lx, Ly, Lz), h."""
        return self.box[:, 1] - self.box[:, 0]

    def counts(self):
        """Particle counts per kind, for the JSON metadata."""
        return {"fluid": self.n_fluid, "wall": self.n_wall, "total": int(self.types.size)}

    def info(self):
        """The JSON document written beside the data file."""
        doc = {
            "pfsph_version": _version(),
            "counts": self.counts(),
            "box": self.box.tolist(),
            "masses": {str(k): float(v) for k, v in sorted(self.masses.items())},
            "types": {"1": "fluid", "2": "wall"},
        }
        doc.update(self.metadata)
        return jsonable(doc)

    def write(self, path, title=None):
        """Write the LAMMPS data file (``atom_style atomic``) and its JSON metadata.

        Parameters
        ----------
        path : str or Path
            Data file to write; the JSON goes to the same name with suffix ``.json``.
        title : str, optional
            First line of the data file.

        Returns
        -------
        tuple of Path
            ``(data_path, json_path)``.
        """
        path = Path(path)
        if self.types.size == 0:
            raise EmptyClusterError("the scene holds no particles; nothing to write")
        pos = self.positions.copy()
        lo, hi = self.box[:, 0], self.box[:, 1]
        length = hi - lo
        pos[:, :2] = lo[:2] + np.mod(pos[:, :2] - lo[:2], length[:2])
        outside = (pos[:, 2] < lo[2]) | (pos[:, 2] > hi[2])
        if np.any(outside):
            z = pos[outside, 2]
            raise ParameterError(
                f"{int(outside.sum())} particles lie outside the box in z "
                f"(z from {z.min():.3f} to {z.max():.3f}, box {lo[2]:.3f}..{hi[2]:.3f})"
            )
        ntypes = max(max(self.masses), int(self.types.max()))
        kind = self.metadata.get("kind", "scene")
        lines = [
            title or f"LAMMPS data file: pfsph scene '{kind}' (pfsph {_version()})",
            "",
            f"{self.types.size} atoms",
            f"{ntypes} atom types",
            "",
            f"{lo[0]:.10g} {hi[0]:.10g} xlo xhi",
            f"{lo[1]:.10g} {hi[1]:.10g} ylo yhi",
            f"{lo[2]:.10g} {hi[2]:.10g} zlo zhi",
            "",
            "Masses",
            "",
        ]
        for t in range(1, ntypes + 1):
            lines.append(f"{t} {float(self.masses.get(t, 1.0)):.10g}")
        lines += ["", "Atoms # atomic", ""]
        ids = np.arange(1, self.types.size + 1)
        body = np.column_stack([ids, self.types, pos])
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", encoding="ascii") as fh:
            fh.write("\n".join(lines) + "\n")
            np.savetxt(fh, body, fmt=["%d", "%d", "%.8f", "%.8f", "%.8f"])
        json_path = path.with_suffix(".json")
        with open(json_path, "w", encoding="utf-8") as fh:
            json.dump(self.info(), fh, indent=2, sort_keys=True)
            fh.write("\n")
        return path, json_path


def jsonable(obj):
    """``obj`` with numpy values turned into plain Python ones and non-finite floats into None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return jsonable(obj.item())
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


# ----------------------------------------------------------------------------
# Drops
# ----------------------------------------------------------------------------


def droplet(radius=None, n_particles=None, density=PAPER_DENSITY, placement="random", seed=0,
            center=(0.0, 0.0, 0.0)):
    """A spherical drop of fluid particles.

    Parameters
    ----------
    radius : float, optional
        Drop radius R, h.  Give exactly one of ``radius`` and ``n_particles``.
    n_particles : int, optional
        Particle count; the radius follows as ``(3 N / (4 pi n))**(1/3)``.
    density : float, optional
        Number density n, 1/h^3 (default 39.2).
    placement : {"random", "lattice"}
        Uniform random positions (the paper's start, to be relaxed), or an fcc
        lattice of density n cut to the sphere.
    seed : int, optional
        Seed of the random placement.
    center : sequence of 3 floats, optional
        Drop centre, h.

    Returns
    -------
    Scene
        Fluid particles only; the box is a cube of edge ``2R + 2h`` around the drop.
    """
    n = _check_positive("density", density)
    if (radius is None) == (n_particles is None):
        raise ParameterError("give exactly one of radius and n_particles")
    if radius is not None:
        r = _check_positive("radius", radius)
        count = int(round(n * 4.0 / 3.0 * math.pi * r**3))
    else:
        if int(n_particles) != n_particles or n_particles < 1:
            raise ParameterError(f"n_particles must be a positive integer, got {n_particles!r}")
        count = int(n_particles)
        r = (3.0 * count / (4.0 * math.pi * n)) ** (1.0 / 3.0)
    c = np.asarray(center, dtype=float).reshape(3)
    if placement == "random":
        rng = np.random.default_rng(seed)
        direction = rng.normal(size=(count, 3))
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        pos = direction * (r * rng.random(count) ** (1.0 / 3.0))[:, None]
    elif placement == "lattice":
        pos = _fcc_ball(r, n)
    else:
        raise ParameterError(f"placement must be 'random' or 'lattice', got {placement!r}")
    if len(pos) == 0:
        raise EmptyClusterError(f"a drop of radius {r:.3f} h at n = {n} holds no particle")
    pos = pos + c
    half = r + H
    box = np.column_stack([c - half, c + half])
    meta = {
        "kind": "droplet",
        "parameters": {"radius": r, "n_particles": int(len(pos)), "density": n,
                       "placement": placement, "center": c},
        "seed": seed if placement == "random" else None,
    }
    return Scene(pos, np.full(len(pos), FLUID), box, metadata=meta)


def _fcc_ball(r, n):
    a = (4.0 / n) ** (1.0 / 3.0)
    k = int(math.ceil(r / a)) + 1
    g = np.arange(-k, k + 1) * a
    base = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
    pts = (base[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    return pts[np.einsum("ij,ij->i", pts, pts) <= r * r]


# ----------------------------------------------------------------------------
# Walls
# ----------------------------------------------------------------------------


def _column_grid(lx, ly, density):
    a = spacing(density)
    nx = max(1, int(round(lx / a)))
    ny = max(1, int(round(ly / a)))
    ax, ay = lx / nx, ly / ny
    az = 1.0 / (density * ax * ay)
    return nx, ny, ax, ay, az


def _fill_columns(height, ax, ay, az, z_bottom):
    """Columns of particles from each height down to at least ``z_bottom``."""
    nx, ny = height.shape
    nk = np.floor((height - z_bottom) / az).astype(int) + 1
    total = int(nk.sum())
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    rep_i = np.repeat(ii.ravel(), nk.ravel())
    rep_j = np.repeat(jj.ravel(), nk.ravel())
    start = np.repeat(np.cumsum(nk.ravel()) - nk.ravel(), nk.ravel())
    k = np.arange(total) - start
    z = height.ravel()[np.ravel_multi_index((rep_i, rep_j), height.shape)] - k * az
    return np.column_stack([(rep_i + 0.5) * ax, (rep_j + 0.5) * ay, z])


class _GridSurface:
    """Periodic bilinear interpolation of the wall's top heights on the column grid."""

    def __init__(self, height, ax, ay):
        self.height = np.asarray(height, dtype=float)
        self.ax, self.ay = ax, ay

    def __call__(self, x, y):
        from scipy.ndimage import map_coordinates

        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        coords = np.vstack([np.ravel(x / self.ax - 0.5), np.ravel(y / self.ay - 0.5)])
        z = map_coordinates(self.height, coords, order=1, mode="grid-wrap")
        return z.reshape(np.shape(x)) if np.ndim(x) else float(z[0])


class _FlatSurface:
    def __init__(self, z):
        self.z = float(z)

    def __call__(self, x, y):
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, self.z) if np.ndim(x) else self.z


def _check_thickness(thickness):
    t = _check_positive("thickness", thickness)
    if t < H:
        raise ParameterError(
            f"wall thickness {t} h is below the kernel support h = {H}; "
            "the fluid must see a full kernel support of wall"
        )
    return t


def flat_wall(lx, ly, thickness=1.0, density=PAPER_DENSITY, lz=16.0, placement="lattice", seed=0):
    """A flat wall slab tiling a periodic ``lx`` x ``ly`` box.

    Parameters
    ----------
    lx, ly : float
        Box lengths in x and y, h (the paper: 32 x 32 or 128 x 64).
    thickness : float, optional
        Depth of wall below its top particle layer, h; at least h (default 1).
    density : float, optional
        Number density of the wall, 1/h^3.
    lz : float, optional
        Box height, h (paper: 16).
    placement : {"lattice", "random"}
        Simple columns on an ``a``-spaced grid that tiles the box, or uniform
        random positions in the slab.
    seed : int, optional
        Seed of the random placement.

    Returns
    -------
    Scene
        Wall particles with the bottom of the slab at z = 0; ``scene.surface``
        gives the top height.
    """
    lx = _check_positive("lx", lx)
    ly = _check_positive("ly", ly)
    n = _check_positive("density", density)
    t = _check_thickness(thickness)
    lz = _check_positive("lz", lz)
    nx, ny, ax, ay, az = _column_grid(lx, ly, n)
    nlayers = int(math.ceil(t / az - 1e-9)) + 1
    top = (nlayers - 1) * az
    if placement == "lattice":
        pos = _fill_columns(np.full((nx, ny), top), ax, ay, az, 0.0)
    elif placement == "random":
        rng = np.random.default_rng(seed)
        count = nx * ny * nlayers
        pos = rng.random((count, 3)) * [lx, ly, top]
    else:
        raise ParameterError(f"placement must be 'lattice' or 'random', got {placement!r}")
    if top >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top:.3f} h)")
    meta = {
        "kind": "flat-wall",
        "parameters": {"lx": lx, "ly": ly, "thickness": t, "density": n, "lz": lz,
                       "placement": placement, "grid": [nx, ny], "layer_spacing": az},
        "seed": seed if placement == "random" else None,
        "wall_top": top,
    }
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    return Scene(pos, np.full(len(pos), WALL), box, metadata=meta, surface=_FlatSurface(top))


def self_affine_surface(nx, ny, dx, dy, hurst, rms, lambda_min, lambda_max, seed=0):
    """Periodic self-affine height field by Fourier (spectral) synthesis.

    The power spectrum is ``C(q) ~ q**(-2 (1 + hurst))`` for wavevectors
    ``2 pi / lambda_max <= |q| <= 2 pi / lambda_min`` and zero elsewhere; each
    Fourier mode has the amplitude of that spectrum and a uniformly random phase,
    taken from the Fourier transform of real Gaussian white noise drawn from
    ``seed`` (so the phases are Hermitian and the field is real).

    Parameters
    ----------
    nx, ny : int
        Grid points in x and y.
    dx, dy : float
        Grid spacing, h.
    hurst : float
        Hurst exponent zeta, 0 < zeta < 1.
    rms : float
        Root-mean-square height, h.
    lambda_min, lambda_max : float
        Short and long cut-off wavelengths, h.
    seed : int, optional
        Seed of the random amplitudes and phases.

    Returns
    -------
    numpy.ndarray, shape (nx, ny)
        Heights with zero mean and the requested rms, h.
    """
    zeta = float(hurst)
    if not (0.0 < zeta < 1.0):
        raise ParameterError(f"Hurst exponent must lie in (0, 1), got {hurst!r}")
    rms = _check_positive("rms", rms)
    lmin = _check_positive("lambda_min", lambda_min)
    lmax = _check_positive("lambda_max", lambda_max)
    if lmin >= lmax:
        raise ParameterError(f"lambda_min ({lmin}) must be smaller than lambda_max ({lmax})")
    if lmin < 2.0 * max(dx, dy):
        raise ParameterError(
            f"lambda_min = {lmin} h is below twice the grid spacing ({2 * max(dx, dy):.3f} h)"
        )
    if lmax > max(nx * dx, ny * dy) * (1 + 1e-9):
        raise ParameterError(
            f"lambda_max = {lmax} h exceeds the box ({nx * dx:.3f} x {ny * dy:.3f} h)"
        )
    qx = 2 * np.pi * np.fft.fftfreq(nx, dx)
    qy = 2 * np.pi * np.fft.fftfreq(ny, dy)
    q = np.hypot(qx[:, None], qy[None, :])
    band = (q >= 2 * np.pi / lmax * (1 - 1e-9)) & (q <= 2 * np.pi / lmin * (1 + 1e-9))
    if np.count_nonzero(band) < 2:
        raise ParameterError(
            f"no Fourier modes between lambda_min = {lmin} and lambda_max = {lmax} on this grid"
        )
    amp = np.zeros_like(q)
    amp[band] = q[band] ** (-(1.0 + zeta))
    rng = np.random.default_rng(seed)
    white = np.fft.fft2(rng.normal(size=q.shape))
    phase = white / np.maximum(np.abs(white), np.finfo(float).tiny)
    z = np.fft.ifft2(amp * phase).real
    z -= z.mean()
    return z * (rms / z.std())


def measure_hurst(height, dx, dy, lambda_min, lambda_max, method="psd"):
    """Hurst exponent of a periodic height field.

    Parameters
    ----------
    height : numpy.ndarray, shape (nx, ny)
        Heights on a regular periodic grid, h.
    dx, dy : float
        Grid spacing, h.
    lambda_min, lambda_max : float
        Wavelength band of the self-affine regime, h.
    method : {"psd", "hhc"}
        ``"psd"``: slope of the power spectrum, ``C(q) ~ q**(-2 - 2 zeta)``,
        fitted to log-power averaged in log-spaced bins of |q| inside the band.
        ``"hhc"``: slope of the height-height correlation
        ``sqrt(<(z(x + r) - z(x))**2>) ~ r**zeta`` for ``lambda_min <= r <= lambda_max / 4``.
        For band-limited surfaces this estimator is biased towards 0.5 (it
        reads about 0.31 / 0.47 / 0.61 for zeta = 0.25 / 0.5 / 0.75 with the
        default band on a 24 h box); it is reported as a cross-check.

    Returns
    -------
    float
        Measured Hurst exponent zeta.
    """
    z = np.asarray(height, dtype=float)
    z = z - z.mean()
    nx, ny = z.shape
    spec = np.abs(np.fft.fft2(z)) ** 2
    if method == "psd":
        qx = 2 * np.pi * np.fft.fftfreq(nx, dx)
        qy = 2 * np.pi * np.fft.fftfreq(ny, dy)
        q = np.hypot(qx[:, None], qy[None, :]).ravel()
        qlo, qhi = 2 * np.pi / lambda_max, 2 * np.pi / lambda_min
        edges = np.geomspace(qlo, qhi, 16)
        idx = np.digitize(q, edges)
        logq, logc = [], []
        for b in range(1, len(edges)):
            sel = idx == b
            if np.count_nonzero(sel) >= 1:
                logq.append(np.log(q[sel]).mean())
                logc.append(np.log(spec.ravel()[sel]).mean())
        if len(logq) < 3:
            raise ParameterError("too few Fourier modes in the band to measure the Hurst exponent")
        slope = np.polyfit(logq, logc, 1)[0]
        return float(-slope / 2.0 - 1.0)
    if method == "hhc":
        corr = np.fft.ifft2(spec).real / z.size
        structure = 2.0 * (corr.flat[0] - corr)
        rx = np.fft.fftfreq(nx, 1.0 / nx) * dx
        ry = np.fft.fftfreq(ny, 1.0 / ny) * dy
        r = np.hypot(rx[:, None], ry[None, :]).ravel()
        edges = np.geomspace(lambda_min, lambda_max / 4.0, 12)
        idx = np.digitize(r, edges)
        logr, logs = [], []
        for b in range(1, len(edges)):
            sel = idx == b
            if np.count_nonzero(sel):
                logr.append(np.log(r[sel]).mean())
                logs.append(0.5 * np.log(structure.ravel()[sel].mean()))
        if len(logr) < 3:
            raise ParameterError("too few separations in the band to measure the Hurst exponent")
        return float(np.polyfit(logr, logs, 1)[0])
    raise ParameterError(f"method must be 'psd' or 'hhc', got {method!r}")


def rough_wall(lx, ly, hurst, rms, lambda_min=None, lambda_max=None, thickness=1.0,
               density=PAPER_DENSITY, lz=16.0, seed=0):
    """A self-affine rough wall tiling a periodic ``lx`` x ``ly`` box.

    The height field comes from :func:`self_affine_surface` on the wall's column
    grid (spacing ``a``); each column of particles ends exactly on the height
    field and reaches down to ``thickness`` below the lowest point.

    Parameters
    ----------
    lx, ly : float
        Box lengths, h.
    hurst : float
        Hurst exponent zeta in (0, 1) (paper: 0.25, 0.5, 0.75).
    rms : float
        Root-mean-square height of the surface, h.
    lambda_min : float, optional
        Short cut-off wavelength, h (default ``4 a``, about 1.2 h).
    lambda_max : float, optional
        Long cut-off wavelength, h (default ``min(lx, ly)``).
    thickness : float, optional
        Wall depth below the lowest surface point, h; at least h.
    density : float, optional
        Number density of the wall, 1/h^3.
    lz : float, optional
        Box height, h.
    seed : int, optional
        Seed of the spectral synthesis; the same seed gives the same wall.

    Returns
    -------
    Scene
        Wall particles, bottom at z = 0.  ``metadata["measured"]`` holds the rms
        and the Hurst exponent measured on the particles' top heights by the
        power spectrum and the height-height correlation.
    """
    lx = _check_positive("lx", lx)
    ly = _check_positive("ly", ly)
    n = _check_positive("density", density)
    t = _check_thickness(thickness)
    lz = _check_positive("lz", lz)
    zeta = float(hurst)
    if not (0.0 < zeta < 1.0):
        raise ParameterError(f"Hurst exponent must lie in (0, 1), got {hurst!r}")
    a = spacing(n)
    lmin = 4.0 * a if lambda_min is None else lambda_min
    lmax = min(lx, ly) if lambda_max is None else lambda_max
    nx, ny, ax, ay, az = _column_grid(lx, ly, n)
    z = self_affine_surface(nx, ny, ax, ay, zeta, rms, lmin, lmax, seed=seed)
    # lowest column top at t + az: every column then reaches at least t below it
    top = z - z.min() + t + az
    if top.max() >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top.max():.3f} h)")
    pos = _fill_columns(top, ax, ay, az, 0.0)
    measured = {
        "rms": float(top.std()),
        "hurst_psd": measure_hurst(top, ax, ay, lmin, lmax, "psd"),
        "hurst_hhc": measure_hurst(top, ax, ay, lmin, lmax, "hhc"),
        "mean_top": float(top.mean()),
        "max_top": float(top.max()),
    }
    meta = {
        "kind": "rough-wall",
        "parameters": {"lx": lx, "ly": ly, "hurst": zeta, "rms": float(rms), "lambda_min": float(lmin),
                       "lambda_max": float(lmax), "thickness": t, "density": n, "lz": lz,
                       "grid": [nx, ny], "layer_spacing": az},
        "seed": seed,
        "measured": measured,
        "wall_top": float(top.max()),
    }
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    scene = Scene(pos, np.full(len(pos), WALL), box, metadata=meta, surface=_GridSurface(top, ax, ay))
    scene.height_map = top
    return scene


def prewet(wall, thickness, density=PAPER_DENSITY, seed=0):
    """Add a fluid film of given thickness on top of any wall.

    The film carries ``density * thickness`` particles per unit wall area, in
    ``max(1, round(thickness / a))`` layers that follow the wall's surface at
    heights ``(k + 1/2) * thickness / layers`` above it, at random x, y.

    Parameters
    ----------
    wall : Scene
        A scene with a wall (from :func:`flat_wall` or :func:`rough_wall`).
    thickness : float
        Film thickness, h (paper: 0.3-0.5 h).
    density : float, optional
        Number density of the film, 1/h^3.
    seed : int, optional
        Seed of the film positions.

    Returns
    -------
    Scene
        The wall plus the film (type 1); ``metadata["film"]`` records it.
    """
    if wall.surface is None:
        raise ParameterError("prewet needs a scene with a wall surface (flat_wall or rough_wall)")
    t = _check_positive("film thickness", thickness)
    n = _check_positive("density", density)
    lx, ly = wall.lengths[:2]
    layers = max(1, int(round(t / spacing(n))))
    per_layer = int(round(n * t * lx * ly / layers))
    rng = np.random.default_rng(seed)
    chunks = []
    for k in range(layers):
        xy = rng.random((per_layer, 2)) * [lx, ly] + wall.box[:2, 0]
        zk = wall.surface(xy[:, 0], xy[:, 1]) + (k + 0.5) * t / layers
        chunks.append(np.column_stack([xy, zk]))
    film = np.vstack(chunks)
    if film[:, 2].max() >= wall.box[2, 1]:
        raise ParameterError("the film does not fit below the top of the box")
    meta = dict(wall.metadata)
    meta["film"] = {"thickness": t, "density": n, "layers": layers, "n_particles": int(len(film)),
                    "seed": seed}
    meta["kind"] = f"prewetted-{wall.metadata.get('kind', 'wall')}"
    scene = Scene(np.vstack([wall.positions, film]),
                  np.concatenate([wall.types, np.full(len(film), FLUID)]),
                  wall.box.copy(), dict(wall.masses), meta, wall.surface)
    if hasattr(wall, "height_map"):
        scene.height_map = wall.height_map
    return scene


def place_droplet(wall, drop, x=None, y=None, gap=0.0, clearance=None, lz=None):
    """Put a drop on (or a small gap above) a wall scene.

    Parameters
    ----------
    wall : Scene
        Wall, possibly prewetted (:func:`prewet`).
    drop : Scene
        Drop from :func:`droplet` or :func:`carve_droplet` (fluid only).
    x, y : float, optional
        Horizontal position of the drop's centre, h (default: box centre).
    gap : float, optional
        Extra height between the resting position and the drop, h.  The paper
        "slowly brings" drops into contact: a gap of ~0.5 h lets gravity do it.
    clearance : float, optional
        Distance of the drop's lowest particle above the highest wall (or film)
        point under its footprint, h (default: the spacing ``a`` of the wall).
    lz : float, optional
        New box height, h (default: the wall's, enlarged to hold the drop plus h).

    Returns
    -------
    Scene
        Wall + drop; film particles closer than ``a/2`` to a drop particle are removed.
        Inclination is set in the deck through gravity (:func:`gravity_vector`).
    """
    if wall.surface is None:
        raise ParameterError("place_droplet needs a scene with a wall surface")
    if drop.n_fluid == 0:
        raise EmptyClusterError("the drop holds no fluid particles")
    gap = float(gap)
    if gap < 0:
        raise ParameterError(f"gap must be >= 0, got {gap}")
    dens = wall.metadata.get("parameters", {}).get("density", PAPER_DENSITY)
    a = spacing(dens)
    clearance = a if clearance is None else float(clearance)
    lx, ly = wall.lengths[:2]
    cx = wall.box[0, 0] + lx / 2 if x is None else float(x)
    cy = wall.box[1, 0] + ly / 2 if y is None else float(y)
    dpos = drop.positions - drop.positions.mean(axis=0)
    extent = np.ptp(dpos[:, :2], axis=0)
    if extent[0] >= lx or extent[1] >= ly:
        raise ParameterError(
            f"the drop ({extent[0]:.2f} x {extent[1]:.2f} h) does not fit the box ({lx:.2f} x {ly:.2f} h)"
        )
    xs = dpos[:, 0] + cx
    ys = dpos[:, 1] + cy
    base = wall.surface(xs, ys)
    film = wall.metadata.get("film")
    if film:
        base = base + film["thickness"]
    shift = np.max(base - dpos[:, 2]) + clearance + gap
    placed = np.column_stack([xs, ys, dpos[:, 2] + shift])
    positions, types = wall.positions, wall.types
    if film:
        from scipy.spatial import cKDTree

        tree = cKDTree(np.column_stack([np.mod(placed[:, :2], [lx, ly]), placed[:, 2]]), boxsize=None)
        fl = types == FLUID
        wrapped = np.column_stack([np.mod(positions[:, :2], [lx, ly]), positions[:, 2]])
        dist, _ = tree.query(wrapped[fl], distance_upper_bound=a / 2)
        keep = np.ones(len(types), bool)
        keep[np.flatnonzero(fl)[np.isfinite(dist)]] = False
        positions, types = positions[keep], types[keep]
    top_needed = placed[:, 2].max() + H
    box = wall.box.copy()
    box[2, 1] = max(box[2, 1], top_needed) if lz is None else float(lz)
    if box[2, 1] < top_needed:
        raise ParameterError(f"lz = {lz} h is too low for the drop (needs {top_needed:.2f} h)")
    meta = dict(wall.metadata)
    meta["kind"] = f"droplet-on-{wall.metadata.get('kind', 'wall')}"
    meta["wall"] = wall.metadata
    meta["drop"] = drop.metadata
    meta["placement"] = {"x": cx, "y": cy, "gap": gap, "clearance": clearance,
                         "lowest_drop_z": float(placed[:, 2].min())}
    scene = Scene(np.vstack([positions, placed]),
                  np.concatenate([types, np.full(len(placed), FLUID)]),
                  box, dict(wall.masses), meta, wall.surface)
    return scene


def gravity_vector(g, alpha_deg):
    """Body force of an inclined wall, eq. 23 (the wall stays horizontal).

    Parameters
    ----------
    g : float
        Magnitude of the gravitational acceleration (model: 0.0001139).
    alpha_deg : float
        Inclination of the wall from the horizontal, degrees (0-90).

    Returns
    -------
    numpy.ndarray, shape (3,)
        ``g (cos(90 deg - alpha), 0, -sin(90 deg - alpha))``; the drop runs downhill in +x.
    """
    g = float(g)
    if g < 0 or not math.isfinite(g):
        raise ParameterError(f"g must be non-negative and finite, got {g}")
    alpha = float(alpha_deg)
    if not (0.0 <= alpha <= 90.0):
        raise ParameterError(f"inclination alpha must lie in [0, 90] degrees, got {alpha_deg!r}")
    beta = math.radians(90.0 - alpha)
    return np.array([g * math.cos(beta), 0.0, -g * math.sin(beta)])


# ----------------------------------------------------------------------------
# The paper's pre-relaxation
# ----------------------------------------------------------------------------


def random_box(length, density=PAPER_DENSITY, seed=0):
    """Randomly placed fluid filling a periodic cube, the paper's initial state.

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
    """
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (3,)).copy()
    for v in lengths:
        _check_positive("box length", v)
    n = _check_positive("density", density)
    count = int(round(n * np.prod(lengths)))
    rng = np.random.default_rng(seed)
    pos = rng.random((count, 3)) * lengths
    box = np.column_stack([np.zeros(3), lengths])
    meta = {"kind": "random-box", "parameters": {"lengths": lengths, "density": n}, "seed": seed}
    return Scene(pos, np.full(count, FLUID), box, metadata=meta)


def relaxation_deck(data_in, data_out, viscosity=1.0, v_stop=1.0e-4, max_steps=20000, check_every=100,
                    dt0=1.0e-3, mass=1.0, density=PAPER_DENSITY):
    """LAMMPS input that relaxes randomly placed fluid the paper's way (section 2).

    Cohesion ``s = 0``, ``g = 0``, a periodic box and a high viscosity damp the
    spurious velocities of the random start; the run stops when the largest
    particle speed falls below ``v_stop`` (or after ``max_steps``) and writes the
    relaxed configuration.

    Parameters
    ----------
    data_in : str
        Data file to read (e.g. from ``random_box(...).write``).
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
        Initial time step before ``fix pfsph/dt`` adapts it.
    mass : float, optional
        Particle mass, used to turn kinetic energy into speed.
    density : float, optional
        Rest density rho0 of the linear EOS used while relaxing (m/h^3).  The
        van der Waals EOS is not used here: random placement puts local
        densities beyond its singularity.

    Returns
    -------
    str
        The deck text.
    """
    mu = _check_positive("viscosity", viscosity)
    _check_positive("v_stop", v_stop)
    return f"""# Pre-relaxation of randomly placed SPH fluid (Kordilla et al. 2013, section 2):
# no cohesion (s = 0), no gravity, periodic box, high viscosity mu = {mu:g}
# until the largest particle speed drops below {v_stop:g} h per time unit.
units           lj
atom_style      atomic
dimension       3
boundary        p p p
atom_modify     map array
comm_modify     vel yes
read_data       {data_in}

pair_style      pfsph 1.0 cohesion shared
pair_coeff      * * 0.0 {mu:g}
# linear EOS (c = 1, near the scaled vdW sound speed 0.97 at rho0): a random start
# has local densities beyond the vdW singularity scale/b = 51 (measured: 57)
fix             dens all pfsph/density eos linear 1.0 {density:g}
fix             move all nve
fix             dt all pfsph/dt
timestep        {dt0:g}

compute         kea all ke/atom
compute         kemax all reduce max c_kea
variable        vmax equal sqrt(2.0*c_kemax/{mass:g})
thermo_style    custom step time dt ke v_vmax
thermo          {int(check_every)}
fix             stop all halt {int(check_every)} v_vmax < {v_stop:g} error continue
run             {int(max_steps)}
write_data      {data_out} nocoeff
"""


def read_data(path):
    """Read a LAMMPS data file (``atom_style atomic``) into a :class:`Scene`.

    Parameters
    ----------
    path : str or Path
        Data file, e.g. written by ``write_data`` after :func:`relaxation_deck`.

    Returns
    -------
    Scene
        Positions and types; the box is taken from the file's header.
    """
    import warnings

    import MDAnalysis as mda

    path = Path(path)
    if not path.is_file():
        raise DumpError(f"data file {str(path)!r} does not exist")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            u = mda.Universe(str(path), format="DATA", atom_style="id type x y z")
    except Exception as exc:
        raise DumpError(f"cannot read LAMMPS data file {str(path)!r}: {exc}") from None
    box = np.zeros((3, 2))
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) >= 4 and parts[2] in ("xlo", "ylo", "zlo"):
                box["xyz".index(parts[2][0])] = [float(parts[0]), float(parts[1])]
            if parts[:1] == ["Atoms"]:
                break
    if not np.all(box[:, 1] > box[:, 0]):
        raise DumpError(f"data file {str(path)!r} lacks xlo/ylo/zlo box bounds")
    order = np.argsort(u.atoms.ids)
    pos = u.atoms.positions[order].astype(float)
    types = u.atoms.types[order].astype(int)
    return Scene(pos, types, box, metadata={"kind": "read", "source": str(path)})


def carve_droplet(source, radius, center=None):
    """Cut a spherical drop out of relaxed bulk fluid (the paper's drop start).

    Parameters
    ----------
    source : Scene or str or Path
        Relaxed periodic fluid (:func:`read_data` of the deck's output), or its path.
    radius : float
        Drop radius, h; must be below half the smallest box edge.
    center : sequence of 3 floats, optional
        Centre of the cut (default: box centre).

    Returns
    -------
    Scene
        Fluid drop re-centred at the origin of its own cube box.
    """
    scene = source if isinstance(source, Scene) else read_data(source)
    r = _check_positive("radius", radius)
    lengths = scene.lengths
    if 2 * r >= lengths.min():
        raise ParameterError(f"radius {r} h does not fit the box (smallest edge {lengths.min():.2f} h)")
    c = scene.box.mean(axis=1) if center is None else np.asarray(center, float)
    d = scene.positions - c
    d -= lengths * np.round(d / lengths)
    fluid = scene.types == FLUID
    sel = fluid & (np.einsum("ij,ij->i", d, d) <= r * r)
    if not np.any(sel):
        raise EmptyClusterError(f"no fluid particle within radius {r} h of {c.tolist()}")
    pos = d[sel]
    half = r + H
    box = np.array([[-half, half]] * 3)
    meta = {"kind": "droplet", "parameters": {"radius": r, "n_particles": int(sel.sum()),
                                               "carved_from": scene.metadata}, "seed": None}
    return Scene(pos, np.full(int(sel.sum()), FLUID), box, metadata=meta)
