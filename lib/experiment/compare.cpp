#include "experiment/compare.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>

#include "core/io.h"
#include "core/yaml_reader.h"
#include "experiment/stats.h"
#include "imagination/agent.h"
#include "imagination/evaluation.h"
#include "sim/metrics.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

CompareOptions CompareOptions::Defaults() {
  CompareOptions o;
  for (const auto& m : sim::EpisodeMetrics())  // wall-clock: machine dependent
    if (m.wall_clock) o.columns[m.column] = {0, 0, true};
  o.columns["cycle_ms_p95"] = {0, 0, true};  // table_navigation.csv's row
  // The imagination table across CPUs: BLAS kernels differ between CPUs, so a few pixels of a
  // million may flip. Pixel counts agree within 1e-4 of their value (a 1 % change fails), the
  // shares and scores within 0.001 (a change of 0.005 fails).
  for (const char* row : {"imagination_pixels", "in_object_pixels", "out_of_object_pixels"})
    o.columns[row] = {0, 1e-4, false};
  for (const char* row :
       {"in_object_share", "iou_own", "precision_own", "recall_own", "f1_own",
        "iou_own_raw_unmasked", "iou_normal", "precision_normal", "recall_normal", "f1_normal"})
    o.columns[row] = {1e-3, 0, false};
  return o;
}

namespace {

Tolerance ReadTolerance(const YamlReader& node, Tolerance t) {
  node.RequireKnownKeys({"abs", "rel", "ignore"});
  if (node.Has("abs")) t.abs = node["abs"].AsDouble();
  if (node.Has("rel")) t.rel = node["rel"].AsDouble();
  if (node.Has("ignore")) t.ignore = node["ignore"].AsBool();
  if (t.abs < 0) node["abs"].Fail("tolerances are non-negative");
  if (t.rel < 0) node["rel"].Fail("tolerances are non-negative");
  return t;
}

// A cell as a number. One beyond double's range (1e-400, 1e400) is no number but text: it
// would read as 0 or inf and equal a cell it does not.
bool ParseNumber(const std::string& s, double* v, bool* integer) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *integer = s.find_first_of(".eEnN") == std::string::npos;
  return true;
}

// Two integer cells compared exactly, as 64-bit integers (2^53 + 1 is not 2^53 as doubles
// would have it); false when either does not fit.
bool SameInteger(const std::string& a, const std::string& b, bool* same) {
  long long x = 0, y = 0;
  const auto ra = std::from_chars(a.data(), a.data() + a.size(), x);
  const auto rb = std::from_chars(b.data(), b.data() + b.size(), y);
  if (ra.ec != std::errc() || rb.ec != std::errc() || ra.ptr != a.data() + a.size() ||
      rb.ptr != b.data() + b.size())
    return false;
  *same = x == y;
  return true;
}

// Non-finite values are values: NaN equals only NaN, an infinity only the same infinity.
bool Within(double a, double b, const Tolerance& t) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (std::isinf(a) || std::isinf(b)) return a == b;
  const double d = std::abs(a - b);
  return d <= t.abs || d <= t.rel * std::max(std::abs(a), std::abs(b));
}

// The columns that name a row: the leading ones among map, path, agent, seed, metric and vs
// (episodes.csv: map/path/agent/seed; stats.csv: metric/agent/vs; the tables: metric), else the
// first column.
size_t KeyColumns(const std::vector<std::string>& header) {
  static const std::set<std::string> keys = {"map", "path", "agent", "seed", "metric", "vs"};
  size_t n = 0;
  while (n < header.size() && keys.count(header[n])) ++n;
  return std::max<size_t>(n, header.empty() ? 0 : 1);
}

std::string RowKey(const std::vector<std::string>& row, size_t key_columns) {
  std::string k;
  for (size_t i = 0; i < key_columns && i < row.size(); ++i) k += (i ? "/" : "") + row[i];
  return k;
}

std::string Signed(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.6g", v);
  return buf;
}

