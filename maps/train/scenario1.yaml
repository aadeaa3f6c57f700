# scenario1 -- data extracted from ignc-research/2d-imagination
# objects: utils/scripts/arena_util_scripts/scripts/pedsim_test.py, def scenario1(), commit bd62da5
#          ("eval paper", 2022-03-20; the function is identical at HEAD a9ef73e). Poses are Flatland
#          model poses in the map frame; theta in rad CCW. Trailing comment = model name in the code.
# walls/bounds: simulator_setup/maps/scenario1/map.yaml + map_scenario1.png (origin [-6,-6,0], res 0.05,
#          666x521 px; identical border in maps/map_empty/map_small.png). Only the rectangular border is a wall;
#          the other occupied pixels in map_scenario1.png are the table/chair legs of the objects below.
# paths: simulator_setup/training/scenario1.json @bd62da5.
#          start theta: not stored; the robot (spawned at (0,0,0)) is driven by move_base to initial_pos with a goal
#          orientation of yaw 0, so the start heading is 0.0. goals = subgoals in order (move_to_goal.py).
name: scenario1
role: train
catalog: ../objects.yaml
bounds: [-4.45, -4.55, 25.95, 18.5]     # free interior of the room [m]
walls:                               # border walls = occupied band of the map PNG, boxes [xmin, ymin, xmax, ymax]
  - {box: [-6.0, -6.0, -4.45, 20.05]}
  - {box: [25.95, -6.0, 27.3, 20.05]}
  - {box: [-4.45, -6.0, 25.95, -4.55]}
  - {box: [-4.45, 18.5, 25.95, 20.05]}
objects:                             # 26 objects
  - {type: table1, pose: [10.0, 3.0, 0.0]}  # 1_table1_1
  - {type: chair1, pose: [11.5, 3.0, -1.570796]}  # 7_table1_chair1_1  theta=-0.5*pi
  - {type: chair1, pose: [11.5, 4.25, -1.570796]}  # 7_table1_chair1_2  theta=-0.5*pi
  - {type: chair1, pose: [11.5, 1.75, -1.570796]}  # 7_table1_chair1_3  theta=-0.5*pi
  - {type: chair1, pose: [8.5, 3.0, 1.570796]}  # 7_table1_chair1_4  theta=0.5*pi
  - {type: chair1, pose: [8.5, 4.25, 1.570796]}  # 7_table1_chair1_5  theta=0.5*pi
  - {type: chair1, pose: [8.5, 1.75, 1.570796]}  # 7_table1_chair1_6  theta=0.5*pi
  - {type: chair1, pose: [10.0, 5.5, 0.0]}  # 7_table1_chair1_7
  - {type: chair1, pose: [10.0, 0.5, 3.141593]}  # 7_table1_chair1_8  theta=1.0*pi
  - {type: table2, pose: [20.0, 3.0, 0.0]}  # 2_table2_1
  - {type: chair4, pose: [22.0, 3.0, -1.570796]}  # 10_table2_chair4_1  theta=-0.5*pi
  - {type: chair4, pose: [18.0, 3.0, 1.570796]}  # 10_table2_chair4_2  theta=0.5*pi
  - {type: chair4, pose: [20.0, 5.0, 0.0]}  # 10_table2_chair4_3
  - {type: chair4, pose: [20.0, 1.0, 3.141593]}  # 10_table2_chair4_4  theta=1.0*pi
  - {type: chair4, pose: [18.5, 1.5, 2.356194]}  # 10_table2_chair4_5  theta=0.75*pi
  - {type: chair4, pose: [21.5, 1.5, -2.356194]}  # 10_table2_chair4_6  theta=-0.75*pi
  - {type: chair4, pose: [18.5, 4.5, 0.785398]}  # 10_table2_chair4_7  theta=0.25*pi
  - {type: chair4, pose: [21.5, 4.5, -0.785398]}  # 10_table2_chair4_8  theta=-0.25*pi
  - {type: table6, pose: [20.0, 13.0, 0.0]}  # 6_table6_1
  - {type: chair1, pose: [22.0, 13.0, -1.570796]}  # 7_table6_chair1_1  theta=-0.5*pi
  - {type: chair1, pose: [18.0, 13.0, 1.570796]}  # 7_table6_chair1_2  theta=0.5*pi
  - {type: table5, pose: [10.0, 13.0, 0.785398]}  # 5_table5_1  theta=0.25*pi
  - {type: chair2, pose: [11.0, 14.0, -0.785398]}  # 8_table5_chair2_1  theta=-0.25*pi
  - {type: chair2, pose: [9.0, 12.0, 2.356194]}  # 8_table5_chair2_2  theta=0.75*pi
  - {type: chair2, pose: [9.0, 14.0, 0.785398]}  # 8_table5_chair2_3  theta=0.25*pi
  - {type: chair2, pose: [11.0, 12.0, 3.926991]}  # 8_table5_chair2_4  theta=1.25*pi
paths:                               # 4 training paths
  - name: p1
    start: [10.0422, -0.5063, 0.0]
    goals: [[8.7131, 0.4219], [7.4051, 1.1814], [7.5738, 5.1899], [8.6287, 5.7384], [9.1772, 6.7511], [10.865, 6.6667], [11.3713, 5.9072], [12.4684, 5.5696], [12.4262, 0.5485], [11.6245, 0.4219], [10.1055, -0.4641]]
  - name: p2
    start: [20.0, -0.211, 0.0]
    goals: [[17.9182, 0.8091], [16.9478, 3.0454], [17.7073, 5.3238], [19.9858, 6.0411], [22.1799, 5.2816], [22.855, 3.0454], [22.2642, 0.9357], [19.9858, -0.2458]]
  - name: p3
    start: [22.6582, 11.8987, 0.0]
    goals: [[17.1588, 11.9483], [17.2009, 14.1002], [22.9393, 14.0158], [22.855, 11.8639]]
  - name: p4
    start: [12.4051, 12.1097, 0.0]
    goals: [[11.0406, 10.8091], [9.9858, 11.02], [9.2685, 10.5981], [7.7495, 11.9483], [8.087, 12.8766], [7.6229, 13.847], [8.8887, 15.2395], [10.0701, 14.9019], [11.2516, 15.3238], [12.3486, 14.1846], [11.8845, 13.0032], [12.3908, 12.2437]]
