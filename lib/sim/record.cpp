#include "sim/record.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/yaml_reader.h"

namespace imaginav::sim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "imaginav-record 1";

// Appends a printf-formatted row to `out`.
template <typename... A>
void Row(std::string& out, const char* format, A... args) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, format, args...);
  if (n > 0) out.append(buf, static_cast<size_t>(std::min<int>(n, sizeof buf - 1)));
}

std::string Hex(std::uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

RecordHeader RecordHeader::Of(const Episode& episode, const std::string& map_file,
                              const std::string& path, const std::string& agent) {
  const EpisodeOptions& o = episode.options();  // resolved
  return {map_file, path, agent, o.seed, o.control_rate, o.robot.radius};
}

void RecordOptions::Validate() const {
  if (!(fused_period > 0.0) || !std::isfinite(fused_period))
    throw ValidationError("", "record.fused_period", FormatDouble(fused_period),
                          "must be a positive number of seconds");
}

std::string MapFileHash(const std::string& map_file) {
  const std::string data = ReadInput(map_file);
  return Hex(Fnv1a64(data.data(), data.size()));
}

EpisodeRecorder::EpisodeRecorder(RecordHeader header, RecordOptions options)
    : header_(std::move(header)), options_(options) {
  options_.Validate();
  cycles_ =
      "cycle,t,x,y,theta,odom_x,odom_y,odom_theta,v,w,cmd_v,cmd_w,under_object,sense_ms,fuse_ms,"
      "imagine_ms,plan_ms,costmap_ms,local_ms,safety_ms\n";
  band_ = "cycle,t,i,x,y,theta\n";
  plans_ = "plan,t,fallback,i,x,y\n";
  scans_ = "scan,t,x,y,theta,angle_rad,range_m,class\n";
  imagination_ = "step,t,origin_x,origin_y,resolution,width,height,cells\n";
  fused_index_ = "index,t,file\n";
}

void EpisodeRecorder::OnStart(const world::Map& map, const Grid8& walls) {
  map_name_ = map.name();
  map_hash_ = header_.map_file.empty() ? "" : MapFileHash(header_.map_file);
  geometry_ = Grid8(walls.width(), walls.height(), walls.resolution(), walls.origin());
}

void EpisodeRecorder::OnScan(double t, const sensing::Scan& scan) {
  const Pose2& p = scan.pose;
  for (const auto& b : scan.beams) {
    if (!b.valid() || b.kind == sensing::HitKind::kNone) continue;
    Row(scans_, "%ld,%.3f,%.4f,%.4f,%.5f,%.5f,%.4f,%d\n", n_scans_, t, p.x, p.y, p.theta, b.angle,
        b.range, sensing::BeamClassCode(b));
  }
  ++n_scans_;
}

void EpisodeRecorder::OnFused(double t, const mapping::FusedMap& fused) {
  // The first fused map of each period: [0, p), [p, 2p), ...
  const auto slot = static_cast<long>(std::floor(t / options_.fused_period + 1e-9));
  if (slot <= last_slot_ || geometry_.size() == 0) return;
  last_slot_ = slot;
  Grid8 laser = geometry_, imagined = geometry_;
  fused.Rasterize(laser, true, false);
  fused.Rasterize(imagined, false, true);
  cv::Mat img(geometry_.height(), geometry_.width(), CV_8UC1);
  for (int iy = 0; iy < geometry_.height(); ++iy)
    for (int ix = 0; ix < geometry_.width(); ++ix) {
      const bool l = laser.at(ix, iy) != 0, m = imagined.at(ix, iy) != 0;
      img.at<unsigned char>(geometry_.height() - 1 - iy, ix) = l && m ? 0 : l ? 80 : m ? 160 : 255;
    }
  char name[32];
  std::snprintf(name, sizeof name, "fused/%05zu.png", fused_.size());
  Row(fused_index_, "%zu,%.3f,%s\n", fused_.size(), t, name);
  fused_.push_back(EncodePng(img));
}

void EpisodeRecorder::OnImagination(double t, const imagination::ImaginationWindow& window) {
  const Grid8& g = window.occupied;
  std::string cells(g.size(), '-');
  for (size_t k = 0; k < g.size(); ++k)
    if (window.mask.data()[k] > 0.0f) cells[k] = g.data()[k] ? '1' : '0';
  Row(imagination_, "%ld,%.3f,%.4f,%.4f,%.4f,%d,%d,", n_steps_, t, g.origin().x(), g.origin().y(),
      g.resolution(), g.width(), g.height());
  imagination_ += cells + "\n";
  ++n_steps_;
}

void EpisodeRecorder::OnGlobalPlan(double t, const std::vector<Point2>& path, bool fallback) {
  for (size_t i = 0; i < path.size(); ++i)
    Row(plans_, "%ld,%.3f,%d,%zu,%.4f,%.4f\n", n_plans_, t, fallback ? 1 : 0, i, path[i].x(),
        path[i].y());
  ++n_plans_;
}

void EpisodeRecorder::OnCycle(double t, const Cycle& c) {
  Row(cycles_, "%ld,%.3f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.4f,%.4f,%.4f,%.4f,%d", n_cycles_, t,
      c.pose.x, c.pose.y, c.pose.theta, c.odom.x, c.odom.y, c.odom.theta, c.robot_v, c.robot_w, c.v,
      c.w, c.under_object ? 1 : 0);
  for (double ms : c.stage_ms) Row(cycles_, ",%.4f", ms);
  cycles_ += "\n";
  for (size_t i = 0; i < c.local_plan.size(); ++i) {
    const Pose2& p = c.local_plan[i];
    Row(band_, "%ld,%.3f,%zu,%.4f,%.4f,%.5f\n", n_cycles_, t, i, p.x, p.y, p.theta);
  }
  ++n_cycles_;
}

void EpisodeRecorder::OnEvent(double t, EpisodeEvent event, const std::string& detail) {
  events_.Col(t).Col(EpisodeEventName(event)).Col(detail).EndRow();
  ++n_events_;
}

void EpisodeRecorder::OnEnd(double t, EndReason reason, const Pose2& pose) {
  ended_ = true;
  end_t_ = t;
  reason_ = reason;
  end_pose_ = pose;
}

std::vector<std::pair<std::string, std::string>> EpisodeRecorder::Files() const {
  IMAGINAV_CHECK(ended_, "a record is complete once its episode has ended");
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << kFormat;
  e << YAML::Key << "map" << YAML::Value << map_name_;
  e << YAML::Key << "map_file" << YAML::Value
    << (header_.map_file.empty() ? std::string()
                                 : fs::absolute(header_.map_file).lexically_normal().string());
  e << YAML::Key << "map_hash" << YAML::Value << map_hash_;
  e << YAML::Key << "path" << YAML::Value << header_.path;
  e << YAML::Key << "agent" << YAML::Value << header_.agent;
  e << YAML::Key << "seed" << YAML::Value << header_.seed;
  e << YAML::Key << "control_rate_hz" << YAML::Value << header_.control_rate;
  e << YAML::Key << "robot_radius_m" << YAML::Value << header_.robot_radius;
  e << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "origin" << YAML::Value << YAML::BeginSeq << geometry_.origin().x()
    << geometry_.origin().y() << YAML::EndSeq;
  e << YAML::Key << "resolution" << YAML::Value << geometry_.resolution();
  e << YAML::Key << "width" << YAML::Value << geometry_.width();
  e << YAML::Key << "height" << YAML::Value << geometry_.height() << YAML::EndMap;
  e << YAML::Key << "fused_period_s" << YAML::Value << options_.fused_period;
  e << YAML::Key << "end" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "t" << YAML::Value << end_t_;
  e << YAML::Key << "reason" << YAML::Value << EndReasonName(reason_);
  e << YAML::Key << "pose" << YAML::Value << YAML::BeginSeq << end_pose_.x << end_pose_.y
    << end_pose_.theta << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "counts" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "cycles" << YAML::Value << n_cycles_;
  e << YAML::Key << "plans" << YAML::Value << n_plans_;
  e << YAML::Key << "scans" << YAML::Value << n_scans_;
  e << YAML::Key << "imagination_steps" << YAML::Value << n_steps_;
  e << YAML::Key << "fused_images" << YAML::Value << fused_.size();
  e << YAML::Key << "events" << YAML::Value << n_events_ << YAML::EndMap;
  // Each table's content hash: the replay refuses a table that is not this record's.
  e << YAML::Key << "hashes" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [name, text] :
       std::vector<std::pair<const char*, std::string>>{{"cycles.csv", cycles_},
                                                        {"band.csv", band_},
                                                        {"plans.csv", plans_},
                                                        {"scans.csv", scans_},
                                                        {"imagination.csv", imagination_},
                                                        {"events.csv", events_.str()},
                                                        {"fused.csv", fused_index_}})
    e << YAML::Key << name << YAML::Value << HashHex(text);
  e << YAML::EndMap;
  e << YAML::EndMap;
  std::vector<std::pair<std::string, std::string>> files = {
      {"record.yaml", std::string(e.c_str()) + "\n"},
      {"cycles.csv", cycles_},
      {"band.csv", band_},
      {"plans.csv", plans_},
      {"scans.csv", scans_},
      {"imagination.csv", imagination_},
      {"events.csv", events_.str()},
      {"fused.csv", fused_index_}};
  for (size_t i = 0; i < fused_.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "fused/%05zu.png", i);
    files.emplace_back(name, std::string(fused_[i].begin(), fused_[i].end()));
  }
  return files;
}