// Per column: how many rows differ beyond tolerance and the largest |delta| among them.
struct ColumnDiff {
  int rows = 0;
  double max_abs = 0.0, max_rel = 0.0;
  int zero_baseline = 0;  // differing rows whose A is 0: no relative change
};

void CompareTables(const std::string& name, const CsvTable& ta, const CsvTable& tb,
                   const CompareOptions& o, CompareReport& r) {
  if (ta.header != tb.header) {
    ++r.differences;
    std::string only;
    for (const auto& h : ta.header)
      if (std::find(tb.header.begin(), tb.header.end(), h) == tb.header.end()) only += " -" + h;
    for (const auto& h : tb.header)
      if (std::find(ta.header.begin(), ta.header.end(), h) == ta.header.end()) only += " +" + h;
    r.lines.push_back(name + ": headers differ" +
                      (only.empty() ? std::string(" (same columns, another order)")
                                    : " (columns only in A -, only in B +:" + only + ")"));
    return;
  }
  const size_t nk = KeyColumns(ta.header);
  std::string key_name;
  for (size_t i = 0; i < nk; ++i) key_name += (i ? "/" : "") + ta.header[i];
  std::map<std::string, size_t> rows_b;
  for (size_t i = 0; i < tb.rows.size(); ++i)
    if (!rows_b.emplace(RowKey(tb.rows[i], nk), i).second)
      throw ParseError(name + " (B)", key_name, RowKey(tb.rows[i], nk), "row listed twice");
  std::set<std::string> seen;
  int diffs = 0, listed = 0;
  auto finding = [&](const std::string& line) {
    ++diffs;
    if (++listed <= 10) r.lines.push_back(line);
  };
  std::map<size_t, ColumnDiff> by_column;
  for (const auto& row_a : ta.rows) {
    const std::string key = RowKey(row_a, nk);
    if (!seen.insert(key).second)
      throw ParseError(name + " (A)", key_name, key, "row listed twice");
    const auto it = rows_b.find(key);
    if (it == rows_b.end()) {
      finding(name + ": row " + key_name + " = " + key + " only in A");
      continue;
    }
    const auto& row_b = tb.rows[it->second];
    for (size_t j = nk; j < ta.header.size(); ++j) {
      const std::string &ca = row_a[j], &cb = row_b[j];
      if (ca == cb) continue;
      const Tolerance* t = nullptr;
      if (auto c = o.columns.find(ta.header[j]); c != o.columns.end()) t = &c->second;
      if (auto c = o.columns.find(row_a[0]); !t && c != o.columns.end()) t = &c->second;
      if (t && t->ignore) continue;
      double va, vb;
      bool ia, ib;
      const bool numbers = ParseNumber(ca, &va, &ia) && ParseNumber(cb, &vb, &ib);
      bool ok = false;
      if (numbers) {
        const Tolerance& tol = t ? *t : ia && ib ? o.counts : o.numbers;
        bool same = false;
        if (ia && ib && tol.abs == 0 && tol.rel == 0 && SameInteger(ca, cb, &same))
          ok = same;
        else
          ok = Within(va, vb, tol);
      }
      if (ok) continue;
      std::string delta;
      if (numbers) {
        const double d = vb - va, rel = va != 0.0 ? d / std::abs(va) : NAN;
        delta = " (B - A " + Signed(d) +
                (std::isnan(rel) ? std::string() : ", " + Signed(100.0 * rel) + " %") + ")";
        ColumnDiff& c = by_column[j];
        c.max_abs = std::max(c.max_abs, std::abs(d));
        if (!std::isnan(rel)) c.max_rel = std::max(c.max_rel, std::abs(rel));
        if (std::isnan(rel)) ++c.zero_baseline;
      }
      ++by_column[j].rows;
      finding(name + ": " + key_name + " = " + key + ", " + ta.header[j] + ": " + ca + " vs " + cb +
              delta);
    }
  }
  for (const auto& row_b : tb.rows) {
    const std::string key = RowKey(row_b, nk);
    if (!seen.count(key)) finding(name + ": row " + key_name + " = " + key + " only in B");
  }
  if (listed > 10)
    r.lines.push_back(name + ": ... " + std::to_string(listed - 10) + " more findings");
  for (const auto& [j, c] : by_column) {
    // A relative change only where every differing row has a baseline: from A = 0 it is none.
    char buf[96];
    if (c.zero_baseline == 0)
      std::snprintf(buf, sizeof buf, "max |B - A| %.6g (%.3g %%)", c.max_abs, 100.0 * c.max_rel);
    else
      std::snprintf(buf, sizeof buf, "max |B - A| %.6g", c.max_abs);
    r.lines.push_back(name + ": column " + ta.header[j] + " differs in " + std::to_string(c.rows) +
                      " of " + std::to_string(ta.rows.size()) + " rows, " + buf);
  }
  r.differences += diffs;
}

