# wide60ext with the plan tolerance chosen on maps/dev (astar.goal_tolerance 0.19 m:
# experiments/dev-goal.yaml) on maps/heldout (20 rooms x 3 paths, one seed), beside
# results/reference/heldout-observation (wide60ext without it) and results/reference/heldout.
name: heldout-goal
maps: [../maps/heldout]
paths: all
agents:
  - {name: wide60ext-gt19, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}}}
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
