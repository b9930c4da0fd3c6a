# Campaigns of section 4 of Kordilla et al. (2013): critical drops (4.1) and sliding drops (4.2).
# Read by workflow/Snakefile and by `pfsph campaign estimate` (python/pfsph/workflow.py).
#
#   snakemake --profile profiles/local --config size=laptop       # or: pfsph campaign inclined laptop
#
# A run is keyed by its physical parameters: R (drop radius, h), s_sf (the calibrated fluid-solid
# strength of theta0, pfsph.params.s_sf_for_theta), alpha (inclination, deg), mu (viscosity).
# A size fixes the grid and the numerics (box, stage lengths) of its runs; its runs live in
# <runs>/<size>/<campaign>/<key>/ and its tables in <results>/<campaign>_<size>.csv.

size: smoke                      # the grid to run: smoke | laptop | paper (--config size=...)
runs: runs/inclined              # run folders (scenes, dumps, logs, restart files): not committed
results: results/inclined        # CSV tables and figures: committed

# Cost model of `pfsph campaign estimate`: one step of N_f fluid and N_w wall particles costs
# N_f / fluid + N_w / wall core-seconds.  Measured here (2026-12-15, wheel LAMMPS, 1 rank, the 2-core
# machine shared with other jobs, load ~2) with inputs/sliding_drop.lmp, 2000 steps of all stages:
#   R = 2 h (1289 fluid) on a 12 x 12 h wall (8405 particles)   15.8 s  -> 163 k fluid particle-steps/s
#   R = 2 h (1289 fluid) on a 32 x 16 h wall (29430 particles)  15.9 s  -> 162 k
#   R = 3 h (4417 fluid) on a 16 x 16 h wall (14580 particles)  53.8 s  -> 164 k
# So the cost follows the fluid; a wall particle, whose wall-wall pairs are excluded (constant-density
# wall), costs nearly nothing: 21,000 more of them changed the time by 0.3 %, within the noise.  `wall`
# is a bound from that pair of runs, not a measurement.  The README benchmark (bulk fluid, no wall)
# gives 375 k.  The estimate also prints the throughput of the finished runs of results/inclined/*.csv.
throughput:
  fluid: 164000.0                # fluid particle-steps per second per core
  wall: 10000000.0               # wall particle-steps per second per core (a bound)
  source: "measured with inputs/sliding_drop.lmp, 1 rank, 2026-12-15 (config/config.yaml comments)"

# What does not change with the size: the deck, which -var are stage lengths (their sum is the
# steps of a run at most, for the estimate and the progress lines; "a*b" multiplies two), and the
# restart files the deck writes (the newest resumes a killed run).
campaigns:
  critical:
    deck: critical_drop.lmp
    stages: [eq, ramp, settle, hold*maxchunks, refblocks*block]
    tilt: {alpha_max: alpha_max, dalpha: dalpha, block: block}
    restart_glob: "critical.*.restart"
  sliding:
    deck: sliding_drop.lmp
    stages: [eq, land, settle, hold, tilt, steps]
    restart_glob: "sliding.*.restart"

