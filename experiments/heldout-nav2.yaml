# maps/heldout (1 seed), oracle and the chosen agent, with the navigation defaults chosen on maps/dev
# (docs/planners.md: the band that turns on the spot, bounded recovery, and the imagination
# lethal as the cost stage chose), and Dijkstra + DWA beside for oracle and the chosen agent. The same agents
# with the settings before are results/reference/heldout. Nothing is tuned on these maps.
name: heldout-nav2
maps: [../maps/heldout]
paths: all
agents:
  - name: wide60ext-gt19-e2
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
  - oracle
  - {name: oracle-dwa, agent: oracle, episode: {global_planner: dijkstra, local_planner: dwa}}
  - {name: wide60ext-gt19-e2-dwa, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, global_planner: dijkstra, local_planner: dwa}}
models: ../models
seeds: [1]
episode: {precision: fp32}
evaluation: {samples: 1, examples: 0}  # navigation only
