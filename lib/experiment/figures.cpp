#include "experiment/figures.h"

#include <cmath>
#include <set>

#include "core/gnuplot.h"
#include "experiment/report.h"
#include "imagination/figure.h"
#include "sim/figure.h"
#include "world/render.h"

namespace imaginav::experiment {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string AgentColorText(const std::string& agent) {
  const cv::Scalar c = sim::AgentColor(agent);
  return GnuplotColor(c[0], c[1], c[2]);
}

const sim::Metric* FindMetric(const std::string& column) {
  for (const auto& m : sim::EpisodeMetrics())
    if (m.column == column) return &m;
  return nullptr;
}

}  // namespace

const std::vector<std::string>& BoxPlotMetrics() {
  static const std::vector<std::string> metrics = {
      "path_length_m",      "duration_s", "avg_velocity_mps",
      "under_object_share", "spl",        "min_clearance_m",
      "safety_share_0.1",   "jerk_rms",   "curvature_mean",
      "fallback_s"};
  return metrics;
}

void AddBoxPlots(OutputSet& out, const std::vector<std::string>& agents,
                 const std::vector<EpisodeRow>& rows) {
  for (const auto& column : BoxPlotMetrics()) {
    const sim::Metric* m = FindMetric(column);
    if (!m) continue;
    GnuplotFigure f;
    f.name = "box_" + column;
    std::string data = "# " + column + " per episode, one block per agent (gnuplot index " + "0.." +
                       std::to_string(agents.size() - 1) + ")\n";
    size_t most = 0;
    for (size_t i = 0; i < agents.size(); ++i) {
      data += (i ? "\n\n" : "") + std::string("# ") + agents[i] + "\n";
      size_t n = 0;
      for (const auto& r : rows)
        if (r.cells[2] == agents[i]) {
          const double v = r.Get(column);
          if (std::isnan(v)) continue;
          data += Num(v) + "\n";
          ++n;
        }
      most = std::max(most, n);
    }
    f.data[f.name + ".dat"] = data;
    const std::string unit = m->unit.empty() || m->unit == "0/1" ? "" : " [" + m->unit + "]";
    std::string s =
        "set title " +
        GnuplotQuote(column + " per episode (" + std::to_string(most) + " episodes per agent)") +
        "\nset ylabel " + GnuplotQuote(column + unit) +
        "\nset style fill solid 0.35 border -1\nset style boxplot outliers "
        "pointtype 7\nset pointsize 0.5\nset boxwidth 0.5\nset grid ytics\nunset key\n"
        "set xrange [0.4:" +
        Num(static_cast<double>(agents.size()) + 0.6) + "]\nset xtics (";
    for (size_t i = 0; i < agents.size(); ++i)
      s += (i ? ", " : "") + GnuplotQuote(agents[i]) + " " + std::to_string(i + 1);
    s += ") rotate by -30\nplot \\\n";
    for (size_t i = 0; i < agents.size(); ++i)
      s += "  " + GnuplotQuote(f.name + ".dat") + " index " + std::to_string(i) + " using (" +
           std::to_string(i + 1) + "):1 with boxplot lc rgb " +
           GnuplotQuote(AgentColorText(agents[i])) + (i + 1 < agents.size() ? ", \\\n" : "\n");
    f.script = s;
    f.width = 800;
    f.height = 480;
    AddGnuplotFigure(out, "figures", f);
  }
}