bool IsImaginationTable(const std::string& file) {
  return fs::path(file).filename() == "table_imagination.csv";
}

// A table of `file` as CompareTables reads it (`side`: " (A)" or " (B)"): the imagination
// table's columns under today's names, so that a run compares with a reference written before
// them.
CsvTable ReadTable(const std::string& file, const std::string& text, const char* side) {
  CsvTable t = ParseCsv(text, file + side);
  if (IsImaginationTable(file))
    for (std::string& h : t.header) h = imagination::CurrentImaginationColumn(h);
  return t;
}

void CompareCsv(const std::string& name, const std::string& a, const std::string& b,
                const CompareOptions& o, CompareReport& r) {
  CompareTables(name, ReadTable(name, a, " (A)"), ReadTable(name, b, " (B)"), o, r);
}

// Two runs whose networks ran in different arithmetic (bf16 against fp32): the agents without a
// network must still agree episode by episode; the model agents' episodes may not, so their
// statistics agree when each run's mean lies within the other's 95 % interval, and the
// imagination table agrees within looser bounds.
struct CrossPrecision {
  std::set<std::string> networked;  // the agents that run a network

  bool Networked(const std::string& agent) const { return networked.count(agent) > 0; }

  // The rows (or, for the navigation table, the columns) of the agents without a network.
  CsvTable WithoutNetworks(const std::string& name, const CsvTable& t) const {
    CsvTable out;
    const int agent = t.Column("agent");
    if (agent >= 0) {
      out.header = t.header;
      for (const auto& row : t.rows)
        if (!Networked(row[static_cast<size_t>(agent)])) out.rows.push_back(row);
      return out;
    }
    if (fs::path(name).filename() != "table_navigation.csv") return t;
    std::vector<size_t> keep;
    for (size_t j = 0; j < t.header.size(); ++j)
      if (!Networked(t.header[j])) keep.push_back(j);
    for (size_t j : keep) out.header.push_back(t.header[j]);
    for (const auto& row : t.rows) {
      out.rows.emplace_back();
      for (size_t j : keep) out.rows.back().push_back(row[j]);
    }
    return out;
  }

