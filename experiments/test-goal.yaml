# The variant chosen on maps/dev with the plan tolerance chosen there (wide60ext with
# astar.goal_tolerance 0.19 m: experiments/dev-goal.yaml, docs/agents.md) judged on the paper's
# test maps scenario6-8 (every path, three seeds, as results/reference/test-observation has
# wide60ext without it). The imagination is wide60ext's own, evaluated there.
name: test-goal
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
paths: all
agents:
  - {name: wide60ext-gt19, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
