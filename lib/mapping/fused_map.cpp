#include "mapping/fused_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/options.h"

namespace imaginav::mapping {

void FusedMapOptions::Declare(OptionTable& t) {
  const Range above_half = Range::Open(0.5, 1.0), below_half = Range::Open(0.0, 0.5);
  t.Number("resolution", resolution, "m", Range::Closed(1e-3, 1.0),
           "voxel size of the fused map, also the global costmap's cell")
      .Number("laser_height", laser_height, "m", Range::Closed(0.0, 10.0),
              "height of the laser slice")
      .Number("laser_hit", laser_hit, "", above_half, "P(occupied | laser return)")
      .Number("laser_miss", laser_miss, "", below_half, "P(occupied | beam crossed the cell)")
      .Number("laser_clamp_min", laser_clamp_min, "", below_half,
              "lower clamping of the laser slice")
      .Number("laser_clamp_max", laser_clamp_max, "", above_half,
              "upper clamping of the laser slice")
      .Number("max_range", max_range, "m", Range::Positive(),
              "beams without a return clear up to here")
      .DerivedFrom("laser.range_max")
      .Number("imagination_hit", imagination_hit, "", above_half, "P(occ | imagined occupied)")
      .Number("imagination_miss", imagination_miss, "", below_half, "P(occ | imagined free)")
      .Number("imagination_clamp_min", imagination_clamp_min, "", below_half,
              "lower clamping of the imagination slice")
      .Number("imagination_clamp_max", imagination_clamp_max, "", above_half,
              "upper clamping of the imagination slice")
      .Number("imagination_mask_min", imagination_mask_min, "", Range{0.0, 1.0, false, true},
              "imagined free cells count only where the mask exceeds this")
      .Number("occupancy_threshold", occupancy_threshold, "", Range::Open(0.0, 1.0),
              "a cell is occupied above this probability");
}

void FusedMapOptions::Validate() const { ValidateDeclared(*this, "fused map options"); }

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

  // The dense mirror of both slices' leaf log-odds over `mirror` (cells on the voxel lattice),
  // updated with every node the map changes; `outside` records a change beyond it.
  bool mirrored = false, outside = false;
  double res = 0.05;
  long mx0 = 0, my0 = 0;  // lattice index of the mirror's first cell
  int mw = 0, mh = 0;
  std::vector<float> mirror[2];
  long Lattice(double v) const { return static_cast<long>(std::floor(v / res + 1e-9)); }
  // The mirrored value of a voxel, or nullptr without a mirror or outside it.
  float* MirrorCell(Slice s, const octomap::OcTreeKey& key) {
    if (!mirrored) return nullptr;
    const long k = KeyIndex(key);
    return k < 0 ? nullptr : &mirror[s == Slice::kLaser ? 0 : 1][static_cast<size_t>(k)];
  }
  // Index into the mirror of a laser-slice key's cell, or -1 outside it.
  long KeyIndex(const octomap::OcTreeKey& key) const {
    const long ix = static_cast<long>(key[0]) - kx0, iy = static_cast<long>(key[1]) - ky0;
    return ix < 0 || iy < 0 || ix >= mw || iy >= mh ? -1 : iy * mw + ix;
  }
  void Insert(const octomap::Pointcloud& cloud, const octomap::point3d& origin, double maxrange);
  // Calls f(grid index, mirror index) for every cell of `grid` whose centre lies in the mirror
  // and returns true; returns false (calling nothing) when the mirror cannot serve the grid (no
  // mirror, a change beyond it, another resolution). A cell's mirror column depends on its
  // column only and its row on its row only, so each is looked up once.
  template <class G, class F>
  bool VisitMirror(const G& grid, F f) const {
    if (!mirrored || outside || std::abs(grid.resolution() - res) >= 1e-12) return false;
    std::vector<long> column(static_cast<size_t>(grid.width()));
    for (int ix = 0; ix < grid.width(); ++ix) {
      const long i = Lattice(grid.CellCenter(ix, 0).x()) - mx0;
      column[static_cast<size_t>(ix)] = i < 0 || i >= mw ? -1 : i;
    }
    for (int iy = 0; iy < grid.height(); ++iy) {
      const long j = Lattice(grid.CellCenter(0, iy).y()) - my0;
      if (j < 0 || j >= mh) continue;
      const size_t out = static_cast<size_t>(iy) * static_cast<size_t>(grid.width());
      for (int ix = 0; ix < grid.width(); ++ix) {
        const long i = column[static_cast<size_t>(ix)];
        if (i >= 0) f(out + static_cast<size_t>(ix), static_cast<size_t>(j * mw + i));
      }
    }
    return true;
  }
  long kx0 = 0, ky0 = 0;  // the key of the mirror's first cell
  // Per-cell stamps of the scan being inserted (the sets of free and occupied cells).
  std::vector<unsigned> free_stamp, occupied_stamp;
  unsigned stamp = 0;
  // The scan's cells inside the mirror, with their mirror index, in the order rays reach them.
  std::vector<std::pair<octomap::OcTreeKey, size_t>> free_keys, occupied_keys;
  octomap::KeyRay ray;
  void Mirror(Slice s, const octomap::OcTreeKey& key, float log_odds) {
    if (float* cell = MirrorCell(s, key))
      *cell = log_odds;
    else if (mirrored)
      outside = true;
  }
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
  impl_->Insert(cloud,
                octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                 static_cast<float>(z)),
                options_.max_range + options_.resolution);
}

