// core/io.h: map_server's PGM + YAML pairs, written and read.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "core/io.h"
#include "core/yaml_reader.h"

namespace imaginav {
namespace fs = std::filesystem;
namespace {

std::string MapServerYaml(const MapServerInfo& info) {
  std::ostringstream s;
  s << "image: " << info.image << "\n"
    << "resolution: " << FormatDouble(info.resolution) << "\n"
    << "origin: [" << FormatDouble(info.origin.x()) << ", " << FormatDouble(info.origin.y())
    << ", 0.0]\n"
    << "negate: " << info.negate << "\n"
    << "occupied_thresh: " << FormatDouble(info.occupied_thresh) << "\n"
    << "free_thresh: " << FormatDouble(info.free_thresh) << "\n";
  if (info.mode != "trinary") s << "mode: " << info.mode << "\n";
  return s.str();
}

}  // namespace

void AddMapServerRaw(OutputSet& out, const std::string& stem, const Grid8& pixels) {
  MapServerInfo info;
  info.image = stem + ".pgm";
  info.resolution = pixels.resolution();
  info.origin = pixels.origin();
  out.Add(stem + ".pgm", EncodePgm(pixels));
  out.Add(stem + ".yaml", MapServerYaml(info));
}

void AddMapServerCosts(OutputSet& out, const std::string& stem, const Grid8& costs) {
  MapServerInfo info;
  info.image = stem + ".pgm";
  info.resolution = costs.resolution();
  info.origin = costs.origin();
  info.mode = "scale";
  info.occupied_thresh = kCostOccupiedThresh;
  info.free_thresh = kCostFreeThresh;
  Grid8 pix(costs.width(), costs.height(), costs.resolution(), costs.origin());
  for (size_t i = 0; i < pix.size(); ++i) pix.data()[i] = 255 - costs.data()[i];
  out.Add(stem + ".pgm", EncodePgm(pix));
  out.Add(stem + ".yaml", MapServerYaml(info));
}

void AddMapServer(OutputSet& out, const std::string& stem, const Grid8& occupancy) {
  Grid8 pix(occupancy.width(), occupancy.height(), occupancy.resolution(), occupancy.origin());
  for (size_t i = 0; i < pix.size(); ++i) {
    const unsigned char v = occupancy.data()[i];
    pix.data()[i] = v == kOccUnknown ? 205 : (v >= 65 ? 0 : 254);
  }
  AddMapServerRaw(out, stem, pix);
}

namespace {

MapServerInfo ReadMapServerYaml(const std::string& yaml_path) {
  const YamlReader root(yaml_path, LoadYamlFile(yaml_path));
  root.RequireMap();
  root.RequireKnownKeys(
      {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  MapServerInfo info;
  info.image = root["image"].AsString();
  info.resolution = root["resolution"].AsDouble();
  if (!(info.resolution > 0.0 && info.resolution <= 10.0))
    root["resolution"].Fail("must be in (0, 10] m per cell");
  const YamlReader o = root["origin"].RequireSequence();
  if (o.size() != 3) o.Fail("expected [x, y, yaw]");
  const auto xyz = o.AsDoubles(3);
  info.origin = {xyz[0], xyz[1]};
  if (xyz[2] != 0.0) o.Fail("a rotated map (yaw != 0) is not supported");
  if (root.Has("occupied_thresh")) info.occupied_thresh = root["occupied_thresh"].AsDouble();
  if (root.Has("free_thresh")) info.free_thresh = root["free_thresh"].AsDouble();
  if (!(info.free_thresh >= 0.0 && info.free_thresh < info.occupied_thresh &&
        info.occupied_thresh <= 1.0))
    root["free_thresh"].Fail("thresholds need 0 <= free_thresh < occupied_thresh <= 1");
  if (root.Has("negate")) {
    info.negate = root["negate"].AsInt32();
    if (info.negate != 0 && info.negate != 1) root["negate"].Fail("expected 0 or 1");
  }
  if (root.Has("mode")) {
    info.mode = root["mode"].AsString();
    if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw")
      root["mode"].Fail("unknown mode (expected trinary, scale or raw)");
  }
  const fs::path img = fs::path(yaml_path).parent_path() / info.image;
  if (!fs::is_regular_file(img))
    root["image"].Fail("image file not found (resolved to " + img.string() + ")");
  return info;
}

// The mean of the colour channels, as map_server reads a pixel; alpha 0 marks unknown (255).
cv::Mat MeanOfChannels(const cv::Mat& img, bool* has_alpha) {
  *has_alpha = img.channels() == 4 || img.channels() == 2;
  if (img.channels() == 1) return img;
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  const int colours = *has_alpha ? img.channels() - 1 : img.channels();
  cv::Mat sum(img.size(), CV_32S, cv::Scalar(0));
  for (int c = 0; c < colours; ++c) {
    cv::Mat c32;
    ch[c].convertTo(c32, CV_32S);
    sum += c32;
  }
  cv::Mat mean;
  sum.convertTo(mean, CV_8U, 1.0 / colours);
  if (*has_alpha) mean.setTo(cv::Scalar(255), ch.back() == 0);
  return mean;
}

}  // namespace

Grid8 ReadMapServer(const std::string& yaml_path, MapServerInfo* info_out) {
  const MapServerInfo info = ReadMapServerYaml(yaml_path);
  const std::string img_path = (fs::path(yaml_path).parent_path() / info.image).string();
  const cv::Mat decoded = DecodeImageBytes(img_path, ReadFile(img_path), cv::IMREAD_UNCHANGED);
  if (decoded.empty() || decoded.depth() != CV_8U)
    throw ParseError(img_path, "", "", "not a readable 8-bit PGM/PNG image");
  bool has_alpha = false;
  const cv::Mat mean = MeanOfChannels(decoded, &has_alpha);
  cv::Mat alpha;
  if (has_alpha) cv::extractChannel(decoded, alpha, decoded.channels() - 1);
  Grid8 pix = ImageToGrid(mean, info.resolution, info.origin);
  Grid8 transparent(pix.width(), pix.height(), pix.resolution(), pix.origin());
  if (has_alpha) transparent = ImageToGrid(alpha == 0, info.resolution, info.origin);
  Grid8 occ(pix.width(), pix.height(), pix.resolution(), pix.origin());
  for (size_t i = 0; i < pix.size(); ++i) {
    const int v = pix.data()[i];
    if (info.mode == "raw") {  // the pixel is the occupancy value itself
      occ.data()[i] = v <= 100 ? static_cast<unsigned char>(v) : kOccUnknown;
      continue;
    }
    const double p = (info.negate ? v : 255 - v) / 255.0;
    const bool scale = info.mode == "scale";
    if (p > info.occupied_thresh && !(scale && transparent.data()[i])) {
      occ.data()[i] = kOccOccupied;
    } else if (p < info.free_thresh && !(scale && transparent.data()[i])) {
      occ.data()[i] = kOccFree;
    } else if (scale && !transparent.data()[i]) {
      occ.data()[i] = static_cast<unsigned char>(99.0 * (p - info.free_thresh) /
                                                 (info.occupied_thresh - info.free_thresh));
    } else {
      occ.data()[i] = kOccUnknown;
    }
  }
  if (info_out) *info_out = info;
  return occ;
}

}  // namespace imaginav
