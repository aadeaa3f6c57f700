# How the memory holds up when odometry drifts: the observation variant chosen on maps/dev
# (wide60ext) with its poses drifting by 1 % and 3 % of the distance driven (metres and radians per
# metre; docs/agents.md), three seeds like it. Drift 0 is the dev-observation run.
name: dev-drift
maps: [../maps/dev]
paths: all
agents:
  - {name: wide60ext-drift1, agent: wide60ext, episode: {observation: {pose_noise: 0.01}}}
  - {name: wide60ext-drift3, agent: wide60ext, episode: {observation: {pose_noise: 0.03}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
evaluation: {samples: 1, examples: 0}  # the imagination table is dev-observation's
