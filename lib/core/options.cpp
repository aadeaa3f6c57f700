#include "core/options.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/robot.h"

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

void RequireOneOf(const std::string& owner, const std::string& field, const std::string& value,
                  const std::vector<std::string>& choices) {
  for (const auto& c : choices)
    if (value == c) return;
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  throw ValidationError(owner, field, value, "expected " + list);
}

void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi) {
  if (v < lo || v > hi)
    throw ValidationError(owner, field, std::to_string(v),
                          "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

namespace {

// "a,b,..." -> exactly n finite numbers; throws ValidationError naming `field` and `form`.
std::vector<double> ParseNumbers(const std::string& text, const std::string& field, size_t n,
                                 const std::string& form) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double d = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0')
      throw ValidationError("command line", field, text, "expected " + form + " (numbers)");
    if (!std::isfinite(d)) throw ValidationError("command line", field, text, "must be finite");
    v.push_back(d);
  }
  if (v.size() != n) throw ValidationError("command line", field, text, "expected " + form);
  return v;
}

}  // namespace

Pose2 ParsePose(const std::string& text, const std::string& field) {
  const std::vector<double> v = ParseNumbers(text, field, 3, "x,y,theta");
  if (std::abs(v[2]) > 2.0 * M_PI)  // 90 meant as degrees, most likely
    std::fprintf(stderr,
                 "warning: %s theta %s is outside [-2 pi, 2 pi]: angles are in radians (90 "
                 "degrees is 1.5708)\n",
                 field.c_str(), FormatValue(v[2]).c_str());
  return {v[0], v[1], v[2]};
}

Point2 ParsePoint(const std::string& text, const std::string& field) {
  const std::vector<double> v = ParseNumbers(text, field, 2, "x,y");
  return {v[0], v[1]};
}

}  // namespace imaginav

namespace imaginav {

void RobotDescription::Validate() const {
  const std::string o = "robot";
  // Plausible for a ground robot indoors: an impossible value is an error, not an outcome row.
  RequireRange(o, "v_max", v_max, 0.01, 10.0);
  RequireRange(o, "w_max", w_max, 0.01, 20.0);
  RequireRange(o, "a_max", a_max, 0.01, 1e9);  // 1e9: reaches any command at once
  RequireRange(o, "alpha_max", alpha_max, 0.01, 1e9);
  RequireRange(o, "radius", radius, 0.01, 2.0);
}

}  // namespace imaginav
