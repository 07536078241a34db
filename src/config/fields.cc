#include "wbmppi/config/fields.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace wbmppi {

namespace {

std::string RangeText(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", ";
  if (hi >= kInf)
    s << "inf";
  else
    s << hi;
  s << "]";
  return s.str();
}

}  // namespace

FieldReader::FieldReader(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

std::string FieldReader::Join(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void FieldReader::Fail(const char* key, const std::string& what) const {
  throw ConfigError(source_ + ": field '" + Join(key) + "' " + what);
}

YAML::Node FieldReader::Take(const char* key) {
  claimed_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;  // const lookup: never inserts the key
  YAML::Node n = map[key];
  if (n && n.IsNull()) Fail(key, "has no value");
  return n;
}

std::string FieldReader::Scalar(const YAML::Node& n, const char* key) const {
  if (!n.IsScalar()) Fail(key, "must be a single value");
  return n.Scalar();
}

void FieldReader::Int(const char* key, int& value, int lo, int hi) {
  YAML::Node n = Take(key);
  if (!n) return;
  std::string s = Scalar(n, key);
  long long v = 0;
  std::size_t used = 0;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty()) Fail(key, "= '" + s + "' is not an integer");
  if (v < lo || v > hi) Fail(key, "= " + s + " is outside the allowed range " + RangeText(lo, hi));
  value = static_cast<int>(v);
}

void FieldReader::UInt64(const char* key, std::uint64_t& value) {
  YAML::Node n = Take(key);
  if (!n) return;
  std::string s = Scalar(n, key);
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || s[0] == '-')
    Fail(key, "= '" + s + "' is not a non-negative integer");
  value = v;
}

void FieldReader::Double(const char* key, double& value, double lo, double hi) {
  YAML::Node n = Take(key);
  if (!n) return;
  std::string s = Scalar(n, key);
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    Fail(key, "= '" + s + "' is not a finite number");
  if (v < lo || v > hi) Fail(key, "= " + s + " is outside the allowed range " + RangeText(lo, hi));
  value = v;
}

void FieldReader::Bool(const char* key, bool& value) {
  YAML::Node n = Take(key);
  if (!n) return;
  std::string s = Scalar(n, key);
  if (s == "true")
    value = true;
  else if (s == "false")
    value = false;
  else
    Fail(key, "= '" + s + "' is not one of: true, false");
}

void FieldReader::String(const char* key, std::string& value) {
  YAML::Node n = Take(key);
  if (!n) return;
  value = Scalar(n, key);
}

void FieldReader::Strings(const char* key, std::vector<std::string>& value, int min_size,
                          int max_size) {
  YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "must be a list of names");
  const int size = static_cast<int>(n.size());
  if (size < min_size || size > max_size)
    Fail(key, "has " + std::to_string(size) + " entries; allowed " + std::to_string(min_size) +
                  (max_size == min_size ? "" : ".." + std::to_string(max_size)));
  std::vector<std::string> out;
  for (int i = 0; i < size; ++i) {
    if (!n[i].IsScalar()) Fail(key, "entry " + std::to_string(i) + " must be a name");
    out.push_back(n[i].as<std::string>());
  }
  value = std::move(out);
}

void FieldReader::Doubles(const char* key, std::vector<double>& value, int min_size, int max_size,
                          double lo, double hi) {
  YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "must be a list of numbers");
  const int size = static_cast<int>(n.size());
  if (size < min_size || size > max_size)
    Fail(key, "has " + std::to_string(size) + " entries; allowed " + std::to_string(min_size) +
                  (max_size == min_size ? "" : ".." + std::to_string(max_size)));
  std::vector<double> out;
  for (int i = 0; i < size; ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    YAML::Node wrap;
    wrap[item] = n[i];
    FieldReader sub(wrap, path_, source_);
    double v = 0;
    sub.Double(item.c_str(), v, lo, hi);
    out.push_back(v);
  }
  value = std::move(out);
}

void FieldReader::Ints(const char* key, std::vector<int>& value, int min_size, int max_size, int lo,
                       int hi) {
  YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "must be a list of integers");
  const int size = static_cast<int>(n.size());
  if (size < min_size || size > max_size)
    Fail(key, "has " + std::to_string(size) + " entries; allowed " + std::to_string(min_size) +
                  (max_size == min_size ? "" : ".." + std::to_string(max_size)));
  std::vector<int> out;
  for (int i = 0; i < size; ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    YAML::Node wrap;
    wrap[item] = n[i];
    FieldReader sub(wrap, path_, source_);
    int v = 0;
    sub.Int(item.c_str(), v, lo, hi);
    out.push_back(v);
  }
  value = std::move(out);
}

void FieldReader::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (claimed_.count(k)) continue;
    std::string known;
    for (const auto& c : claimed_) known += (known.empty() ? "" : ", ") + c;
    throw ConfigError(source_ + ": unknown field '" + Join(k.c_str()) + "' (known here: " + known +
                      ")");
  }
}

std::string ShortestDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);  // shortest round trip
  return std::string(buf, r.ptr);
}

void FieldWriter::Double(const char* key, double& value, double, double) {
  out_ << YAML::Key << key << YAML::Value << ShortestDouble(value);
}

void FieldWriter::Strings(const char* key, std::vector<std::string>& value, int, int) {
  out_ << YAML::Key << key << YAML::Value << YAML::Flow << value;
}

void FieldWriter::Doubles(const char* key, std::vector<double>& value, int, int, double, double) {
  out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : value) out_ << ShortestDouble(v);
  out_ << YAML::EndSeq;
}

void FieldWriter::Fail(const char* key, const std::string& what) const {
  throw ConfigError(std::string("field '") + key + "' " + what);
}

}  // namespace wbmppi
