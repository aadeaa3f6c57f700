// NumPy's .npz format (a zip archive of .npy arrays, stored without compression), as
// numpy.load reads it; and the CRC-32 the zip format checks its entries with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace imaginav {

// CRC-32 (IEEE 802.3, as zip uses it).
std::uint32_t Crc32(const char* data, size_t n);

class NpzWriter {
 public:
  // Adds NAME.npy: `dtype` in NumPy's notation ("|u1", "<i4", "<f8", "<u8", "<U16"), C order,
  // `data` the raw little-endian elements. Throws IoError when the archive would pass 4 GiB
  // (this writer makes no zip64 archives).
  void Add(const std::string& name, const std::string& dtype, const std::vector<size_t>& shape,
           std::string data);
  // The archive's bytes.
  const std::string& bytes() const;

 private:
  struct Entry {
    std::string name;
    std::uint32_t crc = 0, size = 0, offset = 0;
  };
  mutable std::string out_;
  std::vector<Entry> entries_;
  mutable bool closed_ = false;
};

}  // namespace imaginav