void EpisodeRecorder::AddTo(OutputSet& out, const std::string& folder) const {
  for (auto& [name, data] : Files()) out.Add(folder + "/" + name, data);
}

void EpisodeRecorder::WriteFolder(const std::string& dir) const {
  const std::string tmp = TempName(dir);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    for (const auto& [name, data] : Files()) {
      const fs::path p = fs::path(tmp) / name;
      fs::create_directories(p.parent_path(), ec);
      if (ec)
        throw IoError(p.parent_path().string(), "", "", "cannot create folder: " + ec.message());
      WriteFileAtomic(p.string(), data);
    }
    fs::remove_all(dir, ec);
    fs::rename(tmp, dir, ec);
    if (ec) throw IoError(dir, "", "", "cannot rename the record into place: " + ec.message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

// A CSV file of the record, its columns looked up by name.
class RecordTable {
 public:
  // Reads DIR/NAME; with `hashes` (record.yaml's), its content must have the hash given there.
  RecordTable(const std::string& dir, const std::string& name,
              const std::map<std::string, std::string>& hashes)
      : file_((fs::path(dir) / name).string()) {
    const std::string text = ReadInput(file_);
    const auto it = hashes.find(name);
    if (it != hashes.end() && HashHex(text) != it->second)
      throw ParseError(file_, "", "",
                       "its content does not have the hash record.yaml gives (" + it->second +
                           "): it is not this record's table, or it was cut or changed");
    table_ = ParseCsv(text, file_);
  }
  size_t rows() const { return table_.rows.size(); }
  int Col(const std::string& name) const {
    const int c = table_.Column(name);
    if (c < 0) throw ParseError(file_, name, "", "column missing");
    return c;
  }
  const std::string& Text(size_t row, int col) const {
    return table_.rows[row][static_cast<size_t>(col)];
  }
  double Num(size_t row, int col) const {
    const std::string& s = Text(row, col);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v))
      throw ParseError(
          file_,
          table_.header[static_cast<size_t>(col)] + " (line " + std::to_string(row + 2) + ")", s,
          "not a finite number");
    return v;
  }
  long Int(size_t row, int col) const {
    const double v = Num(row, col);
    if (v != std::floor(v) || v < 0 || v > 1e9)
      throw ParseError(
          file_,
          table_.header[static_cast<size_t>(col)] + " (line " + std::to_string(row + 2) + ")",
          Text(row, col), "not a count");
    return static_cast<long>(v);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  CsvTable table_;
};

}  // namespace

