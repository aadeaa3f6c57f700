#include "imagination/dataset_format.h"

#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/io.h"
#include "core/npz.h"

namespace imaginav::imagination {
namespace {

constexpr size_t kPacked60 = kIn * kIn / 8;
constexpr size_t kPacked100 = kBig * kBig / 8;
static_assert(kIn * kIn % 8 == 0 && kBig * kBig % 8 == 0, "bit packing needs whole bytes");

template <typename T>
void Put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void PutPacked(std::string& out, const std::vector<std::uint8_t>& cells, size_t n) {
  IMAGINAV_CHECK(cells.size() == n, "ground truth has the wrong size");
  std::string bytes(n / 8, '\0');
  for (size_t i = 0; i < n; ++i)
    if (cells[i]) bytes[i / 8] = static_cast<char>(bytes[i / 8] | (1 << (i % 8)));
  out += bytes;
}

std::vector<std::uint8_t> Unpack(const char* p, size_t n) {
  std::vector<std::uint8_t> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = (static_cast<unsigned char>(p[i / 8]) >> (i % 8)) & 1;
  return out;
}

}  // namespace

size_t DatasetRecordBytes(std::uint32_t version) {
  const size_t history = version >= kDatasetVersionHistory ? 2 * kBig * kBig : 0;
  return sizeof(std::int32_t) + 3 * sizeof(double) + kIn * kIn + history + 2 * kPacked60 +
         2 * kPacked100;
}

std::vector<std::uint8_t> DatasetSample::Observation(const sensing::ObservationSpec& spec,
                                                     int window, double memory_s,
                                                     const std::string& source) const {
  using sensing::ObservationKind;
  IMAGINAV_CHECK(spec.size <= window && (window == kIn || window == kBig), "bad window");
  if (spec.kind == ObservationKind::kScan && spec.size == kIn)
    return window == kIn ? labels : Input100();
  const auto& full = spec.kind == ObservationKind::kScan ? scan100 : memory100;
  if (full.empty())
    throw ValidationError(source, "observation", spec.Describe(),
                          "the dataset holds no history: make it with imaginav-dataset "
                          "--memory-s");
  if (spec.kind == ObservationKind::kMemory && spec.memory_s != memory_s) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g s (the dataset: %g s)", spec.memory_s, memory_s);
    throw ValidationError(source, "observation.memory_s", buf,
                          "the dataset's memory is of another length");
  }
  if (spec.size == kBig) return full;
  // The 60 x 60 observation: the centre of the 100 x 100 one, embedded again if the window is
  // larger.
  std::vector<std::uint8_t> out(static_cast<size_t>(window) * window, 0);
  const int off = (kBig - kIn) / 2, put = (window - kIn) / 2;
  for (int iy = 0; iy < kIn; ++iy)
    for (int ix = 0; ix < kIn; ++ix)
      out[(iy + put) * window + ix + put] = full[(iy + off) * kBig + ix + off];
  return out;
}

std::string DatasetNpz(const DatasetHeader& header, const std::vector<DatasetSample>& samples) {
  NpzWriter npz;
  const size_t n = samples.size();
  auto cells = [&](const char* name, int side, auto member) {
    std::string data;
    data.reserve(n * side * side);
    for (const DatasetSample& s : samples) {
      const std::vector<std::uint8_t>& v = s.*member;
      IMAGINAV_CHECK(v.size() == static_cast<size_t>(side) * side, "sample window size");
      data.append(reinterpret_cast<const char*>(v.data()), v.size());
    }
    npz.Add(name, "|u1", {n, static_cast<size_t>(side), static_cast<size_t>(side)},
            std::move(data));
  };
  cells("labels", kIn, &DatasetSample::labels);
  const bool history = !samples.empty() && !samples[0].scan100.empty();
  if (history) {
    cells("scan100", kBig, &DatasetSample::scan100);
    cells("memory100", kBig, &DatasetSample::memory100);
  }
  cells("gt60", kIn, &DatasetSample::gt60);
  cells("gt60ext", kIn, &DatasetSample::gt60ext);
  cells("gt100", kBig, &DatasetSample::gt100);
  cells("gt100ext", kBig, &DatasetSample::gt100ext);
  std::string pose, map;
  for (const DatasetSample& s : samples) {
    for (double v : {s.x, s.y, s.theta}) pose.append(reinterpret_cast<const char*>(&v), 8);
    map.append(reinterpret_cast<const char*>(&s.map), 4);
  }
  npz.Add("pose", "<f8", {n, 3}, std::move(pose));
  npz.Add("map", "<i4", {n}, std::move(map));
  size_t longest = 1;
  for (const auto& m : header.maps) longest = std::max(longest, m.size());
  std::string names;  // UTF-32LE, fixed width (the names are ASCII)
  for (const auto& m : header.maps)
    for (size_t i = 0; i < longest; ++i) {
      const std::uint32_t c = i < m.size() ? static_cast<unsigned char>(m[i]) : 0;
      names.append(reinterpret_cast<const char*>(&c), 4);
    }
  npz.Add("maps", "<U" + std::to_string(longest), {header.maps.size()}, std::move(names));
  npz.Add("memory_s", "<f8", {}, std::string(reinterpret_cast<const char*>(&header.memory_s), 8));
  npz.Add("seed", "<u8", {}, std::string(reinterpret_cast<const char*>(&header.seed), 8));
  return npz.bytes();
}

