# The development benchmark: 10 generated rooms x 3 paths (maps/dev, seed 2002), every agent.
# The only maps on which navigation and post-processing settings may be tuned (maps/README.md).
name: dev
maps: [../maps/dev]
paths: all
agents: [none, unet60, unet60ext, unet100, unet100ext, dilate, oracle]
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 60, seed: 7}  # 60 poses per map: 600 poses
