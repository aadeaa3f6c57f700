# The observation variant chosen on maps/dev (wide60ext) judged on the paper's test maps
# scenario6-8 (every path, three seeds, as results/reference/paper has the other agents).
name: test-observation
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
paths: all
agents: [wide60ext]
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 200, seed: 7}  # 200 poses per map (with history): 600 poses
