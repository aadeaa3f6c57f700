#include "mapping/layered_costmap.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/options.h"

namespace imaginav::mapping {

namespace {

// Occupied cells of `src` copied into `dst` where the geometries share the lattice. The source
// column of a cell depends on its column only, its source row on its row only.
void OrInto(Grid8& dst, const Grid8& src) {
  std::vector<int> column(static_cast<size_t>(dst.width()));
  for (int ix = 0; ix < dst.width(); ++ix) {
    const int c = src.WorldToCell(dst.CellCenter(ix, 0)).x();
    column[static_cast<size_t>(ix)] = c >= 0 && c < src.width() ? c : -1;
  }
  for (int iy = 0; iy < dst.height(); ++iy) {
    const int r = src.WorldToCell(dst.CellCenter(0, iy)).y();
    if (r < 0 || r >= src.height()) continue;
    const unsigned char* in = src.data().data() + static_cast<size_t>(r) * src.width();
    unsigned char* out = dst.data().data() + static_cast<size_t>(iy) * dst.width();
    for (int ix = 0; ix < dst.width(); ++ix) {
      const int c = column[static_cast<size_t>(ix)];
      if (c >= 0 && in[c]) out[ix] = 1;
    }
  }
}

}  // namespace

void GridLayer::Mark(Grid8& grid) const { OrInto(grid, cells_); }

void FusedLayer::Mark(Grid8& grid) const {
  fused_->Mark(grid, slice_ == Slice::kLaser, slice_ == Slice::kImagination);
}

void ImaginationCostOptions::Declare(OptionTable& t) {
  t.Number("lethal_probability", lethal_probability, "", Range::Open(0.5, 1.0),
           "graded imagination: lethal at or above this imagined occupancy probability; above "
           "fused.occupancy_threshold")
      .Number("cost_max", cost_max, "", Range::Closed(1.0, 252.0),
              "graded imagination: the highest graded cost (ROS cost values)")
      .Number("inflation_radius", inflation_radius, "m", Range::Closed(0.0, 2.0),
              "graded imagination: inflation radius of the graded cost")
      .Number("cost_scaling", cost_scaling, "1/m", Range::Closed(1e-3, 1000.0),
              "graded imagination: inflation decay of the graded cost")
      .Bool("erode_margin", erode_margin,
            "graded imagination: take the model's truth margin (0.25 m for the extended truth) "
            "off the lethal cells");
}

void ImaginationCostOptions::Validate() const { ValidateDeclared(*this, "imagination layer"); }

namespace {
double LogitOf(double p) { return std::log(p / (1.0 - p)); }
constexpr int kGradedLevels = 4;
}  // namespace

ImaginationCostLayer::ImaginationCostLayer(std::string name, const FusedMap& fused,
                                           ImaginationCostOptions options, double margin)
    : name_(std::move(name)), fused_(&fused), o_(options), margin_(margin) {
  o_.Validate();
  IMAGINAV_CHECK(o_.lethal_probability > fused.options().occupancy_threshold,
                 "the imagination's lethal probability is above the occupancy threshold");
}

double ImaginationCostLayer::GradedCost(double l) const {
  const double thr = LogitOf(fused_->options().occupancy_threshold);
  const double top = LogitOf(o_.lethal_probability);
  if (l <= thr) return 0.0;
  return o_.cost_max * std::min(1.0, (l - thr) / (top - thr));
}

void ImaginationCostLayer::Compute(const Grid8& geometry, Grid8* lethal, GridF* graded) const {
  GridF l(geometry.width(), geometry.height(), geometry.resolution(), geometry.origin(), 0.f);
  fused_->LogOddsGrid(l, FusedMap::Slice::kImagination);
  const double thr = LogitOf(fused_->options().occupancy_threshold);
  const double top = LogitOf(o_.lethal_probability);
  // The distance of each imagined cell to the cells the imagination leaves free.
  GridF to_free;
  const double margin = o_.erode_margin ? margin_ : 0.0;
  if (margin > 0.0) {
    Grid8 free(geometry.width(), geometry.height(), geometry.resolution(), geometry.origin(), 0);
    for (size_t i = 0; i < l.size(); ++i) free.data()[i] = l.data()[i] <= thr ? 1 : 0;
    to_free = DistanceField(free);
  }
  if (lethal)
    *lethal =
        Grid8(geometry.width(), geometry.height(), geometry.resolution(), geometry.origin(), 0);
  if (graded)
    *graded =
        GridF(geometry.width(), geometry.height(), geometry.resolution(), geometry.origin(), 0.f);
  for (size_t i = 0; i < l.size(); ++i) {
    const double v = l.data()[i];
    if (v <= thr) continue;
    const bool core = v >= top - 1e-9 && (margin <= 0.0 || to_free.data()[i] > margin + 1e-6);
    if (core) {
      if (lethal) lethal->data()[i] = 1;
    } else if (graded) {
      graded->data()[i] = static_cast<float>(GradedCost(v));
    }
  }
}

void ImaginationCostLayer::Mark(Grid8& grid) const {
  Grid8 lethal;
  Compute(grid, &lethal, nullptr);
  for (size_t i = 0; i < grid.size(); ++i)
    if (lethal.data()[i]) grid.data()[i] = 1;
}

void ImaginationCostLayer::MarkAll(Grid8& grid) const {
  Grid8 lethal;
  GridF graded;
  Compute(grid, &lethal, &graded);
  for (size_t i = 0; i < grid.size(); ++i)
    if (lethal.data()[i] || graded.data()[i] > 0.f) grid.data()[i] = 1;
}

void ImaginationCostLayer::Raise(Grid8& costs) const {
  GridF graded;
  Compute(costs, nullptr, &graded);
  // Four levels: each level's cells (graded at least that level's cost) give one distance
  // transform, and a cell costs the most of level * exp(-k d) within the inflation radius.
  for (int level = 1; level <= kGradedLevels; ++level) {
    const double c = o_.cost_max * level / kGradedLevels;
    Grid8 at(costs.width(), costs.height(), costs.resolution(), costs.origin(), 0);
    bool any = false;
    for (size_t i = 0; i < graded.size(); ++i)
      if (graded.data()[i] >= c - 1e-6) at.data()[i] = 1, any = true;
    if (!any) break;
    const GridF d = DistanceField(at);
    for (size_t i = 0; i < costs.size(); ++i) {
      const double di = d.data()[i];
      if (di > o_.inflation_radius) continue;
      const double here = di <= 0.0 ? c : c * std::exp(-o_.cost_scaling * di);
      const unsigned char v = static_cast<unsigned char>(std::min(std::lround(here), 252L));
      if (costs.data()[i] < v && costs.data()[i] < kInscribedCost) costs.data()[i] = v;
    }
  }
  // The graded cells themselves at their own cost (between the levels).
  for (size_t i = 0; i < graded.size(); ++i) {
    const unsigned char v =
        static_cast<unsigned char>(std::min(std::lround(graded.data()[i]), 252L));
    if (costs.data()[i] < v && costs.data()[i] < kInscribedCost) costs.data()[i] = v;
  }
}

void KeepOutLayer::Mark(Grid8& grid) const {
  for (const Disk& d : disks_) {
    const int r = static_cast<int>(std::ceil(d.radius / grid.resolution()));
    const Eigen::Vector2i c = grid.WorldToCell(d.center);
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (grid.InBounds(c.x() + dx, c.y() + dy) &&
            (grid.CellCenter(c.x() + dx, c.y() + dy) - d.center).norm() <= d.radius)
          grid.at(c.x() + dx, c.y() + dy) = 1;
  }
}

LayeredCostmap::LayeredCostmap(const Grid8& lattice, CostmapOptions global)
    : lattice_(lattice.width(), lattice.height(), lattice.resolution(), lattice.origin(), 0),
      global_(global) {
  global_.Validate();
}

void LayeredCostmap::AddLayer(std::unique_ptr<CostmapLayer> layer, LayerMode mode) {
  IMAGINAV_CHECK(layer != nullptr, "a costmap layer is given");
  for (const auto& l : layers_)
    IMAGINAV_CHECK(l->name() != layer->name(), "costmap layer names are unique");
  layers_.push_back(std::move(layer));
  modes_.push_back(mode);
}

size_t LayeredCostmap::Index(const std::string& name) const {
  for (size_t i = 0; i < layers_.size(); ++i)
    if (layers_[i]->name() == name) return i;
  IMAGINAV_CHECK(false, "the costmap has a layer '" + name + "'");
  return 0;
}

void LayeredCostmap::SetMode(const std::string& layer, LayerMode mode) {
  modes_[Index(layer)] = mode;
}

LayerMode LayeredCostmap::mode(const std::string& layer) const { return modes_[Index(layer)]; }

const CostmapLayer& LayeredCostmap::layer(const std::string& name) const {
  return *layers_[Index(name)];
}

Grid8 LayeredCostmap::Obstacles() const {
  Grid8 g = lattice_;
  for (size_t i = 0; i < layers_.size(); ++i)
    if (modes_[i] == LayerMode::kLethal) layers_[i]->Mark(g);
  return g;
}

Grid8 LayeredCostmap::Cells(const std::string& layer) const {
  Grid8 g = lattice_;
  layers_[Index(layer)]->MarkAll(g);
  return g;
}

Grid8 LayeredCostmap::Global() const {
  Grid8 costs = Inflate(Obstacles(), global_);
  for (size_t i = 0; i < layers_.size(); ++i)
    if (modes_[i] != LayerMode::kOff) layers_[i]->Raise(costs);
  for (size_t i = 0; i < layers_.size(); ++i) {
    if (modes_[i] != LayerMode::kSoft) continue;
    Grid8 soft = lattice_;
    layers_[i]->Mark(soft);
    for (size_t k = 0; k < costs.size(); ++k)
      if (soft.data()[k] && costs.data()[k] < kMaxNonLethalCost)
        costs.data()[k] = kMaxNonLethalCost;
  }
  return costs;
}

GridF LayeredCostmap::LocalDistance(const Point2& center, double size_m) const {
  Grid8 local = WindowAround(center, size_m, lattice_.resolution());
  for (size_t i = 0; i < layers_.size(); ++i)
    if (modes_[i] == LayerMode::kLethal && layers_[i]->local()) layers_[i]->Mark(local);
  return DistanceField(local);
}

GridF LayeredCostmap::LocalGraded(const Point2& center, double size_m, bool* any) const {
  Grid8 local = WindowAround(center, size_m, lattice_.resolution());
  for (size_t i = 0; i < layers_.size(); ++i)
    if (modes_[i] != LayerMode::kOff && layers_[i]->local()) layers_[i]->Raise(local);
  GridF out(local.width(), local.height(), local.resolution(), local.origin(), 0.f);
  bool raised = false;
  for (size_t i = 0; i < local.size(); ++i) {
    out.data()[i] = static_cast<float>(local.data()[i]) / 252.f;
    raised = raised || local.data()[i] > 0;
  }
  if (any) *any = raised;
  return out;
}

}  // namespace imaginav::mapping
