#include "experiment/compare_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/gnuplot.h"
#include "experiment/figures.h"
#include "experiment/html_report.h"
#include "sim/figure.h"
#include "world/map.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

namespace {

std::string Num(double v) { return FigureNumber(v); }
std::string Color(const std::string& agent) { return GnuplotQuote(AgentGnuplotColor(agent)); }

struct Episodes {
  CsvTable table;
  int agent = -1;
};

Episodes ReadEpisodes(const std::string& dir) {
  const std::string file = (fs::path(dir) / "episodes.csv").string();
  Episodes e;
  if (!fs::is_regular_file(file)) return e;
  e.table = ParseCsv(ReadFile(file), file);
  e.agent = e.table.Column("agent");
  if (e.agent < 0) throw ParseError(file, "agent", "", "column missing");
  // Names become file names and figure titles: each passes the name rule here, at the reader.
  for (const char* column : {"map", "path", "agent"}) {
    const int c = e.table.Column(column);
    if (c < 0) continue;
    for (size_t i = 0; i < e.table.rows.size(); ++i) {
      const std::string& name = e.table.rows[i][static_cast<size_t>(c)];
      if (!world::IsSafeName(name))
        throw ParseError(file, std::string(column) + " (row " + std::to_string(i + 1) + ")", name,
                         std::string("a ") + column + " name " + world::kSafeNameRule);
    }
  }
  return e;
}

// A's and B's agents, A's order first.
std::vector<std::string> Agents(const Episodes& a, const Episodes& b) {
  std::vector<std::string> agents;
  for (const Episodes* e : {&a, &b})
    for (const auto& r : e->table.rows) {
      const std::string& name = r[static_cast<size_t>(e->agent)];
      if (std::find(agents.begin(), agents.end(), name) == agents.end()) agents.push_back(name);
    }
  return agents;
}

// One box plot of a metric with A's and B's boxes side by side per agent; false when neither
// folder has the column.
bool AddSideBySide(OutputSet& out, const std::string& column, const Episodes& a, const Episodes& b,
                   const std::vector<std::string>& agents) {
  const int ca = a.table.Column(column), cb = b.table.Column(column);
  if (ca < 0 && cb < 0) return false;
  GnuplotFigure f;
  f.name = "compare_box_" + column;
  std::string data = "# " + column +
                     " per episode: x (slot + jitter), value; blocks A agent 0, B agent 0, A "
                     "agent 1, ...\n";
  const Episodes* sides[2] = {&a, &b};
  const int cols[2] = {ca, cb};
  std::string plot;
  int block = 0;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (size_t i = 0; i < agents.size(); ++i)
    for (int s = 0; s < 2; ++s) {
      const double slot = static_cast<double>(i + 1) + (s == 0 ? -0.2 : 0.2);
      data += (block ? "\n\n" : "") + std::string("# ") + (s == 0 ? "A " : "B ") + agents[i] + "\n";
      size_t n = 0;
      if (cols[s] >= 0)
        for (const auto& r : sides[s]->table.rows) {
          if (r[static_cast<size_t>(sides[s]->agent)] != agents[i]) continue;
          char* end = nullptr;
          const std::string& cell = r[static_cast<size_t>(cols[s])];
          const double v = std::strtod(cell.c_str(), &end);
          if (cell.empty() || *end != '\0' || !Drawable(v)) continue;
          data += Num(slot + EpisodeJitter(r, 0.2)) + " " + Num(v) + "\n";
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          ++n;
        }
      if (n == 0) data += "\n";  // an empty block keeps the numbering
      if (n > 0) {
        const std::string src = GnuplotQuote(f.name + ".dat") + " index " + std::to_string(block);
        plot += "  " + src + " using (" + Num(slot) + "):2 with boxplot lc rgb " +
                Color(agents[i]) + (s == 0 ? " fs solid 0.3" : " fs pattern 4") + ", \\\n  " + src +
                " using 1:2 with points pt " + std::to_string(sim::AgentMarker(agents[i])) +
                " ps 0.4 lc rgb " + Color(agents[i]) + ", \\\n";
      }
      ++block;
    }
  if (plot.empty()) return false;
  plot.resize(plot.size() - 4);  // the last ", \\\n"
  f.data[f.name + ".dat"] = data;
  f.script = BoxAxes(column,
                     "A and B per agent: A on the left (filled), B on the right (hatched); dots: "
                     "episodes",
                     agents, 0.35, lo, hi) +
             "plot \\\n" + plot + "\n";
  f.width = 800;
  f.height = 480;
  AddGnuplotFigure(out, "figures", f);
  return true;
}

// The blocks of a paths_<map>.dat: agent name -> its text.
std::map<std::string, std::string> PathBlocks(const std::string& text) {
  std::map<std::string, std::string> blocks;
  std::string agent, body;
  size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.rfind("# ", 0) == 0 && line.find(' ', 2) == std::string::npos && line.size() > 2) {
      if (!agent.empty()) blocks[agent] = body;
      agent = line.substr(2);
      if (!world::IsSafeName(agent)) agent.clear();  // not a block of this project's writing
      body.clear();
      header = false;
      continue;
    }
    if (!header && !agent.empty() && (line.empty() || line[0] != '#')) body += line + "\n";
  }
  if (!agent.empty()) blocks[agent] = body;
  return blocks;
}