# The grids.  `vars` are the deck's -var parameters ({R}, {s_sf}, {alpha}, {mu}, {theta0}: the
# run's; data, params, prefix and restart are set by the workflow).  `ranks`: MPI ranks per run
# (the rule's threads), `mem_mb` and `runtime` (minutes): its Slurm request.
sizes:
  smoke:                         # CI: every stage of the workflow in seconds; not physics
    critical:
      radius: [1.5]
      theta0: [80, 110]
      box: [8, 8]
      lz: 8
      wall_thickness: 1
      gap: 0.0                   # on the wall at once: the short ramp would not land it
      ranks: 1
      mem_mb: 1000
      runtime: 10
      vars: {s_sf: "{s_sf}", eq: 100, ramp: 300, settle: 150, hold: 100, maxchunks: 1, refblocks: 2,
             block: 50, dalpha: 30, alpha_max: 90, onset_steps: 50, onset_every: 50,
             restart_every: 200, every: 50}
    sliding:
      radius: [1.5]
      theta0: [80]
      alpha: [30, 90]
      mu: [0.1]
      box: [8, 8]
      lz: 8
      wall_thickness: 1
      gap: 0.0                   # on the wall at once
      ranks: 1
      mem_mb: 1000
      runtime: 10
      vars: {s_sf: "{s_sf}", alpha: "{alpha}", mu: "{mu}", eq: 100, land: 300, settle: 100, hold: 100,
             tilt: 100, steps: 600, restart_every: 200, every: 20}

  laptop:                        # <= 2 h on 2 cores (measured: results/inclined/*_laptop.csv, core_hours)
    # Why this grid: a run costs ~ R^3 (particles) and a sliding drop needs a viscous time rho R^2 / mu to
    # reach its plateau, so a laptop affords R = 2-3 h only.  At the paper's g such drops have Bo' < 0.5
    # and Bo < 0.2: they stick until the wall is nearly vertical (R = 2 h, theta0 = 80 deg: advancing
    # onset at 89 deg) and slide too slowly to show the trend.  The laptop grid therefore runs at three
    # times the paper's g (both campaigns) and spans the dimensionless groups of the figures, Bo'
    # (eq. 27, Fig. 7) and Bo sin(alpha) (eq. 26, Fig. 9), through R, alpha and theta0; these groups are
    # what eqs. 28 and 31 relate.  One viscosity (0.1, the paper's largest: the shortest viscous time).
    critical:                    # Fig. 7: 3 radii x 3 theta0, g = 3 x 0.000164
      radius: [2, 2.5, 3]
      theta0: [60, 80, 110]
      box: [16, 16]
      lz: 12
      wall_thickness: 1
      gap: 0.5
      ranks: 1
      mem_mb: 2000
      runtime: 120
      vars: {s_sf: "{s_sf}", g: 0.000492, eq: 500, ramp: 2000, settle: 1500, hold: 900, maxchunks: 4,
             refblocks: 4, block: 150, dalpha: 1, alpha_max: 90, restart_every: 3000, every: 150}
    sliding:                     # Fig. 9: 3 inclinations x 3 theta0 at R = 2 h, g = 3 x 0.0001139
      radius: [2]
      theta0: [60, 80, 110]
      alpha: [30, 60, 90]
      mu: [0.1]
      box: [32, 16]
      lz: 12
      wall_thickness: 1
      gap: 0.5
      ranks: 1
      mem_mb: 2000
      runtime: 120
      vars: {s_sf: "{s_sf}", alpha: "{alpha}", mu: "{mu}", g: 0.0003417, eq: 500, land: 1500, settle: 1000,
             hold: 1000, tilt: 1000, steps: 24000, restart_every: 4000, every: 200}

  paper:                         # the paper's grid: section 4.1, and 4.2 on 128 x 64 x 16 h
    critical:                    # R_eq 1.77-5.85 h (9 radii), theta0 60-110 deg
      radius: [1.77, 2.28, 2.79, 3.3, 3.81, 4.32, 4.83, 5.34, 5.85]
      theta0: [60, 80, 110]
      box: [32, 32]
      lz: 16
      wall_thickness: 1
      gap: 0.5
      ranks: 1                   # one core per run: a drop fills few ranks' domains (docs/cluster.md)
      mem_mb: 2000
      runtime: 240               # the longest run is ~1.7 core-hours (pfsph campaign estimate)
      vars: {s_sf: "{s_sf}", eq: 500, ramp: 2000, settle: 1500, hold: 900, maxchunks: 12, refblocks: 4,
             block: 150, dalpha: 1, alpha_max: 90, restart_every: 3000, every: 150}
    sliding:                     # 81 Bo sin(alpha) per theta0 (9 radii x 9 inclinations), 3 viscosities
      radius: [1.77, 2.28, 2.79, 3.3, 3.81, 4.32, 4.83, 5.34, 5.85]
      theta0: [60, 80, 110]
      alpha: [10, 20, 30, 40, 50, 60, 70, 80, 90]
      mu: [0.01, 0.03, 0.1]
      box: [128, 64]
      lz: 16
      wall_thickness: 1
      gap: 0.5
      ranks: 1                   # many 1-core jobs: no load imbalance, no MPI
      mem_mb: 3000
      runtime: 240
      vars: {s_sf: "{s_sf}", alpha: "{alpha}", mu: "{mu}", eq: 500, land: 1500, settle: 1000, hold: 1000,
             tilt: 1000, steps: 20000, restart_every: 2000, every: 200}