// As OcTree::insertPointCloud does (OccupancyOcTreeBase::computeUpdate, then the free cells'
// updates and the occupied ones'): every return's ray cells are free, its end cell occupied;
// a beam longer than `maxrange` only clears up to maxrange; occupied wins over free; every cell
// is updated once. Two differences, neither of which changes a cell's value:
//  - the sets are the mirror's per-cell stamps instead of hash sets, so the cells are updated in
//    the order the rays first reach them, not in the hash set's order (each cell is updated once,
//    and updates of different cells commute);
//  - a cell whose mirrored value is already clamped in the update's direction is not looked up:
//    OccupancyOcTreeBase::updateNode returns such a leaf unchanged.
// Without a mirror (or for cells outside it), OctoMap's own KeySet is used.
void FusedMap::Impl::Insert(const octomap::Pointcloud& cloud, const octomap::point3d& origin,
                            double maxrange) {
  if (!mirrored) {
    octomap::KeySet free_cells, occupied_cells;
    tree.computeUpdate(cloud, origin, free_cells, occupied_cells, maxrange);
    for (const auto& key : free_cells) tree.updateNode(key, false);
    for (const auto& key : occupied_cells) tree.updateNode(key, true);
    return;
  }
  if (++stamp == 0) {  // wrapped: forget every old stamp
    std::fill(free_stamp.begin(), free_stamp.end(), 0u);
    std::fill(occupied_stamp.begin(), occupied_stamp.end(), 0u);
    stamp = 1;
  }
  free_keys.clear();
  occupied_keys.clear();
  octomap::KeySet free_outside, occupied_outside;
  auto mark = [&](const octomap::OcTreeKey& key, bool occupied) {
    const long k = KeyIndex(key);
    if (k < 0) {
      (occupied ? occupied_outside : free_outside).insert(key);
      return;
    }
    const size_t i = static_cast<size_t>(k);
    auto& stamps = occupied ? occupied_stamp : free_stamp;
    if (stamps[i] == stamp) return;
    stamps[i] = stamp;
    (occupied ? occupied_keys : free_keys).emplace_back(key, i);
  };
  for (const octomap::point3d& p : cloud) {
    if (maxrange < 0.0 || (p - origin).norm() <= maxrange) {
      if (tree.computeRayKeys(origin, p, ray))
        for (const auto& key : ray) mark(key, false);
      octomap::OcTreeKey key;
      if (tree.coordToKeyChecked(p, key)) mark(key, true);
    } else {
      const octomap::point3d end =
          origin + (p - origin).normalized() * static_cast<float>(maxrange);
      if (tree.computeRayKeys(origin, end, ray))
        for (const auto& key : ray) mark(key, false);
    }
  }
  const float miss_floor = tree.getClampingThresMinLog(),
              hit_ceiling = tree.getClampingThresMaxLog();
  for (const auto& [key, k] : free_keys) {
    if (occupied_stamp[k] == stamp) continue;  // occupied wins
    float& cell = mirror[0][k];
    if (cell <= miss_floor) continue;  // clamped: OctoMap would not change it
    cell = tree.updateNode(key, false)->getLogOdds();
  }
  for (const auto& key : free_outside)
    if (!occupied_outside.count(key)) {
      tree.updateNode(key, false);
      outside = true;
    }
  for (const auto& [key, k] : occupied_keys) {
    float& cell = mirror[0][k];
    if (cell >= hit_ceiling) continue;
    cell = tree.updateNode(key, true)->getLogOdds();
  }
  for (const auto& key : occupied_outside) {
    tree.updateNode(key, true);
    outside = true;
  }
}

