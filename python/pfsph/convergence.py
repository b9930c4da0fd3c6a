"""Convergence of a measured quantity against a numerical knob, and what each setting costs.

A sequence of runs differs in one knob (resolution, hold length, wall thickness, ...) and
measures one quantity Q.  The knob is written as a step size ``h`` that goes to 0 in the
converged limit: for the resolution ``h = 1/R`` with R the drop radius in units of the kernel
support (R/h of the docs), for a hold ``1/steps``, and so on.  Away from 0 a convergent
discretisation behaves as

    Q(h) = Q_inf + C h^p

with the observed order ``p``.  This module gives:

* :func:`richardson`: ``p``, ``Q_inf`` and its uncertainty from three or more runs, or a clear
  "not in the asymptotic range" verdict (with the reason) when the changes between the runs do
  not support an order: they change sign, they grow instead of shrinking, they lie within the
  noise of the runs, or the local orders of successive triplets disagree;
* :func:`error_bounds`: the error of every run against the best estimate of the converged value
  (``Q_inf`` where the sequence allows it, else the finest run, whose own error is then taken to
  be the last change);
* :func:`pareto_front`: the runs no other run beats in both cost and error;
* :func:`recommend`: the cheapest run whose error bound is within a tolerance.

Everything here is arithmetic on arrays; which runs of ``results/`` form a sequence is
:mod:`pfsph.speed_accuracy`'s business.

Examples
--------
>>> import numpy as np
>>> h = np.array([0.5, 0.25, 0.125])
>>> r = richardson(h, 3.0 + 2.0 * h**2)
>>> round(r.order, 6), round(r.q_inf, 6), r.asymptotic
(2.0, 3.0, True)
>>> richardson([0.5, 0.4, 1 / 3], [113.9, 115.0, 112.6]).reason[:12]
'non-monotone'
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .errors import FitError, ParameterError

#: orders outside this range are not taken as an asymptotic order: below, Q_inf lies far beyond
#: the runs (and a slower-than-0.5 "order" is more likely a trend of another kind); above, the
#: changes shrink faster than any discretisation of the model would make them
ORDER_RANGE = (0.5, 6.0)
#: local orders of successive triplets must agree within this fraction of their mean
ORDER_SPREAD = 0.5
#: a change between two runs smaller than this many times its noise (the two runs' errors added in
#: quadrature) is not resolved
NOISE_FACTOR = 2.0


@dataclass(frozen=True)
class Extrapolation:
    """What a sequence of runs says about its converged value.

    Attributes
    ----------
    h, q, q_err : tuple of float
        The runs, coarse (largest h) to fine; ``q_err`` is empty when no errors were given.
    asymptotic : bool
        Whether the sequence supports an order (then ``order``, ``q_inf`` are Richardson's).
    order, order_err : float
        Observed order p and its uncertainty (NaN when not asymptotic or unknown).
    q_inf, q_inf_err : float
        Extrapolated Q(h -> 0) and its uncertainty (NaN when not asymptotic).
    local_orders : tuple of float
        Order of each consecutive triplet of runs (NaN where a triplet is non-monotone).
    reason : str
        Why the sequence is not in the asymptotic range ("" when it is).
    reference, reference_err : float
        The value errors are taken against: ``q_inf`` (``reference_kind = "richardson"``), else
        the finest run (``"finest"``), with the last change between runs as its own uncertainty.
    reference_kind : str
    """

    h: tuple
    q: tuple
    q_err: tuple
    asymptotic: bool
    order: float
    order_err: float
    q_inf: float
    q_inf_err: float
    local_orders: tuple
    reason: str
    reference: float
    reference_err: float
    reference_kind: str

    def as_dict(self) -> dict:
        return asdict(self)


def _sorted_runs(h, q, q_err):
    h = np.asarray(h, dtype=float)
    q = np.asarray(q, dtype=float)
    if h.ndim != 1 or h.shape != q.shape:
        raise ParameterError(f"h and q must be 1-d arrays of the same length, got shapes {h.shape} and {q.shape}")
    if not (np.all(np.isfinite(h)) and np.all(h > 0)):
        raise ParameterError(f"step sizes h must be positive and finite, got {h.tolist()}")
    if not np.all(np.isfinite(q)):
        raise ParameterError(f"measured values q must be finite, got {q.tolist()}")
    if len(np.unique(h)) != len(h):
        raise ParameterError(f"step sizes h must be distinct, got {h.tolist()}")
    if q_err is not None:
        q_err = np.asarray(q_err, dtype=float)
        if q_err.shape != q.shape or not np.all(np.isfinite(q_err)) or np.any(q_err < 0):
            raise ParameterError(f"q_err must be one finite non-negative error per run, got {np.ravel(q_err).tolist()}")
    order = np.argsort(-h)  # coarse to fine
    return h[order], q[order], None if q_err is None else q_err[order]


def _ratio(p, h1, h2, h3):
    """(h1^p - h2^p) / (h2^p - h3^p) for h1 > h2 > h3 > 0 (its p -> 0 limit at p = 0)."""
    if abs(p) < 1e-9:
        return math.log(h1 / h2) / math.log(h2 / h3)
    return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p)


def local_order(h, q) -> float:
    """Order p of three runs ``(h_k, q_k)``: the p for which Q_inf + C h^p passes through all three.

    The ratio of the two changes, (q2 - q1)/(q3 - q2), equals (h1^p - h2^p)/(h2^p - h3^p), which
    grows monotonically from 0 (p -> -inf) to inf (p -> inf); for a constant refinement ratio r it is
    r^p, so p = ln(ratio)/ln(r).  A negative p means the changes grow as h shrinks.

    Returns
    -------
    float
        p, or NaN when the two changes differ in sign or one is zero (no such curve exists).
    """
    from scipy.optimize import brentq

    (h1, h2, h3), (q1, q2, q3) = _sorted_runs(h, q, None)[:2]
    d1, d2 = q2 - q1, q3 - q2
    if d1 == 0 or d2 == 0 or (d1 > 0) != (d2 > 0):
        return math.nan
    h1, h2, h3 = 1.0, h2 / h1, h3 / h1  # scale-free: keeps h^p finite over the bracket
    target = math.log(d1 / d2)

    def f(p):
        return math.log(_ratio(p, h1, h2, h3)) - target

    lo, hi = -30.0, 30.0
    if f(lo) > 0:
        return -math.inf
    if f(hi) < 0:
        return math.inf
    return float(brentq(f, lo, hi, xtol=1e-12))


def _exact_three(h, q):
    """(p, C, Q_inf) of the curve through three runs."""
    p = local_order(h, q)
    c = (q[0] - q[1]) / (h[0] ** p - h[1] ** p)
    return p, c, q[2] - c * h[2] ** p


def _floats(values) -> tuple:
    return () if values is None else tuple(float(x) for x in values)


def _fmt(x) -> str:
    return f"{x:.4g}"


def richardson(h, q, q_err=None, order_range=ORDER_RANGE, spread=ORDER_SPREAD,
               noise_factor=NOISE_FACTOR) -> Extrapolation:
    """Observed order and extrapolated value of a sequence of three or more runs.

    Parameters
    ----------
    h : array_like
        Step size of each run (positive, distinct; any order): 1/R for the resolution.
    q : array_like
        Measured value of each run.
    q_err : array_like, optional
        Noise of each value (e.g. its frame-to-frame standard deviation), same units as q.
    order_range : (float, float), optional
        Orders accepted as asymptotic.
    spread : float, optional
        Local orders of successive triplets must agree within ``spread`` times their mean.
    noise_factor : float, optional
        A change smaller than ``noise_factor`` times its noise is not resolved.

    Returns
    -------
    Extrapolation
        With three runs, p is the local order and Q_inf the exact extrapolation; its uncertainty is
        propagated from ``q_err`` when given, else taken as the extrapolation distance |Q_inf - q_finest|.
        With four or more runs, p and Q_inf come from a least-squares fit of Q_inf + C h^p (weighted by
        ``q_err`` when given) and their uncertainties from its covariance.

    Raises
    ------
    FitError
        With fewer than three runs.
    ParameterError
        For non-positive or repeated h, non-finite q, or errors of the wrong shape.
    """
    h, q, e = _sorted_runs(h, q, q_err)
    n = len(h)
    if n < 3:
        raise FitError(f"a Richardson estimate needs three or more runs, got {n}")
    d = np.diff(q)
    local = tuple(local_order(h[k:k + 3], q[k:k + 3]) for k in range(n - 2))
    last_change = float(abs(d[-1]))

    def verdict(reason):
        return Extrapolation(_floats(h), _floats(q), _floats(e), False, math.nan, math.nan,
                             math.nan, math.nan, local, reason, float(q[-1]), last_change, "finest")

    changes = ", ".join(f"{x:+.4g}" for x in d)
    if np.any(d == 0) or np.any(np.sign(d[1:]) != np.sign(d[:-1])):
        return verdict(f"non-monotone: the changes from coarse to fine are {changes}; the sequence is not in "
                       "the asymptotic range")
    if e is not None:
        noise = np.hypot(e[1:], e[:-1])
        small = np.nonzero(np.abs(d) < noise_factor * noise)[0]
        if small.size:
            k = int(small[0])
            return verdict(f"the change from h = {_fmt(h[k])} to {_fmt(h[k + 1])} ({d[k]:+.4g}) is within "
                           f"{noise_factor:g} x its noise ({noise[k]:.4g}): no order can be resolved; not in the "
                           "asymptotic range")
    lo, hi = order_range
    for k, p in enumerate(local):
        if not lo <= p <= hi:
            what = ("p < 0: measured per step in h, the changes grow" if p < 0 else
                    "the changes shrink too slowly" if p < lo else "the changes shrink too fast")
            return verdict(f"local order {p:.3g} of the runs h = {_fmt(h[k])}, {_fmt(h[k + 1])}, {_fmt(h[k + 2])} "
                           f"lies outside [{lo:g}, {hi:g}] ({what}: changes {changes}); not in the asymptotic range")
    if len(local) > 1:
        mean = float(np.mean(local))
        if max(local) - min(local) > spread * mean:
            return verdict("the local orders of successive triplets disagree ("
                           + ", ".join(f"{p:.3g}" for p in local)
                           + f", more than {spread:g} x their mean apart); not in the asymptotic range")

    if n == 3:
        p, c, q_inf = _exact_three(h, q)
        if e is not None and np.any(e > 0):
            jac = np.zeros((2, 3))
            for k in range(3):
                step = max(1e-6 * abs(d).min(), 1e-12)
                qp = q.copy()
                qp[k] += step
                pk, _, qk = _exact_three(h, qp)
                jac[:, k] = ((pk - p) / step, (qk - q_inf) / step)
            order_err, q_inf_err = (float(math.sqrt(np.sum((row * e) ** 2))) for row in jac)
        else:
            order_err, q_inf_err = math.nan, float(abs(q_inf - q[-1]))
    else:
        from scipy.optimize import curve_fit

        scale = h[0]

        def model(x, qi, c, p):
            return qi + c * (x / scale) ** p

        p0 = float(np.clip(np.median(local), lo, hi))
        c0 = (q[0] - q[-1]) / (1.0 - (h[-1] / scale) ** p0)
        sigma = None if e is None or not np.all(e > 0) else e
        try:
            popt, pcov = curve_fit(model, h, q, p0=[q[-1] - c0 * (h[-1] / scale) ** p0, c0, p0], sigma=sigma,
                                   absolute_sigma=sigma is not None, maxfev=20000)
        except (RuntimeError, ValueError) as exc:
            return verdict(f"the fit of Q_inf + C h^p did not converge ({exc}); not in the asymptotic range")
        q_inf, _, p = (float(x) for x in popt)
        if not lo <= p <= hi:
            return verdict(f"the fitted order {p:.3g} lies outside [{lo:g}, {hi:g}]; not in the asymptotic range")
        perr = np.sqrt(np.abs(np.diag(pcov))) if np.all(np.isfinite(pcov)) else np.full(3, math.nan)
        q_inf_err, order_err = float(perr[0]), float(perr[2])
    return Extrapolation(_floats(h), _floats(q), _floats(e), True, float(p), float(order_err),
                         float(q_inf), float(q_inf_err), local, "", float(q_inf), float(q_inf_err), "richardson")


def finest_reference(h, q) -> Extrapolation:
    """The finest run as the reference of a sequence too short for :func:`richardson` (one or two runs).

    The reference's own uncertainty is unknown (NaN): two runs give one change, which is the error of
    the coarser run against the finer, not the error of the finer one.
    """
    h, q, _ = _sorted_runs(h, q, None)
    if len(h) < 1:
        raise FitError("a sequence needs at least one run")
    return Extrapolation(_floats(h), _floats(q), (), False, math.nan, math.nan, math.nan, math.nan, (),
                         f"{len(h)} run(s): too few for an order (three are needed)", float(q[-1]), math.nan,
                         "finest")


def fixed_reference(h, q, value, err=0.0, kind="external") -> Extrapolation:
    """An independent reference value (another method, a known solution) instead of the sequence's own.

    Parameters
    ----------
    value, err : float
        The reference and its uncertainty.
    kind : str
        What it is (``reference_kind``), e.g. ``"planar slab"``.
    """
    h, q, _ = _sorted_runs(h, q, None)
    return Extrapolation(_floats(h), _floats(q), (), False, math.nan, math.nan, math.nan, math.nan, (),
                         f"errors against the {kind} ({value:.4g} +- {err:.2g}), not against the sequence",
                         float(value), float(err), kind)


def extrapolate(h, q, q_err=None, **kwargs) -> Extrapolation:
    """:func:`richardson` for three or more runs, :func:`finest_reference` for fewer."""
    return richardson(h, q, q_err, **kwargs) if len(np.atleast_1d(h)) >= 3 else finest_reference(h, q)


def error_bounds(q, ext: Extrapolation, relative: bool = False) -> np.ndarray:
    """Error bound of each value ``q`` against the reference of ``ext``: |q - reference| + reference_err.

    The reference's uncertainty is added so that a run is never credited with more accuracy than the
    reference is known to: the finest run of a sequence that is not in the asymptotic range gets
    the last change as its bound.  An unknown reference uncertainty (two runs) adds nothing, and the
    finest run's bound is then NaN (unknown) instead of 0.

    Parameters
    ----------
    q : array_like
        Values, in any order.
    ext : Extrapolation
    relative : bool, optional
        Divide by |reference| (a fraction, not per cent).
    """
    q = np.asarray(q, dtype=float)
    err = np.abs(q - ext.reference)
    if math.isnan(ext.reference_err):
        err = np.where(err == 0, np.nan, err)
    else:
        err = err + ext.reference_err
    if relative:
        err = err / abs(ext.reference)
    return err


def pareto_front(cost, error) -> list[int]:
    """Indices of the points no other point beats in both cost and error, cheapest first.

    A point is dominated when another costs no more and errs no more, and is strictly better in
    one of the two.  Points with a NaN cost or error take no part.
    """
    cost = np.asarray(cost, dtype=float)
    error = np.asarray(error, dtype=float)
    if cost.shape != error.shape:
        raise ParameterError(f"cost and error must have the same length, got {cost.shape} and {error.shape}")
    ok = np.flatnonzero(np.isfinite(cost) & np.isfinite(error))
    front = []
    for i in ok:
        dominated = any(cost[j] <= cost[i] and error[j] <= error[i] and (cost[j] < cost[i] or error[j] < error[i])
                        for j in ok if j != i)
        if not dominated:
            front.append(int(i))
    return sorted(front, key=lambda i: (cost[i], error[i]))


def recommend(cost, error, tolerance) -> int | None:
    """Index of the cheapest point whose error is within ``tolerance`` (ties: the smaller error), or None.

    That point always lies on the :func:`pareto_front`.
    """
    cost = np.asarray(cost, dtype=float)
    error = np.asarray(error, dtype=float)
    ok = [i for i in range(len(cost)) if np.isfinite(cost[i]) and np.isfinite(error[i]) and error[i] <= tolerance]
    if not ok:
        return None
    return int(min(ok, key=lambda i: (cost[i], error[i])))
