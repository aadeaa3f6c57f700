# wide60 with the plan goal tolerance (wide60-gt19), the variant chosen on maps/dev
# (experiments/dev-wide60.yaml, docs/agents.md), judged once on
# maps/heldout2 with one seed after that choice.
# The networks run in fp32 on every CPU, as the references it is compared with did.
name: heldout2-wide60
maps: [../maps/heldout2]
paths: all
agents:
  - {name: wide60-gt19, agent: wide60, episode: {astar: {goal_tolerance: 0.19}}}
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
evaluation: {samples: 30, seed: 7}  # 30 poses per map (with history): 600 poses
