# A quick check of the whole pipeline: one map, two paths on which `none` drives under tables.
name: quick
maps: [../maps/test/scenario8.yaml]
paths: {scenario8: [p2, p6]}
agents: [none, unet60ext]
models: ../models
seeds: [1]
episode: {precision: fp32}  # fp32 on every CPU, as the committed reference (a test) ran
evaluation: {samples: 40, seed: 7, examples: 1}
