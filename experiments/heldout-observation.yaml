# The observation variant chosen on maps/dev (wide60ext) on maps/heldout (20 rooms x 3 paths, one
# seed). The other agents are in results/reference/heldout.
name: heldout-observation
maps: [../maps/heldout]
paths: all
agents: [wide60ext]
models: ../models
seeds: [1]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 30, seed: 7}  # 30 poses per map (with history): 600 poses
