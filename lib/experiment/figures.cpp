#include "experiment/figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/gnuplot.h"
#include "experiment/report.h"
#include "experiment/stats.h"
#include "imagination/figure.h"
#include "sim/figure.h"
#include "world/render.h"

namespace imaginav::experiment {

namespace {

std::string Num(double v) { return FigureNumber(v); }
std::string AgentColorText(const std::string& agent) { return AgentGnuplotColor(agent); }

const sim::Metric* FindMetric(const std::string& column) {
  for (const auto& m : sim::EpisodeMetrics())
    if (m.column == column) return &m;
  return nullptr;
}

}  // namespace

bool Drawable(double v) { return std::isfinite(v) && std::fabs(v) <= 1e12; }

std::string FigureNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string AgentGnuplotColor(const std::string& agent) {
  const cv::Scalar c = sim::AgentColor(agent);
  return GnuplotColor(c[0], c[1], c[2]);
}

std::string MapImageLine(const std::string& image, const Point2& origin, double pixel) {
  return "# map image " + image + ": origin " + Num(origin.x()) + " " + Num(origin.y()) +
         ", pixel " + Num(pixel) + " m\n";
}

double EpisodeJitter(const std::vector<std::string>& key, double width) {
  std::uint64_t h = 1469598103934665603ULL;
  for (size_t c = 0; c < 4 && c < key.size(); ++c) h = Fnv1a64(key[c].data(), key[c].size(), h);
  return (static_cast<double>(h % 1000) / 999.0 - 0.5) * width;
}

std::string BoxAxes(const std::string& column, const std::string& subtitle,
                    const std::vector<std::string>& slots, double box_width, double lo, double hi) {
  std::string s =
      "set title " + GnuplotLines({MetricAxisLabel(column) + " per episode", subtitle}) +
      "\nset ylabel " + GnuplotQuote(MetricAxisLabel(column)) +
      "\nset style boxplot nooutliers\nset boxwidth " + Num(box_width) +
      "\nset grid ytics\nunset key\n" +
      // One value everywhere (a metric at 0 for every episode): a range around it.
      (lo == hi ? "set yrange [" + Num(lo - 1) + ":" + Num(hi + 1) + "]\n" : "") +
      "set xrange [0.4:" + Num(static_cast<double>(slots.size()) + 0.6) + "]\nset xtics (";
  for (size_t i = 0; i < slots.size(); ++i)
    s += (i ? ", " : "") + GnuplotQuote(slots[i]) + " " + std::to_string(i + 1);
  return s + ") rotate by -30\n";
}

std::string MetricAxisLabel(const std::string& column) {
  const sim::Metric* m = FindMetric(column);
  const std::string text = m && !m->shown.label.empty() ? m->shown.label : column;
  const bool unit = m && !m->unit.empty() && m->unit != "0/1" && m->unit != "1";
  return text + (unit ? " [" + m->unit + "]" : "");
}

void AddBoxPlots(OutputSet& out, const std::vector<std::string>& agents,
                 const std::vector<EpisodeRow>& rows, const std::vector<StatsRow>& stats) {
  for (const auto& column : sim::BoxPlotMetrics()) {
    const sim::Metric* m = FindMetric(column);
    if (!m) continue;
    GnuplotFigure f;
    f.name = "box_" + column;
    // Block i (gnuplot index i): agent i's episodes as x (the agent's slot, jittered), value.
    std::string data = "# " + column +
                       " per episode: x (agent slot + jitter), value; one block "
                       "per agent (gnuplot index 0.." +
                       std::to_string(agents.size() - 1) + ")\n";
    std::string means =
        "# agent slot (beside its box), mean, 95 % path-clustered interval low, high, n\n";
    std::vector<size_t> counts;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < agents.size(); ++i) {
      data += (i ? "\n\n" : "") + std::string("# ") + agents[i] + "\n";
      size_t n = 0;
      for (const auto& r : rows)
        if (r.cells[2] == agents[i]) {
          const double v = r.Get(column);
          if (!Drawable(v)) continue;
          const double jitter = EpisodeJitter(r.cells, 0.36);
          data += Num(static_cast<double>(i + 1) + jitter) + " " + Num(v) + "\n";
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          ++n;
        }
      counts.push_back(n);
      for (const auto& st : stats)
        if (st.metric == column && st.agent == agents[i] && st.vs.empty() && Drawable(st.mean))
          means += Num(static_cast<double>(i + 1) + 0.34) + " " + Num(st.mean) + " " +
                   Num(Drawable(st.ci_low) ? st.ci_low : st.mean) + " " +
                   Num(Drawable(st.ci_high) ? st.ci_high : st.mean) + " " + std::to_string(st.n) +
                   "\n";
    }
    // A metric no episode has a drawable value of (min_clearance_m is inf in a room without
    // walls or objects) gets no figure; its tables hold the values.
    if (std::all_of(counts.begin(), counts.end(), [](size_t n) { return n == 0; })) continue;
    f.data[f.name + ".dat"] = data;
    f.data[f.name + "_mean.dat"] = means;
    std::vector<std::string> slots;
    for (size_t i = 0; i < agents.size(); ++i)
      slots.push_back(agents[i] + " (n " + std::to_string(counts[i]) + ")");
    std::string s =
        "set style fill solid 0.25 border -1\n" +
        BoxAxes(column,
                "box: quartiles (from 5 episodes); dots: episodes; diamond and bar: the mean "
                "and its 95 % interval (resampling paths)",
                slots, 0.5, lo, hi) +
        "plot \\\n";
    for (size_t i = 0; i < agents.size(); ++i) {
      if (counts[i] == 0) continue;
      const std::string color = GnuplotQuote(AgentColorText(agents[i]));
      const std::string block = GnuplotQuote(f.name + ".dat") + " index " + std::to_string(i);
      // Below 5 episodes quartiles mean little and the box collapses: the points alone.
      if (counts[i] >= 5)
        s += "  " + block + " using (" + std::to_string(i + 1) + "):2 with boxplot lc rgb " +
             color + ", \\\n";
      s += "  " + block + " using 1:2 with points pt " +
           std::to_string(sim::AgentMarker(agents[i])) + " ps 0.5 lc rgb " + color + ", \\\n";
    }
    s += "  " + GnuplotQuote(f.name + "_mean.dat") +
         " using 1:2:3:4 with yerrorbars pt 12 ps 1.6 lw 1.5 lc rgb '#000000'\n";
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
  unsigned long long first = 0;  // the smallest seed: drawn bold
  for (const auto& t : trajectories) first = first == 0 ? t.seed : std::min(first, t.seed);
  // Positions every 10 cm of travel (and wherever the robot goes under or out from an object):
  // x, y; one blank line between episodes, two between agents (gnuplot index). The first seed's
  // episodes in NAME.dat, the other seeds' in NAME_seeds.dat, the stretches under an object of
  // every episode in NAME_under.dat.
  const double d = 1.0 / ppm;
  const Box2& full = map.extent();
  std::string bold = "# x [m], y [m]; seed " + std::to_string(first) +
                     "; one block per agent, one blank line between paths\n" +
                     MapImageLine(name + "_map.png", full.min + Point2(d / 2, d / 2), d);
  std::string thin = "# x [m], y [m]; the other seeds; one block per agent\n";
  std::string under = "# x [m], y [m] of the stretches driven under an object, every seed\n";
  Box2 box{Point2(HUGE_VAL, HUGE_VAL), Point2(-HUGE_VAL, -HUGE_VAL)};
  auto grow = [&](const Point2& p) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  };
  struct Drawn {
    std::string agent;
    size_t episodes = 0, under = 0;
    bool other_seeds = false;  // NAME_seeds.dat has points of this agent
  };
  std::vector<Drawn> drawn;
  for (const auto& a : agents) {
    Drawn d{a};
    std::string b, t;
    for (const auto& tr : trajectories) {
      if (tr.agent != a || tr.samples.empty()) continue;
      ++d.episodes;
      std::string& dst = tr.seed == first ? b : t;
      Point2 last(HUGE_VAL, HUGE_VAL);
      bool was_under = false, any_under = false;
      for (size_t i = 0; i < tr.samples.size(); ++i) {
        const auto& s = tr.samples[i];
        grow(s.pose.position());
        const bool keep = i == 0 || i + 1 == tr.samples.size() ||
                          (s.pose.position() - last).norm() >= 0.1 || s.under_object != was_under;
        if (s.under_object) under += Num(s.pose.x) + " " + Num(s.pose.y) + "\n";
        if (!s.under_object && was_under) under += "\n";
        any_under = any_under || s.under_object;
        was_under = s.under_object;
        if (!keep) continue;
        last = s.pose.position();
        dst += Num(s.pose.x) + " " + Num(s.pose.y) + "\n";
      }
      dst += "\n";
      under += "\n";
      d.under += any_under ? 1 : 0;
    }
    if (d.episodes == 0) continue;
    d.other_seeds = !t.empty();
    const bool sep = !drawn.empty();
    bold += (sep ? "\n\n" : "") + std::string("# ") + a + "\n" + (b.empty() ? "\n" : b);
    thin += (sep ? "\n\n" : "") + std::string("# ") + a + "\n" + (t.empty() ? "\n" : t);
    drawn.push_back(d);
  }
  f.data[name + ".dat"] = bold;
  f.data[name + "_seeds.dat"] = thin;
  f.data[name + "_under.dat"] = under + "0 0\n";  // never empty: gnuplot refuses an empty file
  // The marks of the paths drawn (every path of the map when none ran yet), start labelled.
  std::set<std::string> ran;
  for (const auto& t : trajectories) ran.insert(t.path);
  std::string marks = "# x [m], y [m], path; block 0 the starts, block 1 the goals\n";
  std::string labels;
  for (const auto& p : map.paths())
    if (ran.empty() || ran.count(p.name)) {
      marks += Num(p.start.x) + " " + Num(p.start.y) + " " + p.name + "\n";
      grow(p.start.position());
      labels += "set label " + GnuplotQuote(p.name) + " at " + Num(p.start.x) + "," +
                Num(p.start.y) + " offset char 0.8,0.8 front font ',11'\n";
    }
  marks += "\n\n";
  for (const auto& p : map.paths())
    if (ran.empty() || ran.count(p.name))
      for (const auto& g : p.goals) {
        marks += Num(g.x()) + " " + Num(g.y()) + " " + p.name + "\n";
        grow(g);
      }
  f.data[name + "_marks.dat"] = marks;
  // The plot shows what was driven and marked, 0.8 m around it, within the map.
  const Box2& extent = map.extent();
  if (!(box.max.x() > box.min.x() && box.max.y() > box.min.y())) box = extent;
  box.min = (box.min - Point2(0.8, 0.8)).cwiseMax(extent.min);
  box.max = (box.max + Point2(0.8, 0.8)).cwiseMin(extent.max);
  std::string s =
      "set title " +
      GnuplotLines({map.name() + ": every trajectory of every agent",
                    "seed " + std::to_string(first) +
                        " bold with the agent's marker, the other seeds thin; highlighted where "
                        "the robot was under an object"}) +
      "\nset size ratio -1\nset xrange [" + Num(box.min.x()) + ":" + Num(box.max.x()) +
      "]\nset yrange [" + Num(box.min.y()) + ":" + Num(box.max.y()) +
      "]\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset key outside top center horizontal box "
      "opaque maxrows 3\n"
      "set grid front lc rgb '#bbbbbb'\n" +
      labels + "plot " + GnuplotQuote(name + "_map.png") + " binary filetype=png dx=" + Num(d) +
      " dy=" + Num(d) + " origin=(" + Num(full.min.x() + d / 2) + "," + Num(full.min.y() + d / 2) +
      ") with rgbimage notitle, \\\n  " + GnuplotQuote(name + "_under.dat") +
      " using 1:2 every ::0::0 with points pt -1 notitle, \\\n  " +
      GnuplotQuote(name + "_under.dat") +
      " using 1:2 with lines lw 9 lc rgb '#60F0E442' title 'under an object'";
  for (size_t i = 0; i < drawn.size(); ++i) {
    const std::string color = GnuplotQuote(AgentColorText(drawn[i].agent));
    const std::string index = " index " + std::to_string(i);
    if (drawn[i].other_seeds)
      s += ", \\\n  " + GnuplotQuote(name + "_seeds.dat") + index +
           " using 1:2 with lines lw 0.6 lc rgb " + color + " notitle";
    s += ", \\\n  " + GnuplotQuote(name + ".dat") + index + " using 1:2 with linespoints lw 2 pt " +
         std::to_string(sim::AgentMarker(drawn[i].agent)) + " pi 12 ps 0.9 lc rgb " + color +
         " title " +
         GnuplotQuote(drawn[i].agent + " (under an object in " + std::to_string(drawn[i].under) +
                      " of " + std::to_string(drawn[i].episodes) + ")");
  }
  s += ", \\\n  " + GnuplotQuote(name + "_marks.dat") +
       " index 0 using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#000000' title 'start', \\\n  " +
       GnuplotQuote(name + "_marks.dat") +
       " index 1 using 1:2 with points pt 7 ps 1.4 lc rgb '#E69F00' title 'goal'\n";
  f.script = s;
  const double aspect = (box.max.y() - box.min.y()) / std::max(1e-9, box.max.x() - box.min.x());
  f.width = 900;
  f.height = std::clamp(static_cast<int>(std::lround(760 * aspect)) + 220, 420, 1400);
  AddGnuplotFigure(out, "figures", f);
}

void AddImaginationFigure(OutputSet& out, const std::string& map, const cv::Mat& panels,
                          const std::string& pose) {
  if (panels.empty()) return;
  GnuplotFigure f;
  f.name = "imagination_" + map;
  const Bytes png = EncodePng(panels);
  f.data[f.name + "_panels.png"] = std::string(png.begin(), png.end());
  auto color = [](const cv::Vec3b& c) { return GnuplotQuote(GnuplotColor(c[0], c[1], c[2])); };
  f.script = "set title " +
             GnuplotLines({map + ": each model's imagination over its own truth",
                           "at one " + (pose.empty() ? std::string("pose") : pose) +
                               ", the robot in orange"}) +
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