EpisodeRecord EpisodeRecord::Load(const std::string& dir) {
  EpisodeRecord r;
  r.dir = dir;
  const std::string meta = (fs::path(dir) / "record.yaml").string();
  if (!fs::is_regular_file(meta))
    throw IoError(dir, "", "",
                  "not an episode record (no record.yaml; record one with "
                  "`imaginav-navigate --record` or `episode: {record: true}`)");
  const YamlReader root(meta, LoadYamlFile(meta));
  root.RequireKnownKeys({"format", "map", "map_file", "map_hash", "path", "agent", "seed",
                         "control_rate_hz", "robot_radius_m", "grid", "fused_period_s", "end",
                         "counts", "hashes"});
  if (root["format"].AsString() != kFormat)
    root["format"].Fail(std::string("not a record of this version (expected ") + kFormat + ")");
  r.map_name = root["map"].AsString();
  r.map_file = root["map_file"].AsString();
  r.map_hash = root["map_hash"].AsString();
  r.path = root["path"].AsString();
  r.agent = root["agent"].AsString();
  const long long seed = root["seed"].AsInt();
  if (seed < 0) root["seed"].Fail("a seed is non-negative");
  r.seed = static_cast<unsigned long long>(seed);
  r.robot_radius = root["robot_radius_m"].AsDouble();
  if (!(r.robot_radius > 0 && r.robot_radius < 5))
    root["robot_radius_m"].Fail("not a robot radius");
  const YamlReader grid = root["grid"].RequireMap();
  const std::vector<double> origin = grid["origin"].AsDoubles(2);
  const double res = grid["resolution"].AsDouble();
  const int w = grid["width"].AsInt32(), h = grid["height"].AsInt32();
  if (!(res > 0) || w <= 0 || h <= 0 || static_cast<long long>(w) * h > kMaxImagePixels)
    grid.Fail("not a grid geometry (resolution > 0, 1 to 16 M cells)");
  r.geometry = Grid8(w, h, res, {origin[0], origin[1]});
  const YamlReader end = root["end"].RequireMap();
  r.end_t = end["t"].AsDouble();
  r.end_reason = end["reason"].AsString();
  const std::vector<double> pose = end["pose"].AsDoubles(3);
  r.end_pose = {pose[0], pose[1], pose[2]};
  const double rate = root["control_rate_hz"].AsDouble();
  if (!(rate > 0 && rate <= 1000)) root["control_rate_hz"].Fail("not a control rate");
  // Records of this version hold each table's hash; one without them is read unverified.
  std::map<std::string, std::string> hashes;
  if (root.Has("hashes")) {
    const YamlReader h = root["hashes"].RequireMap();
    for (const std::string& name : h.Keys()) hashes[name] = h[name].AsString();
  }

  const RecordTable cycles(dir, "cycles.csv", hashes);
  {
    const int t = cycles.Col("t"), x = cycles.Col("x"), y = cycles.Col("y"),
              th = cycles.Col("theta"), v = cycles.Col("v"), wc = cycles.Col("w"),
              cv = cycles.Col("cmd_v"), cw = cycles.Col("cmd_w"), u = cycles.Col("under_object");
    std::vector<int> ms;
    for (const char* s :
         {"sense_ms", "fuse_ms", "imagine_ms", "plan_ms", "costmap_ms", "local_ms", "safety_ms"})
      ms.push_back(cycles.Col(s));
    for (size_t i = 0; i < cycles.rows(); ++i) {
      Cycle c;
      c.t = cycles.Num(i, t);
      c.pose = {cycles.Num(i, x), cycles.Num(i, y), cycles.Num(i, th)};
      c.robot_v = cycles.Num(i, v);
      c.robot_w = cycles.Num(i, wc);
      c.v = cycles.Num(i, cv);
      c.w = cycles.Num(i, cw);
      c.under_object = cycles.Num(i, u) != 0;
      for (size_t k = 0; k < ms.size(); ++k) c.stage_ms[k] = cycles.Num(i, ms[k]);
      if (!r.cycles.empty() && !(c.t > r.cycles.back().t))
        throw ParseError(cycles.file(), "t (line " + std::to_string(i + 2) + ")", cycles.Text(i, t),
                         "cycles are in time order (this one is not after the one before)");
      r.cycles.push_back(std::move(c));
    }
  }
  const RecordTable band(dir, "band.csv", hashes);
  {
    const int n = band.Col("cycle"), x = band.Col("x"), y = band.Col("y"), th = band.Col("theta");
    for (size_t i = 0; i < band.rows(); ++i) {
      const long k = band.Int(i, n);
      if (k >= static_cast<long>(r.cycles.size()))
        throw ParseError(band.file(), "cycle (line " + std::to_string(i + 2) + ")", band.Text(i, n),
                         "no such cycle in cycles.csv");
      r.cycles[static_cast<size_t>(k)].local_plan.push_back(
          {band.Num(i, x), band.Num(i, y), band.Num(i, th)});
    }
  }
  const RecordTable plans(dir, "plans.csv", hashes);
  {
    const int n = plans.Col("plan"), t = plans.Col("t"), f = plans.Col("fallback"),
              x = plans.Col("x"), y = plans.Col("y");
    for (size_t i = 0; i < plans.rows(); ++i) {
      const long k = plans.Int(i, n);
      if (k != static_cast<long>(r.plans.size()) - 1) {
        if (k != static_cast<long>(r.plans.size()))
          throw ParseError(plans.file(), "plan (line " + std::to_string(i + 2) + ")",
                           plans.Text(i, n), "plans are numbered in order from 0");
        r.plans.push_back({plans.Num(i, t), plans.Num(i, f) != 0, {}});
      }
      r.plans.back().points.emplace_back(plans.Num(i, x), plans.Num(i, y));
    }
  }
  const RecordTable scans(dir, "scans.csv", hashes);
  long long scans_numbered = 0;
  {
    const int n = scans.Col("scan"), t = scans.Col("t"), x = scans.Col("x"), y = scans.Col("y"),
              th = scans.Col("theta"), a = scans.Col("angle_rad"), rg = scans.Col("range_m"),
              c = scans.Col("class");
    long last = -1;
    for (size_t i = 0; i < scans.rows(); ++i) {
      scans_numbered = std::max<long long>(scans_numbered, scans.Int(i, n) + 1);
      const long k = scans.Int(i, n);
      if (k < last)
        throw ParseError(scans.file(), "scan (line " + std::to_string(i + 2) + ")",
                         scans.Text(i, n), "scans are in order");
      if (k != last) {
        r.scans.push_back(
            {scans.Num(i, t), {scans.Num(i, x), scans.Num(i, y), scans.Num(i, th)}, {}, {}});
        last = k;
      }
      ScanReturns& s = r.scans.back();
      const double angle = s.pose.theta + scans.Num(i, a), range = scans.Num(i, rg);
      s.points.emplace_back(s.pose.x + range * std::cos(angle), s.pose.y + range * std::sin(angle));
      s.classes.push_back(static_cast<int>(scans.Int(i, c)));
    }
  }
  const RecordTable steps(dir, "imagination.csv", hashes);
  {
    const int t = steps.Col("t"), ox = steps.Col("origin_x"), oy = steps.Col("origin_y"),
              rs = steps.Col("resolution"), ww = steps.Col("width"), hh = steps.Col("height"),
              cells = steps.Col("cells");
    for (size_t i = 0; i < steps.rows(); ++i) {
      const long sw = steps.Int(i, ww), sh = steps.Int(i, hh);
      const double sr = steps.Num(i, rs);
      const std::string& text = steps.Text(i, cells);
      if (!(sr > 0) || sw <= 0 || sh <= 0 || sw * sh > 1000000 ||
          text.size() != static_cast<size_t>(sw * sh))
        throw ParseError(steps.file(), "cells (line " + std::to_string(i + 2) + ")",
                         std::to_string(text.size()) + " characters", "not width x height cells");
      Window win{steps.Num(i, t), Grid8(static_cast<int>(sw), static_cast<int>(sh), sr,
                                        {steps.Num(i, ox), steps.Num(i, oy)})};
      for (size_t k = 0; k < text.size(); ++k) {
        const char ch = text[k];
        if (ch != '0' && ch != '1' && ch != '-')
          throw ParseError(steps.file(), "cells (line " + std::to_string(i + 2) + ")",
                           std::string(1, ch), "a cell is 1, 0 or -");
        win.cells.data()[k] = ch == '1' ? 1 : ch == '0' ? 0 : 255;
      }
      r.windows.push_back(std::move(win));
    }
  }
  const RecordTable fused(dir, "fused.csv", hashes);
  {
    const int t = fused.Col("t"), f = fused.Col("file");
    for (size_t i = 0; i < fused.rows(); ++i) {
      const std::string& name = fused.Text(i, f);
      if (name.find("..") != std::string::npos || name.empty() || name[0] == '/')
        throw ParseError(fused.file(), "file (line " + std::to_string(i + 2) + ")", name,
                         "a file inside the record");
      r.fused.push_back({fused.Num(i, t), (fs::path(dir) / name).string()});
    }
  }
  const RecordTable events(dir, "events.csv", hashes);
  {
    const int t = events.Col("t"), k = events.Col("event"), d = events.Col("detail");
    for (size_t i = 0; i < events.rows(); ++i)
      r.events.push_back({events.Num(i, t), events.Text(i, k), events.Text(i, d)});
  }
  if (r.cycles.empty()) throw ParseError(cycles.file(), "", "", "no cycles recorded");
  // The episode ends within its cycles: at or after the last one, within two control periods.
  if (!(r.end_t >= r.cycles.back().t - 1e-6 && r.end_t <= r.cycles.back().t + 2.0 / rate))
    end["t"].Fail("the episode's end lies outside its cycles (" + FormatValue(r.cycles.front().t) +
                  " to " + FormatValue(r.cycles.back().t) + " s)");
  // And it holds what record.yaml counts.
  if (root.Has("counts")) {
    const YamlReader counts = root["counts"].RequireMap();
    counts.RequireKnownKeys(
        {"cycles", "plans", "scans", "imagination_steps", "fused_images", "events"});
    for (const auto& [key, n] :
         std::vector<std::pair<std::string, size_t>>{{"cycles", r.cycles.size()},
                                                     {"plans", r.plans.size()},
                                                     {"imagination_steps", r.windows.size()},
                                                     {"fused_images", r.fused.size()},
                                                     {"events", r.events.size()}})
      if (counts.Has(key) && counts[key].AsInt() != static_cast<long long>(n))
        counts[key].Fail("the record's tables hold " + std::to_string(n));
    // A scan without a return has no row: scans.csv numbers at most as many as counted.
    if (counts.Has("scans") && counts["scans"].AsInt() < scans_numbered)
      counts["scans"].Fail("scans.csv numbers " + std::to_string(scans_numbered) + " scans");
  }
  return r;
}

cv::Mat EpisodeRecord::FusedAt(double t) const {
  const Fused* at = nullptr;
  for (const auto& f : fused)
    if (f.t <= t + 1e-9) at = &f;
  if (!at) return {};
  cv::Mat img = DecodeImageFile(at->file);
  if (img.rows != geometry.height() || img.cols != geometry.width())
    throw ParseError(at->file, "", std::to_string(img.cols) + " x " + std::to_string(img.rows),
                     "not the record's grid size");
  return img;
}

}  // namespace imaginav::sim