void FusedMap::SetExtent(const Box2& box) {
  IMAGINAV_CHECK(impl_->tree.size() == 0, "SetExtent before the first insertion");
  Impl& m = *impl_;
  m.res = options_.resolution;
  m.mx0 = m.Lattice(box.min.x());
  m.my0 = m.Lattice(box.min.y());
  m.mw = static_cast<int>(m.Lattice(box.max.x()) - m.mx0 + 1);
  m.mh = static_cast<int>(m.Lattice(box.max.y()) - m.my0 + 1);
  IMAGINAV_CHECK(m.mw > 0 && m.mh > 0 && static_cast<double>(m.mw) * m.mh < 1e9,
                 "bad extent for the fused map mirror");
  for (auto& v : m.mirror) v.assign(static_cast<size_t>(m.mw) * m.mh, 0.f);
  m.free_stamp.assign(m.mirror[0].size(), 0u);
  m.occupied_stamp.assign(m.mirror[0].size(), 0u);
  const octomap::OcTreeKey first = m.tree.coordToKey(
      octomap::point3d(static_cast<float>((m.mx0 + 0.5) * m.res),
                       static_cast<float>((m.my0 + 0.5) * m.res), static_cast<float>(m.z_laser)));
  m.kx0 = first[0];
  m.ky0 = first[1];
  m.mirrored = true;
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
      // The mirror holds the leaf's value (0 when unknown); a cell already clamped stays as it
      // is, so the tree is not touched for it.
      float* mirrored = impl_->MirrorCell(Slice::kImagination, key);
      double old;
      if (mirrored) {
        old = *mirrored;
      } else {
        const octomap::OcTreeNode* node = tree.search(key);
        old = node ? node->getLogOdds() : 0.0;
      }
      const float value = static_cast<float>(std::clamp(old + (occ ? hit : miss), lo, hi));
      if (mirrored && value == *mirrored) continue;
      tree.setNodeValue(key, value);
      if (mirrored)
        *mirrored = value;
      else
        impl_->Mirror(Slice::kImagination, key, value);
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
  Mark(grid, laser, imagination);
}

void FusedMap::Mark(Grid8& grid, bool laser, bool imagination) const {
  const auto& tree = impl_->tree;
  const Impl& m = *impl_;
  const double thr = Logit(options_.occupancy_threshold);
  // From the mirror: a cell is the voxel containing its centre.
  unsigned char* cells = grid.data().data();
  if (m.VisitMirror(grid, [&](size_t g, size_t k) {
        if ((laser && static_cast<double>(m.mirror[0][k]) > thr) ||
            (imagination && static_cast<double>(m.mirror[1][k]) > thr))
          cells[g] = 1;
      }))
    return;
  const Box2 box = grid.Extent();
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

std::vector<signed char> FusedMap::Occupancy(const Grid8& geometry) const {
  Grid8 occupied = geometry;
  Rasterize(occupied, true, true);
  std::vector<signed char> v(occupied.size(), -1);
  const Impl& m = *impl_;
  const bool dense = m.mirrored && !m.outside && std::abs(geometry.resolution() - m.res) < 1e-12;
  for (int iy = 0; iy < occupied.height(); ++iy) {
    const long j = m.Lattice(occupied.CellCenter(0, iy).y()) - m.my0;
    for (int ix = 0; ix < occupied.width(); ++ix) {
      const size_t k = static_cast<size_t>(iy) * occupied.width() + ix;
      if (occupied.data()[k]) {
        v[k] = 100;
        continue;
      }
      bool known = false;
      if (dense) {
        const long i = m.Lattice(occupied.CellCenter(ix, 0).x()) - m.mx0;
        if (i >= 0 && i < m.mw && j >= 0 && j < m.mh) {
          const size_t c = static_cast<size_t>(j * m.mw + i);
          known = m.mirror[0][c] != 0.f || m.mirror[1][c] != 0.f;
        }
      } else {
        const Point2 p = occupied.CellCenter(ix, iy);
        known = Known(Slice::kLaser, p) || Known(Slice::kImagination, p);
      }
      if (known) v[k] = 0;
    }
  }
  return v;
}

void FusedMap::LogOddsGrid(GridF& grid, Slice slice) const {
  const Impl& m = *impl_;
  grid.Fill(0.f);
  const std::vector<float>& mirror = m.mirror[slice == Slice::kLaser ? 0 : 1];
  float* cells = grid.data().data();
  if (m.VisitMirror(grid, [&](size_t g, size_t k) { cells[g] = mirror[k]; })) return;
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix)
      grid.at(ix, iy) = static_cast<float>(LogOdds(slice, grid.CellCenter(ix, iy)));
}

size_t FusedMap::NodeCount() const { return impl_->tree.size(); }

}  // namespace imaginav::mapping
