# The second held-out benchmark: 20 generated rooms up to 20 m with table rows up to 8 m, x 3
# paths (maps/heldout2, seed 4004), every agent. Nothing is tuned on these maps; they only judge
# (maps/README.md).
name: heldout2
maps: [../maps/heldout2]    # a folder: the maps its manifest.csv lists
paths: all
agents: [none, unet60, unet60ext, unet100, unet100ext, dilate, oracle]
models: ../models
seeds: [1]
episode: {}
evaluation: {samples: 30, seed: 7}  # 30 poses per map: 600 poses
