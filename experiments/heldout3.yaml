# The third held-out benchmark: 20 generated rooms up to 20 m with table rows up to 8 m, x 3
# paths (maps/heldout3, seed 5005, the recipe of maps/heldout2). It was committed before any
# agent ran on it. Nothing is tuned on these maps and no seed is chosen by them; they judge the
# navigation settings chosen on maps/dev, once (maps/README.md). The agents: the laser alone,
# the paper's four models, the chosen agent (wide60ext with the plan tolerance and its
# imagination eroded by 2 cells, docs/agents.md), dilate and the oracle.
name: heldout3
maps: [../maps/heldout3]    # a folder: the maps its manifest.csv lists
paths: all
agents:
  - none
  - unet60
  - unet60ext
  - unet100
  - unet100ext
  - name: wide60ext-gt19-e2
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
  - dilate
  - oracle
models: ../models
seeds: [1]
episode: {precision: fp32}  # fp32 on every CPU, as the other held-out references
evaluation: {samples: 30, seed: 7}  # 30 poses per map (with history): 600 poses
