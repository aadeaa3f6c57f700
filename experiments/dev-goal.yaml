# Whether the variant chosen on maps/dev (wide60ext) needs fewer fallback plans when the global
# planner may end a plan near a goal that the imagination blocks: most of its fallback plans on
# maps/dev are for a goal inside the imagined footprint (the extended truth it learnt is the
# footprints dilated by 5 cells, and a goal may lie a few centimetres from a table). The plan
# then ends at the nearest unblocked cell within astar.goal_tolerance of the goal (below the
# goal_tolerance of 0.2 m within which the goal counts as reached). Three seeds like
# dev-observation, whose wide60ext and oracle columns are the comparison (docs/agents.md).
name: dev-goal
maps: [../maps/dev]
paths: all
agents:
  - {name: wide60ext-gt10, agent: wide60ext, episode: {astar: {goal_tolerance: 0.1}}}
  - {name: wide60ext-gt15, agent: wide60ext, episode: {astar: {goal_tolerance: 0.15}}}
  - {name: wide60ext-gt19, agent: wide60ext, episode: {astar: {goal_tolerance: 0.19}}}
  # The same for a paper model of the extended truth, to see whether it carries over.
  - {name: unet60ext-gt19, agent: unet60ext, episode: {astar: {goal_tolerance: 0.19}}}
models: ../models
seeds: [1, 2, 3]
episode: {precision: fp32, imagination_cost: lethal, band: {turn_in_place: false, candidates: 1}, recovery_behaviours: spin, max_recoveries: 0, max_episode_recoveries: 0}  # fp32 on every CPU, as its committed reference ran
