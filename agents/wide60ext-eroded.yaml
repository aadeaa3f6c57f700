# The recommended agent: the wide60ext model (a 100 x 100 imagination window trained on the
# extended truth) with its imagination eroded by 2 cells and a global plan that may end within
# 0.19 m of the goal. Chosen on maps/dev; judged on the test maps and the held-out sets
# (docs/agents.md). Experiment files call it `wide60ext-gt19-e2`.
agent: wide60ext
description: wide60ext, its imagination eroded by 2 cells, the plan ending within 0.19 m of the goal
episode: {astar: {goal_tolerance: 0.19}, imaginer: {erode: 2}}
