// The layered costmap (after Nav2's layered costmap): a list of layers on one lattice, each a
// part with a name and a mode, composed into the inflated global costmap for the global planner
// (ROS cost values, costmap.h) and the local rolling window's distance field for the local
// planner. An episode's layers, bottom to top:
//   walls        the walls, known in advance like a static map (a GridLayer)
//   laser        the fused map's laser slice (a FusedLayer)
//   imagination  the fused map's imagination slice: lethal (a FusedLayer), or graded (an
//                ImaginationCostLayer: lethal only where confident, a graded cost below); soft
//                so that a fallback plan crosses as little imagination as it must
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
  // Raises cells of `costs` (the global costmap, ROS values, on the lattice) to the layer's own
  // graded cost where that is higher; never lowers a cell, never writes a lethal value. The
  // layers marking 0/1 only raise nothing.
  virtual void Raise(Grid8& /*costs*/) const {}
  // Sets to 1 every cell the layer holds anything in (its 0/1 cells and its graded ones).
  virtual void MarkAll(Grid8& grid) const { Mark(grid); }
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

// The imagination as a cost (after Nav2's layers that map a probability to cost). On the fused
// map's imagination slice, with p a cell's imagined occupancy probability:
//   lethal   p >= lethal_probability, and farther than the model's truth margin from the cells
//            the imagination leaves free (p <= the occupancy threshold): a model trained on the
//            extended truth imagines each footprint 0.25 m too large, and the costmap's own
//            inflation adds the robot's radius and the inflation around the lethal cells, so
//            the margin is not counted twice
//   graded   every other imagined cell (p above the occupancy threshold):
//            cost_max * min(1, (L(p) - L(threshold)) / (L(lethal_probability) - L(threshold)))
//            with L the log-odds, inflated with the layer's own radius and decay: a cell at
//            distance d from a graded cell of cost c costs c * exp(-cost_scaling * d) for
//            d <= inflation_radius (on four cost levels, so that each is one distance transform)
// The lethal cells go with the other lethal layers (Mark, inflated and in the local window); the
// graded cost is raised on top (Raise) and stays below the inscribed cost, so A* crosses it.
struct ImaginationCostOptions {
  double lethal_probability = 0.9;  // (occupancy threshold, 1)
  double cost_max = 200.0;          // [1, 252]
  double inflation_radius = 0.3;    // [m], [0, 2]
  double cost_scaling = 8.0;        // [1/m], > 0
  bool erode_margin = true;         // the model's truth margin is taken off the lethal cells
  void Declare(OptionTable& t);
  void Validate() const;
};

class ImaginationCostLayer : public CostmapLayer {
 public:
  // `margin`: the model's truth margin [m] (0.25 for the extended truth, else 0).
  ImaginationCostLayer(std::string name, const FusedMap& fused, ImaginationCostOptions options,
                       double margin);
  const std::string& name() const override { return name_; }
  void Mark(Grid8& grid) const override;
  void Raise(Grid8& costs) const override;
  void MarkAll(Grid8& grid) const override;
  // The graded cost [0, cost_max] of a cell of imagination log-odds `l` that is not lethal.
  double GradedCost(double l) const;

 private:
  // The lethal (1) and graded (cost) cells over a grid's geometry.
  void Compute(const Grid8& geometry, Grid8* lethal, GridF* graded) const;
  std::string name_;
  const FusedMap* fused_;
  ImaginationCostOptions o_;
  double margin_;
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
  // 0/1 on the lattice: one layer's cells (lethal and graded), whatever its mode.
  Grid8 Cells(const std::string& layer) const;
  // The inflated global costmap of the layers as their modes say: the lethal layers inflated,
  // then every layer that is not off raises its graded cost (Raise), then each soft layer's
  // cells raised to at least kMaxNonLethalCost.
  Grid8 Global() const;
  // The local rolling window of side `size_m` around `center` on the lattice: the distance [m]
  // from each cell to the nearest cell of a lethal layer that the local window sees.
  GridF LocalDistance(const Point2& center, double size_m) const;
  // The same window's graded cost in [0, 1] (Raise of the layers that are not off and that the
  // local window sees, / 252); `any` tells whether a layer raised a cell.
  GridF LocalGraded(const Point2& center, double size_m, bool* any = nullptr) const;

 private:
  void AddLayer(std::unique_ptr<CostmapLayer> layer, LayerMode mode);
  size_t Index(const std::string& name) const;

  Grid8 lattice_;
  CostmapOptions global_;
  std::vector<std::unique_ptr<CostmapLayer>> layers_;
  std::vector<LayerMode> modes_;
};

}  // namespace imaginav::mapping
