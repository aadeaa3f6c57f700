# Whether the variant chosen on maps/dev (wide60ext, with the plan goal tolerance of dev-goal)
# loses fewer goals and drives shorter paths when the robot may drive backwards
# (robot.allow_reverse: the elastic band may then plan reversing motion, and a robot wedged
# between chair legs and a table can back out instead of turning in place until it gives up),
# alone and with the imagination eroded by 2 and 5 cells (less imagined around the furniture,
# which on maps/dev shortened paths but lost goals in such wedges). `oracle` with reversing
# shows what the planner alone gains. Three seeds like dev-observation and dev-goal, whose
# wide60ext-gt19 and oracle columns are the comparison (docs/agents.md). The networks run in
# fp32 on every CPU, so the episodes compare with those references exactly.
name: dev-reverse
maps: [../maps/dev]
paths: all
agents:
  - name: wide60ext-gt19-rev
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, robot: {allow_reverse: true}}
  - name: wide60ext-gt19-e2
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
  - name: wide60ext-gt19-e2-rev
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}, robot: {allow_reverse: true}}
  - name: wide60ext-gt19-e5-rev
    agent: wide60ext
    episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 5}, robot: {allow_reverse: true}}
  - {name: oracle-rev, agent: oracle, episode: {robot: {allow_reverse: true}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}
