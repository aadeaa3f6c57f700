# The variant chosen on maps/dev (wide60ext) with the plan tolerance chosen there (0.19 m) and its
# imagination eroded by 2 cells, chosen among the dev-reverse agents on maps/dev
# (experiments/dev-reverse.yaml, docs/agents.md), judged once on the paper's test maps scenario6-8
# (every path, three seeds) after that choice. The networks run in fp32 on every CPU, as the
# references it is compared with did.
name: test-erode
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
paths: all
agents:
  - name: wide60ext-gt19-e2
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
