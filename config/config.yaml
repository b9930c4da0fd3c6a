# Campaigns of section 4 of Kordilla et al. (2013): critical drops (4.1) and sliding drops (4.2).
# Read by workflow/Snakefile and by `pfsph campaign estimate` (python/pfsph/workflow.py).
#
#   snakemake --profile profiles/local --config size=laptop       # or: pfsph campaign inclined laptop
#
# A run is keyed by its physical parameters: R (drop radius, h), s_sf (the calibrated fluid-solid
# strength of theta0, pfsph.params.s_sf_for_theta), alpha (inclination, deg), mu (viscosity).
# A size fixes the grid and the numerics (box, stage lengths) of its runs; its runs live in
# <runs>/<size>/<campaign>/<key>/ and its tables in <results>/<campaign>_<size>.csv.

size: smoke                      # the grid to run: smoke | laptop | paper | resolution (--config size=...)
runs: runs                       # run folders (scenes, dumps, logs, restart files), runs/<campaign>/<size>/: not committed
results: results                 # CSV tables and figures, results/<campaign>/: committed

# Cost model of `pfsph campaign estimate`: one step of N_f fluid and N_w wall particles costs
# N_f / fluid + N_w / wall core-seconds, fluid the deck's own rate (fluid_by_deck) where it has one.
# Refitted 2026-12-21 from the decks themselves, with the wall economy (their default), on this project's
# 2-core Intel Xeon with nothing else running (the vCPUs are shared: round-to-round spread below):
#   python -m pfsph.bench_decks --decks sessile critical sliding --repeats 3 --fit
#   (results/performance/deck_throughput_2026-12-21.{csv,txt}): R = 2 h (1289 fluid) on a 12 x 12 h and a
#   48 x 48 h flat wall (8,405 and 132,845 wall particles), every stage of each deck, CPU time per step:
#     sessile_drop.lmp   336 k fluid particle-steps/s (330-418 k)
#     critical_drop.lmp  311 k (266-364 k: its 13 run blocks and per-step computes)
#     sliding_drop.lmp   338 k (326-340 k)
#   The 48 x 48 h wall cost 0.97, 1.03 and 1.01 times the 12 x 12 h one: its 124 k more wall particles are
#   within the noise, so `wall` is a bound (the smallest rate the rounds allow, 3.1e8), not a measurement.
# Before (2026-12-15, the decks without the economy but the sliding deck's, at load ~2): 164 k.  The
# README benchmark (bulk fluid, no wall, pfsph bench) gives 375-408 k.  The estimate also prints the
# throughput of the finished runs of results/inclined/*.csv (most ran at load 2 or more).
throughput:
  fluid: 338000.0                # fluid particle-steps per second per core (the sliding deck's)
  fluid_by_deck:                 # a deck's own rate (its file name)
    critical_drop.lmp: 311000.0
    sliding_drop.lmp: 338000.0
    sessile_drop.lmp: 336000.0
  wall: 310000000.0              # wall particle-steps per second per core (a bound, with the economy)
  # A summed wall (the paper's set, eq. 16) counts its wall-wall pairs (and the economy keeps a wider band of
  # it: reach + h).  Measured (2026-12-15, the shared machine at load ~7): 1000 steps of R = 2 h on a 16 x 12 h
  # wall (11,070 wall particles; inputs/sliding_drop.lmp -var eq 1000, the other stages 1 step, -var params
  # inputs/params_calibrated.lmp or params_paper.lmp) took 21.2 s with the constant wall, 43.2 s with the
  # summed one; 22.0 s for 11.07 M wall particle-steps is 503 k/s, times the fluid's slowdown on that machine
  # (60.8 k against 164 k) 1.36 M/s.  Not measured again on 2026-12-21: on the new fluid basis it would be
  # about twice as fast, so the estimate of a summed-wall campaign errs high.
  wall_summed: 1360000.0         # summed-wall particle-steps per second per core
  source: "python -m pfsph.bench_decks, 1 rank, free cores, 2026-12-21 (config/config.yaml comments)"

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

  resolution:                    # docs/convergence.md: critical angles and Ca against R at fixed Bo', Bo
    # Resolution sequences, not physics grids: only R/h changes.  scale_with_radius keeps the physics of
    # the reference radius: g ~ R^-2 holds Bo (eq. 26) and Bo' (eq. 27), stage lengths ~ R^2 hold the run
    # in viscous times rho R^2 / mu (dalpha ~ R^-2: the tilt rate per viscous time too), and the
    # onset threshold ~ R holds the critical drop's onset at one fraction of the drop.  The reference
    # points are laptop runs: critical R = 2.5 h at theta0 = 80 (alpha_c = 27 deg, Bo' = 0.88), sliding
    # R = 2 h at theta0 = 80, alpha = 90 (Ca = 0.025 at its plateau).
    critical:
      radius: [1.5, 2, 2.5, 3, 3.5]
      theta0: [80]
      box: [16, 16]
      lz: 12
      wall_thickness: 1
      gap: 0.5
      ranks: 1
      mem_mb: 2000
      runtime: 120
      vars: {s_sf: "{s_sf}", g: 0.000492, eq: 500, ramp: 2000, settle: 1500, hold: 900, maxchunks: 4,
             refblocks: 4, block: 150, onset: 0.25, dalpha: 1.0, alpha_max: 90, restart_every: 3000, every: 150}
      scale_with_radius: {radius: 2.5, vars: {g: -2, ramp: 2, settle: 2, hold: 2, dalpha: -2, onset: 1}}
    sliding:
      radius: [1.5, 2, 2.5, 3, 3.5]
      theta0: [80]
      alpha: [90]
      mu: [0.1]
      box: [32, 16]
      lz: 12
      wall_thickness: 1
      gap: 0.5
      ranks: 1
      mem_mb: 2000
      runtime: 180
      vars: {s_sf: "{s_sf}", alpha: "{alpha}", mu: "{mu}", g: 0.0003417, eq: 500, land: 1500, settle: 1000,
             hold: 1000, tilt: 1000, steps: 24000, restart_every: 4000, every: 200}
      scale_with_radius: {radius: 2, vars: {g: -2, land: 2, settle: 2, hold: 2, tilt: 2, steps: 2}}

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
      # balance: with ranks > 1, fix balance follows the sliding drop (docs/cluster.md, "Load balancing")
      vars: {s_sf: "{s_sf}", alpha: "{alpha}", mu: "{mu}", eq: 500, land: 1500, settle: 1000, hold: 1000,
             tilt: 1000, steps: 20000, restart_every: 2000, every: 200, balance: dynamic}

