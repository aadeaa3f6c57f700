#include "core/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "core/io.h"

namespace imaginav {

YAML::Node LoadYamlFile(const std::string& path) { return ParseYamlText(ReadInput(path), path); }

namespace {

// Fails on a mapping with a repeated key anywhere in the document, and on a document that expands
// (YAML aliases repeat the node they name) to more than kMaxYamlNodes nodes. An alias is the
// very node it names, at the same place in the text, so each node is walked once and its
// expanded size remembered by its position: the check is linear in the text, not in the
// expansion.
class TreeCheck {
 public:
  explicit TreeCheck(const std::string& path) : path_(path) {}

  size_t Size(const YAML::Node& n, int depth = 0) {
    if (depth > kMaxDepth)
      throw ParseError(path_, "", "",
                       "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    const int pos = n.Mark().pos;
    if (pos >= 0) {
      const auto it = sizes_.find(pos);
      if (it != sizes_.end()) {
        if (it->second == kInProgress)  // an alias inside the node it names
          throw ParseError(path_, "", "",
                           "an alias at or below line " + std::to_string(n.Mark().line + 1) +
                               " names a node that contains it (a cycle)");
        return it->second;
      }
      sizes_[pos] = kInProgress;
    }
    size_t size = 1;
    if (n.IsSequence()) {
      for (const auto& c : n) size = Add(size, Size(c, depth + 1));
    } else if (n.IsMap()) {
      std::set<std::string> keys;
      for (const auto& kv : n) {
        if (kv.first.IsScalar() && !keys.insert(kv.first.Scalar()).second)
          throw ParseError(path_, kv.first.Scalar(), "",
                           "duplicate key at line " + std::to_string(kv.first.Mark().line + 1));
        size = Add(size, Add(1, Size(kv.second, depth + 1)));
      }
    }
    if (pos >= 0) sizes_[pos] = size;
    return size;
  }

 private:
  static constexpr int kMaxDepth = 500;
  static constexpr size_t kInProgress = static_cast<size_t>(-1);
  size_t Add(size_t a, size_t b) const {
    if (a + b > kMaxYamlNodes)
      throw ParseError(path_, "", "",
                       "the document expands to more than " + std::to_string(kMaxYamlNodes) +
                           " nodes (aliases repeating large nodes?)");
    return a + b;
  }
  const std::string& path_;
  std::map<int, size_t> sizes_;
};

}  // namespace

YAML::Node ParseYamlText(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, "", "",
                     "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  TreeCheck(path).Size(root);
  return root;
}

std::string YamlReader::Where() const {
  std::string w = path_.empty() ? "(document)" : path_;
  if (node_.IsDefined() && node_.Mark().line >= 0)
    w += " (line " + std::to_string(node_.Mark().line + 1) + ")";
  return w;
}

std::string YamlReader::ValueText() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << node_;
  std::string s = e.c_str();
  std::replace(s.begin(), s.end(), '\n', ' ');  // errors are one line
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void YamlReader::Fail(const std::string& reason) const {
  throw ValidationError(file_, Where(), ValueText(), reason);
}
void YamlReader::FailValue(const std::string& value, const std::string& reason) const {
  throw ValidationError(file_, Where(), value, reason);
}

bool YamlReader::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false");
  const std::string v = node_.Scalar();
  if (v == "true" || v == "True" || v == "yes" || v == "1") return true;
  if (v == "false" || v == "False" || v == "no" || v == "0") return false;
  Fail("expected true or false");
}

std::string YamlReader::KeyText(const YAML::Node& key) const {
  if (!key.IsScalar()) Fail("mapping keys must be plain names");
  return key.Scalar();
}

std::vector<std::string> YamlReader::Keys() const {
  RequireMap();
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(KeyText(kv.first));
  return keys;
}

void YamlReader::RequireKnownKeys(const std::vector<std::string>& allowed) const {
  RequireMap();
  for (const auto& kv : node_) {
    const std::string key = KeyText(kv.first);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    // A long list (the episode's 200 options) is no help in one line: its size instead.
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    list = allowed.size() <= 16
               ? "expected one of: " + list
               : "not one of the " + std::to_string(allowed.size()) + " keys known here";
    const std::string where = path_.empty() ? key : path_ + "." + key;
    const int line = kv.first.Mark().line;
    throw ValidationError(file_,
                          where + (line >= 0 ? " (line " + std::to_string(line + 1) + ")" : ""),
                          key, "unknown key" + DidYouMean(key, allowed) + " (" + list + ")");
  }
}

bool YamlReader::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YamlReader YamlReader::operator[](const std::string& key) const {
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  if (!node_.IsMap()) Fail("expected a mapping with key '" + key + "'");
  const YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull())
    throw ValidationError(file_, sub, "", "missing required field (in " + Where() + ")");
  return YamlReader(file_, child, sub);
}

YamlReader YamlReader::operator[](size_t i) const {
  return YamlReader(file_, node_[i], path_ + "[" + std::to_string(i) + "]");
}

size_t YamlReader::size() const {
  RequireSequence();
  return node_.size();
}

YamlReader YamlReader::RequireMap() const {
  if (!node_.IsMap()) Fail("expected a mapping");
  return *this;
}
YamlReader YamlReader::RequireSequence() const {
  if (!node_.IsSequence()) Fail("expected a list");
  return *this;
}

double YamlReader::AsDouble() const {
  if (!node_.IsScalar()) Fail("expected a number");
  double v;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail("expected a number");
  }
  if (!std::isfinite(v)) Fail("must be finite");
  return v;
}

long long YamlReader::AsInt() const {
  if (!node_.IsScalar()) Fail("expected an integer");
  try {
    return node_.as<long long>();
  } catch (const YAML::Exception&) {
    Fail("expected an integer");
  }
}

int YamlReader::AsInt32() const {
  const long long v = AsInt();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    Fail("integer out of range [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
         std::to_string(std::numeric_limits<int>::max()) + "]");
  return static_cast<int>(v);
}

std::string YamlReader::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlReader::AsDoubles(int n) const {
  if (!node_.IsSequence())
    Fail(n > 0 ? "expected a list of " + std::to_string(n) + " numbers" : "expected a list");
  if (n >= 0 && static_cast<int>(node_.size()) != n)
    Fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(node_.size()));
  if (n < 0 && node_.size() == 0) Fail("expected a non-empty list");
  std::vector<double> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].AsDouble());
  return out;
}

}  // namespace imaginav
