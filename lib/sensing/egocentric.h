// Egocentric grids: what the U-Net sees and what it should imagine, around one robot pose.
//
// Geometry. A window of N x N cells at 0.05 m, aligned with the map axes (like a ROS rolling
// window). Its origin lies on the global 0.05 m lattice (multiples of the resolution), so window
// cells coincide with the cells of every map-aligned grid at that resolution and can be fused
// without resampling. The robot lies in cell (N/2, N/2): with k = floor(x / res),
// origin.x = (k - N/2) * res (the same for y). N = 60 covers 3 m x 3 m, N = 100 covers 5 m x 5 m.
//
// Input encoding (one label per cell, one-hot channel c = label value, channels-first):
//   0 kUnknown   not observed (not crossed by any beam, or outside the observed 60 x 60 window)
//   1 kFree      crossed by at least one beam (traversal from the robot up to the return, or up
//                to range_max for beams without return), clipped to the window
//   2 kWall      a beam's return on a wall lies in the cell
//   3 kChair     a beam's return on a chair leg lies in the cell
//   4 kTable     a beam's return on a table leg lies in the cell
// Returns take precedence over free; among returns in one cell the larger label wins.
// The 100 x 100 input is the 60 x 60 observation in its centre with kUnknown around it.
//
// Ground truth at the same window: 1 where the cell centre lies inside an object footprint
// (union of legs and top of every object; walls are not objects), 0 elsewhere. The extended
// ground truth adds every cell whose centre lies within 5 px (0.25 m) of a footprint cell centre
// (exact Euclidean distance transform), computed on a window padded by 5 px so that objects just
// outside the window still dilate into it. Walls are a separate mask.
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/grid2d.h"
#include "sensing/semantic_laser.h"
#include "world/map.h"

namespace imaginav::sensing {

enum Label : std::uint8_t { kUnknown = 0, kFree = 1, kWall = 2, kChair = 3, kTable = 4 };
constexpr int kNumChannels = 5;
constexpr const char* kChannelNames[kNumChannels] = {"unknown", "free", "wall", "chair", "table"};
constexpr double kEgoResolution = 0.05;  // [m]
constexpr int kObservedSize = 60;        // the laser-observed window [cells]
constexpr int kLargeSize = 100;
constexpr int kExtendPixels = 5;  // extended ground truth dilation [cells]

// Origin of the N x N window around `robot` (see the geometry note above).
Point2 WindowOrigin(const Point2& robot, int size, double resolution = kEgoResolution);
Grid8 MakeWindow(const Point2& robot, int size, unsigned char fill = 0);

// The label of a beam's return (wall, chair or table); the beam must have one.
Label ReturnLabel(const Beam& beam);

// Labels (enum Label) of the observed window of `size` cells around scan.pose.
Grid8 ObservationGrid(const Scan& scan, int size = kObservedSize);
// The 60 x 60 observation embedded in a larger window of unknown cells (same robot cell).
Grid8 EmbedObservation(const Grid8& observed, int size = kLargeSize);
// The inverse: the centred size x size part of a larger window (the same robot cell).
template <typename T>
Grid2D<T> CentreCrop(const Grid2D<T>& g, int size) {
  if (g.width() == size) return g;
  IMAGINAV_CHECK(size < g.width() && (g.width() - size) % 2 == 0,
                 "window must shrink by an even number of cells");
  const int off = (g.width() - size) / 2;
  Grid2D<T> out(size, size, g.resolution(), g.origin() + Point2::Constant(off * g.resolution()),
                T{});
  for (int iy = 0; iy < size; ++iy)
    for (int ix = 0; ix < size; ++ix) out.at(ix, iy) = g.at(ix + off, iy + off);
  return out;
}
// 1 where the observation holds an object return (chair or table), else 0.
Grid8 ObjectHits(const Grid8& labels);

// Footprint ground truth (0/1), normal or extended (5 px).
Grid8 GroundTruth(const world::Map& map, const Point2& robot, int size, bool extended);
// Wall cells (0/1) of the window.
Grid8 WallMask(const world::Map& map, const Point2& robot, int size);

// Channels-first one-hot encoding: out[c * W * H + iy * W + ix] = (labels(ix, iy) == c).
void OneHot(const Grid8& labels, float* out);
std::vector<float> OneHot(const Grid8& labels);

}  // namespace imaginav::sensing
