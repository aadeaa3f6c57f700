# scenario5 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario5(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario5/map.yaml + map_scenario5.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario5.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario5.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario5
role: train
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 31 objects
  - {type: table2, pose: [5.0, 13.0, 0.0]}  # 2_table2_1
  - {type: table6, pose: [7.8, 13.0, 0.0]}  # 6_table6_1
  - {type: table2, pose: [10.6, 13.0, 0.0]}  # 2_table2_2
  - {type: table6, pose: [13.4, 13.0, 0.0]}  # 6_table6_2
  - {type: chair3, pose: [5.0, 15.0, 0.0]}  # 9_table2_chair3_1
  - {type: chair4, pose: [7.8, 15.0, 0.0]}  # 10_table6_chair4_1
  - {type: chair3, pose: [10.6, 15.0, 0.0]}  # 9_table2_chair3_2
  - {type: chair4, pose: [13.4, 15.0, 0.0]}  # 10_table6_chair4_2
  - {type: chair3, pose: [5.0, 11.0, 3.141593]}  # 9_table2_chair3_3  theta=1.0*pi
  - {type: chair4, pose: [7.8, 11.0, 3.141593]}  # 10_table6_chair4_3  theta=1.0*pi
  - {type: chair3, pose: [10.6, 11.0, 3.141593]}  # 9_table2_chair3_4  theta=1.0*pi
  - {type: chair4, pose: [13.4, 11.0, 3.141593]}  # 10_table6_chair4_4  theta=1.0*pi
  - {type: chair3, pose: [3.0, 13.0, 3.141593]}  # 9_table2_chair3_5  theta=1.0*pi
  - {type: chair4, pose: [15.4, 13.0, -1.570796]}  # 10_table6_chair4_5  theta=-0.5*pi
  - {type: chair1, pose: [4.0, 3.0, -1.570796]}  # 7_table5_chair1_1  theta=-0.5*pi
  - {type: table5, pose: [2.75, 3.0, 0.0]}  # 5_table5_1
  - {type: chair1, pose: [5.0, 4.0, 3.141593]}  # 7_table5_chair1_2  theta=1.0*pi
  - {type: table5, pose: [5.0, 5.25, 0.0]}  # 5_table5_2
  - {type: chair1, pose: [6.0, 3.0, 1.570796]}  # 7_table5_chair1_3  theta=0.5*pi
  - {type: table5, pose: [7.25, 3.0, 0.0]}  # 5_table5_3
  - {type: chair1, pose: [5.0, 2.0, 0.0]}  # 7_table5_chair1_4
  - {type: table5, pose: [5.0, 0.75, 0.0]}  # 5_table5_4
  - {type: chair3, pose: [16.0, 3.0, 0.0]}  # 9_table0_chair3_1
  - {type: chair2, pose: [18.0, 3.0, -1.570796]}  # 8_table0_chair2_1  theta=-0.5*pi
  - {type: chair2, pose: [14.0, 3.0, 1.570796]}  # 8_table0_chair2_2  theta=0.5*pi
  - {type: chair2, pose: [16.0, 5.0, 0.0]}  # 8_table0_chair2_3
  - {type: chair2, pose: [16.0, 1.0, 3.141593]}  # 8_table0_chair2_4  theta=1.0*pi
  - {type: chair2, pose: [14.5, 1.5, 2.356194]}  # 8_table0_chair2_5  theta=0.75*pi
  - {type: chair2, pose: [17.5, 1.5, -2.356194]}  # 8_table0_chair2_6  theta=-0.75*pi
  - {type: chair2, pose: [14.5, 4.5, 0.785398]}  # 8_table0_chair2_7  theta=0.25*pi
  - {type: chair2, pose: [17.5, 4.5, -0.785398]}  # 8_table0_chair2_8  theta=-0.25*pi
paths:                               # 3 training paths
  - name: p1
    start: [3.1055, 5.0633, 0.0]
    goals: [[1.5148, 4.4093], [1.481, 1.7426], [3.4388, 1.3038], [3.6414, -0.5527], [6.3755, -0.5527], [6.7806, 1.2363], [8.8059, 1.6076], [8.7046, 4.308], [6.6456, 4.8481], [6.4093, 6.5696], [3.9114, 6.6371], [3.2025, 4.9494]]
  - name: p2
    start: [4.2194, 9.7553, 0.0]
    goals: [[3.7426, 11.6329], [2.0886, 12.2068], [2.0886, 14.2996], [3.5401, 14.5359], [4.0464, 16.0549], [14.3755, 16.0886], [14.443, 14.2321], [16.5359, 13.9283], [16.4684, 12.0042], [14.4093, 11.903], [14.4093, 10.0802], [4.1814, 10.0127]]
  - name: p3
    start: [13.7046, 5.3671, 0.0]
    goals: [[16.097, 6.1646], [18.3249, 5.3544], [19.135, 2.9916], [18.3249, 0.6624], [15.9958, -0.0802], [13.7342, 0.73], [12.9578, 3.0928], [13.6329, 5.3544]]
