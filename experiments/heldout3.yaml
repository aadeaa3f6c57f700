# The third held-out benchmark: 20 generated rooms up to 20 m with table rows up to 8 m, x 3
# paths (maps/heldout3, seed 5005, the recipe of maps/heldout2). It was committed before any
# agent ran on it. Nothing is tuned on these maps and no seed is chosen by them; they judge the
# navigation settings chosen on maps/dev, once (maps/README.md). The agents: the laser alone,
# the paper's four models, the chosen agent (wide60ext with the plan tolerance and its
# imagination eroded by 2 cells, docs/agents.md), dilate and the oracle, each with the navigation
# defaults chosen on maps/dev (docs/planners.md) and as `NAME-before` with the settings before
# (`imagination_cost: lethal`, the band before, recovery unbounded); oracle and the chosen agent
# also with Dijkstra + DWA.
name: heldout3
maps: [../maps/heldout3]    # a folder: the maps its manifest.csv lists
paths: all
agents:
  - none
  - unet60
  - unet60ext
  - unet100
  - unet100ext
  - name: wide60ext-gt19-e2
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
  - dilate
  - oracle
  - {name: none-before, agent: none, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: unet60-before, agent: unet60, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: unet60ext-before, agent: unet60ext, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: unet100-before, agent: unet100, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: unet100ext-before, agent: unet100ext, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: wide60ext-gt19-e2-before, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: dilate-before, agent: dilate, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: oracle-before, agent: oracle, episode: {imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}}
  - {name: oracle-dwa, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: wide60ext-gt19-e2-dwa, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, global_planner: dijkstra, local_planner: dwa}}
models: ../models
seeds: [1]
episode: {precision: fp32}  # fp32 on every CPU, as the other held-out references
evaluation: {samples: 30, seed: 7}  # 30 poses per map (with history): 600 poses
