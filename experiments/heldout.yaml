# The held-out benchmark: 20 generated rooms x 3 paths (maps/heldout, seed 3003), every agent.
# Never tune anything on these maps; they only judge (maps/README.md).
name: heldout
maps: [../maps/heldout]    # a folder: the maps its manifest.csv lists
paths: all
agents: [none, unet60, unet60ext, unet100, unet100ext, dilate, oracle]
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 30, seed: 7}  # 30 poses per map: 600 poses