  // stats.csv's rows of the networked agents: each run's mean within the other's interval.
  void CompareIntervals(const CsvTable& ta, const CsvTable& tb, CompareReport& r) const {
    const int agent = ta.Column("agent"), metric = ta.Column("metric"), vs = ta.Column("vs"),
              mean = ta.Column("mean"), lo = ta.Column("ci_low"), hi = ta.Column("ci_high");
    if (agent < 0 || metric < 0 || vs < 0 || mean < 0 || lo < 0 || hi < 0 || ta.header != tb.header)
      return;  // the exact comparison reports the headers
    auto cell = [](const std::vector<std::string>& row, int j) -> const std::string& {
      return row[static_cast<size_t>(j)];
    };
    auto key = [&](const std::vector<std::string>& row) {
      return cell(row, metric) + "/" + cell(row, agent) + "/" + cell(row, vs);
    };
    auto num = [&](const std::vector<std::string>& row, int j) {
      return cell(row, j).empty() ? NAN : std::stod(cell(row, j));
    };
    std::map<std::string, const std::vector<std::string>*> in_b;
    for (const auto& row : tb.rows)
      if (Networked(cell(row, agent))) in_b[key(row)] = &row;
    int listed = 0;
    for (const auto& row : ta.rows) {
      if (!Networked(cell(row, agent))) continue;
      const auto it = in_b.find(key(row));
      std::string line;
      if (it == in_b.end()) {
        line = "stats.csv: row metric/agent/vs = " + key(row) + " only in A";
      } else {
        const auto& rb = *it->second;
        const double ma = num(row, mean), mb = num(rb, mean);
        if (std::isnan(ma) && std::isnan(mb)) continue;
        if (mb >= num(row, lo) && mb <= num(row, hi) && ma >= num(rb, lo) && ma <= num(rb, hi))
          continue;
        line = "stats.csv: metric/agent/vs = " + key(row) + ": mean " + cell(row, mean) + " [" +
               cell(row, lo) + ", " + cell(row, hi) + "] vs " + cell(rb, mean) + " [" +
               cell(rb, lo) + ", " + cell(rb, hi) +
               "]: a mean outside the other run's 95 % interval";
      }
      ++r.differences;
      if (++listed <= 10) r.lines.push_back(line);
    }
    if (listed > 10)
      r.lines.push_back("stats.csv: ... " + std::to_string(listed - 10) + " more findings");
  }
};

// The resolved configuration a run's run.yaml records, parsed; null when the folder records none
// (no run.yaml, another tool's, or one that does not parse).
YAML::Node RunResolved(const std::string& dir) {
  const fs::path p = fs::path(dir) / "run.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return {};
  try {
    const YAML::Node run = LoadYamlFile(p.string());
    if (!run.IsMap() || !run["resolved"] || !run["resolved"].IsScalar()) return {};
    const YAML::Node resolved = ParseYamlText(run["resolved"].Scalar(), p.string());
    return resolved.IsMap() ? resolved : YAML::Node();
  } catch (const YAML::Exception&) {
    return {};
  } catch (const InputError&) {
    return {};
  }
}

// The arithmetic a run's networks used, from run.yaml's resolved episode options; "" when the
// folder does not record it.
std::string RunPrecision(const std::string& dir) {
  const YAML::Node resolved = RunResolved(dir);
  if (!resolved || !resolved["episode"] || !resolved["episode"].IsMap()) return "";
  const YAML::Node precision = resolved["episode"]["precision"];
  return precision && precision.IsScalar() ? precision.Scalar() : "";
}

// What each column of a run runs, from run.yaml's resolved agent_options (a column that runs
// another agent, or a preset: its `runs:`); empty when the folder does not record it.
std::map<std::string, std::string> RunColumnAgents(const std::string& dir) {
  std::map<std::string, std::string> out;
  const YAML::Node resolved = RunResolved(dir);
  if (!resolved || !resolved["agent_options"] || !resolved["agent_options"].IsMap()) return out;
  for (const auto& kv : resolved["agent_options"]) {
    if (!kv.first.IsScalar() || !kv.second.IsMap()) continue;
    const YAML::Node runs = kv.second["runs"] ? kv.second["runs"] : kv.second["agent"];
    if (runs && runs.IsScalar()) out[kv.first.Scalar()] = runs.Scalar();
  }
  return out;
}

// The agents of a run that run a network: every column of episodes.csv but those that run a
// built-in agent (under its own name, another column's or a preset's).
std::set<std::string> NetworkedAgents(const std::string& dir) {
  std::set<std::string> out;
  const fs::path p = fs::path(dir) / "episodes.csv";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return out;
  const std::map<std::string, std::string> runs = RunColumnAgents(dir);
  const CsvTable t = ParseCsv(ReadFile(p.string()), p.string());
  const int agent = t.Column("agent");
  if (agent < 0) return out;
  for (const auto& row : t.rows) {
    const std::string& a = row[static_cast<size_t>(agent)];
    const auto it = runs.find(a);
    if (!imagination::IsBuiltinAgent(it == runs.end() ? a : it->second)) out.insert(a);
  }
  return out;
}

