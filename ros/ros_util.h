// What the two ROS programs share: typed private parameters that fail with one line naming the
// parameter, and the project's grids as nav_msgs/OccupancyGrid messages.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/grid2d.h"
#include "core/options.h"
#include "imagination/agent.h"

namespace imaginav::rosutil {

// The private parameters a program has asked for through Param, in order.
inline std::vector<std::string>& AskedParams() {
  static std::vector<std::string> names;
  return names;
}

// Throws ValidationError naming the first private parameter of `nh` set on the parameter server
// that the program never asked for (`_modle:=...`), with the nearest known one: a typo is an
// error, not a silent default. Call it after the last Param.
inline void RefuseUnknownParams(const ros::NodeHandle& nh) {
  std::vector<std::string> all;
  if (!ros::param::getParamNames(all)) return;
  const std::string prefix = nh.getNamespace() + "/";
  for (const std::string& full : all) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string rest = full.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('/'));
    const auto& known = AskedParams();
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw ValidationError("parameter", "~" + name, "",
                            "unknown private parameter" + DidYouMean(name, known));
  }
}

// Reads private parameter `name` into `value` when it is set; leaves `value` otherwise. Throws
// ValidationError naming ~name when it has another type (a double also takes an integer).
template <typename T>
void Param(const ros::NodeHandle& nh, const std::string& name, T& value) {
  if (std::find(AskedParams().begin(), AskedParams().end(), name) == AskedParams().end())
    AskedParams().push_back(name);
  if (!nh.hasParam(name)) return;
  XmlRpc::XmlRpcValue v;
  nh.getParam(name, v);
  const auto type = v.getType();
  auto fail = [&](const char* what) {
    std::string text;
    switch (type) {
      case XmlRpc::XmlRpcValue::TypeInt:
        text = std::to_string(static_cast<int>(v));
        break;
      case XmlRpc::XmlRpcValue::TypeDouble:
        text = FormatValue(static_cast<double>(v));
        break;
      case XmlRpc::XmlRpcValue::TypeBoolean:
        text = static_cast<bool>(v) ? "true" : "false";
        break;
      case XmlRpc::XmlRpcValue::TypeString:
        text = static_cast<std::string>(v);
        break;
      default:
        text = v.toXml();
    }
    throw ValidationError("parameter", "~" + name, text, std::string("must be ") + what);
  };
  if constexpr (std::is_same_v<T, std::string>) {
    if (type != XmlRpc::XmlRpcValue::TypeString) fail("a string");
    value = static_cast<std::string>(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (type != XmlRpc::XmlRpcValue::TypeBoolean) fail("true or false");
    value = static_cast<bool>(v);
  } else if constexpr (std::is_integral_v<T>) {
    if (type != XmlRpc::XmlRpcValue::TypeInt) fail("an integer");
    value = static_cast<int>(v);
  } else {
    if (type == XmlRpc::XmlRpcValue::TypeInt)
      value = static_cast<int>(v);
    else if (type == XmlRpc::XmlRpcValue::TypeDouble)
      value = static_cast<double>(v);
    else
      fail("a number");
  }
}

// Reads the declared field `f` (core/options.h) from the private parameter `param` (the field's
// name by default) with the field's kind, and checks it against its range or choices, naming
// ~param: a node's parameters come from the same declarations as the tools' flags.
inline void ParamField(const ros::NodeHandle& nh, const OptionField& f, std::string param = "") {
  if (param.empty()) param = f.name;
  if (f.real) Param(nh, param, *f.real);
  if (f.integer) Param(nh, param, *f.integer);
  if (f.boolean) Param(nh, param, *f.boolean);
  if (f.Named()) {
    std::string name = f.Value();
    Param(nh, param, name);
    if (!f.SetName(name)) RequireOneOf("parameter", "~" + param, name, f.choices);
  }
  try {
    f.Check("parameter");
  } catch (const InputError& e) {
    throw ValidationError("parameter", "~" + param, e.value(), e.reason());
  }
}

// Every field of `fields` as ParamField reads it; `param_of` renames a field's parameter.
inline void ParamFields(const ros::NodeHandle& nh, const std::vector<OptionField>& fields,
                        const std::map<std::string, std::string>& param_of = {}) {
  for (const OptionField& f : fields) {
    const auto it = param_of.find(f.name);
    ParamField(nh, f, it == param_of.end() ? f.name : it->second);
  }
}

// One line per field for a node's --help: "  ~name  meaning; range or choices [default]".
inline std::string ParamHelp(const std::vector<OptionField>& fields) {
  std::string text;
  for (const OptionField& f : fields) {
    std::string rule;
    if (f.real || f.integer) rule = "; " + f.range.Text();
    for (size_t i = 0; i < f.choices.size(); ++i)
      rule += (i == 0 ? ": " : i + 1 == f.choices.size() ? " or " : ", ") + f.choices[i];
    text += "  ~" + f.name + std::string(f.name.size() < 12 ? 12 - f.name.size() : 1, ' ') +
            f.help + rule + " [" + f.Value() + "]\n";
  }
  return text;
}

// "~a, ~b, ..." of `fields` (renamed by `param_of`), for a node's --help.
inline std::string ParamList(const std::vector<OptionField>& fields,
                             const std::map<std::string, std::string>& param_of = {}) {
  std::string list;
  for (const OptionField& f : fields) {
    const auto it = param_of.find(f.name);
    list += (list.empty() ? "~" : ", ~") + (it == param_of.end() ? f.name : it->second);
  }
  return list;
}

// An occupancy message over `geometry`'s cells (row 0 at the bottom, as the grids), in `frame`.
inline nav_msgs::OccupancyGrid OccupancyMsg(const Grid8& geometry, std::vector<signed char> cells,
                                            const ros::Time& stamp, const std::string& frame) {
  nav_msgs::OccupancyGrid g;
  g.header.stamp = stamp;
  g.header.frame_id = frame;
  g.info.map_load_time = stamp;
  g.info.resolution = static_cast<float>(geometry.resolution());
  g.info.width = static_cast<unsigned>(geometry.width());
  g.info.height = static_cast<unsigned>(geometry.height());
  g.info.origin.position.x = geometry.origin().x();
  g.info.origin.position.y = geometry.origin().y();
  g.info.origin.orientation.w = 1.0;
  g.data.assign(cells.begin(), cells.end());
  return g;
}

// The imagination window: 100 imagined, 0 free under the mask, -1 where the mask is 0.
inline nav_msgs::OccupancyGrid ImaginationGrid(const imagination::ImaginationWindow& w,
                                               const ros::Time& stamp, const std::string& frame) {
  return OccupancyMsg(w.occupied, imagination::ImaginationOccupancy(w), stamp, frame);
}

// The mask, 0 to 100.
inline nav_msgs::OccupancyGrid MaskGrid(const imagination::ImaginationWindow& w,
                                        const ros::Time& stamp, const std::string& frame) {
  std::vector<signed char> v(w.mask.size());
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = static_cast<signed char>(std::lround(100.0 * std::clamp(w.mask.data()[i], 0.f, 1.f)));
  return OccupancyMsg(w.occupied, std::move(v), stamp, frame);
}

}  // namespace imaginav::rosutil
