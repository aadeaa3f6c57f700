#include "core/options.h"

#include <cmath>

namespace imaginav {

void RequireFinite(const std::string& owner, const std::string& field, double v) {
  if (!std::isfinite(v)) throw ValidationError(owner, field, FormatValue(v), "must be finite");
}

void RequirePositive(const std::string& owner, const std::string& field, double v) {
  RequireFinite(owner, field, v);
  if (!(v > 0.0)) throw ValidationError(owner, field, FormatValue(v), "must be > 0");
}

void RequireNonNegative(const std::string& owner, const std::string& field, double v) {
  RequireFinite(owner, field, v);
  if (!(v >= 0.0)) throw ValidationError(owner, field, FormatValue(v), "must be >= 0");
}

void RequireRange(const std::string& owner, const std::string& field, double v, double lo,
                  double hi) {
  RequireFinite(owner, field, v);
  if (!(v >= lo && v <= hi))
    throw ValidationError(owner, field, FormatValue(v),
                          "must be in [" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
}

void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi) {
  if (v < lo || v > hi)
    throw ValidationError(owner, field, std::to_string(v),
                          "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace imaginav
