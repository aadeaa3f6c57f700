// Grid2D: a dense, map-aligned raster. Cell (ix, iy) covers
//   [origin.x + ix*res, origin.x + (ix+1)*res) x [origin.y + iy*res, origin.y + (iy+1)*res),
// stored row-major with iy = 0 at the bottom (y up). Written to PGM with row 0 at the top (y
// flipped), as ROS map_server does.
#pragma once

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/geometry.h"

namespace imaginav {

// Cell lookups add this fraction of a cell before flooring, so that a coordinate that is a
// multiple of the resolution up to rounding (0.7 / 0.05 = 13.999999999999998) lands in the
// cell it names, the same way in every grid and window.
constexpr double kCellSnap = 1e-9;

// The origin of a cells x cells window on the world's cell lattice whose cell cells/2 (the upper
// middle one when cells is even) holds `center`: robot-centred windows of every module.
inline Point2 CenteredWindowOrigin(const Point2& center, int cells, double resolution) {
  const double kx = std::floor(center.x() / resolution + kCellSnap);
  const double ky = std::floor(center.y() / resolution + kCellSnap);
  const int half = cells / 2;
  return {(kx - half) * resolution, (ky - half) * resolution};
}

template <typename T>
class Grid2D {
 public:
  Grid2D() = default;
  Grid2D(int width, int height, double resolution, const Point2& origin, T fill = T{})
      : width_(width), height_(height), resolution_(resolution), origin_(origin) {
    IMAGINAV_CHECK(width >= 0 && height >= 0, "negative grid size");
    IMAGINAV_CHECK(resolution > 0.0, "resolution must be positive");
    data_.assign(static_cast<size_t>(width) * height, fill);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Point2& origin() const { return origin_; }
  size_t size() const { return data_.size(); }

  bool InBounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  T& at(int ix, int iy) { return data_[Index(ix, iy)]; }
  const T& at(int ix, int iy) const { return data_[Index(ix, iy)]; }
  size_t Index(int ix, int iy) const {
    IMAGINAV_CHECK(InBounds(ix, iy), "cell out of range");
    return static_cast<size_t>(iy) * width_ + ix;
  }

  // The cell containing p (may be out of bounds).
  Eigen::Vector2i WorldToCell(const Point2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_ + kCellSnap)),
            static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_ + kCellSnap))};
  }
  Point2 CellCenter(int ix, int iy) const {
    return {origin_.x() + (ix + 0.5) * resolution_, origin_.y() + (iy + 0.5) * resolution_};
  }
  Box2 Extent() const {
    return {origin_, origin_ + Point2(width_ * resolution_, height_ * resolution_)};
  }

  std::vector<T>& data() { return data_; }
  const std::vector<T>& data() const { return data_; }
  void Fill(T v) { std::fill(data_.begin(), data_.end(), v); }

  bool SameGeometry(const Grid2D& o) const {
    return width_ == o.width_ && height_ == o.height_ && resolution_ == o.resolution_ &&
           origin_ == o.origin_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Point2 origin_{0.0, 0.0};
  std::vector<T> data_;
};

using Grid8 = Grid2D<unsigned char>;
using GridF = Grid2D<float>;

}  // namespace imaginav
