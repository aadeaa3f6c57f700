# The normal-truth twin of wide60ext (`make memory-models`: the same memory over 100 x 100 and
# the same central 60 x 60 window, trained on the footprints themselves instead of their 0.25 m
# extension), on maps/dev with three seeds like dev-observation and dev-goal, without and with
# the plan goal tolerance chosen in dev-goal. Their wide60ext-gt19 and oracle columns are the
# comparison (docs/agents.md). The networks run in fp32 on every CPU, so the episodes compare
# with those references exactly; the imagination table is on the 600 poses with history of
# dev-observation.
name: dev-wide60
maps: [../maps/dev]
paths: all
agents:
  - wide60
  - {name: wide60-gt19, agent: wide60, episode: {astar: {goal_tolerance: 0.19}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
evaluation: {samples: 60, seed: 7}
