# scenario3 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario3(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario3/map.yaml + map_scenario3.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario3.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario3.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario3
role: train
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 35 objects
  - {type: table4, pose: [2.2, 11.8, 0.0]}  # 4_table4_1
  - {type: table4, pose: [15.8, 11.8, 0.0]}  # 4_table4_2
  - {type: table4, pose: [5.0, 13.0, 1.570796]}  # 4_table4_3  theta=0.5*pi
  - {type: table4, pose: [9.0, 13.0, 1.570796]}  # 4_table4_4  theta=0.5*pi
  - {type: table4, pose: [13.0, 13.0, 1.570796]}  # 4_table4_5  theta=0.5*pi
  - {type: chair1, pose: [17.0, 12.5, -1.570796]}  # 7_table4_chair1_1  theta=-0.5*pi
  - {type: chair1, pose: [1.0, 12.5, 1.570796]}  # 7_table4_chair1_2  theta=0.5*pi
  - {type: chair1, pose: [4.25, 14.25, 0.0]}  # 7_table4_chair1_3
  - {type: chair1, pose: [5.75, 14.25, 0.0]}  # 7_table4_chair1_4
  - {type: chair1, pose: [8.35, 14.25, 0.0]}  # 7_table4_chair1_5
  - {type: chair1, pose: [9.85, 14.25, 0.0]}  # 7_table4_chair1_6
  - {type: chair1, pose: [12.45, 14.25, 0.0]}  # 7_table4_chair1_7
  - {type: chair1, pose: [13.95, 14.25, 0.0]}  # 7_table4_chair1_8
  - {type: chair1, pose: [17.0, 11.0, -1.570796]}  # 7_table4_chair1_0  theta=-0.5*pi
  - {type: chair1, pose: [1.0, 11.0, 1.570796]}  # 7_table4_chair1_10  theta=0.5*pi
  - {type: table4, pose: [9.0, 7.5, 1.570796]}  # 4_table4_6  theta=0.5*pi
  - {type: chair1, pose: [9.0, 6.25, 3.141593]}  # 7_table4_chair1_11  theta=1.0*pi
  - {type: table5, pose: [17.6, 2.0, 0.0]}  # 5_table5_1
  - {type: table5, pose: [16.0, 2.0, 0.0]}  # 5_table5_2
  - {type: table5, pose: [17.6, 0.4, 0.0]}  # 5_table5_3
  - {type: table5, pose: [16.0, 0.4, 0.0]}  # 5_table5_4
  - {type: chair2, pose: [17.6, -0.825, 3.141593]}  # 8_table5_chair2_1  theta=1.0*pi
  - {type: chair2, pose: [16.0, -0.825, 3.141593]}  # 8_table5_chair2_2  theta=1.0*pi
  - {type: chair2, pose: [17.6, 3.225, 0.0]}  # 8_table5_chair2_3
  - {type: chair2, pose: [16.0, 3.225, 0.0]}  # 8_table5_chair2_4
  - {type: chair2, pose: [18.825, 0.4, -1.570796]}  # 8_table5_chair2_5  theta=-0.5*pi
  - {type: chair2, pose: [14.775, 0.4, 1.570796]}  # 8_table5_chair2_6  theta=0.5*pi
  - {type: chair2, pose: [18.825, 2.0, -1.570796]}  # 8_table5_chair2_7  theta=-0.5*pi
  - {type: chair2, pose: [14.775, 2.0, 1.570796]}  # 8_table5_chair2_8  theta=0.5*pi
  - {type: table3, pose: [3.1, 0.1, 0.0]}  # 3_table3_1
  - {type: chair3, pose: [3.1, -1.375, 0.0]}  # 9_table3_chair3_1
  - {type: table3, pose: [4.2, 2.0, 0.534071]}  # 3_table3_2  theta=0.17*pi
  - {type: chair3, pose: [5.5, 2.75, 0.534071]}  # 9_table3_chair3_2  theta=0.17*pi
  - {type: table3, pose: [2.0, 2.0, -0.534071]}  # 3_table3_3  theta=-0.17*pi
  - {type: chair3, pose: [0.7, 2.75, -0.534071]}  # 9_table3_chair3_3  theta=-0.17*pi
paths:                               # 4 training paths
  - name: p1
    start: [4.5907, 0.4388, 0.0]
    goals: [[7.0295, 2.3418], [5.9156, 4.2658], [3.0802, 3.0844], [0.346, 4.2996], [-0.6329, 2.5781], [1.6624, 0.654], [1.9662, -2.3165], [4.1941, -2.3165], [4.5992, 0.4515]]
  - name: p2
    start: [13.9409, 2.9705, 0.0]
    goals: [[13.8481, -0.3249], [15.5359, -1.7089], [18.6076, -1.6414], [19.7553, -0.0211], [19.7215, 2.7806], [18.6414, 4.1983], [15.4346, 4.2658], [14.0169, 3.1519]]
  - name: p3
    start: [7.9325, 5.5359, 0.0]
    goals: [[10.0338, 5.5485], [11.5527, 6.7975], [11.5527, 8.7215], [6.7257, 8.654], [6.692, 6.6962], [7.9747, 5.5823]]
  - name: p4
    start: [3.5781, 9.4177, 0.0]
    goals: [[1.3924, 9.2616], [0.211, 9.9367], [0.211, 13.7848], [1.6624, 14.4262], [2.7426, 14.4937], [3.6878, 15.3038], [6.3207, 15.2025], [7.1308, 14.865], [8.0759, 15.1688], [10.4388, 15.1688], [11.1477, 14.9662], [12.1266, 15.2025], [14.6245, 15.2025], [15.4008, 14.4599], [16.7173, 14.3924], [17.8987, 13.7848], [17.8312, 10.038], [16.7511, 9.2954], [14.557, 9.3291], [14.557, 11.6245], [3.519, 11.6245], [3.5865, 9.3291]]
