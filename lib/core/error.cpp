#include "core/error.h"

#include <cmath>
#include <sstream>

namespace imaginav {
namespace {

std::string Compose(const std::string& file, const std::string& field, const std::string& value,
                    const std::string& reason) {
  std::string out = file;
  if (!field.empty()) out += (out.empty() ? "" : ": ") + field;
  if (!value.empty()) out += " = " + value;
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