# =====================================================================================================
# Sections 5 and 6 and Fig. 16: sliding drops on prewetted walls (section 5, Figs. 13-15) and on rough
# walls (section 6, Figs. 17-18), and the regime map (Fig. 16) drawn from the tables of the campaigns.
#
#   pfsph campaign prewetted|rough|regime SIZE      # the Snakemake targets prewetted, rough, regime
#
# Rules: workflow/rules/walls.smk (scene, run, analyze: both campaigns), prewetted.smk, rough.smk,
# regime.smk.  Runs in runs/<campaign>/<size>/<entry>/T<T>_R<R>_ssf<s_sf>_a<alpha>_mu<mu>/ (T: the
# film thickness, 0 on a dry wall), tables and figures in results/<campaign>/.  The deck is the
# sliding deck of section 4.2; the cost model is `throughput` above (a summed wall: `wall_summed`).
#
# `walls`: what a grid entry names.  A wall gives
#   params   the model set, inputs/params_<params>.lmp: calibrated (s_ff = 0.078, sigma = 0.25, constant
#            wall 39.2, which keeps the fluid out) or paper (s_ff = 0.05, sigma = 0.131, summed wall);
#   scene    options of `pfsph scene droplet` that build the wall (wall: rough, hurst: 0.5, rms: ...;
#            a true value is a flag), on top of the size's box, lz, wall_thickness, gap and prewet;
#   vars     extra -var of inputs/sliding_drop.lmp (e.g. a fluid-wall repulsion rep: 0.5, rrep: 0.25);
#   theta0   the static angle each s_sf stands for, where it was measured (labels; the calibrated set's
#            come from pfsph.params.S_SF_FOR_PAPER_THETA).
# A grid entry: {wall: NAME or [NAMES], s_sf: [...]} (or theta0: [...], the calibrated set only) and,
# optionally, name (its runs' folder; default the wall's name: letters, digits, dots, dashes), scene
# and vars (added to the wall's), prewet, radius, alpha, mu (instead of the size's).  The size's
# `vars` are templates: {R} {s_sf} {alpha} {mu} {theta0} {T} (film) {ssf0} (s_sf on a prewetted
# wall, 0 on a dry one: the deck's s_sf of its first stage).
# `analysis.film_height`: fluid columns lower than this are film, not drop (pfsph analyze sliding);
# a film thickness T must stay below it.

