#include "core/options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/io.h"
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

std::string ExpectedOneOf(const std::string& value, const std::vector<std::string>& choices) {
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return "expected " + list + DidYouMean(value, choices);
}

void RequireOneOf(const std::string& owner, const std::string& field, const std::string& value,
                  const std::vector<std::string>& choices) {
  ChoiceIndex(owner, field, value, choices);
}

size_t ChoiceIndex(const std::string& owner, const std::string& field, const std::string& value,
                   const std::vector<std::string>& choices) {
  const auto it = std::find(choices.begin(), choices.end(), value);
  if (it == choices.end())
    throw ValidationError(owner, field, value, ExpectedOneOf(value, choices));
  return static_cast<size_t>(it - choices.begin());
}

void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi) {
  if (v < lo || v > hi)
    throw ValidationError(owner, field, std::to_string(v),
                          "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

bool Range::Contains(double v) const {
  if (std::isnan(v)) return nan_allowed;
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::Text() const {
  std::string t;
  if (hi == HUGE_VAL && lo == -HUGE_VAL)
    t = "any";
  else if (hi == HUGE_VAL)
    t = (lo_open ? "> " : ">= ") + FormatValue(lo);
  else if (lo == -HUGE_VAL)
    t = (hi_open ? "< " : "<= ") + FormatValue(hi);
  else
    t = std::string(lo_open ? "(" : "[") + FormatValue(lo) + ", " + FormatValue(hi) +
        (hi_open ? ")" : "]");
  return nan_allowed ? t + " or NaN" : t;
}

const char* OptionField::Kind() const {
  if (real) return "number";
  if (integer) return "integer";
  if (boolean != nullptr) return "bool";
  return choices.empty() ? "text" : "enum";
}

std::string OptionField::Value() const {
  if (real) return FormatDouble(*real);
  if (text) return *text;
  if (choice_index) {
    const size_t i = choice_index();
    IMAGINAV_CHECK(i < choices.size(), name + " holds a value without a name");
    return choices[i];
  }
  if (boolean != nullptr) return *boolean ? "true" : "false";
  return std::to_string(static_cast<long long>(*integer));
}

bool OptionField::SetName(const std::string& value) const {
  if (text) {
    *text = value;
    return true;
  }
  IMAGINAV_CHECK(static_cast<bool>(set_choice_index), name + " is not a text or an enum");
  const auto it = std::find(choices.begin(), choices.end(), value);
  if (it == choices.end()) return false;
  set_choice_index(static_cast<size_t>(it - choices.begin()));
  return true;
}

void OptionField::Check(const std::string& owner) const {
  if (real) {
    if (!std::isfinite(*real) && !(std::isnan(*real) && range.nan_allowed))
      throw ValidationError(owner, name, FormatValue(*real), "must be finite");
    if (!range.Contains(*real)) {
      const std::string rule = range.Text();
      const bool words = rule[0] == '>' || rule[0] == '<';
      throw ValidationError(owner, name, FormatValue(*real),
                            words ? "must be " + rule : "must be in " + rule);
    }
  } else if (integer) {
    if (!range.Contains(*integer))
      throw ValidationError(owner, name, std::to_string(*integer), "must be in " + range.Text());
  } else if (text && !choices.empty()) {
    RequireOneOf(owner, name, *text, choices);
  }
}

OptionTable& OptionTable::Number(std::string name, double& v, std::string unit, Range range,
                                 std::string help) {
  OptionField f;
  f.name = std::move(name);
  f.real = &v;
  f.unit = std::move(unit);
  f.range = range;
  f.help = std::move(help);
  fields_.push_back(std::move(f));
  return *this;
}

OptionTable& OptionTable::Integer(std::string name, int& v, Range range, std::string help) {
  OptionField f;
  f.name = std::move(name);
  f.integer = &v;
  f.range = range;
  f.help = std::move(help);
  fields_.push_back(std::move(f));
  return *this;
}

OptionTable& OptionTable::Bool(std::string name, bool& v, std::string help) {
  OptionField f;
  f.name = std::move(name);
  f.boolean = &v;
  f.help = std::move(help);
  fields_.push_back(std::move(f));
  return *this;
}

OptionTable& OptionTable::Enum(std::string name, std::string& v, std::vector<std::string> choices,
                               std::string help) {
  OptionField f;
  f.name = std::move(name);
  f.text = &v;
  f.choices = std::move(choices);
  f.help = std::move(help);
  fields_.push_back(std::move(f));
  return *this;
}

OptionTable& OptionTable::DerivedFrom(std::string source) {
  IMAGINAV_CHECK(!fields_.empty(), "a field is declared before DerivedFrom");
  fields_.back().derived_from = std::move(source);
  return *this;
}

void OptionTable::Validate(const std::string& owner) const {
  for (const OptionField& f : fields_) f.Check(owner);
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

void RobotDescription::Declare(OptionTable& t) {
  // Plausible for a ground robot indoors: an impossible value is an error, not an outcome row.
  // An acceleration of 1e9 reaches any command at once.
  t.Number("radius", radius, "m", Range::Closed(0.01, 2.0),
           "robot radius: collisions, inscribed radius, band footprint")
      .Number("v_max", v_max, "m/s", Range::Closed(0.01, 10.0),
              "robot maximum speed, also the local planners'")
      .Number("w_max", w_max, "rad/s", Range::Closed(0.01, 20.0),
              "robot maximum turn rate, also the local planners'")
      .Number("a_max", a_max, "m/s^2", Range::Closed(0.01, 1e9),
              "robot maximum acceleration, also the local planners'")
      .Number("alpha_max", alpha_max, "rad/s^2", Range::Closed(0.01, 1e9),
              "robot maximum angular acceleration, also the local planners'")
      .Bool("allow_reverse", allow_reverse,
            "the robot may drive backwards (the supervisor otherwise recovers from a reversing "
            "command)");
}

void DeclareRobotLimits(OptionTable& t, const std::string& planner, double& v_max, double& w_max,
                        double& a_max, double& alpha_max) {
  t.Number("v_max", v_max, "m/s", Range::Positive(), planner + " maximum speed")
      .DerivedFrom("robot.v_max")
      .Number("w_max", w_max, "rad/s", Range::Positive(), planner + " maximum turn rate")
      .DerivedFrom("robot.w_max")
      .Number("a_max", a_max, "m/s^2", Range::Positive(), planner + " maximum acceleration")
      .DerivedFrom("robot.a_max")
      .Number("alpha_max", alpha_max, "rad/s^2", Range::Positive(),
              planner + " maximum angular acceleration")
      .DerivedFrom("robot.alpha_max");
}

void RobotDescription::Validate() const { ValidateDeclared(*this, "robot"); }

std::string OptionsMarkdown(const std::vector<OptionField>& fields, const std::string& key_header) {
  auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string table = "| " + key_header + " | flag | type | unit | range | default | meaning |\n" +
                      "|---|---|---|---|---|---|---|\n";
  for (const auto& f : fields) {
    std::string range;
    if (f.real || f.integer) range = f.range.Text();
    for (size_t i = 0; i < f.choices.size(); ++i) range += (i ? ", " : "") + f.choices[i];
    const std::string value = f.real ? FormatValue(*f.real) : f.Value();
    table += "| `" + f.name + "` | `" + OptionFlag(f.name) + "` | " + f.Kind() + " | " + f.unit +
             " | " + cell(range) + " | " + value + " | " + cell(f.help) + " |\n";
  }
  return table;
}

std::string OptionFlag(const std::string& name) {
  std::string flag = "--" + name;
  std::replace(flag.begin() + 2, flag.end(), '_', '-');
  std::replace(flag.begin() + 2, flag.end(), '.', '-');
  return flag;
}

}  // namespace imaginav
