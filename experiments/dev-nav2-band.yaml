# The band's rotation, homotopy candidates and bounded recovery, chosen on the development maps
# only (maps/dev, 3 seeds), by the order of docs/planners.md ("Navigation v2"): a0 the band
# before (no rotation, one band, spin recoveries unbounded), a1 rotation in the band with bounded
# recovery, a2 a1 with two homotopy candidates; oracle and the chosen agent (wide60ext with the
# plan tolerance and its imagination eroded by 2 cells), and oracle with Dijkstra + DWA beside.
name: dev-nav2-band
maps: [../maps/dev]
paths: all
agents:
  - {name: oracle-a0, agent: oracle, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: chosen-a0, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: oracle-a1, agent: oracle, episode: {band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20}}
  - {name: chosen-a1, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20}}
  - {name: oracle-a2, agent: oracle, episode: {band: {turn_in_place: true, candidates: 2}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20}}
  - {name: chosen-a2, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, band: {turn_in_place: true, candidates: 2}, recovery_behaviours: spin_backup_wait, max_recoveries: 8, max_episode_recoveries: 20}}
  - {name: oracle-dwa, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa, band: {turn_in_place: false}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32}
evaluation: {samples: 1, examples: 0}  # navigation only
