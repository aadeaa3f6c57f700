// Checked access to a parsed YAML document: every failure throws an InputError that names the
// file, the path of the entry (e.g. "objects[3].pose") with its line, and the offending value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace imaginav {

// Parses a YAML file; throws IoError (unreadable) or ParseError (malformed), naming the file.
YAML::Node LoadYamlFile(const std::string& path);
// The most nodes a document may expand to, aliases counted each time they are used.
constexpr size_t kMaxYamlNodes = 2000000;

// Parses YAML text as if read from `path` (named in errors); throws ParseError, also for a
// repeated mapping key and for a document expanding to more than kMaxYamlNodes nodes.
YAML::Node ParseYamlText(const std::string& text, const std::string& path);

class YamlReader {
 public:
  YamlReader(std::string file, const YAML::Node& node, std::string path = "")
      : file_(std::move(file)), node_(node), path_(std::move(path)) {}

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  // "objects[3].pose (line 12)"
  std::string Where() const;

  bool Has(const std::string& key) const;
  YamlReader operator[](const std::string& key) const;  // required key
  YamlReader operator[](size_t i) const;
  size_t size() const;  // requires a sequence

  YamlReader RequireMap() const;
  YamlReader RequireSequence() const;
  double AsDouble() const;  // finite
  long long AsInt() const;
  int AsInt32() const;  // fails outside the range of int instead of wrapping
  std::string AsString() const;
  // A sequence of exactly n finite numbers (n < 0: any length >= 1).
  std::vector<double> AsDoubles(int n) const;
  bool AsBool() const;
  // The text of a mapping key of this node; fails unless the key is a scalar.
  std::string KeyText(const YAML::Node& key) const;
  // The keys of a mapping, in document order.
  std::vector<std::string> Keys() const;
  // Fails naming the first key of this mapping that is not in `allowed`.
  void RequireKnownKeys(const std::vector<std::string>& allowed) const;

  [[noreturn]] void Fail(const std::string& reason) const;
  [[noreturn]] void FailValue(const std::string& value, const std::string& reason) const;
  std::string ValueText() const;

 private:
  std::string file_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace imaginav