prewetted:                       # section 5: the drop slides over a film of thickness T
  deck: sliding_drop.lmp
  stages: [eq, land, settle, hold, tilt, steps]
  restart_glob: "sliding.*.restart"
  walls:
    calibrated:                  # the lowest calibrated angle: 60 deg at s_sf = 0.06 (docs/calibration.md 4.5);
      params: calibrated         # 40 and 25 deg, the paper's section-5 angles, are not reached by a tight wall
    paper:                       # the paper's literal set: 30 deg at s_sf = 0.05, but its under-dense face draws
      params: paper              # fluid into its top layer and pins the drop (docs/calibration.md 4.4)
      theta0: {0.04: 45, 0.05: 32}  # measured, advancing cap, R = 2 h (docs/calibration.md 4.6; 46 and 38 at 2.5 h)
  sizes:
    smoke:                       # CI: every stage in seconds; not physics
      grid:
        - {wall: calibrated, s_sf: [0.06]}
        - {wall: paper, s_sf: [0.05]}
        - {wall: paper, name: paper-dry, s_sf: [0.05], prewet: 0}     # the dry reference
      prewet: 0.4                # film thickness T, h (the paper: 0.3-0.5 h)
      radius: [1.5]
      alpha: [90]
      mu: [0.1]
      box: [8, 8]
      lz: 8
      wall_thickness: 1
      gap: 0.0
      analysis: {film_height: 0.6}
      ranks: 1
      mem_mb: 1000
      runtime: 10
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", eq: 100, land: 200, settle: 100,
             hold: 100, tilt: 100, steps: 500, restart_every: 200, every: 20}

    laptop:                      # <= 45 min on 2 cores (pfsph campaign estimate --size laptop)
      # Why this grid: a film costs n T particles per h^2 of wall (0.4 h on 12 x 10 h: 1882, 1.5 drops of
      # R = 2 h), and the paper's summed wall counts its wall-wall pairs (wall_summed), so the box is the
      # smallest that holds a R = 2 h drop at 30 deg (footprint 8.5 h) and the drops are the inclined
      # laptop campaign's (R = 2 h, mu = 0.1, g = 3 x the paper's: results/inclined/sliding_laptop.csv is
      # the calibrated set's dry line).  Three inclinations give gamma (eq. 31) on the paper's wall,
      # prewetted and dry, at mu = 0.1, where the paper finds the velocities nearly tripled; the
      # calibrated set's 60 deg drop, pinned on the dry wall at every alpha (inclined laptop), is run
      # prewetted at 90 deg.  The lower viscosities of Figs. 14-15, mu = 0.03 and 0.01, at 90 deg only:
      # each wall prewetted, and the paper's dry reference.  The radii (the paper fits R > 4.31 h) are
      # the paper size's.
      grid:
        - {wall: paper, s_sf: [0.05]}
        - {wall: paper, name: paper-dry, s_sf: [0.05], prewet: 0}
        - {wall: calibrated, s_sf: [0.06], alpha: [90]}
        - {wall: paper, s_sf: [0.05], alpha: [90], mu: [0.03, 0.01]}
        - {wall: calibrated, s_sf: [0.06], alpha: [90], mu: [0.03, 0.01]}
        - {wall: paper, name: paper-dry, s_sf: [0.05], prewet: 0, alpha: [90], mu: [0.03, 0.01]}
      prewet: 0.3                # from the dry runs' trailing films: one layer (docs/films_roughness.md, "Films")
      radius: [2]
      alpha: [40, 65, 90]
      mu: [0.1]
      box: [12, 10]
      lz: 10
      wall_thickness: 1
      gap: 0.5
      analysis: {film_height: 0.6}
      ranks: 1
      mem_mb: 2000
      runtime: 120
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", g: 0.0003417, eq: 300, land: 1000,
             settle: 700, hold: 700, tilt: 700, steps: 14000, restart_every: 4000, every: 200}

    paper:                       # the paper's section 5: s_sf = 0.04, 0.05 prewetted (and dry), 9 R x 9 alpha x 3 mu
      grid:
        - {wall: paper, s_sf: [0.04, 0.05]}
        - {wall: paper, name: paper-dry, s_sf: [0.04, 0.05], prewet: 0}
        - {wall: calibrated, s_sf: [0.06]}     # its dry line: the inclined paper campaign (same numerics)
      prewet: 0.3                # from the dry runs' trailing films (docs/films_roughness.md, "Films")
      radius: [1.77, 2.28, 2.79, 3.3, 3.81, 4.32, 4.83, 5.34, 5.85]
      alpha: [10, 20, 30, 40, 50, 60, 70, 80, 90]
      mu: [0.01, 0.03, 0.1]
      box: [128, 64]
      lz: 16
      wall_thickness: 1
      gap: 0.5
      analysis: {film_height: 0.6, gamma_min_radius: 4.31}   # gamma on R > 4.31 h only, as the paper (Fig. 14)
      ranks: 1
      mem_mb: 4000
      runtime: 720
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", eq: 500, land: 1500, settle: 1000,
             hold: 1000, tilt: 1000, steps: 20000, restart_every: 2000, every: 200, balance: dynamic}