void AddPathFigure(OutputSet& out, const world::Map& map, const std::vector<std::string>& agents,
                   const std::vector<AgentTrajectory>& trajectories) {
  const std::string name = "paths_" + map.name();
  const double ppm = 20.0;
  const world::View view{map.extent(), ppm};
  GnuplotFigure f;
  f.name = name;
  f.data[name + "_map.png"] = [&] {
    const Bytes png = EncodePng(world::RenderMap(map, view, false));
    return std::string(png.begin(), png.end());
  }();
  unsigned long long seed = 0;
  for (const auto& t : trajectories) seed = seed == 0 ? t.seed : std::min(seed, t.seed);
  // Positions every 10 cm of travel (and wherever the robot goes under or out from an object):
  // x, y, under; one blank line between episodes, two between agents (gnuplot index).
  std::string paths = "# x [m], y [m], under an object (0/1); seed " + std::to_string(seed) +
                      "; one block per agent, one blank line between paths\n";
  std::string under = "# x [m], y [m] of the stretches driven under an object\n";
  std::vector<std::string> drawn;
  for (const auto& a : agents) {
    bool any = false;
    for (const auto& t : trajectories) {
      if (t.agent != a || t.seed != seed || t.samples.empty()) continue;
      if (!any) paths += (drawn.empty() ? "" : "\n\n") + std::string("# ") + a + "\n";
      any = true;
      Point2 last(HUGE_VAL, HUGE_VAL);
      bool was_under = false;
      for (size_t i = 0; i < t.samples.size(); ++i) {
        const auto& s = t.samples[i];
        const bool keep = i == 0 || i + 1 == t.samples.size() ||
                          (s.pose.position() - last).norm() >= 0.1 || s.under_object != was_under;
        if (s.under_object) under += Num(s.pose.x) + " " + Num(s.pose.y) + "\n";
        if (!s.under_object && was_under) under += "\n";
        was_under = s.under_object;
        if (!keep) continue;
        last = s.pose.position();
        paths += Num(s.pose.x) + " " + Num(s.pose.y) + " " + (s.under_object ? "1" : "0") + "\n";
      }
      paths += "\n";
      under += "\n";
    }
    if (any) drawn.push_back(a);
  }
  f.data[name + ".dat"] = paths;
  f.data[name + "_under.dat"] = under + "0 0\n";  // never empty: gnuplot refuses an empty file
  // The marks of the paths drawn (every path of the map when none ran yet).
  std::set<std::string> ran;
  for (const auto& t : trajectories) ran.insert(t.path);
  std::string marks = "# x [m], y [m], path; block 0 the starts, block 1 the goals\n";
  for (const auto& p : map.paths())
    if (ran.empty() || ran.count(p.name))
      marks += Num(p.start.x) + " " + Num(p.start.y) + " " + p.name + "\n";
  marks += "\n\n";
  for (const auto& p : map.paths())
    if (ran.empty() || ran.count(p.name))
      for (const auto& g : p.goals) marks += Num(g.x()) + " " + Num(g.y()) + " " + p.name + "\n";
  f.data[name + "_marks.dat"] = marks;
  const Box2& box = map.extent();
  const double d = 1.0 / ppm;
  std::string s =
      "set title " +
      GnuplotQuote(map.name() + ": the trajectories of seed " + std::to_string(seed) +
                   " (red: under an object)") +
      "\nset size ratio -1\nset xrange [" + Num(box.min.x()) + ":" + Num(box.max.x()) +
      "]\nset yrange [" + Num(box.min.y()) + ":" + Num(box.max.y()) +
      "]\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset key outside right top box opaque\n"
      "set grid front lc rgb '#bbbbbb'\nplot " +
      GnuplotQuote(name + "_map.png") + " binary filetype=png dx=" + Num(d) + " dy=" + Num(d) +
      " origin=(" + Num(box.min.x() + d / 2) + "," + Num(box.min.y() + d / 2) +
      ") with rgbimage notitle, \\\n  " + GnuplotQuote(name + "_under.dat") +
      " using 1:2 every ::0::0 with points pt -1 notitle, \\\n  " +
      GnuplotQuote(name + "_under.dat") +
      " using 1:2 with lines lw 6 lc rgb '#e60000' title 'under an object'";
  for (size_t i = 0; i < drawn.size(); ++i)
    s += ", \\\n  " + GnuplotQuote(name + ".dat") + " index " + std::to_string(i) +
         " using 1:2 with lines lw 1.5 lc rgb " + GnuplotQuote(AgentColorText(drawn[i])) +
         " title " + GnuplotQuote(drawn[i]);
  s += ", \\\n  " + GnuplotQuote(name + "_marks.dat") +
       " index 0 using 1:2 with points pt 5 ps 1.4 lc rgb '#000000' title 'start', \\\n  " +
       GnuplotQuote(name + "_marks.dat") +
       " index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#d08000' title 'goal'\n";
  f.script = s;
  const double aspect = (box.max.y() - box.min.y()) / std::max(1e-9, box.max.x() - box.min.x());
  f.width = 1100;
  f.height = std::max(400, static_cast<int>(std::lround(800 * aspect)) + 120);
  AddGnuplotFigure(out, "figures", f);
}

void AddImaginationFigure(OutputSet& out, const std::string& map, const cv::Mat& panels) {
  if (panels.empty()) return;
  GnuplotFigure f;
  f.name = "imagination_" + map;
  const Bytes png = EncodePng(panels);
  f.data[f.name + "_panels.png"] = std::string(png.begin(), png.end());
  auto color = [](const cv::Vec3b& c) { return GnuplotQuote(GnuplotColor(c[0], c[1], c[2])); };
  f.script = "set title " +
             GnuplotQuote(map + ": each model's imagination over its own truth, one pose") +
             "\nset size ratio -1\nunset xtics\nunset ytics\nunset border\nset xrange [0:" +
             std::to_string(panels.cols) + "]\nset yrange [0:" + std::to_string(panels.rows) +
             "]\nset key below horizontal\nset style fill solid 1.0\nplot " +
             GnuplotQuote(f.name + "_panels.png") +
             " binary filetype=png with rgbimage notitle, \\\n  keyentry with boxes lc rgb " +
             color(imagination::kOverlayBoth) +
             " title 'imagined, in the truth', \\\n  keyentry with boxes lc rgb " +
             color(imagination::kOverlayFalse) +
             " title 'imagined, not in the truth (false positive)', \\\n  keyentry with boxes "
             "lc rgb " +
             color(imagination::kOverlayMissed) + " title 'in the truth, missed'\n";
  f.width = std::max(600, panels.cols + 80);
  f.height = panels.rows + 140;
  AddGnuplotFigure(out, "figures", f);
}

}  // namespace imaginav::experiment
