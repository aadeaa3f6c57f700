// The layered costmap (after Nav2's layered costmap): a list of layers on one lattice, each a
// part with a name and a mode, composed into the inflated global costmap for the global planner
// (ROS cost values, costmap.h) and the local rolling window's distance field for the local
// planner. An episode's layers, bottom to top:
//   walls        the walls, known in advance like a static map (a GridLayer)
//   laser        the fused map's laser slice (a FusedLayer)
//   imagination  the fused map's imagination slice (a FusedLayer): lethal, or soft so that a
//                fallback plan crosses as little imagination as it must
//   keep_out     disks the supervisor blocks for the global planner where the robot stalled
// The generator's path checks compose GridLayers of the true walls, legs and tops the same way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/grid2d.h"
#include "mapping/costmap.h"
#include "mapping/fused_map.h"

namespace imaginav::mapping {

// kLethal: the layer's cells are obstacles, inflated with the others; kSoft: its cells cost at
// least kMaxNonLethalCost (crossable, not inflated); kOff: the layer is not used.
enum class LayerMode { kOff, kLethal, kSoft };

class CostmapLayer {
 public:
  virtual ~CostmapLayer() = default;
  virtual const std::string& name() const = 0;
  // Sets to 1 the cells of `grid` that this layer occupies; never clears a cell. `grid` may be
  // any window on the costmap's lattice.
  virtual void Mark(Grid8& grid) const = 0;
  // Whether the local planner's window sees the layer (keep-out zones steer the global planner
  // only).
  virtual bool local() const { return true; }
};

// A fixed 0/1 grid on the costmap's lattice (the walls; the generator's true objects).
class GridLayer : public CostmapLayer {
 public:
  GridLayer(std::string name, Grid8 cells) : name_(std::move(name)), cells_(std::move(cells)) {}
  const std::string& name() const override { return name_; }
  void Mark(Grid8& grid) const override;
  const Grid8& cells() const { return cells_; }

 private:
  std::string name_;
  Grid8 cells_;
};

// One slice of a fused map, which must outlive the layer.
class FusedLayer : public CostmapLayer {
 public:
  enum class Slice { kLaser, kImagination };
  FusedLayer(std::string name, const FusedMap& fused, Slice slice)
      : name_(std::move(name)), fused_(&fused), slice_(slice) {}
  const std::string& name() const override { return name_; }
  void Mark(Grid8& grid) const override;

 private:
  std::string name_;
  const FusedMap* fused_;
  Slice slice_;
};

// Disks blocked for the global planner.
class KeepOutLayer : public CostmapLayer {
 public:
  explicit KeepOutLayer(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  void Mark(Grid8& grid) const override;
  bool local() const override { return false; }
  // Blocks the cells whose centres lie within `radius` of `center`.
  void Add(const Point2& center, double radius) { disks_.push_back({center, radius}); }
  void Clear() { disks_.clear(); }
  bool empty() const { return disks_.empty(); }

 private:
  struct Disk {
    Point2 center;
    double radius;
  };
  std::string name_;
  std::vector<Disk> disks_;
};

class LayeredCostmap {
 public:
  // `lattice`: the global costmap's geometry (its cells are ignored); `global`: the inflation
  // options of the global costmap.
  LayeredCostmap(const Grid8& lattice, CostmapOptions global);

  // Adds a layer on top of the others; names are unique. Returns the layer.
  template <class L>
  L& Add(std::unique_ptr<L> layer, LayerMode mode) {
    L& ref = *layer;
    AddLayer(std::move(layer), mode);
    return ref;
  }
  void SetMode(const std::string& layer, LayerMode mode);
  LayerMode mode(const std::string& layer) const;
  const CostmapLayer& layer(const std::string& name) const;

  // An empty grid of the global costmap's geometry.
  const Grid8& lattice() const { return lattice_; }
  const CostmapOptions& global_options() const { return global_; }

  // 0/1 on the lattice: the lethal layers' cells.
  Grid8 Obstacles() const;
  // 0/1 on the lattice: one layer's cells, whatever its mode.
  Grid8 Cells(const std::string& layer) const;
  // The inflated global costmap of the layers as their modes say: the lethal layers inflated,
  // then each soft layer's cells raised to at least kMaxNonLethalCost.
  Grid8 Global() const;
  // The local rolling window of side `size_m` around `center` on the lattice: the distance [m]
  // from each cell to the nearest cell of a lethal layer that the local window sees.
  GridF LocalDistance(const Point2& center, double size_m) const;

 private:
  void AddLayer(std::unique_ptr<CostmapLayer> layer, LayerMode mode);
  size_t Index(const std::string& name) const;

  Grid8 lattice_;
  CostmapOptions global_;
  std::vector<std::unique_ptr<CostmapLayer>> layers_;
  std::vector<LayerMode> modes_;
};

}  // namespace imaginav::mapping
