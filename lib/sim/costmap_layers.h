// The registry of an episode's costmap layers (after Nav2's plugin list of a layered costmap):
// each layer by name, with what it is, the mode it starts in and how it is built from the
// episode. The episode stacks them bottom to top in registry order. A new layer is its own
// class (mapping/layered_costmap.h or files of its own) and one line in the registry
// (costmap_layers.cpp).
#pragma once

#include <memory>
#include <vector>

#include "core/grid2d.h"
#include "mapping/fused_map.h"
#include "mapping/layered_costmap.h"
#include "sim/episode_options.h"

namespace imaginav::sim {

// What a layer is built from: the walls on the global lattice, the episode's fused map (which
// outlives the layers), its options, and the truth margin of the agent's model (0 without one).
struct LayerContext {
  const Grid8& walls;
  const mapping::FusedMap& fused;
  const EpisodeOptions& options;
  double truth_margin = 0.0;
};

struct CostmapLayerEntry {
  const char* name;
  const char* what;
  mapping::LayerMode mode;  // the mode the episode starts it in
  std::unique_ptr<mapping::CostmapLayer> (*make)(const LayerContext& context);
};

// walls, laser, imagination, keep_out, bottom to top.
const std::vector<CostmapLayerEntry>& CostmapLayerRegistry();

// The names of the layers the episode switches (fallback plans) and fills (keep-out zones).
inline constexpr char kImaginationLayer[] = "imagination";
inline constexpr char kKeepOutLayer[] = "keep_out";
inline constexpr char kWallsLayer[] = "walls";

}  // namespace imaginav::sim
