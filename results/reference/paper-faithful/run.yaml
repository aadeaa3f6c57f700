tool: imaginav-experiment
revision: c1b1907312c7
options:
  experiment: experiments/paper-faithful.yaml
  out: results/paper-faithful
  jobs: 2
  max-episodes: -1
  shard: 0/1
  report-only: ~
  force: ~
resolved: |
  name: paper-faithful
  maps:
    - file: maps/test/scenario6.yaml
      paths: [p3]
    - file: maps/test/scenario7.yaml
      paths: [p1, p2, p3, p4]
    - file: maps/test/scenario8.yaml
      paths: [p1, p2, p3]
  agents: [none, unet60, unet60ext, unet100, unet100ext, oracle]
  models: models
  seeds: [1]
  evaluation: {samples: 200, seed: 7}
  episode:
    astar.cost_weight: 2
    avoid_radius: 0.3
    band.inflation_dist: 0.35
    band.inner_iterations: 5
    band.line_search: bisection
    band.min_obstacle_dist: 0.15
    band.outer_iterations: 2
    control_rate: 10
    costmap.cost_scaling: 3
    costmap.inflation_radius: 0.2
    dilate_radius: 0.35
    fused.imagination_hit: 0.7
    fused.imagination_miss: 0.4
    goal_tolerance: 0.2
    imagination_rate: 2.5
    laser.angle_min: -1.5707963267948966
    laser.beams: 360
    laser.noise_sigma: 0
    laser.range_max: 8
    local_size: 3
    lookahead: 1.4
    max_avoids: 4
    no_path_timeout: 20
    observation.pose_noise: 0
    postprocess: paper
    precision: fp32
    progress_timeout: 60
    replan_period: 1
    robot.a_max: 2.5
    robot.alpha_max: 3.2
    robot.radius: 0.1
    robot.v_max: 0.3
    robot.w_max: 2.84
    safety_horizon: 0.2
    safety_margin: 0.01
    scan_rate: 10
    stall_timeout: 15
    start_jitter_deg: 0
    start_jitter_xy: 0
    substeps: 5
    timeout: 600
