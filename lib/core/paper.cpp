#include "core/paper.h"

#include <algorithm>
#include <map>

namespace imaginav::paper {

const Navigation* TableIII(const std::string& agent) {
  static const std::map<std::string, Navigation> kTable = {{"unet60", {36.15, 245.33, 0.15}},
                                                           {"unet60ext", {29.29, 113.76, 0.26}},
                                                           {"unet100", {32.64, 245.4, 0.13}},
                                                           {"unet100ext", {27.97, 181.55, 0.15}},
                                                           {"none", {21.5, 84.38, 0.25}}};
  const auto it = kTable.find(agent);
  return it == kTable.end() ? nullptr : &it->second;
}

const Imagination* TableII(const std::string& model) {
  static const std::map<std::string, Imagination> kTable = {{"unet60", {32570, 23616, 8954}},
                                                            {"unet60ext", {36529, 24322, 12207}},
                                                            {"unet100", {32391, 21737, 10654}},
                                                            {"unet100ext", {37754, 26110, 11644}}};
  const auto it = kTable.find(model);
  return it == kTable.end() ? nullptr : &it->second;
}

bool IsPaperTestMap(const std::string& name, const std::string& role) {
  return role == "test" && (name == "scenario6" || name == "scenario7" || name == "scenario8");
}

bool IsPaperTestSet(const std::vector<std::pair<std::string, std::string>>& maps_and_roles) {
  std::vector<std::string> names;
  for (const auto& [name, role] : maps_and_roles) {
    if (!IsPaperTestMap(name, role)) return false;
    if (std::find(names.begin(), names.end(), name) != names.end()) return false;
    names.push_back(name);
  }
  return names.size() == 3;
}

}  // namespace imaginav::paper
