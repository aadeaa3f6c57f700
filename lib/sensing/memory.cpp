#include "sensing/memory.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/options.h"
#include "sensing/egocentric.h"
#include "sensing/traversal.h"

namespace imaginav::sensing {

const std::vector<std::string>& ObservationKindNames() {
  static const std::vector<std::string> names = {"scan", "memory"};
  return names;
}

const char* ObservationKindName(ObservationKind k) {
  return ObservationKindNames()[static_cast<size_t>(k)].c_str();
}

ObservationKind ParseObservationKind(const std::string& text, const std::string& source,
                                     const std::string& field) {
  return static_cast<ObservationKind>(ChoiceIndex(source, field, text, ObservationKindNames()));
}

std::string ObservationSpec::Describe() const {
  std::string d = std::string(ObservationKindName(kind)) + " " + std::to_string(size);
  if (kind == ObservationKind::kMemory) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " (%g s)", memory_s);
    d += buf;
  }
  return d;
}

void ObservationSpec::Validate(const std::string& source, const std::string& field) const {
  if (size != kObservedSize && size != kLargeSize)
    throw ValidationError(source, field + ".size", std::to_string(size), "must be 60 or 100");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", memory_s);
  if (kind == ObservationKind::kMemory && !(memory_s > 0.0 && memory_s <= 60.0))
    throw ValidationError(source, field + ".memory_s", buf, "must be in (0, 60] for memory");
  if (kind == ObservationKind::kScan && memory_s != 0.0)
    throw ValidationError(source, field + ".memory_s", buf, "is only for kind memory");
}

SemanticMemory::SemanticMemory(double memory_s, int side)
    : memory_s_(memory_s),
      side_(side),
      mask_((side & (side - 1)) == 0 ? side - 1 : -1),
      slots_(static_cast<size_t>(side) * side) {
  IMAGINAV_CHECK(memory_s >= 0.0 && side >= 8, "memory needs memory_s >= 0 and a side >= 8");
}

void SemanticMemory::Clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  scans_ = 0;
  last_t_ = -HUGE_VAL;
}

size_t SemanticMemory::Index(int gx, int gy) const {
  if (mask_ >= 0)  // a power-of-two side: the low bits are the positive remainder
    return static_cast<size_t>(gy & mask_) * side_ + static_cast<size_t>(gx & mask_);
  const int sx = ((gx % side_) + side_) % side_, sy = ((gy % side_) + side_) % side_;
  return static_cast<size_t>(sy) * side_ + sx;
}

const SemanticMemory::Slot* SemanticMemory::Find(int gx, int gy) const {
  const Slot& s = slots_[Index(gx, gy)];
  return s.scan >= 0 && s.gx == gx && s.gy == gy ? &s : nullptr;
}

void SemanticMemory::Insert(const Scan& scan, double t, const Pose2& odom) {
  IMAGINAV_CHECK(t >= last_t_, "memory scans must come in time order");
  last_t_ = t;
  const std::int32_t id = scans_++;
  const double res = kEgoResolution;
  const double sx = odom.x / res, sy = odom.y / res;
  // Free cells first: a cell this scan crosses is free now unless this scan also returns in it.
  for (const Beam& b : scan.beams) {
    if (b.range == -HUGE_VAL) continue;
    const double a = odom.theta + b.angle;
    const double len = (b.valid() ? b.range : scan.options.range_max) / res;
    TraverseCells(sx, sy, std::cos(a), std::sin(a), len, [&](int gx, int gy) {
      Slot& s = At(gx, gy);
      if (s.scan != id || s.gx != gx || s.gy != gy) s = {gx, gy, id, t, kFree};
      return true;
    });
  }
  for (const Beam& b : scan.beams) {
    if (!b.valid() || b.kind == HitKind::kNone) continue;
    const double a = odom.theta + b.angle;
    const int gx = static_cast<int>(std::floor((odom.x + b.range * std::cos(a)) / res + kCellSnap));
    const int gy = static_cast<int>(std::floor((odom.y + b.range * std::sin(a)) / res + kCellSnap));
    const Label l = ReturnLabel(b);
    Slot& s = At(gx, gy);
    if (s.scan != id || s.gx != gx || s.gy != gy || s.label < kWall || l > s.label)
      s = {gx, gy, id, t, l};
  }
}

