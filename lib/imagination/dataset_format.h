// The imaginav dataset file: one compact binary file per dataset, readable with the standard
// library alone (no OpenCV, no CGAL), so that training runs wherever libtorch runs.
//
// Layout (little-endian):
//   header   char magic[8] = "IMGNVDS\0"; u32 version = 1; u32 input_size = 60;
//            u32 large_size = 100; u32 sample_count; u32 map_count; u64 seed;
//            u64 record_bytes; u64 checksum (FNV-1a 64 over all record bytes);
//            then map_count map names, each u32 length + bytes
//   index    sample_count x u64: the file offset of each record
//   records  per sample:
//            i32 map (index into the names); f64 x, y, theta (robot pose, map frame)
//            u8 labels[60 * 60]          observation labels (sensing/egocentric.h Label),
//                                        row-major from the bottom row (iy = 0)
//            u8 gt60[450], gt60ext[450]  ground truths 60 x 60, bit-packed (bit i % 8 of byte
//                                        i / 8 is cell i, row-major from the bottom row)
//            u8 gt100[1250], gt100ext[1250]  ground truths 100 x 100, bit-packed alike
// The 100 x 100 input is not stored: it is the 60 x 60 observation embedded in unknown cells
// (Input100 rebuilds it).
//
// Version 2 (datasets with history, imaginav-dataset --memory-s): the header gains f64 memory_s
// after the checksum, and each record after labels[60 * 60] gains
//            u8 scan100[100 * 100]       the current scan alone, 100 x 100 (every return within
//                                        2.5 m in the window)
//            u8 memory100[100 * 100]     the semantic memory of the approach's last memory_s
//                                        seconds (sensing/memory.h), 100 x 100
// The 60 x 60 memory is the centre of memory100 (the windows share the robot cell).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sensing/observation.h"

namespace imaginav::imagination {

constexpr char kDatasetMagic[8] = {'I', 'M', 'G', 'N', 'V', 'D', 'S', '\0'};
constexpr std::uint32_t kDatasetVersion = 1;         // without history
constexpr std::uint32_t kDatasetVersionHistory = 2;  // with scan100 and memory100
constexpr int kIn = 60;                              // observed window [cells]
constexpr int kBig = 100;                            // large window [cells]

struct DatasetSample {
  std::int32_t map = 0;
  double x = 0.0, y = 0.0, theta = 0.0;
  std::vector<std::uint8_t> labels;                          // kIn * kIn
  std::vector<std::uint8_t> gt60, gt60ext, gt100, gt100ext;  // 0/1 per cell, unpacked
  std::vector<std::uint8_t> scan100, memory100;              // version 2 only, kBig * kBig

  // The 100 x 100 input labels (observation in the centre, unknown = 0 around it).
  std::vector<std::uint8_t> Input100() const;
  // The labels a model sees, in its network window of `window` cells (60 or 100): `spec`'s
  // observation, embedded in unknown cells where it is smaller than the window. Throws
  // ValidationError naming `source` when the sample does not hold that observation (a memory or
  // a 100 x 100 scan needs a dataset with history, of the same memory_s).
  std::vector<std::uint8_t> Observation(const sensing::ObservationSpec& spec, int window,
                                        double memory_s, const std::string& source) const;
  // Ground truth for a model's window size (60 or 100) and truth kind.
  const std::vector<std::uint8_t>& Truth(int size, bool extended) const;
};

struct DatasetHeader {
  std::uint32_t version = kDatasetVersion;
  std::uint32_t sample_count = 0;
  std::uint64_t seed = 0;
  double memory_s = 0.0;  // version 2: the seconds of history of memory100
  std::vector<std::string> maps;
  std::uint64_t checksum = 0;  // as read from a file (FNV-1a 64 of the records); unused by writes
};

// Writes a dataset file atomically. Throws IoError.
void WriteDataset(const std::string& path, const DatasetHeader& header,
                  const std::vector<DatasetSample>& samples);

// The dataset as NumPy arrays (numpy.load reads the bytes as an .npz), sample for sample:
//   labels  uint8 [N, 60, 60]      the current scan's observation (sensing::Label)
//   scan100, memory100  uint8 [N, 100, 100]  with history only: the 100 x 100 scan and memory
//   gt60, gt60ext  uint8 [N, 60, 60];  gt100, gt100ext  uint8 [N, 100, 100]  truths, 0/1
//   pose    float64 [N, 3]         x, y, theta of the robot [m, m, rad]
//   map     int32 [N]              index into `maps`
//   maps    unicode [M]            the map names
//   memory_s float64 [], seed uint64 []
// Rows of every window are y upward from the window's origin, columns x (as the grids).
std::string DatasetNpz(const DatasetHeader& header, const std::vector<DatasetSample>& samples);
// The layout above as a short Markdown note, written beside dataset.npz (dataset.npz.md).
std::string DatasetNpzReadme();

// Reads and checks a dataset file (magic, version, sizes, index, checksum). Throws ParseError
// naming the file and what is wrong (wrong magic, unsupported version, truncated, corrupted,
// empty) or IoError.
class DatasetReader {
 public:
  explicit DatasetReader(const std::string& path);
  const DatasetHeader& header() const { return header_; }
  size_t size() const { return header_.sample_count; }
  DatasetSample Get(size_t i) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  DatasetHeader header_;
  std::string data_;
  std::vector<std::uint64_t> offsets_;
};

size_t DatasetRecordBytes(std::uint32_t version = kDatasetVersion);

}  // namespace imaginav::imagination
