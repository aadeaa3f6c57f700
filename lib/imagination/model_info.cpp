#include "imagination/model_info.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>

#include "core/error.h"
#include "core/io.h"
#include "core/npz.h"
#include "core/yaml_reader.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

double ModelInfo::TruthMargin() const {
  return extended ? sensing::kExtendPixels * sensing::kEgoResolution : 0.0;
}

namespace {

// A YAML sequence of scalars, each read by `read`.
template <typename T>
std::vector<T> List(const YamlReader& r, T (YamlReader::*read)() const) {
  r.RequireSequence();
  std::vector<T> out;
  for (size_t i = 0; i < r.size(); ++i) out.push_back((r[i].*read)());
  return out;
}
std::vector<std::string> Strings(const YamlReader& r) { return List(r, &YamlReader::AsString); }
std::vector<double> Doubles(const YamlReader& r) { return List(r, &YamlReader::AsDouble); }

}  // namespace

std::string ModelInfo::PathFor(const std::string& model_path) {
  std::filesystem::path p(model_path);
  p.replace_extension(".yaml");
  return p.string();
}

std::string ModelInfo::ToYaml() const {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << name;
  e << YAML::Key << "size" << YAML::Value << size;
  e << YAML::Key << "truth" << YAML::Value << (extended ? "ext" : "normal");
  e << YAML::Key << "observation" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "kind" << YAML::Value << sensing::ObservationKindName(observation.kind);
  e << YAML::Key << "size" << YAML::Value << observation.size;
  if (observation.kind == sensing::ObservationKind::kMemory)
    e << YAML::Key << "memory_s" << YAML::Value << observation.memory_s;
  e << YAML::EndMap;
  e << YAML::Key << "output" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "size" << YAML::Value << OutputSize() << YAML::EndMap;
  e << YAML::Key << "channels" << YAML::Value << YAML::Flow << channels;
  e << YAML::Key << "base" << YAML::Value << base;
  e << YAML::Key << "threshold" << YAML::Value << threshold;
  e << YAML::Key << "mask_sigma" << YAML::Value << mask_sigma;
  e << YAML::Key << "mask_kernel" << YAML::Value << mask_kernel;
  e << YAML::Key << "dataset" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "file" << YAML::Value << dataset;
  e << YAML::Key << "maps" << YAML::Value << YAML::Flow << maps;
  e << YAML::Key << "samples" << YAML::Value << samples;
  e << YAML::Key << "seed" << YAML::Value << seed;
  e << YAML::Key << "hash" << YAML::Value << dataset_hash << YAML::EndMap;
  e << YAML::Key << "epochs" << YAML::Value << epochs;
  e << YAML::Key << "init" << YAML::Value << init;
  const Training& t = training;
  e << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "maps" << YAML::Value << YAML::Flow << t.maps;
  e << YAML::Key << "excluded_maps" << YAML::Value << YAML::Flow << t.excluded_maps;
  e << YAML::Key << "samples" << YAML::Value << t.samples;
  e << YAML::Key << "batch" << YAML::Value << t.batch;
  e << YAML::Key << "lr" << YAML::Value << t.lr;
  e << YAML::Key << "lr_min" << YAML::Value << t.lr_min;
  e << YAML::Key << "schedule" << YAML::Value << t.schedule;
  e << YAML::Key << "seed" << YAML::Value << t.seed;
  e << YAML::Key << "precision" << YAML::Value << t.precision;
  e << YAML::Key << "threads" << YAML::Value << t.threads;
  e << YAML::Key << "augmentation" << YAML::Value << t.augmentation << YAML::EndMap;
  e << YAML::Key << "validation" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "maps" << YAML::Value << YAML::Flow << val_maps;
  e << YAML::Key << "samples" << YAML::Value << val_samples;
  e << YAML::Key << "loss" << YAML::Value << val_loss;
  e << YAML::Key << "iou_raw" << YAML::Value << val_iou;
  e << YAML::Key << "iou" << YAML::Value << val_iou_post << YAML::EndMap;
  const Calibration& c = calibration;
  e << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "revision" << YAML::Value << c.revision;
  e << YAML::Key << "sigmas" << YAML::Value << YAML::Flow << c.sigmas;
  e << YAML::Key << "thresholds" << YAML::Value << YAML::Flow << c.thresholds;
  e << YAML::Key << "paper_iou" << YAML::Value << c.paper_iou;
  e << YAML::Key << "none_iou" << YAML::Value << c.none_iou << YAML::EndMap;
  e << YAML::Key << "train_seconds" << YAML::Value << train_seconds;
  e << YAML::Key << "revision" << YAML::Value << revision;
  if (!provenance.empty()) {
    e << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : provenance) e << YAML::Key << k << YAML::Value << v;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

ModelInfo ModelInfo::Load(const std::string& path) { return Parse(ReadInput(path), path); }

namespace {

// Checks every stored entry of a model archive (a zip, as libtorch writes it) against the CRC-32
// its central directory records, so that a file with corrupted weights is refused instead of
// loaded (libtorch's reader does not check). Entries it cannot check (compressed, zip64) and
// files that are not a zip pass on to libtorch, which reports what it finds.
void VerifyArchive(const std::string& z, const std::string& path) {
  auto u16 = [&](size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(z[at])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(z[at + 1])) << 8;
  };
  auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
  if (z.size() < 22) return;
  size_t eocd = std::string::npos;
  for (size_t i = z.size() - 22;; --i) {
    if (z.compare(i, 4, "PK\x05\x06") == 0) {
      eocd = i;
      break;
    }
    if (i == 0 || z.size() - i > 65557) break;
  }
  if (eocd == std::string::npos) return;
  const std::uint32_t entries = u16(eocd + 10), cd = u32(eocd + 16);
  size_t at = cd;
  for (std::uint32_t e = 0; e < entries; ++e) {
    if (at + 46 > z.size() || z.compare(at, 4, "PK\x01\x02") != 0) return;
    const std::uint32_t method = u16(at + 10), crc = u32(at + 16), csize = u32(at + 20),
                        usize = u32(at + 24), nlen = u16(at + 28), elen = u16(at + 30),
                        clen = u16(at + 32), local = u32(at + 42);
    if (at + 46 + nlen > z.size()) return;
    const std::string name = z.substr(at + 46, nlen);
    at += 46 + nlen + elen + clen;
    if (method != 0 || csize != usize || csize == 0xFFFFFFFFU || local == 0xFFFFFFFFU) continue;
    if (static_cast<size_t>(local) + 30 > z.size() || z.compare(local, 4, "PK\x03\x04") != 0)
      throw ParseError(path, name, "", "a corrupted model archive (no entry where its index says)");
    const size_t data = local + 30 + u16(local + 26) + u16(local + 28);
    if (data + csize > z.size()) throw ParseError(path, name, "", "a truncated model archive");
    if (Crc32(z.data() + data, csize) != crc)
      throw ParseError(path, name, "",
                       "a corrupted model archive: the entry's checksum does not match (replace "
                       "the file, e.g. from git)");
  }
}

}  // namespace

