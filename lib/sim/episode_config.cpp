#include "sim/episode_config.h"

#include <algorithm>
#include <map>

#include "core/io.h"

namespace imaginav::sim {

std::vector<EpisodeField> EpisodeFields(EpisodeOptions& o) {
  auto r = [](std::string n, double& v, std::string h) {
    return EpisodeField{std::move(n), &v, nullptr, nullptr, nullptr, std::move(h)};
  };
  auto i = [](std::string n, int& v, std::string h) {
    return EpisodeField{std::move(n), nullptr, &v, nullptr, nullptr, std::move(h)};
  };
  auto s = [](std::string n, std::string& v, std::string h) {
    return EpisodeField{std::move(n), nullptr, nullptr, &v, nullptr, std::move(h)};
  };
  auto b = [](std::string n, bool& v, std::string h) {
    return EpisodeField{std::move(n), nullptr, nullptr, nullptr, &v, std::move(h)};
  };
  return {
      r("scan_rate", o.scan_rate, "scans per second"),
      r("imagination_rate", o.imagination_rate, "imaginations per second"),
      r("control_rate", o.control_rate, "control cycles per second"),
      i("substeps", o.substeps, "integration steps per control cycle"),
      r("timeout", o.timeout, "simulated seconds per episode"),
      r("goal_tolerance", o.goal_tolerance, "goal reached within [m]"),
      r("replan_period", o.replan_period, "global replanning period [s]"),
      r("no_path_timeout", o.no_path_timeout, "give up after this long without a path [s]"),
      r("progress_timeout", o.supervisor.progress_timeout,
        "give up without progress for this long [s]"),
      r("stall_timeout", o.supervisor.stall_timeout,
        "avoid the gap ahead after no progress for [s]"),
      r("avoid_radius", o.supervisor.avoid_radius, "radius of a keep-out zone [m]"),
      i("max_avoids", o.supervisor.max_avoids, "keep-out zones per goal"),
      r("local_size", o.local_size, "local costmap side [m]"),
      r("lookahead", o.lookahead, "local planner target distance along the global path [m]"),
      r("dilate_radius", o.agent.dilate_radius, "radius of the dilate agent [m]"),
      r("start_jitter_xy", o.start_jitter_xy,
        "start position jitter per axis, uniform in +-value, drawn from the seed [m]"),
      r("start_jitter_deg", o.start_jitter_deg,
        "start heading jitter, uniform in +-value, drawn from the seed [deg]"),
      r("observation.pose_noise", o.pose_noise,
        "memory agents: odometry drift of the poses the semantic memory is kept at, in metres and "
        "radians per metre driven (docs/agents.md); 0: exact odometry"),
      s("precision", o.precision,
        "network arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)"),
      s("postprocess", o.postprocess,
        "model agents' post-processing: calibrated (the model's), paper (the original code's: "
        "the object returns dilated 6 x 6, a 31 x 31 Gaussian of sigma 5 px, threshold 0.2; "
        "docs/training.md) or none (no mask, threshold 0.5)"),
      r("safety_horizon", o.supervisor.safety_horizon, "command safety check horizon [s]"),
      r("safety_margin", o.supervisor.safety_margin, "command safety margin [m]"),
      i("laser.beams", o.laser.beams, "laser beams"),
      r("laser.angle_min", o.laser.angle_min,
        "angle of the first beam from the heading [rad] (the original Flatland laser: -pi/2)"),
      r("laser.range_max", o.laser.range_max,
        "laser maximum range, also the fused map's clearing range [m]"),
      r("laser.noise_sigma", o.laser.noise_sigma, "laser range noise [m]"),
      r("robot.v_max", o.robot.v_max, "robot maximum speed, also the band's [m/s]"),
      r("robot.w_max", o.robot.w_max, "robot maximum turn rate, also the band's [rad/s]"),
      r("robot.a_max", o.robot.a_max, "robot maximum acceleration, also the band's [m/s^2]"),
      r("robot.alpha_max", o.robot.alpha_max,
        "robot maximum angular acceleration, also the band's [rad/s^2]"),
      r("robot.radius", o.robot.radius,
        "robot radius: collisions, inscribed radius, band footprint [m]"),
      r("fused.imagination_hit", o.fused.imagination_hit, "P(occ | imagined occupied)"),
      r("fused.imagination_miss", o.fused.imagination_miss, "P(occ | imagined free)"),
      r("costmap.inflation_radius", o.costmap.inflation_radius, "inflation radius [m]"),
      r("costmap.cost_scaling", o.costmap.cost_scaling, "inflation decay k [1/m]"),
      s("global_planner", o.global_planner,
        "global planner: astar (octile heuristic) or dijkstra (no heuristic, as move_base's "
        "NavFn)"),
      s("local_planner", o.local_planner,
        "local planner: band (timed elastic band) or dwa (dynamic window approach)"),
      r("astar.cost_weight", o.astar.cost_weight, "A* cost weight w"),
      b("astar.heuristic", o.astar.heuristic, "A* octile heuristic (false: Dijkstra)"),
      b("astar.smooth", o.astar.smooth,
        "shortcut the global path where the straight line is as cheap"),
      r("band.dt_ref", o.band.dt_ref, "band reference time step [s]"),
      r("band.dt_hysteresis", o.band.dt_hysteresis, "band time step hysteresis [s]"),
      i("band.min_poses", o.band.min_poses, "band poses at least"),
      i("band.max_poses", o.band.max_poses, "band poses at most"),
      r("band.w_velocity", o.band.w_velocity, "band weight: velocity limit"),
      r("band.w_angular_velocity", o.band.w_angular_velocity,
        "band weight: angular velocity limit"),
      r("band.w_acceleration", o.band.w_acceleration, "band weight: acceleration limit"),
      r("band.w_angular_acceleration", o.band.w_angular_acceleration,
        "band weight: angular acceleration limit"),
      r("band.w_nonholonomic", o.band.w_nonholonomic, "band weight: non-holonomic kinematics"),
      r("band.w_forward", o.band.w_forward, "band weight: forward drive"),
      r("band.w_obstacle", o.band.w_obstacle, "band weight: minimum obstacle distance"),
      r("band.w_inflation", o.band.w_inflation, "band weight: inflation distance"),
      r("band.w_path", o.band.w_path, "band weight: following the global path"),
      r("band.w_time", o.band.w_time, "band weight: time optimality"),
      i("band.feasibility_poses", o.band.feasibility_poses,
        "band poses checked against the costmap"),
      r("dwa.sim_time", o.dwa.sim_time, "DWA: trajectory simulation time [s]"),
      r("dwa.sim_granularity", o.dwa.sim_granularity, "DWA: simulation step at most [m]"),
      i("dwa.vx_samples", o.dwa.vx_samples, "DWA: linear velocity samples"),
      i("dwa.vth_samples", o.dwa.vth_samples, "DWA: angular velocity samples"),
      r("dwa.path_distance_bias", o.dwa.path_distance_bias,
        "DWA weight: distance to the global path [1/m]"),
      r("dwa.goal_distance_bias", o.dwa.goal_distance_bias,
        "DWA weight: distance to the local goal [1/m]"),
      r("dwa.occdist_scale", o.dwa.occdist_scale, "DWA weight: inflated obstacle cost"),
      r("dwa.forward_point_distance", o.dwa.forward_point_distance,
        "DWA: the scored point ahead of a trajectory's end [m]"),
      r("band.min_obstacle_dist", o.band.min_obstacle_dist, "band obstacle distance [m]"),
      r("band.inflation_dist", o.band.inflation_dist, "band inflation distance [m]"),
      i("band.outer_iterations", o.band.outer_iterations, "band outer iterations"),
      i("band.inner_iterations", o.band.inner_iterations, "band solver iterations"),
      s("band.line_search", o.band.line_search,
        "band: Ceres' line search along each step: bisection, cubic (Ceres' default, the "
        "band before docs/performance.md) or none"),
  };
}

namespace {

void Apply(const YamlReader& node, const std::string& prefix, std::vector<EpisodeField>& fields) {
  std::vector<std::string> allowed;
  std::map<std::string, bool> groups;
  for (const auto& f : fields) {
    if (f.name.rfind(prefix, 0) != 0) continue;
    const std::string rest = f.name.substr(prefix.size());
    const size_t dot = rest.find('.');
    const std::string key = dot == std::string::npos ? rest : rest.substr(0, dot);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) allowed.push_back(key);
    groups[key] = dot != std::string::npos;
    if (dot != std::string::npos) allowed.push_back(rest);  // a dotted key: "band.w_path"
  }
  node.RequireKnownKeys(allowed);
  for (const std::string& key : node.Keys()) {
    const YamlReader v = node[key];
    if (key.find('.') == std::string::npos && groups[key]) {
      Apply(v.RequireMap(), prefix + key + ".", fields);
      continue;
    }
    for (auto& f : fields)
      if (f.name == prefix + key) {
        if (f.real) *f.real = v.AsDouble();
        if (f.text) *f.text = v.AsString();
        if (f.boolean) *f.boolean = v.AsBool();
        if (f.integer) {
          const long long x = v.AsInt();
          if (x < -1000000000LL || x > 1000000000LL) v.Fail("integer out of range");
          *f.integer = static_cast<int>(x);
        }
      }
  }
}

}  // namespace

