// The published numbers of "Imagination-augmented Navigation Based on 2D Laser Sensor
// Observations" (arXiv 2206.05775), in one place: Table II (imagination pixels over the paper's
// three evaluation scenarios) and Table III (navigation means). Results tables show them beside
// ours as `paper:<agent>` or `paper:<model>` columns.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace imaginav::paper {

// Table III, per agent (none and the four U-Nets).
struct Navigation {
  double length;    // trajectory length [m]
  double duration;  // [s]
  double velocity;  // average velocity [m/s]
};
const Navigation* TableIII(const std::string& agent);  // null when the paper has no such agent

// Table II, per model: imagination pixels, and those inside and outside an object.
struct Imagination {
  double pixels, in_object, out_object;
};
const Imagination* TableII(const std::string& model);  // null when the paper has no such model

// Whether a map is one of the paper's three evaluation scenarios (scenario6-8, role test): the
// tables show the paper's columns only for experiments on those maps.
bool IsPaperTestMap(const std::string& name, const std::string& role);
// The paper's evaluation set: its three test maps, each once, and no other map. Its Table II
// pixel counts are sums over these three, so only such a set is compared with them.
bool IsPaperTestSet(const std::vector<std::pair<std::string, std::string>>& maps_and_roles);

}  // namespace imaginav::paper
