# scenario7 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario7(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario7/map.yaml + map_scenario7.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario7.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario7_eval.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario7
role: test
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 21 objects
  - {type: table1, pose: [3.0, 7.0, 0.0]}  # 1_table1_1
  - {type: chair2, pose: [1.8, 7.0, 1.570796]}  # 8_table1_chair2_1  theta=0.5*pi
  - {type: chair2, pose: [1.8, 5.95, 1.570796]}  # 8_table1_chair2_2  theta=0.5*pi
  - {type: chair2, pose: [1.8, 8.05, 1.570796]}  # 8_table1_chair2_3  theta=0.5*pi
  - {type: chair2, pose: [3.0, 9.4, 0.0]}  # 8_table1_chair2_4
  - {type: chair2, pose: [3.0, 4.6, 3.141593]}  # 8_table1_chair2_5  theta=1.0*pi
  - {type: table1, pose: [5.0, 7.0, 0.0]}  # 1_table1_2
  - {type: chair2, pose: [6.2, 7.0, -1.570796]}  # 8_table1_chair2_6  theta=-0.5*pi
  - {type: chair2, pose: [6.2, 5.95, -1.570796]}  # 8_table1_chair2_7  theta=-0.5*pi
  - {type: chair2, pose: [6.2, 8.05, -1.570796]}  # 8_table1_chair2_8  theta=-0.5*pi
  - {type: chair2, pose: [5.0, 9.4, 0.0]}  # 8_table1_chair2_9
  - {type: chair2, pose: [5.0, 4.6, 3.141593]}  # 8_table1_chair2_10  theta=1.0*pi
  - {type: table2, pose: [14.0, 5.0, 0.0]}  # 2_table2_1
  - {type: chair3, pose: [16.0, 5.0, -1.570796]}  # 9_table2_chair3_1  theta=-0.5*pi
  - {type: chair3, pose: [12.0, 5.0, -1.570796]}  # 9_table2_chair3_2  theta=-0.5*pi
  - {type: chair3, pose: [14.0, 3.0, -1.570796]}  # 9_table2_chair3_3  theta=-0.5*pi
  - {type: table4, pose: [14.0, 8.4, 0.0]}  # 4_table4_1
  - {type: chair3, pose: [12.6, 9.1, -1.570796]}  # 9_table4_chair3_1  theta=-0.5*pi
  - {type: chair3, pose: [15.4, 9.1, -1.570796]}  # 9_table4_chair3_2  theta=-0.5*pi
  - {type: chair3, pose: [12.6, 7.7, -1.570796]}  # 9_table4_chair3_3  theta=-0.5*pi
  - {type: chair3, pose: [15.4, 7.7, -1.570796]}  # 9_table4_chair3_4  theta=-0.5*pi
paths:                               # 7 evaluation paths (4 original + 3 added)
  - name: p1
    start: [4.0876, 0.1978, 0.0]
    goals: [[4.0612, 12.823]]
  - name: p2
    start: [14.1086, 0.2637, 0.0]
    goals: [[14.0823, 12.889]]
  - name: p3
    start: [-1.1472, 7.0214, 0.0]
    goals: [[22.02, 3.2964]]
  - name: p4
    start: [1.2263, 2.9997, 0.0]
    goals: [[20.8333, 12.5923]]
  # ADDED for imaginav (not in the original evaluation): three more paths so each test map has seven
  - name: p5
    start: [9.0, 8.4, 0.0]
    goals: [[19.0, 8.4]]
  - name: p6
    start: [1.0, 11.0, 0.0]
    goals: [[7.0, 3.0]]
  - name: p7
    start: [20.0, 2.0, 0.0]
    goals: [[10.0, 10.5]]
