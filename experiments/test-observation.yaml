# The observation variant chosen on maps/dev (wide60ext) judged on the paper's test maps
# scenario6-8 (every path, one seed), beside the laser alone, the paper's unet60ext and the oracle.
name: test-observation
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]
paths: all
agents: [none, unet60ext, wide60ext, oracle]
models: ../models
seeds: [1]
episode: {}
evaluation: {samples: 200, seed: 7}  # 200 poses per map (with history): 600 poses
