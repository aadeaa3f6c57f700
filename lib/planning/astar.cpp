#include "planning/astar.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "core/options.h"

namespace imaginav::planning {

void AStarOptions::Declare(OptionTable& t) {
  t.Number("cost_weight", cost_weight, "", Range::Closed(0.0, 100.0), "A* cost weight w")
      .Bool("heuristic", heuristic, "A* octile heuristic (false: Dijkstra)")
      .Bool("smooth", smooth, "shortcut the global path where the straight line is as cheap")
      .Number("goal_tolerance", goal_tolerance, "m", Range::Closed(0.0, 1.0),
              "a blocked goal: plan to the nearest unblocked cell within this distance of it "
              "(move_base's default_tolerance); 0: the goal's cell only");
}

void AStarOptions::Validate() const { ValidateDeclared(*this, "a* options"); }

const char* StatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kOutOfMap:
      return "out_of_map";
    case PlanStatus::kNoPath:
      return "no_path";
  }
  return "no_path";
}

namespace {

bool Blocked(unsigned char c) { return c >= 253 && c != 255; }
double Multiplier(unsigned char c, double w) { return 1.0 + w * (c == 255 ? 0 : c) / 252.0; }

constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// The unblocked cell whose centre is nearest to `goal` within `tolerance`, the first of equals in
// row-major order; (-1, -1) when there is none.
Eigen::Vector2i NearestUnblocked(const Grid8& costmap, const Point2& goal, double tolerance) {
  const Eigen::Vector2i g = costmap.WorldToCell(goal);
  const int r = static_cast<int>(std::ceil(tolerance / costmap.resolution()));
  Eigen::Vector2i best(-1, -1);
  double best_d = HUGE_VAL;
  for (int y = g.y() - r; y <= g.y() + r; ++y)
    for (int x = g.x() - r; x <= g.x() + r; ++x) {
      if (!costmap.InBounds(x, y) || Blocked(costmap.at(x, y))) continue;
      const double d = (costmap.CellCenter(x, y) - goal).norm();
      if (d <= tolerance && d < best_d) {
        best_d = d;
        best = {x, y};
      }
    }
  return best;
}

}  // namespace

double PathCost(const Grid8& costmap, const std::vector<Eigen::Vector2i>& cells, double w) {
  double cost = 0.0;
  for (size_t i = 1; i < cells.size(); ++i) {
    const Eigen::Vector2i d = cells[i] - cells[i - 1];
    const double len = (d.x() && d.y() ? M_SQRT2 : 1.0) * costmap.resolution();
    cost += len * Multiplier(costmap.at(cells[i].x(), cells[i].y()), w);
  }
  return cost;
}

Plan PlanPath(const Grid8& costmap, const Point2& start, const Point2& goal,
              const AStarOptions& o) {
  o.Validate();
  Plan plan;
  const Eigen::Vector2i s = costmap.WorldToCell(start);
  Eigen::Vector2i g = costmap.WorldToCell(goal);
  if (!costmap.InBounds(s.x(), s.y()) || !costmap.InBounds(g.x(), g.y())) {
    plan.status = PlanStatus::kOutOfMap;
    return plan;
  }
  if (Blocked(costmap.at(s.x(), s.y()))) {
    plan.status = PlanStatus::kStartBlocked;
    return plan;
  }
  if (Blocked(costmap.at(g.x(), g.y()))) {
    g = o.goal_tolerance > 0 ? NearestUnblocked(costmap, goal, o.goal_tolerance)
                             : Eigen::Vector2i(-1, -1);
    if (g.x() < 0) {
      plan.status = PlanStatus::kGoalBlocked;
      return plan;
    }
  }
  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.resolution();
  auto heur = [&](int x, int y) {
    if (!o.heuristic) return 0.0;
    const double dx = std::abs(x - g.x()), dy = std::abs(y - g.y());
    return res * (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
  };
  std::vector<double> dist(static_cast<size_t>(w) * h, HUGE_VAL);
  std::vector<int> parent(static_cast<size_t>(w) * h, -1);
  std::vector<char> closed(static_cast<size_t>(w) * h, 0);
  using Item = std::pair<double, int>;  // (f, index)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int si = s.y() * w + s.x(), gi = g.y() * w + g.x();
  dist[si] = 0.0;
  open.push({heur(s.x(), s.y()), si});
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    ++plan.expanded;
    if (cur == gi) break;
    const int cx = cur % w, cy = cur / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int ni = ny * w + nx;
      const unsigned char c = costmap.data()[ni];
      if (closed[ni] || Blocked(c)) continue;
      const double step = (k < 4 ? res : res * M_SQRT2) * Multiplier(c, o.cost_weight);
      const double nd = dist[cur] + step;
      if (nd < dist[ni]) {
        dist[ni] = nd;
        parent[ni] = cur;
        open.push({nd + heur(nx, ny), ni});
      }
    }
  }
  if (!closed[gi]) {
    plan.status = PlanStatus::kNoPath;
    return plan;
  }
  for (int c = gi; c >= 0; c = parent[c]) plan.cells.emplace_back(c % w, c / w);
  std::reverse(plan.cells.begin(), plan.cells.end());
  plan.cost = dist[gi];
  plan.status = PlanStatus::kOk;
  for (const auto& c : plan.cells) plan.path.push_back(costmap.CellCenter(c.x(), c.y()));
  if (o.smooth && plan.path.size() > 2) {
    // Keep a waypoint only where the straight line to the next kept one would cross a blocked
    // or costlier cell (sampled at half a cell).
    std::vector<Point2> out = {plan.path.front()};
    size_t anchor = 0;
    auto clear = [&](const Point2& a, const Point2& b) {
      const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * res))) + 1;
      for (int i = 0; i <= n; ++i) {
        const Eigen::Vector2i c = costmap.WorldToCell(a + (b - a) * (double(i) / n));
        if (!costmap.InBounds(c.x(), c.y())) return false;
        const unsigned char v = costmap.at(c.x(), c.y());
        if (Blocked(v) || (v != 255 && v > 0)) return false;
      }
      return true;
    };
    for (size_t i = 2; i < plan.path.size(); ++i)
      if (!clear(plan.path[anchor], plan.path[i])) {
        out.push_back(plan.path[i - 1]);
        anchor = i - 1;
      }
    out.push_back(plan.path.back());
    plan.path = out;
  }
  return plan;
}

}  // namespace imaginav::planning
