# The planners the original system ran (move_base's Dijkstra and DWA) against this project's A*
# and elastic band, on the development maps, for none, unet60ext and oracle (DWA's obstacle
# weight was chosen on maps/dev by experiments/planners-dev-tuning.yaml).
# The band columns are dev-observation's (the same maps, paths and seeds).
name: planners-dev
maps: [../maps/dev]
paths: all
agents:
  - {name: none-dwa, agent: none, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: unet60ext-dwa, agent: unet60ext, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: oracle-dwa, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 1, examples: 0}  # the imagination table is dev-observation's
