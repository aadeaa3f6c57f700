tool: imaginav-experiment
revision: 255b3d2715a1-dirty+src.533096908311
options:
  experiment: experiments/planners-dev.yaml
  out: /tmp/rr/planners-dev
  jobs: 2
  max-episodes: -1
  shard: 0/1
  report-only: ~
  force: ~
resolved: |
  name: planners-dev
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
  agents: [none-dwa, unet60ext-dwa, oracle-dwa]
  agent_options:
    none-dwa: {agent: none, global_planner: dijkstra, local_planner: dwa}
    unet60ext-dwa: {agent: unet60ext, global_planner: dijkstra, local_planner: dwa}
    oracle-dwa: {agent: oracle, global_planner: dijkstra, local_planner: dwa}
  models: models
  seeds: [1, 2, 3]
  evaluation: {samples: 1, seed: 7}
  episode:
    astar.cost_weight: 2
    astar.goal_tolerance: 0
    astar.heuristic: true
    astar.smooth: false
    avoid_radius: 0.3
    backup_distance: 0.1
    band.candidates: 1
    band.dt_hysteresis: 0.1
    band.dt_ref: 0.3
    band.feasibility_poses: 5
    band.inflation_dist: 0.35
    band.inner_iterations: 5
    band.line_search: bisection
    band.max_poses: 60
    band.min_obstacle_dist: 0.15
    band.min_poses: 3
    band.outer_iterations: 2
    band.switch_ratio: 0.8
    band.turn_in_place: false
    band.w_acceleration: 1
    band.w_angular_acceleration: 1
    band.w_angular_velocity: 10
    band.w_forward: 100
    band.w_graded: 0
    band.w_inflation: 0.1
    band.w_nonholonomic: 1000
    band.w_obstacle: 50
    band.w_path: 1
    band.w_time: 1
    band.w_velocity: 50
    control_rate: 10
    costmap.cost_scaling: 8
    costmap.inflation_radius: 0.35
    dilate_radius: 0.35
    dwa.forward_point_distance: 0.325
    dwa.goal_distance_bias: 24
    dwa.occdist_scale: 0.02
    dwa.path_distance_bias: 32
    dwa.sim_granularity: 0.025
    dwa.sim_time: 1.7
    dwa.vth_samples: 20
    dwa.vx_samples: 6
    fused.imagination_clamp_max: 0.97
    fused.imagination_clamp_min: 0.12
    fused.imagination_hit: 0.7
    fused.imagination_mask_min: 0.05
    fused.imagination_miss: 0.4
    fused.laser_clamp_max: 0.971
    fused.laser_clamp_min: 0.1192
    fused.laser_height: 0.2
    fused.laser_hit: 0.7
    fused.laser_miss: 0.4
    fused.occupancy_threshold: 0.5
    fused.resolution: 0.05
    global_planner: astar
    goal_tolerance: 0.2
    imagination_cost: lethal
    imagination_layer.cost_max: 200
    imagination_layer.cost_scaling: 8
    imagination_layer.erode_margin: true
    imagination_layer.inflation_radius: 0.3
    imagination_layer.lethal_probability: 0.9
    imagination_rate: 2.5
    imaginer.erode: 0
    imaginer.fold_batch_norm: true
    imaginer.mask_kernel: 0
    imaginer.mask_sigma: nan
    imaginer.threads: 1
    imaginer.threshold: nan
    laser.angle_min: 0
    laser.beams: 360
    laser.fov: 6.283185307179586
    laser.noise_sigma: 0.01
    laser.range_max: 3.5
    laser.range_min: 0.12
    local_planner: band
    local_size: 5
    lookahead: 2
    max_avoids: 4
    max_episode_recoveries: 0
    max_recoveries: 0
    no_path_timeout: 20
    observation.pose_noise: 0
    postprocess: calibrated
    precision: fp32
    progress_timeout: 60
    recovery_behaviours: spin
    replan_period: 1
    robot.a_max: 2.5
    robot.allow_reverse: false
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
    wait_time: 1