void ComparePgm(const std::string& name, const std::string& pa, const std::string& pb,
                const CompareOptions& o, CompareReport& r) {
  const cv::Mat a = DecodeImageBytes(pa, ReadFile(pa), cv::IMREAD_UNCHANGED);
  const cv::Mat b = DecodeImageBytes(pb, ReadFile(pb), cv::IMREAD_UNCHANGED);
  if (a.empty() || b.empty()) throw ParseError(a.empty() ? pa : pb, "", "", "not a readable PGM");
  if (a.size() != b.size() || a.type() != b.type()) {
    ++r.differences;
    r.lines.push_back(name + ": image sizes differ");
    return;
  }
  cv::Mat diff;
  cv::compare(a.reshape(1), b.reshape(1), diff, cv::CMP_NE);
  const int n = cv::countNonZero(diff);
  const double share = static_cast<double>(n) / static_cast<double>(a.total() * a.channels());
  if (n > 0 && share > o.pixel_share) {
    ++r.differences;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", share);
    r.lines.push_back(name + ": " + std::to_string(n) + " pixels differ (share " + buf + ")");
  }
}

std::set<std::string> ListFiles(const std::string& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    const std::string ext = e.path().extension().string();
    if (rel.rfind("episodes/", 0) == 0) continue;  // per-episode files: episodes.csv holds them
    if (ext == ".csv" || ext == ".pgm") files.insert(rel);
  }
  return files;
}

}  // namespace

void CompareOptions::LoadFile(const std::string& file) {
  const YamlReader root(file, LoadYamlFile(file));
  root.RequireKnownKeys({"numbers", "counts", "columns", "pixel_share"});
  if (root.Has("numbers")) numbers = ReadTolerance(root["numbers"], numbers);
  if (root.Has("counts")) counts = ReadTolerance(root["counts"], counts);
  if (root.Has("columns"))
    for (const auto& key : root["columns"].Keys())
      columns[key] =
          ReadTolerance(root["columns"][key], columns.count(key) ? columns[key] : Tolerance{});
  if (root.Has("pixel_share")) {
    pixel_share = root["pixel_share"].AsDouble();
    if (pixel_share < 0 || pixel_share > 1) root["pixel_share"].Fail("expected a share in [0, 1]");
  }
}

