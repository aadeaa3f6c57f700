#include "experiment/compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/io.h"
#include "core/yaml_reader.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

CompareOptions CompareOptions::Defaults() {
  CompareOptions o;
  o.columns["cycle_ms_mean"] = {0, 0, true};
  o.columns["cycle_ms_p95"] = {0, 0, true};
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

bool ParseNumber(const std::string& s, double* v, bool* integer) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *integer = s.find_first_of(".eEnN") == std::string::npos;
  return true;
}

bool Within(double a, double b, const Tolerance& t) {
  if (std::isnan(a) && std::isnan(b)) return true;
  const double d = std::abs(a - b);
  return d <= t.abs || d <= t.rel * std::max(std::abs(a), std::abs(b));
}

void CompareCsv(const std::string& name, const std::string& a, const std::string& b,
                const CompareOptions& o, CompareReport& r) {
  const CsvTable ta = ParseCsv(a, name + " (A)"), tb = ParseCsv(b, name + " (B)");
  if (ta.header != tb.header) {
    ++r.differences;
    r.lines.push_back(name + ": headers differ");
    return;
  }
  if (ta.rows.size() != tb.rows.size()) {
    ++r.differences;
    r.lines.push_back(name + ": " + std::to_string(ta.rows.size()) + " rows vs " +
                      std::to_string(tb.rows.size()));
    return;
  }
  int diffs = 0;
  for (size_t i = 0; i < ta.rows.size(); ++i)
    for (size_t j = 0; j < ta.header.size(); ++j) {
      const std::string &ca = ta.rows[i][j], &cb = tb.rows[i][j];
      if (ca == cb) continue;
      const Tolerance* t = nullptr;
      if (auto it = o.columns.find(ta.header[j]); it != o.columns.end()) t = &it->second;
      if (auto it = o.columns.find(ta.rows[i][0]); !t && it != o.columns.end()) t = &it->second;
      if (t && t->ignore) continue;
      double va, vb;
      bool ia, ib;
      bool ok = false;
      if (ParseNumber(ca, &va, &ia) && ParseNumber(cb, &vb, &ib)) {
        if (t)
          ok = Within(va, vb, *t);
        else if (!(ia && ib))
          ok = Within(va, vb, o.numbers);
      }
      if (ok) continue;
      ++diffs;
      if (diffs <= 10)
        r.lines.push_back(name + ": row " + std::to_string(i + 1) + " (" + ta.rows[i][0] +
                          "), column " + ta.header[j] + ": " + ca + " vs " + cb);
    }
  if (diffs > 10) r.lines.push_back(name + ": ... " + std::to_string(diffs) + " cells differ");
  r.differences += diffs;
}

void ComparePgm(const std::string& name, const std::string& pa, const std::string& pb,
                const CompareOptions& o, CompareReport& r) {
  const cv::Mat a = cv::imread(pa, cv::IMREAD_UNCHANGED), b = cv::imread(pb, cv::IMREAD_UNCHANGED);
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
  root.RequireKnownKeys({"numbers", "columns", "pixel_share"});
  if (root.Has("numbers")) numbers = ReadTolerance(root["numbers"], numbers);
  if (root.Has("columns"))
    for (const auto& key : root["columns"].Keys())
      columns[key] =
          ReadTolerance(root["columns"][key], columns.count(key) ? columns[key] : Tolerance{});
  if (root.Has("pixel_share")) {
    pixel_share = root["pixel_share"].AsDouble();
    if (pixel_share < 0 || pixel_share > 1) root["pixel_share"].Fail("expected a share in [0, 1]");
  }
}

CompareReport CompareFolders(const std::string& a, const std::string& b, const CompareOptions& o) {
  for (const auto& d : {a, b}) {
    if (!fs::is_directory(d)) throw IoError(d, "", "", "not a result folder");
    RequireCommitted(d);  // an interrupted commit may mix two runs' files
  }
  CompareReport r;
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
  for (const auto& f : fa) {
    if (!fb.count(f)) continue;
    ++r.files_compared;
    const std::string pa = (fs::path(a) / f).string(), pb = (fs::path(b) / f).string();
    if (fs::path(f).extension() == ".csv")
      CompareCsv(f, ReadFile(pa), ReadFile(pb), o, r);
    else
      ComparePgm(f, pa, pb, o, r);
  }
  return r;
}

}  // namespace imaginav::experiment
