# wide60-gt19 with lower thresholds than its calibrated 0.8 (0.7 and 0.6: more imagined around
# the footprints), on maps/dev with three seeds like dev-wide60, whose wide60-gt19 column is the
# comparison (docs/agents.md). The networks run in fp32 on every CPU.
name: dev-wide60-threshold
maps: [../maps/dev]
paths: all
agents:
  - name: wide60-gt19-t70
    agent: wide60
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {threshold: 0.7}}
  - name: wide60-gt19-t60
    agent: wide60
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {threshold: 0.6}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
