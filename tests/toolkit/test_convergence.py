"""The convergence driver (pfsph.convergence) on synthetic sequences, and the report built on it
(pfsph.speed_accuracy) on hand-made and committed tables.

* a synthetic Q = Q_inf + C h^p reproduces p and Q_inf exactly from three runs (constant and varying
  refinement ratio), and within its stated uncertainty from five noisy runs;
* non-monotone, diverging and noise-limited sequences are reported as not in the asymptotic range,
  with the reason, and their reference is the finest run;
* the Pareto front and the recommended setting of a hand-made set;
* the charts and the summary are redrawn from CSV rows alone (no run), and the summary of the
  committed tables holds the numbers docs/convergence.md quotes.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from pfsph import params
from pfsph.convergence import (error_bounds, extrapolate, local_order, pareto_front, recommend, richardson)
from pfsph.errors import FitError, ParameterError

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("p", [1.0, 2.0, 3.5])
def test_three_runs_halving_give_the_order_exactly(p):
    h = np.array([0.4, 0.2, 0.1])
    r = richardson(h, 7.0 - 3.0 * h ** p)
    assert r.asymptotic and r.reason == ""
    assert r.order == pytest.approx(p, abs=1e-9)
    assert r.q_inf == pytest.approx(7.0, abs=1e-9)
    assert r.reference_kind == "richardson" and r.reference == r.q_inf
    # no errors given: the uncertainty is the extrapolation distance
    assert r.q_inf_err == pytest.approx(3.0 * 0.1 ** p, rel=1e-6)


def test_varying_refinement_ratio_and_order_of_input():
    """The resolutions of the calibration: R = 2, 2.5, 3 h, i.e. h = 1/R, given fine to coarse."""
    R = np.array([3.0, 2.5, 2.0])
    h = 1.0 / R
    r = richardson(h, 70.0 - 17.0 * h ** 2)
    assert r.order == pytest.approx(2.0, abs=1e-9) and r.q_inf == pytest.approx(70.0, abs=1e-9)
    assert r.h == (0.5, 0.4, 1 / 3)  # sorted coarse to fine
    assert local_order([0.5, 0.4, 1 / 3], [1.0, 2.0, 1.5]) != local_order([0.5, 0.4, 1 / 3], [1.0, 2.0, 2.5])


def test_five_noisy_runs_reproduce_p_and_q_inf_within_their_uncertainty():
    rng = np.random.default_rng(7)
    h = 1.0 / np.array([2.0, 2.5, 3.0, 4.0, 5.0])
    noise = 2e-3
    q = 0.25 + 0.4 * h ** 1.5 + rng.normal(0.0, noise, h.size)
    r = richardson(h, q, np.full(h.size, noise))
    assert r.asymptotic, r.reason
    assert abs(r.order - 1.5) < 3 * r.order_err and r.order_err < 0.5
    assert abs(r.q_inf - 0.25) < 3 * r.q_inf_err and r.q_inf_err < 0.02
    # the noise propagated through three runs
    r3 = richardson(h[:3], (0.25 + 0.4 * h ** 1.5)[:3], np.full(3, noise))
    assert r3.asymptotic and 0 < r3.q_inf_err < 0.1 and 0 < r3.order_err < 1


def test_non_monotone_sequence_is_not_asymptotic():
    # advancing cap angle at s_sf = 0.01, R = 2, 2.5, 3 h (results/calibration/contact_angle.csv)
    r = richardson(1 / np.array([2.0, 2.5, 3.0]), [113.949, 114.982, 112.578])
    assert not r.asymptotic
    assert r.reason.startswith("non-monotone: the changes from coarse to fine are +1.033, -2.404")
    assert math.isnan(r.order) and math.isnan(r.q_inf)
    assert (r.reference_kind, r.reference) == ("finest", 112.578)
    assert r.reference_err == pytest.approx(2.404)


def test_growing_changes_are_not_asymptotic():
    r = richardson([0.5, 0.25, 0.125], [1.0, 1.1, 1.4])
    assert not r.asymptotic and r.order != r.order
    assert "p < 0: measured per step in h, the changes grow" in r.reason
    assert r.local_orders[0] == pytest.approx(-np.log2(3.0))


def test_changes_within_noise_are_not_asymptotic():
    r = richardson([0.5, 0.25, 0.125], [1.0, 1.01, 1.012], [0.01, 0.01, 0.01])
    assert not r.asymptotic and "within 2 x its noise" in r.reason


def test_disagreeing_local_orders_are_not_asymptotic():
    h = np.array([0.5, 0.25, 0.125, 0.0625])
    q = np.concatenate([1.0 + h[:3] ** 1.0, [1.0 + 0.125 - 0.125 ** 2 * 0.5]])
    r = richardson(h, q)
    assert not r.asymptotic and "disagree" in r.reason


def test_too_few_or_bad_runs():
    with pytest.raises(FitError, match="three or more runs, got 2"):
        richardson([0.5, 0.25], [1.0, 2.0])
    with pytest.raises(ParameterError, match="distinct"):
        richardson([0.5, 0.5, 0.25], [1.0, 2.0, 3.0])
    with pytest.raises(ParameterError, match="positive"):
        richardson([0.5, 0.0, 0.25], [1.0, 2.0, 3.0])
    two = extrapolate([0.5, 0.25], [1.0, 1.2])
    assert two.reference == 1.2 and math.isnan(two.reference_err) and "too few" in two.reason


def test_error_bounds_add_the_reference_uncertainty():
    r = richardson([0.5, 0.4, 1 / 3], [113.949, 114.982, 112.578])
    b = error_bounds([113.949, 114.982, 112.578], r)
    assert b == pytest.approx([1.371 + 2.404, 2.404 + 2.404, 2.404])
    two = extrapolate([0.5, 0.25], [1.0, 1.2])
    b = error_bounds([1.0, 1.2], two, relative=True)
    assert b[0] == pytest.approx(0.2 / 1.2) and math.isnan(b[1])


def test_pareto_front_and_recommendation_of_a_hand_made_set():
    #          a     b     c     d     e     f
    cost = [10.0, 20.0, 20.0, 40.0, 80.0, np.nan]
    error = [8.0, 3.0, 5.0, 3.0, 0.5, 0.1]
    assert pareto_front(cost, error) == [0, 1, 4]  # c is beaten by b, d by b; f has no cost
    assert recommend(cost, error, 5.0) == 1  # b and c cost the same: the smaller error
    assert recommend(cost, error, 8.0) == 0
    assert recommend(cost, error, 1.0) == 4
    assert recommend(cost, error, 0.05) is None
    assert pareto_front([1.0, 1.0], [2.0, 2.0]) == [0, 1]  # equal points do not dominate each other
    for tol in (0.5, 3.0, 5.0, 8.0):  # the recommendation always lies on the front
        assert recommend(cost, error, tol) in pareto_front(cost, error)


# ----------------------------------------------------------------------------- the report on tables

def write_csv(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def hand_made_results(root):
    """results/calibration/sigma.csv with an exact h^2 sequence, and a contact-angle table with one
    non-monotone R sequence."""
    sig = []
    for R in (2.0, 2.5, 3.0, 4.0):
        sig.append({"name": f"R{R:.1f}-shared-lattice-eq30-s0.078", "R_set": R, "s_ff": params.CALIBRATED.s_ff,
                    "status": "ok",
                    "sigma_rv15": 0.25 - 0.2 / R ** 2, "sigma_std_rv15": 1e-5, "particles": 1000 * R ** 3,
                    "equil": 1000, "steps": 2000, "wall_s": 10 * R ** 3, "cores": 1})
    write_csv(root / "calibration" / "sigma.csv", sig)
    ca = []
    for R, up, down in ((2.0, 70.0, 60.0), (2.5, 72.0, 61.0), (3.0, 71.0, 63.0)):
        for case, theta, direction in ((f"R{R:g}-const-t1-up-st2-sff0.078", up, "up"),
                                       (f"R{R:g}-const-t1-down-st2-sff0.078", down, "down")):
            for stage, s_sf in enumerate((0.01, 0.03, 0.06) if direction == "up" else (0.06, 0.03, 0.01)):
                ca.append({"name": f"{case}@{s_sf}", "case": case, "R": R, "box": 12, "wall_thickness": 1,
                           "wall": "constant", "particles": 8405 + int(1000 * R ** 3), "direction": direction,
                           "stage": stage, "s_sf": s_sf, "status": "ok", "theta_cap": theta - 10 * s_sf,
                           "theta_cap_std": 0.1, "steps_case": 3000, "stage_end_step": 1000 * (stage + 1),
                           "wall_s_case": 30 * R ** 3 * (2 if R == 2.5 else 1), "cores": 1})
    write_csv(root / "calibration" / "contact_angle.csv", ca)
    # the sequence driver's table: an exact h^1 landing sequence, a failed run, and a smoke table
    land = [{"name": f"R{R:g}-ssf0.06-hold1000x12", "R": R, "s_sf": 0.06, "hold": 1000, "maxchunks": 12,
             "tol": 0.002, "fluid_particles": 100 * R ** 3, "steps": 1000, "wall_s": R ** 3, "cores": 1,
             "stability": "stable", "status": "ok", "theta_cap": 70.0 - 8.0 / R, "theta_cap_std": 0.01}
            for R in (2.0, 2.5, 3.0, 4.0)]
    land.append({**land[-1], "name": "R5-ssf0.06-hold1000x12", "R": 5.0, "stability": "failed", "theta_cap": 10.0})
    write_csv(root / "convergence" / "theta0_landing.csv", land)
    write_csv(root / "convergence" / "theta0_smoke.csv", [{**land[0], "theta_cap": 1.0}])
    # the inclined campaigns' resolution size: Ca exact in h^2, one drop without a plateau left out;
    # critical angles exact in h^1
    slide = [{"name": f"sliding/R{R:g}_ssf0.035_a90_mu0.1", "R": R, "theta0": 80, "alpha": 90, "mu": 0.1,
              "ca": 0.025 * (1 - 1.0 / R ** 2), "ca_err": 1e-6, "plateau_found": "True",
              "fluid_particles": 160 * R ** 3, "steps_run": 6000 * R ** 2, "wall_s": R ** 5, "cores": 1}
             for R in (1.5, 2.0, 2.5, 3.0)]
    slide.append({**slide[-1], "name": "sliding/R4_ssf0.035_a90_mu0.1", "R": 4.0, "ca": 0.9, "plateau_found": "False"})
    write_csv(root / "inclined" / "sliding_resolution.csv", slide)
    crit = [{"name": f"critical/R{R:g}_ssf0.035", "R": R, "theta0": 80, "critical_theta_min_mean": 70 - 3 / R,
             "critical_theta_min_std": 1e-4, "critical_theta_max_at_critical": 80 + 2 / R,
             "critical_theta_max_std": 1e-4, "critical_bo_prime": 0.9 + 0.001 * R, "critical_bo_prime_err": 0.03,
             "fluid_particles": 160 * R ** 3, "steps_run": 10000, "wall_s": R ** 3, "cores": 1}
            for R in (1.5, 2.0, 2.5, 3.0)]
    write_csv(root / "inclined" / "critical_resolution.csv", crit)


def test_report_is_drawn_from_csv_rows_alone(tmp_path):
    from pfsph.speed_accuracy import build, write_outputs

    results = tmp_path / "results"
    hand_made_results(results)
    report = build(results)
    sig = next(s for s in report if s.series.quantity == "sigma_laplace" and s.series.knob == "R")
    assert sig.extrapolation.asymptotic
    assert sig.extrapolation.order == pytest.approx(2.0, abs=1e-6)
    assert sig.extrapolation.q_inf == pytest.approx(0.25, abs=1e-6)
    adv = next(s for s in report if s.series.quantity == "theta_advancing" and "0.03" in s.series.label)
    assert not adv.extrapolation.asymptotic and adv.extrapolation.reason.startswith("non-monotone")
    # cost of a stage: the case's work up to the end of the stage (1000 of its 3000 steps for the first), priced at
    # the best throughput of the cases (R = 2.5 h ran at half the rate of the others: its load is not its cost)
    first = next(s for s in report if s.series.quantity == "theta_landing" and s.series.knob == "R"
                 and s.series.family == "")
    assert first.series.measured == pytest.approx([30 * 8 / 3, 2 * 30 * 2.5 ** 3 / 3, 30 * 27 / 3])
    assert first.series.work == pytest.approx([1000 * 8 * 1000, 1000 * 2.5 ** 3 * 1000, 1000 * 27 * 1000])
    assert first.series.cost == pytest.approx([30 * 8 / 3, 30 * 2.5 ** 3 / 3, 30 * 27 / 3])
    # the driver's table: the failed run and the smoke table are left out; four runs give the order 1
    driver = next(s for s in report if s.series.family == "theta0_landing, hold 1000 x <= 12")
    assert driver.series.setting == [2.0, 2.5, 3.0, 4.0]
    assert driver.extrapolation.asymptotic and driver.extrapolation.order == pytest.approx(1.0, abs=1e-3)
    assert driver.extrapolation.q_inf == pytest.approx(70.0, abs=1e-2)
    assert not any("smoke" in s.series.family for s in report)
    # the inclined resolution sequences: the drop without a plateau is left out of Ca
    ca = next(s for s in report if s.series.quantity == "ca_sliding")
    assert ca.series.knob == "R_fixed_bo" and ca.series.setting == [1.5, 2.0, 2.5, 3.0]
    assert ca.series.label == "theta0 = 80, alpha = 90, mu = 0.1"
    assert ca.extrapolation.asymptotic and ca.extrapolation.order == pytest.approx(2.0, abs=1e-3)
    assert ca.extrapolation.q_inf == pytest.approx(0.025, rel=1e-4)
    tmin = next(s for s in report if s.series.quantity == "critical_theta_min")
    assert tmin.extrapolation.order == pytest.approx(1.0, abs=1e-3)
    assert tmin.extrapolation.q_inf == pytest.approx(70.0, abs=1e-3)
    tmax = next(s for s in report if s.series.quantity == "critical_theta_max")
    assert tmax.extrapolation.q_inf == pytest.approx(80.0, abs=1e-3)
    bo = next(s for s in report if s.series.quantity == "critical_bo_prime")
    assert not bo.extrapolation.asymptotic  # constant: the changes are within the noise
    out = tmp_path / "out"
    written = write_outputs(report, out)
    names = sorted(p.name for p in written)
    assert "summary.csv" in names and "convergence_sigma_laplace.png" in names
    assert all(p.stat().st_size > 0 for p in written)
    rows = list(csv.DictReader(open(out / "summary.csv")))
    srow = {r["tolerance"]: r for r in rows if r["quantity"] == "sigma_laplace" and r["knob"] == "R"}
    assert float(srow["0.1"]["order"]) == pytest.approx(2.0, abs=1e-4)
    # within 10 %: 0.2/R^2 / 0.25 <= 0.1 needs R >= 2.83 h: R = 3 h (8.9 %), its cost 270 core-s
    assert srow["0.1"]["recommended"] == "R = 3 h"
    assert float(srow["0.1"]["recommended_cost_core_s"]) == pytest.approx(270)
    assert float(srow["0.1"]["recommended_error"]) == pytest.approx(0.2 / 9 / 0.25, abs=1e-3)
    # within 5 %: R = 4 h is 5.0 % off plus the uncertainty of Q_inf: none qualifies
    assert srow["0.05"]["recommended"] == ""
    assert any(r["quantity"] == "sigma_slab" and r["reason"].startswith("no sequence") for r in rows)
    assert not any(r["quantity"] == "ca_sliding" and r["reason"].startswith("no sequence") for r in rows)
    assert "convergence_ca_sliding.png" in names and "convergence_critical_theta_min.png" in names


def test_summary_of_the_committed_tables():
    """The numbers docs/convergence.md quotes, from results/ as committed."""
    from pfsph.speed_accuracy import build

    report = {(s.series.quantity, s.series.knob, s.series.label): s for s in build(REPO / "results")
              if s.series.family == ""}
    adv06 = report[("theta_advancing", "R", "s_sf = 0.06")].extrapolation
    assert adv06.asymptotic and adv06.order == pytest.approx(2.04, abs=0.01)
    assert adv06.q_inf == pytest.approx(73.7, abs=0.1)
    land = report[("theta_landing", "R", "s_sf = 0.06")].extrapolation
    assert not land.asymptotic and land.reference == pytest.approx(69.8, abs=0.05)
    sig = report[("sigma_laplace", "R", f"s_ff = {params.CALIBRATED.s_ff:g}")].extrapolation
    assert not sig.asymptotic and sig.reason.startswith("non-monotone")
    # the inclined size resolution: Ca converges with an order tested by four runs, R = 2 h is > 2x the limit
    ca = report[("ca_sliding", "R_fixed_bo", "theta0 = 80, alpha = 90, mu = 0.1")]
    assert ca.series.setting == [2.0, 2.5, 3.0, 3.5]
    assert ca.extrapolation.asymptotic and ca.extrapolation.order == pytest.approx(3.6, abs=0.05)
    assert ca.extrapolation.q_inf == pytest.approx(0.0110, abs=2e-4)
    assert ca.error[0] > 1.2
    bo = report[("critical_bo_prime", "R_fixed_bo", "theta0 = 80")]
    assert len(bo.series.q) == 5 and not bo.extrapolation.asymptotic
    assert max(bo.series.q) - min(bo.series.q) < 0.15
    # the driver's one-stage landing to R = 5 h: still rising, no order
    drive = next(s for s in build(REPO / "results") if s.series.family == "theta0_landing, hold 1000 x <= 12"
                 and s.series.label == "s_sf = 0.06")
    assert drive.series.setting[-1] == 5.0 and not drive.extrapolation.asymptotic
    assert drive.series.q[-1] > 72.0


def test_figures_entry_point_redraws_without_running(tmp_path, monkeypatch):
    """`pfsph plot convergence` reads CSV rows only: it works where no LAMMPS could run."""
    from pfsph import cli

    results = tmp_path / "results"
    hand_made_results(results)
    monkeypatch.setenv("PATH", "")  # no lmp, no mpiexec
    assert cli.main(["plot", "convergence", "--results", str(results), "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "summary.csv").is_file()
    assert (tmp_path / "out" / "figures" / "convergence_theta_advancing.png").stat().st_size > 0


def test_sequence_grids_and_their_cases():
    """pfsph.calibration.convergence: the grids and the setup of each case, without running (its smoke size
    runs in the calibration campaign's test)."""
    from pfsph.calibration import convergence

    assert [r[0] for r in convergence.runs("smoke")] == ["R1.5-ssf0.06-hold500x1", "R2-ssf0.06-hold500x1"]
    landing = convergence.runs("landing")
    assert len(landing) == 21 and {r[1] for r in landing} == {2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0}
    assert [convergence.box(r) for r in (2.0, 2.5, 3.0, 3.5, 4.0)] == [12, 14, 16, 18, 20]  # the calibration's scenes
    hold = convergence.cases("hold")
    assert len(hold) == 12 and hold["R2-ssf0.06-hold2000x12"]["hold"] == 2000
    assert hold["R2-ssf0.06-hold2000x12"]["maxchunks"] == 12 and hold["R2-ssf0.06-hold2000x12"]["tol"] == 0.002
    assert convergence.most_steps("hold", 2000, 12) == 300 + 1500 + 1500 + 2000 * 12
