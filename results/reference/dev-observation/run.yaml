tool: imaginav-experiment
revision: c1b1907312c7
options:
  experiment: experiments/dev-observation.yaml
  out: results/dev-observation
  jobs: 2
  max-episodes: -1
  shard: 0/1
  report-only: ~
  force: ~
resolved: |
  name: dev-observation
  maps:
    - file: maps/dev/dev0000.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0001.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0002.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0003.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0004.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0005.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0006.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0007.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0008.yaml
      paths: [p1, p2, p3]
    - file: maps/dev/dev0009.yaml
      paths: [p1, p2, p3]
  agents: [none, unet60, unet60ext, unet100, unet100ext, mem60ext, wide60ext, mem100ext, scan100ext, dilate, oracle]
  models: models
  seeds: [1, 2, 3]
  evaluation: {samples: 60, seed: 7}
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
