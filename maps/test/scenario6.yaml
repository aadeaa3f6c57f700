# scenario6 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario6(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario6/map.yaml + map_scenario6.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario6.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario6_eval.json (p3) + 01_recording/{1..7}_no_imagination_part*_dwa.csv (p1..p7) @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario6
role: test
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 31 objects
  - {type: table4, pose: [3.0, 10.0, 0.0]}  # 4_table4_1
  - {type: table4, pose: [4.6, 10.0, 0.0]}  # 4_table4_2
  - {type: chair3, pose: [1.5, 11.25, 0.0]}  # 9_table4_chair3_1
  - {type: chair3, pose: [1.5, 10.0, 0.0]}  # 9_table4_chair3_2
  - {type: chair3, pose: [1.5, 8.75, 0.0]}  # 9_table4_chair3_3
  - {type: chair3, pose: [6.1, 11.25, 0.0]}  # 9_table4_chair3_4
  - {type: chair3, pose: [6.1, 10.0, 0.0]}  # 9_table4_chair3_5
  - {type: chair3, pose: [6.1, 8.75, 0.0]}  # 9_table4_chair3_6
  - {type: chair3, pose: [3.0, 12.7, 0.0]}  # 9_table4_chair3_7
  - {type: chair3, pose: [4.6, 12.7, 0.0]}  # 9_table4_chair3_8
  - {type: chair3, pose: [3.0, 7.25, 0.0]}  # 9_table4_chair3_9
  - {type: chair3, pose: [4.6, 7.25, 0.0]}  # 9_table4_chair3_10
  - {type: table2, pose: [16.0, 10.0, 0.0]}  # 2_table2_1
  - {type: chair2, pose: [16.0, 12.0, 0.0]}  # 8_table2_chair2_1
  - {type: chair2, pose: [16.0, 8.0, 0.0]}  # 8_table2_chair2_2
  - {type: chair2, pose: [14.65, 11.8, 0.0]}  # 8_table2_chair2_3
  - {type: chair2, pose: [14.0, 10.75, 0.0]}  # 8_table2_chair2_4
  - {type: chair2, pose: [14.0, 9.25, 0.0]}  # 8_table2_chair2_6
  - {type: chair2, pose: [14.75, 8.3, 0.0]}  # 8_table2_chair2_7
  - {type: chair2, pose: [17.35, 11.8, 0.0]}  # 8_table2_chair2_8
  - {type: chair2, pose: [18.0, 10.75, 0.0]}  # 8_table2_chair2_9
  - {type: chair2, pose: [18.0, 9.25, 0.0]}  # 8_table2_chair2_11
  - {type: chair2, pose: [17.25, 8.3, 0.0]}  # 8_table2_chair2_12
  - {type: table5, pose: [8.0, 4.0, 0.0]}  # 5_table5_1
  - {type: table5, pose: [11.25, 4.0, 0.0]}  # 5_table5_2
  - {type: chair4, pose: [8.0, 2.5, 0.0]}  # 10_table5_chair4_1
  - {type: chair4, pose: [7.0, 2.5, 0.0]}  # 10_table5_chair4_2
  - {type: chair4, pose: [9.0, 2.5, 0.0]}  # 10_table5_chair4_3
  - {type: chair4, pose: [11.25, 2.5, 0.0]}  # 10_table5_chair4_4
  - {type: chair4, pose: [10.25, 2.5, 0.0]}  # 10_table5_chair4_5
  - {type: chair4, pose: [12.25, 2.5, 0.0]}  # 10_table5_chair4_6
paths:                               # 7 evaluation paths
  # RECONSTRUCTED from recording 1_no_imagination_part1_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p1
    start: [2.22, -0.24, 0.0]
    goals: [[22.24, 14.74]]
  # RECONSTRUCTED from recording 2_no_imagination_part2_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p2
    start: [14.99, -0.02, 0.0]
    goals: [[-0.03, 14.21]]
  # exact values from scenario6_eval.json @bd62da5 (= recorded part3: start (-1.09,10.12), goal reached at (21.53,9.99))
  - name: p3
    start: [-1.0549, 10.087, 0.0]
    goals: [[21.5552, 9.9519]]
  # RECONSTRUCTED from recording 4_no_imagination_part4_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p4
    start: [20.54, -0.01, 0.0]
    goals: [[20.56, 4.07], [-1.23, 3.97]]
  # RECONSTRUCTED from recording 5_no_imagination_part5_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p5
    start: [2.96, 0.1, 0.0]
    goals: [[2.99, 15.19]]
  # RECONSTRUCTED from recording 6_no_imagination_part6_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p6
    start: [9.62, 0.09, 0.0]
    goals: [[9.58, 14.8]]
  # RECONSTRUCTED from recording 7_no_imagination_part7_dwa.csv (robot odom position at the goal-reached waits), +-0.1 m; no json in the repo
  - name: p7
    start: [15.96, 0.22, 0.0]
    goals: [[16.08, 14.32]]
# Not used in the recorded evaluation (kept for reference only): scenario6_eval_test.json @bd62da5
# (= scenario6_eval.json at bc91664, 2022-02-26), 3 paths, format start [x, y] -> goals:
#   t1: start [-1.4241, 7.4367] goals [[1.4768, 7.384], [5.9599, 7.4367], [8.0696, 7.5949]]
#   t2: start [16.1656, 13.9722] goals [[16.0338, 5.9949]]
#   t3: start [14.0559, 4.3467] goals [[5.8149, 4.1489]]
