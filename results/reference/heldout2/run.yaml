tool: imaginav-experiment
revision: c1b1907312c7
options:
  experiment: experiments/heldout2.yaml
  out: results/heldout2
  jobs: 2
  max-episodes: -1
  shard: 0/1
  report-only: ~
  force: ~
resolved: |
  name: heldout2
  maps:
    - file: maps/heldout2/heldout2_0000.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0001.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0002.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0003.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0004.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0005.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0006.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0007.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0008.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0009.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0010.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0011.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0012.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0013.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0014.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0015.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0016.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0017.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0018.yaml
      paths: [p1, p2, p3]
    - file: maps/heldout2/heldout2_0019.yaml
      paths: [p1, p2, p3]
  agents: [none, unet60, unet60ext, wide60ext, dilate, oracle]
  models: models
  seeds: [1]
  evaluation: {samples: 30, seed: 7}
  episode:
    astar.cost_weight: 2
    avoid_radius: 0.3
    band.inflation_dist: 0.35
    band.inner_iterations: 5
    band.line_search: bisection
    band.min_obstacle_dist: 0.15
    band.outer_iterations: 2
    control_rate: 10
    costmap.cost_scaling: 8
    costmap.inflation_radius: 0.35
    dilate_radius: 0.35
    fused.imagination_hit: 0.7
    fused.imagination_miss: 0.4
    goal_tolerance: 0.2
    imagination_rate: 2.5
    laser.angle_min: 0
    laser.beams: 360
    laser.noise_sigma: 0.01
    laser.range_max: 3.5
    local_size: 5
    lookahead: 2
    max_avoids: 4
    no_path_timeout: 20
    observation.pose_noise: 0
    postprocess: calibrated
    precision: fp32
    progress_timeout: 60
    replan_period: 1
    robot.a_max: 2.5
    robot.alpha_max: 3.2
    robot.radius: 0.105
    robot.v_max: 0.22
    robot.w_max: 2.84
    safety_horizon: 0.2
    safety_margin: 0.01
    scan_rate: 5
    stall_timeout: 15
    start_jitter_deg: 5
    start_jitter_xy: 0.05
    substeps: 5
    timeout: 600
