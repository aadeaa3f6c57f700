# The quick experiment with the robot's top speed lowered to 0.18 m/s: the example of
# `imaginav-compare A B --report DIR` (docs/outputs.md).
name: quick-slower
maps: [../maps/test/scenario8.yaml]
paths: {scenario8: [p2, p6]}
agents: [none, unet60ext]
models: ../models
seeds: [1]
episode: {precision: fp32, robot: {v_max: 0.18}, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
evaluation: {samples: 40, seed: 7, examples: 1}
