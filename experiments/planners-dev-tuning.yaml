# DWA's obstacle weight (dwa.occdist_scale), chosen on the development maps only: oracle with
# Dijkstra + DWA at base_local_planner's default 0.01, the TurtleBot3 Burger's 0.02, and 0.05 and
# 0.1 (docs/planners.md); the column occN has occdist_scale N / 100.
name: planners-dev-tuning
maps: [../maps/dev]
paths: all
agents:
  - {name: oracle-dwa-occ1, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa, dwa: {occdist_scale: 0.01}}}
  - {name: oracle-dwa-occ2, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa, dwa: {occdist_scale: 0.02}}}
  - {name: oracle-dwa-occ5, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa, dwa: {occdist_scale: 0.05}}}
  - {name: oracle-dwa-occ10, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa, dwa: {occdist_scale: 0.1}}}
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 1, examples: 0}  # no imagination table: oracle only
