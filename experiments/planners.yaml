# The planners the original system ran: move_base's Dijkstra (NavFn) with DWA, on the test maps,
# for none, unet60ext and oracle. Judging only: DWA's settings were chosen on maps/dev
# (experiments/planners-dev.yaml). The A* + elastic band columns of the same agents, maps, paths
# and seeds are results/reference/paper's (the default planners behave as they did there).
# `make run EXP=planners` runs it into results/planners.
name: planners
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
paths: all
agents:
  - {name: none-dwa, agent: none, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: unet60ext-dwa, agent: unet60ext, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: oracle-dwa, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 1, examples: 0}  # the imagination table is paper's
