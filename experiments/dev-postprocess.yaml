# Whether the variant chosen on maps/dev (wide60ext) drives better with less imagined occupancy:
# its calibrated threshold (0.7) raised to 0.8 and 0.9, and its occupancy eroded by 2, 3 and 5
# cells (the extended truth it learnt is the footprints dilated by 5 cells, and the costmap
# inflates what it imagines again). Three seeds like dev-observation, whose wide60ext and oracle
# columns are the comparison (docs/agents.md).
name: dev-postprocess
maps: [../maps/dev]
paths: all
agents:
  - {name: wide60ext-t80, agent: wide60ext, episode: {imaginer: {threshold: 0.8}}}
  - {name: wide60ext-t90, agent: wide60ext, episode: {imaginer: {threshold: 0.9}}}
  - {name: wide60ext-erode2, agent: wide60ext, episode: {imaginer: {erode: 2}}}
  - {name: wide60ext-erode3, agent: wide60ext, episode: {imaginer: {erode: 3}}}
  - {name: wide60ext-erode5, agent: wide60ext, episode: {imaginer: {erode: 5}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 60, seed: 7}  # 60 poses per map with history: 600 poses, as dev-observation
