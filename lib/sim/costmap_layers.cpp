#include "sim/costmap_layers.h"

namespace imaginav::sim {

namespace {

using mapping::LayerMode;
using Slice = mapping::FusedLayer::Slice;

std::unique_ptr<mapping::CostmapLayer> Walls(const LayerContext& c) {
  return std::make_unique<mapping::GridLayer>(kWallsLayer, c.walls);
}

std::unique_ptr<mapping::CostmapLayer> Laser(const LayerContext& c) {
  return std::make_unique<mapping::FusedLayer>("laser", c.fused, Slice::kLaser);
}

// imagination_cost: lethal, the fused imagination slice as obstacles; graded, the imagination
// as a cost, with the truth margin the model declares not counted a second time.
std::unique_ptr<mapping::CostmapLayer> Imagination(const LayerContext& c) {
  if (c.options.imagination_cost == ImaginationCost::kGraded)
    return std::make_unique<mapping::ImaginationCostLayer>(
        kImaginationLayer, c.fused, c.options.imagination_layer, c.truth_margin);
  return std::make_unique<mapping::FusedLayer>(kImaginationLayer, c.fused, Slice::kImagination);
}

std::unique_ptr<mapping::CostmapLayer> KeepOut(const LayerContext&) {
  return std::make_unique<mapping::KeepOutLayer>(kKeepOutLayer);
}

}  // namespace

const std::vector<CostmapLayerEntry>& CostmapLayerRegistry() {
  static const std::vector<CostmapLayerEntry> registry = {
      {kWallsLayer, "the walls, known in advance like a static map", LayerMode::kLethal, Walls},
      {"laser", "the fused map's laser slice", LayerMode::kLethal, Laser},
      {kImaginationLayer, "the fused map's imagination slice: lethal, or graded (imagination_cost)",
       LayerMode::kLethal, Imagination},
      {kKeepOutLayer, "disks the supervisor blocks for the global planner where the robot stalled",
       LayerMode::kOff, KeepOut},
  };
  return registry;
}

}  // namespace imaginav::sim