ModelFiles ModelFiles::Read(const std::string& weights_path) {
  ModelFiles f;
  f.weights_path = weights_path;
  f.weights = ReadInput(weights_path);
  VerifyArchive(f.weights, weights_path);
  f.metadata = ReadInput(f.metadata_path());
  return f;
}

std::string ModelFiles::Hash() const { return HashHex(weights + metadata); }

ModelInfo ModelInfo::Parse(const std::string& text, const std::string& path) {
  const YamlReader r(path, ParseYamlText(text, path));
  r.RequireMap();
  ModelInfo m;
  m.name = r["name"].AsString();
  m.size = r["size"].AsInt32();
  if (m.size != 60 && m.size != 100) r["size"].Fail("must be 60 or 100");
  const std::string truth = r["truth"].AsString();
  if (truth != "normal" && truth != "ext") r["truth"].Fail("must be normal or ext");
  m.extended = truth == "ext";
  // The paper's models record neither: the current scan's 60 x 60 window, imagining `size`.
  m.observation = {};
  m.output = m.size;
  if (r.Has("observation")) {
    const YamlReader o = r["observation"];
    o.RequireKnownKeys({"kind", "size", "memory_s"});
    m.observation.kind =
        sensing::ParseObservationKind(o["kind"].AsString(), path, "observation.kind");
    m.observation.size = o["size"].AsInt32();
    if (o.Has("memory_s")) m.observation.memory_s = o["memory_s"].AsDouble();
    m.observation.Validate(path, "observation");
    if (m.observation.size > m.size)
      o["size"].Fail("the observation is larger than the network's window (size " +
                     std::to_string(m.size) + ")");
  }
  if (r.Has("output")) {
    const YamlReader o = r["output"];
    o.RequireKnownKeys({"size"});
    m.output = o["size"].AsInt32();
    if (m.output != 60 && m.output != 100) o["size"].Fail("must be 60 or 100");
    if (m.output > m.size)
      o["size"].Fail("the output is larger than the network's window (size " +
                     std::to_string(m.size) + ")");
  }
  if (std::max(m.output, m.observation.size) != m.size)
    r["size"].Fail("must be the larger of the observation's and the output's sizes");
  const YamlReader ch = r["channels"].RequireSequence();
  m.channels.clear();
  for (size_t i = 0; i < ch.size(); ++i) m.channels.push_back(ch[i].AsString());
  std::vector<std::string> ours(sensing::kChannelNames,
                                sensing::kChannelNames + sensing::kNumChannels);
  if (m.channels != ours)
    ch.Fail("channel encoding differs from this build's (unknown, free, wall, chair, table)");
  m.base = r["base"].AsInt32();
  m.threshold = r["threshold"].AsDouble();
  if (!(m.threshold > 0.0 && m.threshold < 1.0)) r["threshold"].Fail("must be in (0, 1)");
  // mask_sigma 0 with mask_kernel 0: the calibration chose no mask.
  const bool no_mask = r.Has("mask_sigma") && r.Has("mask_kernel") &&
                       r["mask_sigma"].AsDouble() == 0.0 && r["mask_kernel"].AsInt32() == 0;
  if (no_mask) {
    m.mask_sigma = 0.0;
    m.mask_kernel = 0;
  } else {
    if (r.Has("mask_sigma")) {
      m.mask_sigma = r["mask_sigma"].AsDouble();
      if (!(m.mask_sigma > 0.0 && m.mask_sigma <= 1000.0))
        r["mask_sigma"].Fail("must be in (0, 1000], or 0 with mask_kernel 0 (no mask)");
    }
    if (r.Has("mask_kernel")) {
      m.mask_kernel = r["mask_kernel"].AsInt32();
      if (m.mask_kernel < 1 || m.mask_kernel > 2001 || m.mask_kernel % 2 == 0)
        r["mask_kernel"].Fail("must be odd and in [1, 2001], or 0 with mask_sigma 0 (no mask)");
    }
  }
  if (r.Has("dataset")) {
    const YamlReader d = r["dataset"];
    if (d.Has("file")) m.dataset = d["file"].AsString();
    if (d.Has("samples")) m.samples = d["samples"].AsInt();
    if (d.Has("seed")) m.seed = static_cast<unsigned long long>(d["seed"].AsInt());
    if (d.Has("hash")) m.dataset_hash = d["hash"].AsString();
    if (d.Has("maps")) m.maps = Strings(d["maps"]);
  }
  if (r.Has("training")) {
    const YamlReader t = r["training"];
    Training& o = m.training;
    if (t.Has("maps")) o.maps = Strings(t["maps"]);
    if (t.Has("excluded_maps")) o.excluded_maps = Strings(t["excluded_maps"]);
    if (t.Has("samples")) o.samples = t["samples"].AsInt();
    if (t.Has("batch")) o.batch = t["batch"].AsInt32();
    if (t.Has("lr")) o.lr = t["lr"].AsDouble();
    if (t.Has("lr_min")) o.lr_min = t["lr_min"].AsDouble();
    if (t.Has("schedule")) o.schedule = t["schedule"].AsString();
    if (t.Has("seed")) o.seed = static_cast<unsigned long long>(t["seed"].AsInt());
    if (t.Has("precision")) o.precision = t["precision"].AsString();
    if (t.Has("threads")) o.threads = t["threads"].AsInt32();
    if (t.Has("augmentation")) o.augmentation = t["augmentation"].AsString();
  }
  if (r.Has("calibration")) {
    const YamlReader c = r["calibration"];
    Calibration& o = m.calibration;
    if (c.Has("revision")) o.revision = c["revision"].AsString();
    if (c.Has("sigmas")) o.sigmas = Doubles(c["sigmas"]);
    if (c.Has("thresholds")) o.thresholds = Doubles(c["thresholds"]);
    if (c.Has("paper_iou")) o.paper_iou = c["paper_iou"].AsDouble();
    if (c.Has("none_iou")) o.none_iou = c["none_iou"].AsDouble();
  }
  if (r.Has("provenance")) {
    const YamlReader p = r["provenance"].RequireMap();
    for (const std::string& k : p.Keys()) m.provenance[k] = p[k].AsString();
  }
  if (r.Has("epochs")) m.epochs = r["epochs"].AsInt32();
  if (r.Has("init")) m.init = r["init"].AsString();
  if (r.Has("validation")) {
    const YamlReader v = r["validation"];
    if (v.Has("maps")) m.val_maps = Strings(v["maps"]);
    if (v.Has("samples")) m.val_samples = v["samples"].AsInt();
    if (v.Has("loss")) m.val_loss = v["loss"].AsDouble();
    if (v.Has("iou_raw")) m.val_iou = v["iou_raw"].AsDouble();
    if (v.Has("iou")) m.val_iou_post = v["iou"].AsDouble();
  }
  if (r.Has("train_seconds")) m.train_seconds = r["train_seconds"].AsDouble();
  if (r.Has("revision")) m.revision = r["revision"].AsString();
  return m;
}

}  // namespace imaginav::imagination
