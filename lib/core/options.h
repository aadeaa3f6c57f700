// Helpers for Options::Validate(): each names the field, its value and the rule it breaks.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/geometry.h"

namespace imaginav {

// `owner` names where options come from, e.g. "laser options"; it becomes the error's file part.
void RequireFinite(const std::string& owner, const std::string& field, double v);
void RequirePositive(const std::string& owner, const std::string& field, double v);
void RequireNonNegative(const std::string& owner, const std::string& field, double v);
void RequireRange(const std::string& owner, const std::string& field, double v, double lo,
                  double hi);
// "expected a, b or c", and " (did you mean 'b'?)" where `value` is near one of them.
std::string ExpectedOneOf(const std::string& value, const std::vector<std::string>& choices);
// Throws ValidationError "expected a, b or c" unless `value` is one of `choices`.
void RequireOneOf(const std::string& owner, const std::string& field, const std::string& value,
                  const std::vector<std::string>& choices);
// The index of `value` in `choices` (an enum's names in the enum's order, so that the index is
// the value); throws as RequireOneOf does when it is none of them.
size_t ChoiceIndex(const std::string& owner, const std::string& field, const std::string& value,
                   const std::vector<std::string>& choices);
void RequireIntRange(const std::string& owner, const std::string& field, long long v, long long lo,
                     long long hi);

// The range of a declared number or integer: closed or open at each end; `nan_allowed` also
// admits NaN (a field whose NaN means "not overridden").
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;
  bool nan_allowed = false;
  static Range Closed(double lo, double hi) { return {lo, hi, false, false, false}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true, false}; }
  static Range AboveAtMost(double lo, double hi) { return {lo, hi, true, false, false}; }
  static Range Positive() { return {0.0, HUGE_VAL, true, false, false}; }
  static Range NonNegative() { return {0.0, HUGE_VAL, false, false, false}; }
  Range OrNan() const {
    Range r = *this;
    r.nan_allowed = true;
    return r;
  }
  bool Contains(double v) const;
  // "[0, 1]", "(0.5, 1)", "> 0", ">= 0", with " or NaN" where NaN is allowed.
  std::string Text() const;
};

// One declared option of a part (after OMPL's declareParam): its name, kind, unit, range or
// choices and help, with a pointer to the field. Exactly one of real, integer, boolean, text and
// the typed enum's accessors is set; a text with choices is an enum kept as its name.
struct OptionField {
  std::string name;  // within its table; nested groups are joined by '.'
  double* real = nullptr;
  int* integer = nullptr;
  bool* boolean = nullptr;
  std::string* text = nullptr;
  // A typed enum (OptionTable::Enum of an enum type): the index of its value in `choices`, and
  // the setter of the value of an index. Its name exists only here, at the edge.
  std::function<size_t()> choice_index;
  std::function<void(size_t)> set_choice_index;
  std::string unit;                  // "m", "s", "1/m", ... ; empty: none
  Range range;                       // real and integer
  std::vector<std::string> choices;  // an enum's; empty: any text
  std::string help;
  // Where the value comes from when the part is built from another option ("robot.radius"):
  // validated like the others but never set on its own. Empty: an option.
  std::string derived_from;

  const char* Kind() const;   // "number", "integer", "bool", "enum" or "text"
  std::string Value() const;  // the value as text (FormatDouble for numbers, true/false)
  bool Named() const { return text != nullptr || static_cast<bool>(choice_index); }
  // Sets a text or a typed enum from its name; false (nothing set) for a typed enum's unknown
  // name. Not for numbers, integers and bools.
  bool SetName(const std::string& value) const;
  // Throws ValidationError naming `owner`, the field, its value and the rule it breaks.
  void Check(const std::string& owner) const;
};

// The declared options of a part. A part declares each field once, in `void Declare(OptionTable&)`;
// its Validate(), the tools' flags, the experiment files' keys, the episode's hash and
// docs/options.md derive from the declarations.
class OptionTable {
 public:
  OptionTable& Number(std::string name, double& v, std::string unit, Range range, std::string help);
  OptionTable& Integer(std::string name, int& v, Range range, std::string help);
  OptionTable& Bool(std::string name, bool& v, std::string help);
  OptionTable& Enum(std::string name, std::string& v, std::vector<std::string> choices,
                    std::string help);
  // A typed enum: `names[i]` names the value E(i). Flags and YAML keys take the names; the field
  // holds the enum.
  template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
  OptionTable& Enum(std::string name, E& v, std::vector<std::string> names, std::string help) {
    OptionField f;
    f.name = std::move(name);
    f.choices = std::move(names);
    E* p = &v;
    f.choice_index = [p] { return static_cast<size_t>(*p); };
    f.set_choice_index = [p](size_t i) { *p = static_cast<E>(i); };
    f.help = std::move(help);
    fields_.push_back(std::move(f));
    return *this;
  }
  // Marks the last declared field as set from `source` (see OptionField::derived_from).
  OptionTable& DerivedFrom(std::string source);
  // The fields `part.Declare` declares, named "prefix.name" (as declared for an empty prefix).
  template <class Part>
  OptionTable& Group(const std::string& prefix, Part& part) {
    OptionTable sub;
    part.Declare(sub);
    for (OptionField& f : sub.fields_) {
      if (!prefix.empty()) f.name = prefix + "." + f.name;
      fields_.push_back(std::move(f));
    }
    return *this;
  }
  // Checks every field against its range or choices, in declaration order.
  void Validate(const std::string& owner) const;
  const std::vector<OptionField>& fields() const { return fields_; }
  std::vector<OptionField>& fields() { return fields_; }

 private:
  std::vector<OptionField> fields_;
};

// A Markdown table of declared fields: key (`key_header` names the column), flag, type, unit,
// range or choices, default and meaning, one row per field in declaration order.
std::string OptionsMarkdown(const std::vector<OptionField>& fields, const std::string& key_header);

// A declared option's flag: "--" and its name with '.' and '_' as '-' ("band.w_path" ->
// --band-w-path). Every tool names an option so, and so does docs/options.md.
std::string OptionFlag(const std::string& name);

// Checks the declared fields of `part` (ranges, choices), naming `owner`.
template <class Part>
void ValidateDeclared(const Part& part, const std::string& owner) {
  OptionTable t;
  const_cast<Part&>(part).Declare(t);  // Declare takes addresses only; nothing is written
  t.Validate(owner);
}

// "x,y,theta" -> Pose2; throws ValidationError naming `field`.
// Prints a warning naming radians when |theta| > 2 pi (degrees given by mistake).
Pose2 ParsePose(const std::string& text, const std::string& field);
// "x,y" -> Point2; throws ValidationError naming `field`.
Point2 ParsePoint(const std::string& text, const std::string& field);

}  // namespace imaginav
