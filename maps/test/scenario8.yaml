# scenario8 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario8(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario8/map.yaml + map_scenario8.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario8.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario8_eval.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario8
role: test
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 14 objects
  - {type: table5, pose: [9.0, 3.0, 0.0]}  # 5_table5_1
  - {type: chair4, pose: [9.0, 4.3, 0.0]}  # 10_table5_chair4_1
  - {type: chair4, pose: [9.0, 1.7, 3.141593]}  # 10_table5_chair4_2  theta=1.0*pi
  - {type: chair2, pose: [7.8, 3.0, 1.570796]}  # 8_table5_chair2_3  theta=0.5*pi
  - {type: chair2, pose: [10.2, 3.0, -1.570796]}  # 8_table5_chair2_4  theta=-0.5*pi
  - {type: table4, pose: [15.0, 8.0, 0.0]}  # 4_table4_1
  - {type: chair1, pose: [15.0, 10.4, 0.0]}  # 7_table4_chair1_1
  - {type: chair1, pose: [15.0, 5.6, 3.141593]}  # 7_table4_chair1_2  theta=1.0*pi
  - {type: table3, pose: [4.0, 7.5, 0.0]}  # 3_table3_1
  - {type: chair2, pose: [4.0, 9.0, 0.0]}  # 8_table4_chair2_1
  - {type: chair2, pose: [5.1, 9.0, 0.0]}  # 8_table4_chair2_2
  - {type: chair2, pose: [2.9, 9.0, 0.0]}  # 8_table4_chair2_3
  - {type: chair2, pose: [6.2, 8.5, -0.785398]}  # 8_table4_chair2_4  theta=-0.25*pi
  - {type: chair2, pose: [1.8, 8.5, 0.785398]}  # 8_table4_chair2_5  theta=0.25*pi
paths:                               # 7 evaluation paths (3 original + 4 added)
  - name: p1
    start: [9.0322, 0.0659, 0.0]
    goals: [[9.0355, 6.4016]]
  - name: p2
    start: [14.9789, 12.711, 0.0]
    goals: [[14.9262, 2.1097]]
  - name: p3
    start: [3.9557, 0.1978, 0.0]
    goals: [[4.0249, 11.544]]
  # ADDED for imaginav (not in the original evaluation): four more paths so each test map has seven
  - name: p4
    start: [11.0, 8.0, 0.0]
    goals: [[19.0, 8.0]]
  - name: p5
    start: [0.0, 7.5, 0.0]
    goals: [[8.0, 7.5]]
  - name: p6
    start: [6.0, 0.5, 0.0]
    goals: [[12.0, 5.5]]
  - name: p7
    start: [1.0, 12.0, 0.0]
    goals: [[19.0, 3.0]]