std::string DatasetNpzReadme() {
  return "# dataset.npz\n\n"
         "The samples of an imaginav dataset as NumPy arrays (`numpy.load`), sample i in row i:\n\n"
         "| array | type | shape | what |\n|---|---|---|---|\n"
         "| labels | uint8 | N x 60 x 60 | the current scan's observation: 0 unknown, 1 free, 2 "
         "wall, 3 chair, 4 table |\n"
         "| scan100, memory100 | uint8 | N x 100 x 100 | with history only: the 100 x 100 scan "
         "and the semantic memory of memory_s seconds |\n"
         "| gt60, gt60ext | uint8 | N x 60 x 60 | the normal and extended truths, 0/1 |\n"
         "| gt100, gt100ext | uint8 | N x 100 x 100 | the same for the 100 x 100 window |\n"
         "| pose | float64 | N x 3 | x, y, theta of the robot [m, m, rad] |\n"
         "| map | int32 | N | index into maps |\n"
         "| maps | unicode | M | the map names |\n"
         "| memory_s, seed | float64, uint64 | scalar | the memory's seconds, the seed |\n\n"
         "Windows are map-aligned and centred on the robot's cell, 0.05 m per cell; row 0 is "
         "the lowest y, column 0 the lowest x. python/imaginav/model.py builds a model's input "
         "from them; docs/pytorch.md in the repository has the round trip.\n";
}

std::vector<std::uint8_t> DatasetSample::Input100() const {
  std::vector<std::uint8_t> out(kBig * kBig, 0);
  const int off = (kBig - kIn) / 2;
  for (int iy = 0; iy < kIn; ++iy)
    for (int ix = 0; ix < kIn; ++ix) out[(iy + off) * kBig + ix + off] = labels[iy * kIn + ix];
  return out;
}

const std::vector<std::uint8_t>& DatasetSample::Truth(int size, bool extended) const {
  IMAGINAV_CHECK(size == kIn || size == kBig, "window size must be 60 or 100");
  if (size == kIn) return extended ? gt60ext : gt60;
  return extended ? gt100ext : gt100;
}

void WriteDataset(const std::string& path, const DatasetHeader& header,
                  const std::vector<DatasetSample>& samples) {
  const std::uint32_t version = header.version;
  IMAGINAV_CHECK(version == kDatasetVersion || version == kDatasetVersionHistory,
                 "unknown dataset version");
  std::string records;
  records.reserve(samples.size() * DatasetRecordBytes(version));
  for (const auto& s : samples) {
    Put(records, s.map);
    Put(records, s.x);
    Put(records, s.y);
    Put(records, s.theta);
    IMAGINAV_CHECK(s.labels.size() == kIn * kIn, "labels have the wrong size");
    records.append(reinterpret_cast<const char*>(s.labels.data()), s.labels.size());
    if (version == kDatasetVersionHistory) {
      IMAGINAV_CHECK(s.scan100.size() == kBig * kBig && s.memory100.size() == kBig * kBig,
                     "history labels have the wrong size");
      records.append(reinterpret_cast<const char*>(s.scan100.data()), s.scan100.size());
      records.append(reinterpret_cast<const char*>(s.memory100.data()), s.memory100.size());
    }
    PutPacked(records, s.gt60, kIn * kIn);
    PutPacked(records, s.gt60ext, kIn * kIn);
    PutPacked(records, s.gt100, kBig * kBig);
    PutPacked(records, s.gt100ext, kBig * kBig);
  }
  std::string out(kDatasetMagic, 8);
  Put(out, version);
  Put(out, static_cast<std::uint32_t>(kIn));
  Put(out, static_cast<std::uint32_t>(kBig));
  Put(out, static_cast<std::uint32_t>(samples.size()));
  Put(out, static_cast<std::uint32_t>(header.maps.size()));
  Put(out, header.seed);
  Put(out, static_cast<std::uint64_t>(DatasetRecordBytes(version)));
  Put(out, Fnv1a64(records.data(), records.size()));
  if (version == kDatasetVersionHistory) Put(out, header.memory_s);
  for (const auto& m : header.maps) {
    Put(out, static_cast<std::uint32_t>(m.size()));
    out += m;
  }
  const std::uint64_t first = out.size() + samples.size() * sizeof(std::uint64_t);
  for (size_t i = 0; i < samples.size(); ++i)
    Put(out, static_cast<std::uint64_t>(first + i * DatasetRecordBytes(version)));
  out += records;
  WriteFileAtomic(path, out);
}