namespace {

// run.yaml's revision and its resolved configuration as "path: value" lines (nested keys
// joined by '.'), "" when a folder has no run.yaml.
std::map<std::string, std::string> RunLines(const std::string& dir) {
  std::map<std::string, std::string> lines;
  const fs::path p = fs::path(dir) / "run.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return lines;
  // A folder's run.yaml as this project writes it; anything else is a ParseError naming it.
  const YamlReader run(p.string(), LoadYamlFile(p.string()));
  run.RequireMap();
  if (run.Has("revision")) lines["revision"] = run["revision"].AsString();
  if (!run.Has("resolved")) return lines;
  const std::string resolved = run["resolved"].AsString();
  std::function<void(const YAML::Node&, const std::string&)> flatten =
      [&](const YAML::Node& n, const std::string& prefix) {
        if (n.IsMap()) {
          for (const auto& kv : n) {
            if (!kv.first.IsScalar())
              throw ParseError(p.string(), "resolved", prefix, "a key that is not a plain name");
            flatten(kv.second, (prefix.empty() ? "" : prefix + ".") + kv.first.Scalar());
          }
        } else if (n.IsSequence()) {
          YAML::Emitter e;
          e << YAML::Flow << n;
          lines[prefix] = e.c_str();
        } else {
          lines[prefix] = n.IsNull() ? "~" : n.Scalar();
        }
      };
  flatten(ParseYamlText(resolved, p.string() + " (resolved)"), "");
  return lines;
}

std::vector<std::string> ConfigurationDiff(const std::string& a, const std::string& b) {
  const auto la = RunLines(a), lb = RunLines(b);
  std::vector<std::string> out;
  if (la.empty() || lb.empty()) {
    if (la.empty() != lb.empty())
      out.push_back("configuration: only " + std::string(la.empty() ? "B" : "A") +
                    " has a run.yaml");
    return out;
  }
  for (const auto& [key, va] : la) {
    const auto it = lb.find(key);
    if (it == lb.end())
      out.push_back("configuration: " + key + ": " + va + " (only in A)");
    else if (it->second != va)
      out.push_back("configuration: " + key + ": " + va + " -> " + it->second);
  }
  for (const auto& [key, vb] : lb)
    if (!la.count(key)) out.push_back("configuration: " + key + ": " + vb + " (only in B)");
  return out;
}

// The key metrics of the paired table.
const std::vector<std::string>& PairedMetrics() {
  static const std::vector<std::string> m = {"success",       "spl",        "under_object_share",
                                             "path_length_m", "duration_s", "avg_velocity_mps",
                                             "recoveries"};
  return m;
}

std::vector<PairedRow> PairedTable(const std::string& a, const std::string& b) {
  std::vector<PairedRow> out;
  const fs::path pa = fs::path(a) / "episodes.csv", pb = fs::path(b) / "episodes.csv";
  std::error_code ec;
  if (!fs::is_regular_file(pa, ec) || !fs::is_regular_file(pb, ec)) return out;
  const CsvTable ta = ParseCsv(ReadFile(pa.string()), pa.string());
  const CsvTable tb = ParseCsv(ReadFile(pb.string()), pb.string());
  const int map = ta.Column("map"), path = ta.Column("path"), agent = ta.Column("agent"),
            seed = ta.Column("seed");
  if (map < 0 || path < 0 || agent < 0 || seed < 0 || ta.header != tb.header) return out;
  auto key = [&](const std::vector<std::string>& r) {
    return r[static_cast<size_t>(map)] + "/" + r[static_cast<size_t>(path)] + "/" +
           r[static_cast<size_t>(seed)];
  };
  // agent -> episode key -> row
  std::map<std::string, std::map<std::string, const std::vector<std::string>*>> rows_b;
  for (const auto& r : tb.rows) rows_b[r[static_cast<size_t>(agent)]][key(r)] = &r;
  std::vector<std::string> agents;
  for (const auto& r : ta.rows)
    if (std::find(agents.begin(), agents.end(), r[static_cast<size_t>(agent)]) == agents.end() &&
        rows_b.count(r[static_cast<size_t>(agent)]))
      agents.push_back(r[static_cast<size_t>(agent)]);
  for (const auto& ag : agents)
    for (const auto& metric : PairedMetrics()) {
      const int c = ta.Column(metric);
      if (c < 0) continue;
      std::map<std::string, std::vector<double>> by_path;  // map/path -> differences
      int n = 0;
      for (const auto& r : ta.rows) {
        if (r[static_cast<size_t>(agent)] != ag) continue;
        const auto it = rows_b[ag].find(key(r));
        if (it == rows_b[ag].end()) continue;
        char* end = nullptr;
        const double va = std::strtod(r[static_cast<size_t>(c)].c_str(), &end);
        const double vb = std::strtod((*it->second)[static_cast<size_t>(c)].c_str(), &end);
        if (!std::isfinite(va) || !std::isfinite(vb)) continue;
        by_path[r[static_cast<size_t>(map)] + "/" + r[static_cast<size_t>(path)]].push_back(vb -
                                                                                            va);
        ++n;
      }
      if (n == 0) continue;
      PairedRow row{ag, metric, n, static_cast<int>(by_path.size())};
      std::vector<std::vector<double>> clusters;
      std::vector<double> path_means;
      double sum = 0;
      for (const auto& [p, d] : by_path) {
        clusters.push_back(d);
        double m = 0;
        for (double x : d) m += x;
        sum += m;
        path_means.push_back(m / static_cast<double>(d.size()));
      }
      row.mean = sum / n;
      const Interval ci = ClusterBootstrapMeanCi(clusters, 0.95, 2000, 0x636f6d70617265ULL);
      row.low = ci.low;
      row.high = ci.high;
      row.p = WilcoxonSignedRank(path_means).p;
      out.push_back(row);
    }
  return out;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.4g", v);
  return buf;
}

std::string PText(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", p);
  return buf;
}

}  // namespace

