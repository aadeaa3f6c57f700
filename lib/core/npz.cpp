#include "core/npz.h"

#include <array>

#include "core/error.h"

namespace imaginav {

std::uint32_t Crc32(const char* data, size_t n) {
  static const auto kTable = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (size_t i = 0; i < n; ++i)
    c = kTable[(c ^ static_cast<unsigned char>(data[i])) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

namespace {

void U16(std::string& s, unsigned v) {
  s += static_cast<char>(v & 0xFF);
  s += static_cast<char>((v >> 8) & 0xFF);
}
void U32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}

// The .npy file: magic, version 1.0, the header dictionary padded to 64 bytes, the data.
std::string Npy(const std::string& dtype, const std::vector<size_t>& shape,
                const std::string& data) {
  std::string dims;  // (), (a,), (a, b)
  for (size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) dims += ",";
  std::string header =
      "{'descr': '" + dtype + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string npy = "\x93NUMPY";
  npy += '\x01';
  npy += '\x00';
  U16(npy, static_cast<unsigned>(header.size()));
  return npy + header + data;
}

}  // namespace

void NpzWriter::Add(const std::string& name, const std::string& dtype,
                    const std::vector<size_t>& shape, std::string data) {
  IMAGINAV_CHECK(!closed_, "an npz archive takes no arrays after bytes()");
  const std::string file = name + ".npy";
  const std::string npy = Npy(dtype, shape, data);
  data.clear();
  if (out_.size() + npy.size() + 30 + file.size() > 0xFFFFFFF0ULL)
    throw IoError(name, "", "", "the npz archive would exceed 4 GiB");
  Entry e;
  e.name = file;
  e.crc = Crc32(npy.data(), npy.size());
  e.size = static_cast<std::uint32_t>(npy.size());
  e.offset = static_cast<std::uint32_t>(out_.size());
  // Local file header: stored (method 0), no data descriptor.
  U32(out_, 0x04034b50U);
  U16(out_, 20);
  U16(out_, 0);
  U16(out_, 0);
  U16(out_, 0);
  U16(out_, 0x21);  // 1980-01-01
  U32(out_, e.crc);
  U32(out_, e.size);
  U32(out_, e.size);
  U16(out_, static_cast<unsigned>(file.size()));
  U16(out_, 0);
  out_ += file;
  out_ += npy;
  entries_.push_back(e);
}

const std::string& NpzWriter::bytes() const {
  if (closed_) return out_;
  closed_ = true;
  const auto start = static_cast<std::uint32_t>(out_.size());
  for (const Entry& e : entries_) {
    U32(out_, 0x02014b50U);
    U16(out_, 20);
    U16(out_, 20);
    U16(out_, 0);
    U16(out_, 0);
    U16(out_, 0);
    U16(out_, 0x21);
    U32(out_, e.crc);
    U32(out_, e.size);
    U32(out_, e.size);
    U16(out_, static_cast<unsigned>(e.name.size()));
    U16(out_, 0);
    U16(out_, 0);
    U16(out_, 0);
    U16(out_, 0);
    U32(out_, 0);
    U32(out_, e.offset);
    out_ += e.name;
  }
  const auto size = static_cast<std::uint32_t>(out_.size() - start);
  U32(out_, 0x06054b50U);
  U16(out_, 0);
  U16(out_, 0);
  U16(out_, static_cast<unsigned>(entries_.size()));
  U16(out_, static_cast<unsigned>(entries_.size()));
  U32(out_, size);
  U32(out_, start);
  U16(out_, 0);
  return out_;
}

}  // namespace imaginav
