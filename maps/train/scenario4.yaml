# scenario4 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario4(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario4/map.yaml + map_scenario4.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario4.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario4.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario4
role: train
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 47 objects
  - {type: table2, pose: [5.0, 13.0, 0.0]}  # 2_table2_1
  - {type: table2, pose: [7.8, 13.0, 0.0]}  # 2_table2_2
  - {type: table2, pose: [10.6, 13.0, 0.0]}  # 2_table2_3
  - {type: table3, pose: [2.0, 5.0, 0.0]}  # 3_table3_1
  - {type: table3, pose: [3.6, 5.0, 0.0]}  # 3_table3_2
  - {type: table3, pose: [5.2, 5.0, 0.0]}  # 3_table3_3
  - {type: table3, pose: [2.0, 3.4, 0.0]}  # 3_table3_4
  - {type: table3, pose: [5.2, 3.4, 0.0]}  # 3_table3_5
  - {type: table3, pose: [2.0, 1.8, 0.0]}  # 3_table3_6
  - {type: table3, pose: [3.6, 1.8, 0.0]}  # 3_table3_7
  - {type: table3, pose: [5.2, 1.8, 0.0]}  # 3_table3_8
  - {type: chair4, pose: [2.0, 6.4, 0.0]}  # 10_table3_chair4_1
  - {type: chair4, pose: [3.6, 6.4, 0.0]}  # 10_table3_chair4_2
  - {type: chair4, pose: [5.2, 6.4, 0.0]}  # 10_table3_chair4_3
  - {type: chair4, pose: [0.6, 5.0, 1.570796]}  # 10_table3_chair4_4  theta=0.5*pi
  - {type: chair4, pose: [6.6, 5.0, -1.570796]}  # 10_table3_chair4_5  theta=-0.5*pi
  - {type: chair4, pose: [0.6, 3.4, 1.570796]}  # 10_table3_chair4_6  theta=0.5*pi
  - {type: chair4, pose: [6.6, 3.4, -1.570796]}  # 10_table3_chair4_7  theta=-0.5*pi
  - {type: chair4, pose: [0.6, 1.8, 1.570796]}  # 10_table3_chair4_8  theta=0.5*pi
  - {type: chair4, pose: [6.6, 1.8, -1.570796]}  # 10_table3_chair4_9  theta=-0.5*pi
  - {type: chair4, pose: [2.0, 0.4, 3.141593]}  # 10_table3_chair4_10  theta=1.0*pi
  - {type: chair4, pose: [3.6, 0.4, 3.141593]}  # 10_table3_chair4_11  theta=1.0*pi
  - {type: chair4, pose: [5.2, 0.4, 3.141593]}  # 10_table3_chair4_12  theta=1.0*pi
  - {type: table1, pose: [18.0, 8.0, 1.570796]}  # 1_table1_1  theta=0.5*pi
  - {type: chair1, pose: [16.5, 9.2, 0.0]}  # 7_table1_chair1_1
  - {type: chair1, pose: [17.5, 9.2, 0.0]}  # 7_table1_chair1_2
  - {type: chair1, pose: [18.5, 9.2, 0.0]}  # 7_table1_chair1_3
  - {type: chair1, pose: [19.5, 9.2, 0.0]}  # 7_table1_chair1_4
  - {type: chair1, pose: [16.5, 5.0, 3.141593]}  # 7_table1_chair1_5  theta=1.0*pi
  - {type: chair1, pose: [18.0, 5.0, 3.141593]}  # 7_table1_chair1_6  theta=1.0*pi
  - {type: chair1, pose: [19.5, 5.0, 3.141593]}  # 7_table1_chair1_7  theta=1.0*pi
  - {type: chair1, pose: [15.75, 4.0, 3.141593]}  # 7_table1_chair1_8  theta=1.0*pi
  - {type: chair1, pose: [17.25, 4.0, 3.141593]}  # 7_table1_chair1_9  theta=1.0*pi
  - {type: chair1, pose: [18.75, 4.0, 3.141593]}  # 7_table1_chair1_10  theta=1.0*pi
  - {type: chair1, pose: [20.25, 4.0, 3.141593]}  # 7_table1_chair1_11  theta=1.0*pi
  - {type: chair1, pose: [16.5, 3.0, 3.141593]}  # 7_table1_chair1_12  theta=1.0*pi
  - {type: chair1, pose: [18.0, 3.0, 3.141593]}  # 7_table1_chair1_13  theta=1.0*pi
  - {type: chair1, pose: [19.5, 3.0, 3.141593]}  # 7_table1_chair1_14  theta=1.0*pi
  - {type: chair1, pose: [15.75, 2.0, 3.141593]}  # 7_table1_chair1_15  theta=1.0*pi
  - {type: chair1, pose: [17.25, 2.0, 3.141593]}  # 7_table1_chair1_16  theta=1.0*pi
  - {type: chair1, pose: [18.75, 2.0, 3.141593]}  # 7_table1_chair1_17  theta=1.0*pi
  - {type: chair1, pose: [20.25, 2.0, 3.141593]}  # 7_table1_chair1_18  theta=1.0*pi
  - {type: chair1, pose: [15.0, 0.0, 3.141593]}  # 7_table1_chair1_19  theta=1.0*pi
  - {type: chair1, pose: [16.5, 0.0, 3.141593]}  # 7_table1_chair1_20  theta=1.0*pi
  - {type: chair1, pose: [18.0, 0.0, 3.141593]}  # 7_table1_chair1_21  theta=1.0*pi
  - {type: chair1, pose: [19.5, 0.0, 3.141593]}  # 7_table1_chair1_22  theta=1.0*pi
  - {type: chair1, pose: [21.0, 0.0, 3.141593]}  # 7_table1_chair1_23  theta=1.0*pi
paths:                               # 3 training paths
  - name: p1
    start: [-0.4051, 6.1435, 0.0]
    goals: [[-0.4473, 0.8435], [0.8354, 0.5734], [1.173, -0.5068], [6.135, -0.5743], [6.3713, 0.5397], [7.6203, 0.8097], [7.5865, 6.0755], [6.4726, 6.2105], [5.8987, 7.527], [1.3755, 7.527], [0.7679, 6.4131], [-0.3797, 6.143]]
  - name: p2
    start: [3.6118, 11.5105, 0.0]
    goals: [[3.6371, 14.5143], [12.1097, 14.5481], [12.1097, 11.6114], [3.6709, 11.6451]]
  - name: p3
    start: [16.0338, 6.0084, 0.0]
    goals: [[20.5148, 5.9743], [20.5148, 10.0924], [15.5865, 9.9911], [15.5865, 9.9911], [15.8228, 6.9869], [20.346, 7.0544], [20.481, 5.1979], [21.4599, 4.1177], [20.8861, 3.1051], [21.3924, 0.9785], [14.0338, 0.911], [14.0338, -0.7768], [22.0, -0.8105], [22.1013, 1.2485], [14.5738, 1.2823], [15.2827, 3.0038], [14.7089, 4.084], [15.4177, 5.1304], [16.0253, 6.0418]]
