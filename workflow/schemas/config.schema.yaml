$schema: "https://json-schema.org/draft/2020-12/schema"
title: pfsph campaigns (config/config.yaml)
description: >
  The campaigns of sections 4-6 and Fig. 16 on Snakemake: their grids by size, their decks and the cost
  model.  The Snakefile and `pfsph campaign` validate the configuration against this schema
  (snakemake.utils.validate) before anything runs; pfsph.workflow then checks what a schema cannot
  (a theta0 without a calibrated s_sf, a scene option pfsph scene droplet does not have).
type: object
required: [size, runs, results, throughput, campaigns, sizes, prewetted, rough, regime, calibration]
additionalProperties: false
properties:
  size: {type: string, pattern: "^[a-z0-9_-]+$", description: "the grid to run (--config size=...)"}
  runs: {type: string, minLength: 1, description: "run folders of the inclined campaigns"}
  results: {type: string, minLength: 1, description: "tables and figures of the inclined campaigns"}
  throughput:
    type: object
    required: [fluid, wall]
    additionalProperties: false
    properties:
      fluid: {$ref: "#/$defs/positive"}
      fluid_by_deck:
        description: a deck's own fluid particle-steps per second per core (the deck's file name); fluid otherwise
        type: object
        additionalProperties: {$ref: "#/$defs/positive"}
      wall: {$ref: "#/$defs/positive"}
      wall_summed: {$ref: "#/$defs/positive"}
      source: {type: string}
  calibration:
    description: the calibration campaigns (pfsph.calibration) and the table each size writes
    type: object
    additionalProperties:
      type: object
      required: [sizes]
      additionalProperties: false
      properties:
        sizes:
          type: object
          minProperties: 1
          additionalProperties:
            type: object
            required: [table, runtime, mem_mb]
            additionalProperties: false
            properties:
              table: {type: string, pattern: "^[A-Za-z0-9_./-]+[.]csv$"}
              extra:
                type: object
                additionalProperties: {type: string, pattern: "^[A-Za-z0-9_./-]+[.]csv$"}
              runtime: {$ref: "#/$defs/positive"}
              mem_mb: {$ref: "#/$defs/positive"}
  campaigns:
    type: object
    required: [critical, sliding]
    additionalProperties: false
    properties:
      critical: {$ref: "#/$defs/campaign"}
      sliding: {$ref: "#/$defs/campaign"}
  sizes:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [critical, sliding]
      additionalProperties: false
      properties:
        critical: {$ref: "#/$defs/inclined_size"}
        sliding: {$ref: "#/$defs/inclined_size"}
  prewetted: {$ref: "#/$defs/wall_campaign"}
  rough: {$ref: "#/$defs/wall_campaign"}
  regime:
    type: object
    required: [sizes]
    additionalProperties: false
    properties:
      sizes:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          required: [sources]
          additionalProperties: false
          properties:
            film_threshold: {$ref: "#/$defs/positive"}
            sources:
              type: array
              minItems: 1
              items:
                type: object
                required: [table]
                additionalProperties: false
                properties:
                  table: {type: string, minLength: 1}
                  surface: {enum: [dry, prewetted]}
                  walls: {type: array, items: {type: string}}
                  optional: {type: boolean}

$defs:
  positive: {type: number, exclusiveMinimum: 0}
  count: {type: integer, minimum: 1}
  numbers: {type: array, minItems: 1, items: {type: number}}
  stage_list: {type: array, minItems: 1, items: {type: string, minLength: 1}}
  deck_vars:
    type: object
    description: "-var NAME VALUE of the deck; {s_sf}, {alpha}, {mu}, {ssf0} are filled in per run"
    additionalProperties: {type: [number, string]}
  campaign:
    type: object
    required: [deck, stages, restart_glob]
    additionalProperties: false
    properties:
      deck: {type: string, pattern: "\\.lmp$"}
      stages: {$ref: "#/$defs/stage_list"}
      tilt: {type: object, additionalProperties: {type: string}}
      restart_glob: {type: string, minLength: 1}
  inclined_size:
    type: object
    required: [radius, theta0, box, lz, wall_thickness, gap, ranks, mem_mb, runtime, vars]
    additionalProperties: false
    properties:
      radius: {$ref: "#/$defs/numbers"}
      theta0: {$ref: "#/$defs/numbers"}
      alpha: {$ref: "#/$defs/numbers"}
      mu: {$ref: "#/$defs/numbers"}
      box: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/positive"}}
      lz: {$ref: "#/$defs/positive"}
      wall_thickness: {$ref: "#/$defs/positive"}
      gap: {type: number, minimum: 0}
      ranks: {$ref: "#/$defs/count"}
      mem_mb: {$ref: "#/$defs/count"}
      runtime: {$ref: "#/$defs/count"}
      vars: {$ref: "#/$defs/deck_vars"}
      scale_with_radius:
        type: object
        required: [radius, vars]
        additionalProperties: false
        properties:
          radius: {$ref: "#/$defs/positive"}
          vars: {type: object, additionalProperties: {type: number}}
  wall_campaign:
    type: object
    required: [deck, stages, restart_glob, walls, sizes]
    additionalProperties: false
    properties:
      deck: {type: string, pattern: "\\.lmp$"}
      stages: {$ref: "#/$defs/stage_list"}
      restart_glob: {type: string, minLength: 1}
      walls:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            params: {enum: [calibrated, paper]}
            theta0: {type: object, additionalProperties: {type: number}}
            scene: {type: object}
            vars: {$ref: "#/$defs/deck_vars"}
      sizes:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          required: [grid, radius, alpha, mu, box, lz, wall_thickness, gap, ranks, mem_mb, runtime, vars]
          additionalProperties: false
          properties:
            grid:
              type: array
              minItems: 1
              items:
                type: object
                required: [wall]
                additionalProperties: false
                properties:
                  wall: {oneOf: [{type: string}, {type: array, minItems: 1, items: {type: string}}]}
                  name: {type: string}
                  s_sf: {$ref: "#/$defs/numbers"}
                  theta0: {$ref: "#/$defs/numbers"}
                  alpha: {$ref: "#/$defs/numbers"}
                  mu: {$ref: "#/$defs/numbers"}
                  radius: {$ref: "#/$defs/numbers"}
                  prewet: {type: number, minimum: 0}
                  scene: {type: object}
                  vars: {$ref: "#/$defs/deck_vars"}
            prewet: {type: number, minimum: 0}
            radius: {$ref: "#/$defs/numbers"}
            alpha: {$ref: "#/$defs/numbers"}
            mu: {$ref: "#/$defs/numbers"}
            box: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/positive"}}
            lz: {$ref: "#/$defs/positive"}
            wall_thickness: {$ref: "#/$defs/positive"}
            gap: {type: number, minimum: 0}
            analysis: {type: object, additionalProperties: {type: number}}
            ranks: {$ref: "#/$defs/count"}
            mem_mb: {$ref: "#/$defs/count"}
            runtime: {$ref: "#/$defs/count"}
            vars: {$ref: "#/$defs/deck_vars"}
