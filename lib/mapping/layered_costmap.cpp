#include "mapping/layered_costmap.h"

#include <cmath>
#include <vector>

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

LayeredCostmap::LayeredCostmap(Grid8 walls, const FusedMap& fused, CostmapOptions global)
    : walls_(std::move(walls)), fused_(&fused), global_(global), keep_out_(walls_) {
  global_.Validate();
  keep_out_.Fill(0);
}

void LayeredCostmap::AddKeepOut(const Point2& center, double radius) {
  const int r = static_cast<int>(std::ceil(radius / keep_out_.resolution()));
  const Eigen::Vector2i c = keep_out_.WorldToCell(center);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (keep_out_.InBounds(c.x() + dx, c.y() + dy) &&
          (keep_out_.CellCenter(c.x() + dx, c.y() + dy) - center).norm() <= radius)
        keep_out_.at(c.x() + dx, c.y() + dy) = 1;
}

void LayeredCostmap::ClearKeepOuts() { keep_out_.Fill(0); }

Grid8 LayeredCostmap::Obstacles(bool imagination) const {
  Grid8 g = walls_;
  fused_->Rasterize(g, true, imagination);
  for (size_t i = 0; i < g.size(); ++i) g.data()[i] |= walls_.data()[i];
  return g;
}

Grid8 LayeredCostmap::ImaginationSlice() const {
  Grid8 g = walls_;
  fused_->Rasterize(g, false, true);
  return g;
}

Grid8 LayeredCostmap::Global(Imagination imagination, bool keep_out) const {
  if (imagination == Imagination::kSoft) {
    Grid8 soft = Inflate(Obstacles(false), global_);
    const Grid8 imagined = ImaginationSlice();
    for (size_t i = 0; i < soft.size(); ++i)
      if (imagined.data()[i] && soft.data()[i] < kMaxNonLethalCost)
        soft.data()[i] = kMaxNonLethalCost;
    return soft;
  }
  Grid8 blocked = Obstacles(imagination == Imagination::kLethal);
  if (keep_out)
    for (size_t i = 0; i < blocked.size(); ++i) blocked.data()[i] |= keep_out_.data()[i];
  return Inflate(blocked, global_);
}

GridF LayeredCostmap::LocalDistance(const Point2& center, double size_m, bool imagination) const {
  Grid8 local = WindowAround(center, size_m, walls_.resolution());
  fused_->Rasterize(local, true, imagination);
  OrInto(local, walls_);
  return DistanceField(local);
}

}  // namespace imaginav::mapping
