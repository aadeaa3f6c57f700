# The second held-out benchmark: 20 generated rooms up to 20 m with table rows up to 8 m, x 3
# paths (maps/heldout2, seed 4004). Nothing is tuned on these maps; they only judge
# (maps/README.md). The agents: the laser alone, the paper's two 60 x 60 models, the observation
# variant chosen on maps/dev (wide60ext: the semantic memory at 100 x 100, imagining the central
# 60 x 60; docs/agents.md), dilate and the oracle.
name: heldout2
maps: [../maps/heldout2]    # a folder: the maps its manifest.csv lists
paths: all
agents: [none, unet60, unet60ext, wide60ext, dilate, oracle]
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 30, seed: 7}  # 30 poses per map (with history): 600 poses
