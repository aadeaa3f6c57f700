# The imagination's cost, chosen on the development maps only (maps/dev, 3 seeds), by the order of
# docs/planners.md, with the band chosen before (a1: rotation, one band, bounded recovery): b0
# lethal (the paper's), b1 graded, b2 graded without the truth margin taken off; the chosen agent
# (wide60ext, plan tolerance 0.19 m, eroded by 2 cells) and unet60ext; b3 wide60ext graded without
# the erosion; b4 b1 with the band weighing the graded cost (band.w_graded 0.5).
name: dev-nav2-cost
maps: [../maps/dev]
paths: all
agents:
  - {name: chosen-b0, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: lethal}}
  - {name: unet60ext-b0, agent: unet60ext, episode: {band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: lethal}}
  - {name: chosen-b1, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded}}
  - {name: unet60ext-b1, agent: unet60ext, episode: {band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded}}
  - {name: chosen-b2, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded, imagination_layer: {erode_margin: false}}}
  - {name: unet60ext-b2, agent: unet60ext, episode: {band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded, imagination_layer: {erode_margin: false}}}
  - {name: wide60ext-b3, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded}}
  - {name: chosen-b4, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true, w_graded: 0.5}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded}}
  - {name: unet60ext-b4, agent: unet60ext, episode: {band: {turn_in_place: true, w_graded: 0.5}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20, imagination_cost: graded}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32}
evaluation: {samples: 1, examples: 0}  # navigation only