// A's and B's first-seed trajectories of one map over A's map image; false when either folder
// lacks the map's path data or A's says nothing of its image.
bool AddOverlay(OutputSet& out, const std::string& map, const std::string& a,
                const std::string& b) {
  const fs::path fa = fs::path(a) / "figures" / ("paths_" + map + ".dat");
  const fs::path fb = fs::path(b) / "figures" / ("paths_" + map + ".dat");
  const fs::path image = fs::path(a) / "figures" / ("paths_" + map + "_map.png");
  if (!fs::is_regular_file(fa) || !fs::is_regular_file(fb) || !fs::is_regular_file(image))
    return false;
  const std::string ta = ReadFile(fa.string()), tb = ReadFile(fb.string());
  const size_t at = ta.find("# map image ");
  if (at == std::string::npos) return false;
  double ox = 0, oy = 0, px = 0;
  const size_t colon = ta.find(": origin ", at);
  if (colon == std::string::npos ||
      std::sscanf(ta.c_str() + colon, ": origin %lf %lf, pixel %lf", &ox, &oy, &px) != 3 ||
      !(px > 0))
    return false;
  const auto ba = PathBlocks(ta), bb = PathBlocks(tb);
  GnuplotFigure f;
  f.name = "compare_paths_" + map;
  f.data[f.name + "_map.png"] = ReadFile(image.string());
  std::string data = "# x [m], y [m]; blocks: A agent 0, B agent 0, A agent 1, ...\n", plot;
  int block = 0;
  std::vector<std::string> agents;
  agents.reserve(ba.size() + bb.size());
  for (const auto& [agent, body] : ba) agents.push_back(agent);
  for (const auto& [agent, body] : bb)
    if (!ba.count(agent)) agents.push_back(agent);
  for (const auto& agent : agents)
    for (int s = 0; s < 2; ++s) {
      const auto& blocks = s == 0 ? ba : bb;
      const auto it = blocks.find(agent);
      data += (block ? "\n\n" : "") + std::string("# ") + (s == 0 ? "A " : "B ") + agent + "\n" +
              (it == blocks.end() || it->second.empty() ? std::string("\n") : it->second);
      if (it != blocks.end() && !it->second.empty())
        plot += ", \\\n  " + GnuplotQuote(f.name + ".dat") + " index " + std::to_string(block) +
                " using 1:2 with lines lw 2 " + (s == 0 ? "dt 1" : "dt 2") + " lc rgb " +
                Color(agent) + " title " + GnuplotQuote((s == 0 ? "A " : "B ") + agent);
      ++block;
    }
  if (plot.empty()) return false;
  // Cropped to what was driven, 0.8 m around it.
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  for (size_t pos = 0; pos < data.size();) {
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    double x = 0, y = 0;
    if (data[pos] != '#' && std::sscanf(data.c_str() + pos, "%lf %lf", &x, &y) == 2) {
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
    pos = end + 1;
  }
  const std::string range = x1 > x0 && y1 > y0 ? "set xrange [" + Num(x0 - 0.8) + ":" +
                                                     Num(x1 + 0.8) + "]\nset yrange [" +
                                                     Num(y0 - 0.8) + ":" + Num(y1 + 0.8) + "]\n"
                                               : std::string();
  f.data[f.name + ".dat"] = data;
  f.script = range + "set title " +
             GnuplotLines({map + ": the trajectories of A (solid) and B (dashed)",
                           "the first seed of each, every agent in its colour"}) +
             "\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset key outside top "
             "center horizontal box opaque maxrows 4\nplot " +
             GnuplotQuote(f.name + "_map.png") + " binary filetype=png dx=" + Num(px) +
             " dy=" + Num(px) + " origin=(" + Num(ox) + "," + Num(oy) + ") with rgbimage notitle" +
             plot + "\n";
  f.width = 900;
  f.height = 800;
  AddGnuplotFigure(out, "figures", f);
  return true;
}

}  // namespace

void WriteCompareReport(const std::string& a, const std::string& b, const CompareReport& report,
                        const std::string& dir) {
  OutputSet out(dir);
  HtmlCompareInput in;
  in.a = fs::absolute(a).lexically_normal().string();
  in.b = fs::absolute(b).lexically_normal().string();
  in.configuration = report.configuration;
  for (const auto& p : report.paired)
    in.paired.push_back({p.agent, p.metric, p.episodes, p.paths, p.mean, p.low, p.high, p.p});
  in.lines = report.lines;
  in.differences = report.differences;
  in.files_compared = report.files_compared;
  const Episodes ea = ReadEpisodes(a), eb = ReadEpisodes(b);
  const std::vector<std::string> agents = Agents(ea, eb);
  std::set<std::string> maps;
  for (const Episodes* e : {&ea, &eb}) {
    const int c = e->table.Column("map");
    if (c >= 0)
      for (const auto& r : e->table.rows) maps.insert(r[static_cast<size_t>(c)]);
  }
  for (const auto& map : maps)
    if (AddOverlay(out, map, a, b))
      in.figures.push_back({"figures/compare_paths_" + map + ".png",
                            map + ": A's and B's trajectories (first seed) over one map"});
  for (const auto& column : sim::BoxPlotMetrics())
    if (!agents.empty() && AddSideBySide(out, column, ea, eb, agents))
      in.figures.push_back({"figures/compare_box_" + column + ".png",
                            MetricAxisLabel(column) + ", A and B side by side per agent (" +
                                std::to_string(ea.table.rows.size()) + " and " +
                                std::to_string(eb.table.rows.size()) + " episodes)"});
  out.Add("compare.html", HtmlComparePage(in));
  out.RefuseOverwriting(
      {(fs::path(a) / "episodes.csv").string(), (fs::path(b) / "episodes.csv").string()},
      "--report");
  out.Commit();
}

}  // namespace imaginav::experiment