void ApplyEpisodeYaml(const YamlReader& node, EpisodeOptions& o) {
  std::vector<EpisodeField> fields = EpisodeFields(o);
  Apply(node.RequireMap(), "", fields);
}

std::string EpisodeOptionsText(const EpisodeOptions& o) {
  EpisodeOptions copy = o;
  copy.precision =  // as resolved on this machine, like Resolve()
      imagination::PrecisionName(imagination::ParsePrecision(copy.precision, "precision"));
  std::vector<EpisodeField> fields = EpisodeFields(copy);
  std::sort(fields.begin(), fields.end(),
            [](const EpisodeField& a, const EpisodeField& b) { return a.name < b.name; });
  std::string text;
  for (const auto& f : fields) text += f.name + ": " + FieldText(f) + "\n";
  return text;
}

std::string EpisodeOptionsTable() {
  EpisodeOptions o;
  std::string table =
      "| experiment key (`episode:`) | flag | type | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : EpisodeFields(o)) {
    const std::string flag = FlagName(f);
    const char* type = f.real ? "float" : f.integer ? "int" : f.boolean ? "bool" : "text";
    std::string value = f.real ? FormatValue(*f.real) : FieldText(f), help;
    for (char c : f.help) help += c == '|' ? std::string("\\|") : std::string(1, c);
    table +=
        "| `" + f.name + "` | `" + flag + "` | " + type + " | " + value + " | " + help + " |\n";
  }
  return table;
}

std::string FlagName(const EpisodeField& f) {
  std::string flag = "--" + f.name;
  std::replace(flag.begin() + 2, flag.end(), '_', '-');
  std::replace(flag.begin() + 2, flag.end(), '.', '-');
  return flag;
}

std::string FieldText(const EpisodeField& f) {
  if (f.real) return FormatDouble(*f.real);
  if (f.text) return *f.text;
  if (f.boolean) return *f.boolean ? "true" : "false";
  return std::to_string(static_cast<long long>(*f.integer));
}

std::vector<std::string> EpisodeOptionsDiff(const EpisodeOptions& base, const EpisodeOptions& o) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < text.size()) {
      const size_t end = text.find('\n', start);
      out.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    return out;
  };
  const std::vector<std::string> a = lines(EpisodeOptionsText(base)),
                                 b = lines(EpisodeOptionsText(o));
  std::vector<std::string> diff;
  for (size_t i = 0; i < b.size(); ++i)
    if (i >= a.size() || a[i] != b[i]) diff.push_back(b[i]);
  return diff;
}

}  // namespace imaginav::sim