rough:                           # section 6: self-affine rough walls of Hurst exponent zeta, and the smooth wall
  deck: sliding_drop.lmp
  stages: [eq, land, settle, hold, tilt, steps]
  restart_glob: "sliding.*.restart"
  # The paper gives no roughness amplitude.  Chosen: rms 0.5 h (1.7 particle spacings: the paper's
  # "macroscale" roughness, d_r/d_p >= 1, and small against the capillary length, 56 h), between the
  # shortest wavelength 4 a = 1.2 h and lambda_max = 12 h (the laptop box's width: the same wall
  # statistics at every size); one seed per zeta, the same phases, so the walls differ by zeta only.
  # The leak check measures depth below the local wall top (fix pfsph/check zwall local 0.3).
  walls:
    smooth:   {params: calibrated}
    zeta0.25: {params: calibrated, scene: {wall: rough, hurst: 0.25, rms: 0.5, lambda_max: 12, wall_seed: 6},
               vars: {leakzwall: "local 0.3"}}
    zeta0.5:  {params: calibrated, scene: {wall: rough, hurst: 0.5, rms: 0.5, lambda_max: 12, wall_seed: 6},
               vars: {leakzwall: "local 0.3"}}
    zeta0.75: {params: calibrated, scene: {wall: rough, hurst: 0.75, rms: 0.5, lambda_max: 12, wall_seed: 6},
               vars: {leakzwall: "local 0.3"}}
    # half the amplitude, about one particle spacing: on the laptop's R = 2 h drops rms 0.5 h pins almost
    # every drop (docs/films_roughness.md, "Campaigns"), which the paper sees only at 60 deg
    zeta0.25-rms0.25: {params: calibrated, scene: {wall: rough, hurst: 0.25, rms: 0.25, lambda_max: 12, wall_seed: 6},
                       vars: {leakzwall: "local 0.3"}}
    zeta0.5-rms0.25:  {params: calibrated, scene: {wall: rough, hurst: 0.5, rms: 0.25, lambda_max: 12, wall_seed: 6},
                       vars: {leakzwall: "local 0.3"}}
    zeta0.75-rms0.25: {params: calibrated, scene: {wall: rough, hurst: 0.75, rms: 0.25, lambda_max: 12, wall_seed: 6},
                       vars: {leakzwall: "local 0.3"}}
  sizes:
    smoke:                       # CI: every stage in seconds; not physics
      grid:
        - {wall: smooth, theta0: [80]}
        - {wall: zeta0.5, theta0: [80], scene: {lambda_max: 8}}       # the 8 h box holds no 12 h wave
      radius: [1.5]
      alpha: [90]
      mu: [0.1]
      box: [8, 8]
      lz: 8
      wall_thickness: 1
      gap: 0.0
      analysis: {film_height: 0.6}
      ranks: 1
      mem_mb: 1000
      runtime: 10
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", eq: 100, land: 200, settle: 100,
             hold: 100, tilt: 100, steps: 500, restart_every: 200, every: 20}

    laptop:                      # <= 45 min on 2 cores (pfsph campaign estimate --size laptop)
      # Why this grid: the drops of the inclined laptop campaign (R = 2 h, mu = 0.1, g = 3 x the paper's,
      # the same stages), which at 80 deg reach a plateau on the smooth wall and at 110 deg still
      # accelerate after 24,000 steps (their largest velocity is compared then); at 60 deg they are
      # pinned already on the smooth wall (results/inclined/sliding_laptop.csv), so 60 deg is left to
      # the paper size.  Both inclinations of the paper (90, 45 deg), the three zeta and the smooth
      # reference on the same box: 4 walls x 2 theta0 x 2 alpha; and the three zeta at half the amplitude,
      # rms 0.25 h, at 80 deg and 90 deg (rms 0.5 h pins these small drops).  A 24 x 12 h box holds the
      # R = 2 h drop (footprint 5.5 h at 80 deg) and two lambda_max.  mu = 0.1 (the paper: 0.03): the
      # shortest viscous time.
      grid:
        - {wall: [smooth, zeta0.25, zeta0.5, zeta0.75], theta0: [110, 80]}
        - {wall: [zeta0.25-rms0.25, zeta0.5-rms0.25, zeta0.75-rms0.25], theta0: [80], alpha: [90]}
      radius: [2]
      alpha: [90, 45]
      mu: [0.1]
      box: [24, 12]
      lz: 12
      wall_thickness: 1
      gap: 0.5
      analysis: {film_height: 0.6}
      ranks: 1
      mem_mb: 2000
      runtime: 120
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", g: 0.0003417, eq: 500, land: 1500,
             settle: 1000, hold: 1000, tilt: 1000, steps: 20000, restart_every: 4000, every: 200}

    paper:                       # the paper's section 6: R = 5.85 h, mu = 0.03, alpha 90 and 45, theta0 110, 80, 60
      grid:
        - {wall: [smooth, zeta0.25, zeta0.5, zeta0.75], theta0: [110, 80, 60]}
      radius: [5.85]
      alpha: [90, 45]
      mu: [0.03]
      box: [128, 64]
      lz: 20
      wall_thickness: 1
      gap: 0.5
      analysis: {film_height: 0.6}
      ranks: 1
      mem_mb: 4000
      runtime: 480
      vars: {s_sf: "{s_sf}", ssf0: "{ssf0}", alpha: "{alpha}", mu: "{mu}", eq: 500, land: 1500, settle: 1000,
             hold: 1000, tilt: 1000, steps: 20000, restart_every: 2000, every: 200, balance: dynamic}

