#include "mapping/fused_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

#include "core/options.h"

namespace imaginav::mapping {

void FusedMapOptions::Validate() const {
  const std::string o = "fused map options";
  RequireRange(o, "resolution", resolution, 1e-3, 1.0);
  RequireRange(o, "laser_height", laser_height, 0.0, 10.0);
  RequireRange(o, "laser_hit", laser_hit, 0.5 + 1e-9, 1.0 - 1e-9);
  RequireRange(o, "laser_miss", laser_miss, 1e-9, 0.5 - 1e-9);
  RequireRange(o, "laser_clamp_min", laser_clamp_min, 1e-9, 0.5 - 1e-9);
  RequireRange(o, "laser_clamp_max", laser_clamp_max, 0.5 + 1e-9, 1.0 - 1e-9);
  RequirePositive(o, "max_range", max_range);
  RequireRange(o, "imagination_hit", imagination_hit, 0.5 + 1e-9, 1.0 - 1e-9);
  RequireRange(o, "imagination_miss", imagination_miss, 1e-9, 0.5 - 1e-9);
  RequireRange(o, "imagination_clamp_min", imagination_clamp_min, 1e-9, 0.5 - 1e-9);
  RequireRange(o, "imagination_clamp_max", imagination_clamp_max, 0.5 + 1e-9, 1.0 - 1e-9);
  RequireRange(o, "imagination_mask_min", imagination_mask_min, 0.0, 1.0 - 1e-9);
  RequireRange(o, "occupancy_threshold", occupancy_threshold, 1e-9, 1.0 - 1e-9);
}

namespace {
double Logit(double p) { return std::log(p / (1.0 - p)); }
}  // namespace

struct FusedMap::Impl {
  explicit Impl(const FusedMapOptions& o) : tree(o.resolution) {
    tree.setProbHit(o.laser_hit);
    tree.setProbMiss(o.laser_miss);
    tree.setClampingThresMin(o.laser_clamp_min);
    tree.setClampingThresMax(o.laser_clamp_max);
    tree.setOccupancyThres(o.occupancy_threshold);
    const double layer = std::floor(o.laser_height / o.resolution + 1e-9);
    z_laser = (layer + 0.5) * o.resolution;
    z_imagination = (layer + 1.5) * o.resolution;
  }
  double Z(Slice s) const { return s == Slice::kLaser ? z_laser : z_imagination; }
  octomap::OcTree tree;
  double z_laser, z_imagination;
};

FusedMap::FusedMap(FusedMapOptions options) : options_(options) {
  options_.Validate();
  impl_ = std::make_unique<Impl>(options_);
}
FusedMap::~FusedMap() = default;
FusedMap::FusedMap(FusedMap&&) noexcept = default;

void FusedMap::InsertScan(const Point2& origin, const std::vector<Point2>& hits,
                          const std::vector<Point2>& clear_ends) {
  const double z = impl_->z_laser;
  octomap::Pointcloud cloud;
  cloud.reserve(hits.size() + clear_ends.size());
  for (const auto& h : hits)
    cloud.push_back(static_cast<float>(h.x()), static_cast<float>(h.y()), static_cast<float>(z));
  // Beams without return: their end points lie beyond maxrange, so insertPointCloud only clears.
  const double beyond = options_.max_range + 2.0 * options_.resolution;
  for (const auto& e : clear_ends) {
    const Point2 d = e - origin;
    const double n = d.norm();
    if (n <= 0) continue;
    const Point2 far = origin + d * (beyond / n);
    cloud.push_back(static_cast<float>(far.x()), static_cast<float>(far.y()),
                    static_cast<float>(z));
  }
  impl_->tree.insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                       static_cast<float>(z)),
      options_.max_range + options_.resolution);
}

void FusedMap::InsertImagination(const Grid8& occupied, const GridF& mask) {
  IMAGINAV_CHECK(occupied.width() == mask.width() && occupied.height() == mask.height(),
                 "imagination and mask differ in size");
  const double hit = Logit(options_.imagination_hit), miss = Logit(options_.imagination_miss);
  const double lo = Logit(options_.imagination_clamp_min),
               hi = Logit(options_.imagination_clamp_max);
  auto& tree = impl_->tree;
  const double z = impl_->z_imagination;
  for (int iy = 0; iy < occupied.height(); ++iy)
    for (int ix = 0; ix < occupied.width(); ++ix) {
      const bool occ = occupied.at(ix, iy) != 0;
      if (!occ && !(mask.at(ix, iy) > options_.imagination_mask_min)) continue;
      const Point2 c = occupied.CellCenter(ix, iy);
      octomap::OcTreeKey key;
      if (!tree.coordToKeyChecked(octomap::point3d(c.x(), c.y(), z), key)) continue;
      const octomap::OcTreeNode* node = tree.search(key);
      const double old = node ? node->getLogOdds() : 0.0;
      tree.setNodeValue(key, static_cast<float>(std::clamp(old + (occ ? hit : miss), lo, hi)));
    }
}

double FusedMap::LogOdds(Slice slice, const Point2& p) const {
  const octomap::OcTreeNode* n = impl_->tree.search(p.x(), p.y(), impl_->Z(slice));
  return n ? n->getLogOdds() : 0.0;
}

bool FusedMap::Known(Slice slice, const Point2& p) const {
  return impl_->tree.search(p.x(), p.y(), impl_->Z(slice)) != nullptr;
}

double FusedMap::Probability(Slice slice, const Point2& p) const {
  return 1.0 / (1.0 + std::exp(-LogOdds(slice, p)));
}

void FusedMap::Rasterize(Grid8& grid, bool laser, bool imagination) const {
  grid.Fill(0);
  const auto& tree = impl_->tree;
  const Box2 box = grid.Extent();
  const double thr = Logit(options_.occupancy_threshold);
  for (const Slice s : {Slice::kLaser, Slice::kImagination}) {
    if ((s == Slice::kLaser && !laser) || (s == Slice::kImagination && !imagination)) continue;
    const double z = impl_->Z(s);
    const octomap::point3d lo(box.min.x(), box.min.y(), z), hi(box.max.x(), box.max.y(), z);
    for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
      if (it->getLogOdds() <= thr) continue;
      const double half = it.getSize() / 2.0;
      const Point2 c(it.getX(), it.getY());
      const Eigen::Vector2i a = grid.WorldToCell(c - Point2::Constant(half - 1e-6));
      const Eigen::Vector2i b = grid.WorldToCell(c + Point2::Constant(half - 1e-6));
      for (int y = std::max(0, a.y()); y <= std::min(grid.height() - 1, b.y()); ++y)
        for (int x = std::max(0, a.x()); x <= std::min(grid.width() - 1, b.x()); ++x)
          grid.at(x, y) = 1;
    }
  }
}

size_t FusedMap::NodeCount() const { return impl_->tree.size(); }

}  // namespace imaginav::mapping
