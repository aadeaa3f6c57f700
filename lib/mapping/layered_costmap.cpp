#include "mapping/layered_costmap.h"

#include <cmath>
#include <vector>

#include "core/error.h"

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
  layers_[Index(layer)]->Mark(g);
  return g;
}

Grid8 LayeredCostmap::Global() const {
  Grid8 costs = Inflate(Obstacles(), global_);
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

}  // namespace imaginav::mapping