regime:                          # Fig. 16: Re_max against s_sf, dry and prewetted, classified by the trailing film
  # A run leaves a trailing film when it lost more than `film_threshold` of its mass to the wall between
  # its first frames (at rest) and its last ones (deposit_fraction of pfsph analyze sliding: on a
  # prewetted wall net of the film it took up).  0.02: the drops that leave no trail scatter by
  # +-0.012 (the rim that the film cut takes from the drop changes with its shape; the inclined laptop
  # 80 deg drops).  Re_max: Re at the velocity plateau, else from the largest velocity reached (a lower
  # bound: still accelerating), and no Re for a drop that never moves.
  sizes:
    smoke: &regime_sources
      film_threshold: 0.02
      sources:                   # the tables the map is drawn from ({size}: this size); surface: dry or
        - {table: "inclined/sliding_{size}.csv", surface: dry}                  # the prewet column
        - {table: "prewetted/sliding_prewetted_{size}.csv"}
        - {table: "rough/sliding_rough_{size}.csv", walls: [smooth], optional: true}
    laptop: *regime_sources
    paper: *regime_sources

# The calibration campaigns (docs/calibration.md, docs/stability.md, docs/convergence.md, docs/model.md 11):
# pfsph campaign CAMPAIGN SIZE.  What a case runs and measures, and the cases of each size, live in
# pfsph.calibration.<module> (python -m pfsph.calibration list CAMPAIGN SIZE); here, per size, the table it
# writes (relative to <results>), its extra tables and the Slurm request of one case (minutes, MB).  Runs go
# to <runs>/<campaign>/<size>/<case>/.  smoke is CI's (seconds, not physics); the committed laptop tables
# (and convergence's landing) are read as they are: their rows ran these cases through the drivers the
# engine replaced, and a laptop rerun rewrites a table whole from the records of its cases.
calibration:
  sigma-drop:
    sizes:
      smoke: {table: calibration/sigma_smoke.csv, runtime: 10, mem_mb: 1000,
              extra: {profiles: calibration/sigma_profiles_smoke.csv, shells: calibration/sigma_pressure_shells_smoke.csv}}
      laptop: {table: calibration/sigma.csv, runtime: 120, mem_mb: 4000,
               extra: {profiles: calibration/sigma_profiles.csv, shells: calibration/sigma_pressure_shells.csv}}
  sigma-slab:
    sizes:
      smoke: {table: calibration/sigma_slab_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: calibration/sigma_slab.csv, runtime: 120, mem_mb: 2000}
  contact-angle:
    sizes:
      smoke: {table: calibration/contact_angle_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: calibration/contact_angle.csv, runtime: 600, mem_mb: 2000}
  low-angles:
    sizes:
      smoke: {table: calibration/low_angles_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: calibration/low_angles.csv, runtime: 600, mem_mb: 2000}
  film-map:
    sizes:
      smoke: {table: films/film_stability_smoke.csv, extra: {frames: films/film_stability_smoke_frames.csv},
              runtime: 10, mem_mb: 1000}
      laptop: {table: films/film_stability_laptop.csv, extra: {frames: films/film_stability_laptop_frames.csv},
               runtime: 240, mem_mb: 2000}
  stability-map:
    sizes:
      smoke: {table: stability/map_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: stability/map_laptop.csv, runtime: 30, mem_mb: 2000}
  convergence:
    sizes:
      smoke: {table: convergence/theta0_smoke.csv, runtime: 10, mem_mb: 1000}
      landing: {table: convergence/theta0_landing.csv, runtime: 600, mem_mb: 4000}
      hold: {table: convergence/theta0_hold.csv, runtime: 300, mem_mb: 2000}
  reduced-wall:
    sizes:
      smoke: {table: roughness/reduced_wall_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: roughness/reduced_wall.csv, runtime: 120, mem_mb: 4000}
  viscosity:
    sizes:
      smoke: {table: viscosity/viscosity_smoke.csv, runtime: 10, mem_mb: 1000}
      laptop: {table: viscosity/viscosity.csv, runtime: 60, mem_mb: 2000}
  structure:
    sizes:
      smoke: {table: structure/summary_smoke.csv, runtime: 10, mem_mb: 1000,
              extra: {gr: structure/gr_smoke.csv, msd: structure/msd_smoke.csv, shear: structure/shear_smoke.csv}}
      laptop: {table: structure/summary.csv, runtime: 60, mem_mb: 2000,
               extra: {gr: structure/gr.csv, msd: structure/msd.csv, shear: structure/shear.csv}}