Grid8 SemanticMemory::Render(const Pose2& truth, const Pose2& odom, double t, int size) const {
  Grid8 g = MakeWindow(truth.position(), size, kUnknown);
  const double res = g.resolution();
  // A scan exactly memory_s old is still remembered (times are sums of periods: a margin).
  const double oldest = t - memory_s_ - 1e-6;
  auto label = [&](int gx, int gy) -> unsigned char {
    const Slot* s = Find(gx, gy);
    return s && s->t >= oldest ? s->label : static_cast<unsigned char>(kUnknown);
  };
  const bool drift = truth.x != odom.x || truth.y != odom.y || truth.theta != odom.theta;
  if (!drift) {
    // The window's cells are lattice cells: an exact lookup.
    const int gx0 = static_cast<int>(std::lround(g.origin().x() / res));
    const int gy0 = static_cast<int>(std::lround(g.origin().y() / res));
    for (int iy = 0; iy < size; ++iy)
      for (int ix = 0; ix < size; ++ix) g.at(ix, iy) = label(gx0 + ix, gy0 + iy);
    return g;
  }
  // A window cell's centre, seen from the true pose, lies at the same offset from the believed
  // pose in the odometry frame.
  const double dth = odom.theta - truth.theta, c = std::cos(dth), s = std::sin(dth);
  for (int iy = 0; iy < size; ++iy)
    for (int ix = 0; ix < size; ++ix) {
      const Point2 p = g.CellCenter(ix, iy) - truth.position();
      const double ox = odom.x + c * p.x() - s * p.y(), oy = odom.y + s * p.x() + c * p.y();
      g.at(ix, iy) =
          label(static_cast<int>(std::floor(ox / res)), static_cast<int>(std::floor(oy / res)));
    }
  return g;
}

ObservationBuilder::ObservationBuilder(const ObservationSpec& spec) : spec_(spec) {
  if (spec_.kind == ObservationKind::kMemory)
    memory_ = std::make_unique<SemanticMemory>(spec_.memory_s);
}

void ObservationBuilder::Add(const Scan& scan, double t, const Pose2& odom) {
  if (memory_) memory_->Insert(scan, t, odom);
}

Grid8 ObservationBuilder::Observe(const Scan& scan, const Pose2& truth, const Pose2& odom,
                                  double t) const {
  return memory_ ? memory_->Render(truth, odom, t, spec_.size) : ObservationGrid(scan, spec_.size);
}

void ObservationBuilder::Clear() {
  if (memory_) memory_->Clear();
}

OdometryDrift::OdometryDrift(double rate, const Pose2& start, std::mt19937_64& rng)
    : rate_(rate), last_truth_(start), believed_(start) {
  IMAGINAV_CHECK(rate >= 0.0, "drift rate must be >= 0");
  if (rate_ > 0.0) {
    direction_ = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    sign_ = std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0;
  }
}

Pose2 OdometryDrift::Update(const Pose2& truth) {
  if (rate_ == 0.0) {
    last_truth_ = believed_ = truth;
    return believed_;
  }
  // The true motion in the robot's frame, applied to the believed pose, plus the drift.
  const double c = std::cos(last_truth_.theta), s = std::sin(last_truth_.theta);
  const double dx = truth.x - last_truth_.x, dy = truth.y - last_truth_.y;
  const double fx = c * dx + s * dy, fy = -s * dx + c * dy;
  const double dth = NormalizeAngle(truth.theta - last_truth_.theta);
  const double d = std::hypot(dx, dy);
  const double bc = std::cos(believed_.theta), bs = std::sin(believed_.theta);
  believed_.x += bc * fx - bs * fy + rate_ * d * std::cos(believed_.theta + direction_);
  believed_.y += bs * fx + bc * fy + rate_ * d * std::sin(believed_.theta + direction_);
  believed_.theta = NormalizeAngle(believed_.theta + dth + sign_ * rate_ * d);
  last_truth_ = truth;
  return believed_;
}

}  // namespace imaginav::sensing
