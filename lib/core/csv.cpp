// core/io.h: CSV writing and parsing, and the shortest exact text of a double.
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
std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // The shortest text that reads back as the same double (std::to_chars), e.g. 60, 0.1, 1e+300.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
  for (size_t i = 0; i < header.size(); ++i) text_ += (i ? "," : "") + header[i];
  text_ += "\n";
}

CsvWriter& CsvWriter::Col(const std::string& s) {
  IMAGINAV_CHECK(in_row_ < columns_, "too many CSV columns");
  const bool quote = s.find_first_of(",\"\n") != std::string::npos;
  std::string cell = s;
  if (quote) {
    cell = "\"";
    for (char c : s) cell += c == '"' ? std::string("\"\"") : std::string(1, c);
    cell += "\"";
  }
  text_ += (in_row_++ ? "," : "") + cell;
  return *this;
}
CsvWriter& CsvWriter::Col(double v) { return Col(FormatDouble(v)); }
CsvWriter& CsvWriter::Col(long long v) { return Col(std::to_string(v)); }
void CsvWriter::EndRow() {
  IMAGINAV_CHECK(in_row_ == columns_, "CSV row has the wrong number of columns");
  text_ += "\n";
  in_row_ = 0;
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable ParseCsv(const std::string& text, const std::string& source) {
  CsvTable t;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  int line = 1;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (t.header.empty() && t.rows.empty() && row.size() >= 1 && !any) {
      t.header = row;
    } else {
      if (row.size() != t.header.size())
        throw ParseError(source, "line " + std::to_string(line), std::to_string(row.size()),
                         "row has " + std::to_string(row.size()) + " cells, header " +
                             std::to_string(t.header.size()));
      t.rows.push_back(row);
    }
    any = true;
    row.clear();
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      end_row();
      ++line;
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (quoted) throw ParseError(source, "line " + std::to_string(line), "", "unterminated quote");
  if (!cell.empty() || !row.empty()) end_row();
  if (t.header.empty()) throw ParseError(source, "", "", "empty CSV file (no header)");
  return t;
}

}  // namespace imaginav