CompareReport CompareFolders(const std::string& a, const std::string& b, const CompareOptions& o) {
  for (const auto& d : {a, b}) {
    if (!fs::is_directory(d)) throw IoError(d, "", "", "not a result folder");
    RequireCommitted(d);  // an interrupted commit may mix two runs' files
  }
  CompareReport r;
  r.configuration = ConfigurationDiff(a, b);
  if (r.configuration.empty() && fs::exists(fs::path(a) / "run.yaml") &&
      fs::exists(fs::path(b) / "run.yaml"))
    r.lines.emplace_back("configuration: the same (code and run.yaml)");
  for (size_t i = 0; i < r.configuration.size() && i < 40; ++i)
    r.lines.push_back(r.configuration[i]);
  if (r.configuration.size() > 40)
    r.lines.push_back("configuration: ... and " + std::to_string(r.configuration.size() - 40) +
                      " more differences");
  r.paired = PairedTable(a, b);
  for (const auto& p : r.paired)
    if (p.metric == PairedMetrics().front()) {
      std::string line = "paired B - A, " + p.agent + " (" + std::to_string(p.episodes) +
                         " shared episodes on " + std::to_string(p.paths) + " paths):";
      for (const auto& q : r.paired)
        if (q.agent == p.agent)
          line += " " + q.metric + " " + Number(q.mean) + " [" + Number(q.low) + ", " +
                  Number(q.high) + "]" + (std::isnan(q.p) ? std::string() : " p " + PText(q.p)) +
                  ";";
      line.pop_back();
      r.lines.push_back(line);
    }
  const std::set<std::string> fa = ListFiles(a), fb = ListFiles(b);
  for (const auto& f : fa)
    if (!fb.count(f)) {
      ++r.differences;
      r.lines.push_back(f + ": only in A");
    }
  for (const auto& f : fb)
    if (!fa.count(f)) {
      ++r.differences;
      r.lines.push_back(f + ": only in B");
    }
  const std::string prec_a = RunPrecision(a), prec_b = RunPrecision(b);
  std::optional<CrossPrecision> cross;
  if (!prec_a.empty() && !prec_b.empty() && prec_a != prec_b) {
    cross.emplace();
    cross->networked = NetworkedAgents(a);
    for (const auto& n : NetworkedAgents(b)) cross->networked.insert(n);
    r.cross_precision = "A ran its networks in " + prec_a + ", B in " + prec_b +
                        " (their CPUs differ): the agents without a network compare episode by "
                        "episode, the model agents' statistics within their 95 % intervals and "
                        "the imagination table within rel 0.01 (counts) and abs 0.005 (scores)";
    r.lines.push_back(r.cross_precision);
  }
  CompareOptions loose = o;  // the imagination table across arithmetics
  for (auto& [column, t] : loose.columns) {
    if (t.ignore) continue;
    if (t.rel > 0) t.rel = std::max(t.rel, 0.01);
    if (t.abs > 0) t.abs = std::max(t.abs, 0.005);
  }
  for (const auto& f : fa) {
    if (!fb.count(f)) continue;
    ++r.files_compared;
    const std::string pa = (fs::path(a) / f).string(), pb = (fs::path(b) / f).string();
    if (fs::path(f).extension() != ".csv") {
      ComparePgm(f, pa, pb, o, r);
    } else if (!cross) {
      CompareCsv(f, ReadFile(pa), ReadFile(pb), o, r);
    } else {
      const CsvTable ta = ReadTable(f, ReadFile(pa), " (A)");
      const CsvTable tb = ReadTable(f, ReadFile(pb), " (B)");
      CompareTables(f, cross->WithoutNetworks(f, ta), cross->WithoutNetworks(f, tb),
                    IsImaginationTable(f) ? loose : o, r);
      if (fs::path(f).filename() == "stats.csv") cross->CompareIntervals(ta, tb, r);
    }
  }
  return r;
}

}  // namespace imaginav::experiment
