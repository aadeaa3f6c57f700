# The paper's navigation experiment: the three test maps, all seven paths each, every agent.
name: paper
maps: [../maps/test/scenario6.yaml, ../maps/test/scenario7.yaml, ../maps/test/scenario8.yaml]  # relative to this file
paths: all                 # or {scenario6: [p1, p3], ...}
agents: [none, unet60, unet60ext, unet100, unet100ext, dilate, oracle]
models: ../models          # where unet* agents find NAME.pt / NAME.yaml
seeds: [1, 2, 3]           # one episode per (map, path, agent, seed): laser noise and start jitter
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # overrides of the episode options (scan rate, timeout, ...); fp32 on every CPU
evaluation: {samples: 200, seed: 7}  # the imagination table's evaluation set