DatasetReader::DatasetReader(const std::string& path) : path_(path), data_(ReadInput(path)) {
  size_t pos = 0;
  auto need = [&](size_t n, const char* what) {
    if (data_.size() - pos < n || pos > data_.size())
      throw ParseError(path_, what, "",
                       "file is truncated (" + std::to_string(data_.size()) + " bytes)");
  };
  auto get32 = [&](const char* what) {
    need(4, what);
    std::uint32_t v;
    std::memcpy(&v, data_.data() + pos, 4);
    pos += 4;
    return v;
  };
  auto get64 = [&](const char* what) {
    need(8, what);
    std::uint64_t v;
    std::memcpy(&v, data_.data() + pos, 8);
    pos += 8;
    return v;
  };
  if (data_.size() < 8 || std::memcmp(data_.data(), kDatasetMagic, 8) != 0)
    throw ParseError(path_, "magic", "", "not an imaginav dataset (wrong magic)");
  pos = 8;
  header_.version = get32("version");
  if (header_.version != kDatasetVersion && header_.version != kDatasetVersionHistory)
    throw ParseError(path_, "version", std::to_string(header_.version),
                     "unsupported dataset version (expected " + std::to_string(kDatasetVersion) +
                         " or " + std::to_string(kDatasetVersionHistory) + ")");
  const std::uint32_t in = get32("input_size"), big = get32("large_size");
  if (in != kIn || big != kBig)
    throw ParseError(path_, "input_size", std::to_string(in) + "/" + std::to_string(big),
                     "expected window sizes 60/100");
  header_.sample_count = get32("sample_count");
  const std::uint32_t maps = get32("map_count");
  header_.seed = get64("seed");
  const std::uint64_t record = get64("record_bytes");
  const std::uint64_t checksum = get64("checksum");
  header_.checksum = checksum;
  if (header_.version == kDatasetVersionHistory) {
    const std::uint64_t bits = get64("memory_s");
    std::memcpy(&header_.memory_s, &bits, 8);
    if (!(header_.memory_s > 0.0 && header_.memory_s <= 60.0))
      throw ParseError(path_, "memory_s", std::to_string(header_.memory_s), "must be in (0, 60]");
  }
  if (record != DatasetRecordBytes(header_.version))
    throw ParseError(path_, "record_bytes", std::to_string(record), "unexpected record size");
  if (header_.sample_count == 0) throw ParseError(path_, "sample_count", "0", "empty dataset");
  if (maps > 100000) throw ParseError(path_, "map_count", std::to_string(maps), "implausible");
  for (std::uint32_t m = 0; m < maps; ++m) {
    const std::uint32_t len = get32("map names");
    need(len, "map names");
    header_.maps.emplace_back(data_.data() + pos, len);
    pos += len;
  }
  need(static_cast<size_t>(header_.sample_count) * 8, "index");
  offsets_.resize(header_.sample_count);
  for (auto& o : offsets_) o = get64("index");
  const std::uint64_t expected_end =
      pos + static_cast<std::uint64_t>(header_.sample_count) * record;
  if (data_.size() < expected_end)
    throw ParseError(path_, "records", "",
                     "file is truncated (" + std::to_string(data_.size()) + " of " +
                         std::to_string(expected_end) + " bytes)");
  if (data_.size() > expected_end) throw ParseError(path_, "records", "", "trailing bytes");
  for (size_t i = 0; i < offsets_.size(); ++i)
    if (offsets_[i] != pos + i * record)
      throw ParseError(path_, "index", std::to_string(i), "index entry points outside the records");
  if (Fnv1a64(data_.data() + pos, expected_end - pos) != checksum)
    throw ParseError(path_, "checksum", "", "records are corrupted (checksum mismatch)");
}

DatasetSample DatasetReader::Get(size_t i) const {
  IMAGINAV_CHECK(i < offsets_.size(), "sample index out of range");
  const char* p = data_.data() + offsets_[i];
  DatasetSample s;
  std::memcpy(&s.map, p, 4);
  std::memcpy(&s.x, p + 4, 8);
  std::memcpy(&s.y, p + 12, 8);
  std::memcpy(&s.theta, p + 20, 8);
  p += 28;
  s.labels.assign(p, p + kIn * kIn);
  p += kIn * kIn;
  if (header_.version == kDatasetVersionHistory) {
    s.scan100.assign(p, p + kBig * kBig);
    p += kBig * kBig;
    s.memory100.assign(p, p + kBig * kBig);
    p += kBig * kBig;
  }
  s.gt60 = Unpack(p, kIn * kIn);
  p += kPacked60;
  s.gt60ext = Unpack(p, kIn * kIn);
  p += kPacked60;
  s.gt100 = Unpack(p, kBig * kBig);
  p += kPacked100;
  s.gt100ext = Unpack(p, kBig * kBig);
  return s;
}

}  // namespace imaginav::imagination
