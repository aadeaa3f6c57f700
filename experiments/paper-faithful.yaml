# The paper's navigation experiment set as the paper and its code fix it, where this project can
# (README.md, "Deviations from the paper", says what stays different and why). Judging only: the
# test maps steer nothing. `make run EXP=paper-faithful` runs it into results/paper-faithful.
name: paper-faithful
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
# The original paths only: scenario6_eval.json holds one (p3), scenario7_eval.json four,
# scenario8_eval.json three (docs/sources.md).
paths: {scenario6: [p3], scenario7: [p1, p2, p3, p4], scenario8: [p1, p2, p3]}
# The paper's four models and its baseline; oracle shows what this stack does with the truth.
agents: [none, unet60, unet60ext, unet100, unet100ext, oracle]
models: ../models
seeds: [1]                  # the paper ran each path once
episode:
  imagination_cost: lethal  # the navigation before (docs/planners.md)
  band: {turn_in_place: false, candidates: 1}
  recovery_behaviours: spin
  max_recoveries: 0
  max_episode_recoveries: 0
  precision: fp32           # fp32 on every CPU, as its committed reference ran
  postprocess: paper        # the original code: hits dilated 6 x 6, 31 x 31 Gaussian (5 px), 0.2
  scan_rate: 10             # the original Flatland laser: 10 Hz,
  laser:
    beams: 360              # 360 beams
    angle_min: -1.5707963267948966  # from -90 deg,
    range_max: 8.0          # 8 m range,
    noise_sigma: 0.0        # no noise
  robot:
    radius: 0.1             # the original robot: a disk of 0.10 m
    v_max: 0.3              # the paper's `none` averaged 0.25 m/s, above the Burger's 0.22; the
                            # original's limit is not published: 0.3 m/s is assumed
  costmap:
    inflation_radius: 0.2   # the original costmaps: inflation 0.2 m,
    cost_scaling: 3         # cost scaling factor 3,
  local_size: 3             # a 3 m local window,
  lookahead: 1.4            # the band's goal inside it (TEB follows the plan within its window)
  start_jitter_xy: 0        # the original robot starts at the JSON's position,
  start_jitter_deg: 0       # heading 0
evaluation: {samples: 200, seed: 7}  # Table II with the paper's post-processing
