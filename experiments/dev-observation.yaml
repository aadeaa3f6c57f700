# What the network sees, measured on the development maps (maps/dev: 10 rooms x 3 paths): the
# paper's four models against the four observation variants (docs/agents.md), dilate, oracle and
# none, over three seeds. The variant that goes on to be judged is chosen on these results alone.
name: dev-observation
maps: [../maps/dev]
paths: all
agents: [none, unet60, unet60ext, unet100, unet100ext, mem60ext, wide60ext, mem100ext, scan100ext,
         dilate, oracle]
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 60, seed: 7}  # 60 poses per map with history: 600 poses
