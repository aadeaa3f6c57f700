# scenario2 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario2(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario2/map.yaml + map_scenario2.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario2.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario2.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario2
role: train
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 44 objects
  - {type: table5, pose: [8.0, 6.0, 0.785398]}  # 5_table5_1  theta=0.25*pi
  - {type: table2, pose: [18.0, 3.0, 0.0]}  # 2_table2_1
  - {type: chair1, pose: [18.0, 4.75, 0.0]}  # 7_table2_chair1_1
  - {type: chair1, pose: [18.0, 1.25, 3.141593]}  # 7_table2_chair1_2  theta=1.0*pi
  - {type: chair1, pose: [16.95, 1.55, 2.552544]}  # 7_table2_chair1_3  theta=0.8125*pi
  - {type: chair1, pose: [19.05, 1.55, -2.552544]}  # 7_table2_chair1_4  theta=-0.8125*pi
  - {type: chair1, pose: [16.95, 4.45, 0.589049]}  # 7_table2_chair1_5  theta=0.1875*pi
  - {type: chair1, pose: [19.05, 4.45, -0.589049]}  # 7_table2_chair1_6  theta=-0.1875*pi
  - {type: chair1, pose: [19.7, 3.55, -1.256637]}  # 7_table2_chair1_7  theta=-0.4*pi
  - {type: chair1, pose: [16.3, 3.55, 1.256637]}  # 7_table2_chair1_8  theta=0.4*pi
  - {type: chair1, pose: [19.675, 2.45, -1.884956]}  # 7_table2_chair1_9  theta=-0.6*pi
  - {type: chair1, pose: [16.325, 2.45, 1.884956]}  # 7_table2_chair1_10  theta=0.6*pi
  - {type: table4, pose: [2.0, 13.0, 1.570796]}  # 4_table4_1  theta=0.5*pi
  - {type: table4, pose: [6.1, 13.0, 1.570796]}  # 4_table4_2  theta=0.5*pi
  - {type: table4, pose: [10.2, 13.0, 1.570796]}  # 4_table4_3  theta=0.5*pi
  - {type: chair2, pose: [12.625, 13.0, -1.570796]}  # 8_table4_chair2_1  theta=-0.5*pi
  - {type: chair2, pose: [-0.425, 13.0, 1.570796]}  # 8_table4_chair2_2  theta=0.5*pi
  - {type: chair2, pose: [0.75, 14.25, 0.0]}  # 8_table4_chair2_3
  - {type: chair2, pose: [2.0, 14.25, 0.0]}  # 8_table4_chair2_4
  - {type: chair2, pose: [3.25, 14.25, 0.0]}  # 8_table4_chair2_5
  - {type: chair2, pose: [4.85, 14.25, 0.0]}  # 8_table4_chair2_6
  - {type: chair2, pose: [6.1, 14.25, 0.0]}  # 8_table4_chair2_7
  - {type: chair2, pose: [7.35, 14.25, 0.0]}  # 8_table4_chair2_8
  - {type: chair2, pose: [8.95, 14.25, 0.0]}  # 8_table4_chair2_9
  - {type: chair2, pose: [10.2, 14.25, 0.0]}  # 8_table4_chair2_10
  - {type: chair2, pose: [11.45, 14.25, 0.0]}  # 8_table4_chair2_11
  - {type: chair2, pose: [0.75, 11.75, 3.141593]}  # 8_table4_chair2_12  theta=1.0*pi
  - {type: chair2, pose: [2.0, 11.75, 3.141593]}  # 8_table4_chair2_13  theta=1.0*pi
  - {type: chair2, pose: [3.25, 11.75, 3.141593]}  # 8_table4_chair2_14  theta=1.0*pi
  - {type: chair2, pose: [4.85, 11.75, 3.141593]}  # 8_table4_chair2_15  theta=1.0*pi
  - {type: chair2, pose: [6.1, 11.75, 3.141593]}  # 8_table4_chair2_16  theta=1.0*pi
  - {type: chair2, pose: [7.35, 11.75, 3.141593]}  # 8_table4_chair2_17  theta=1.0*pi
  - {type: chair2, pose: [8.95, 11.75, 3.141593]}  # 8_table4_chair2_18  theta=1.0*pi
  - {type: chair2, pose: [10.2, 11.75, 3.141593]}  # 8_table4_chair2_19  theta=1.0*pi
  - {type: chair2, pose: [11.45, 11.75, 3.141593]}  # 8_table4_chair2_20  theta=1.0*pi
  - {type: table6, pose: [3.0, 4.0, 0.0]}  # 6_table6_1
  - {type: table6, pose: [5.0, 2.0, 0.0]}  # 6_table6_2
  - {type: chair3, pose: [2.875, 1.875, 0.0]}  # 9_table6_chair3_1
  - {type: chair3, pose: [3.5, 0.5, 0.785398]}  # 9_table6_chair3_2  theta=0.25*pi
  - {type: chair3, pose: [4.75, -0.125, 0.785398]}  # 9_table6_chair3_3  theta=0.25*pi
  - {type: chair3, pose: [6.125, 0.25, 0.785398]}  # 9_table6_chair3_4  theta=0.25*pi
  - {type: chair3, pose: [1.5, 2.5, 0.785398]}  # 9_table6_chair3_5  theta=0.25*pi
  - {type: chair3, pose: [0.875, 3.75, 0.785398]}  # 9_table6_chair3_6  theta=0.25*pi
  - {type: chair3, pose: [1.125, 5.125, 0.785398]}  # 9_table6_chair3_7  theta=0.25*pi
paths:                               # 4 training paths
  - name: p1
    start: [7.6287, 0.1013, 0.0]
    goals: [[6.211, -0.9114], [4.5232, -1.2827], [3.0717, -0.4051], [2.0253, 0.9789], [0.8439, 1.789], [-0.2363, 3.6456], [0.0, 5.4346], [1.2827, 6.5148], [7.7975, 0.135]]
  - name: p2
    start: [15.6287, 4.557, 0.0]
    goals: [[15.2911, 2.9705], [15.7637, 1.4515], [17.2489, 0.4388], [18.8692, 0.4388], [20.2869, 1.4852], [20.827, 2.9705], [20.1857, 4.6582], [18.9367, 5.6371], [17.0802, 5.6371], [15.73, 4.6582]]
  - name: p3
    start: [9.8903, 6.0084, 0.0]
    goals: [[8.1688, 4.2532], [6.2785, 6.0084], [8.0, 7.7637], [9.9578, 6.0759]]
  - name: p4
    start: [12.3882, 10.903, 0.0]
    goals: [[-0.0675, 10.9367], [-0.3713, 11.8481], [-1.1814, 12.2869], [-1.2152, 13.9072], [-0.3376, 14.3122], [0.1688, 15.1561], [12.2532, 15.1561], [12.7257, 14.2447], [13.5021, 13.9409], [13.4346, 12.2869], [12.692, 11.8819], [12.4557, 10.9367]]
