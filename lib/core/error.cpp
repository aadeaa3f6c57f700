#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace imaginav {
namespace {

// A value as an error line shows it: on one line, and at most kShownValue characters of it.
constexpr size_t kShownValue = 160;
std::string Shown(const std::string& value) {
  std::string out;
  for (const char c : value.substr(0, kShownValue)) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else
      out += c;
  }
  if (value.size() > kShownValue) out += "... (" + std::to_string(value.size()) + " bytes)";
  return out;
}

std::string Compose(const std::string& file, const std::string& field, const std::string& value,
                    const std::string& reason) {
  std::string out = file;
  if (!field.empty()) out += (out.empty() ? "" : ": ") + field;
  if (!value.empty()) out += " = " + Shown(value);
  if (!reason.empty()) out += (out.empty() ? "" : ": ") + reason;
  return out;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string value,
                       const std::string& reason)
    : std::runtime_error(Compose(file, field, value, reason)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)),
      reason_(reason) {}

std::string DidYouMean(const std::string& given, const std::vector<std::string>& names) {
  const auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
        diagonal = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(1, given.size() / 3) + 1;
  for (const auto& n : names) {
    const size_t d = distance(given, n);
    if (d < best_d && n != given) {
      best_d = d;
      best = n;
    }
  }
  // No near spelling: the one name that is `given` inside a group ("v_max" -> "robot.v_max",
  // "--v-max" -> "--robot-v-max").
  if (best.empty()) {
    const std::string bare = given.substr(given.find_first_not_of('-') == std::string::npos
                                              ? given.size()
                                              : given.find_first_not_of('-'));
    int found = 0;
    for (const auto& n : names)
      for (const char sep : {'.', '-', '_'})
        if (!bare.empty() && n.size() > bare.size() &&
            n.compare(n.size() - bare.size(), bare.size(), bare) == 0 &&
            n[n.size() - bare.size() - 1] == sep) {
          if (found++ == 0) best = n;
          break;
        }
    if (found != 1) best.clear();
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string FormatValue(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void CheckFailed(const char* expr, const char* file, int line, const std::string& msg) {
  std::fprintf(stderr, "internal error: %s:%d: check '%s' failed: %s\n", file, line, expr,
               msg.c_str());
  std::abort();
}

}  // namespace imaginav
