#pragma once
/// @file
/// Field visitors that map plain config structs to and from YAML.
///
/// Every config struct declares its fields once, in a free function
/// `template <class V> void Visit(V& v, Struct& s)`, by calling `v.Int(...)`, `v.Double(...)`, ...
/// with the field's key, a reference and its allowed range. `FieldReader` uses that list to load
/// and validate (unknown keys and out-of-range values throw ConfigError naming file, field path and
/// range); `FieldWriter` uses the same list to emit the resolved config. One list, so load and save
/// agree.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

/// A (name, value) pair of an enumerated config field.
template <class E>
using EnumNames = std::vector<std::pair<const char*, E>>;

/// Reads fields from one YAML mapping; missing keys keep their defaults.
class FieldReader {
 public:
  /// @param node a YAML map (or null: all defaults). @param path dotted path of this map, "" at
  /// top.
  /// @param source the file name (and override note) used in error messages.
  FieldReader(YAML::Node node, std::string path, std::string source);

  void Int(const char* key, int& value, int lo, int hi);
  void UInt64(const char* key, std::uint64_t& value);
  void Double(const char* key, double& value, double lo, double hi);
  void Bool(const char* key, bool& value);
  void String(const char* key, std::string& value);
  /// A list of strings with `min_size..max_size` entries.
  void Strings(const char* key, std::vector<std::string>& value, int min_size, int max_size);
  /// A list of doubles with `min_size..max_size` entries, each in [lo, hi].
  void Doubles(const char* key, std::vector<double>& value, int min_size, int max_size, double lo,
               double hi);
  /// A list of integers with `min_size..max_size` entries, each in [lo, hi].
  void Ints(const char* key, std::vector<int>& value, int min_size, int max_size, int lo, int hi);

  template <class E>
  void Enum(const char* key, E& value, const EnumNames<E>& names) {
    YAML::Node n = Take(key);
    if (!n) return;
    std::string s = Scalar(n, key);
    for (const auto& [name, e] : names) {
      if (s == name) {
        value = e;
        return;
      }
    }
    std::string allowed;
    for (const auto& [name, e] : names)
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    Fail(key, "'" + s + "' is not one of: " + allowed);
  }

  template <class T>
  void Struct(const char* key, T& value) {
    YAML::Node n = Take(key);
    if (n && !n.IsMap()) Fail(key, "must be a mapping");
    FieldReader sub(n, Join(key), source_);
    Visit(sub, value);
    sub.Finish();
  }

  /// A list of structs; an explicit list replaces the default list as a whole.
  template <class T>
  void List(const char* key, std::vector<T>& value, int min_size) {
    YAML::Node n = Take(key);
    if (!n) {
      if (static_cast<int>(value.size()) < min_size) Fail(key, "is required");
      return;
    }
    if (!n.IsSequence()) Fail(key, "must be a list");
    if (static_cast<int>(n.size()) < min_size)
      Fail(key, "needs at least " + std::to_string(min_size) + " entries");
    std::vector<T> out(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsMap()) Fail(key, "entry " + std::to_string(i) + " must be a mapping");
      FieldReader sub(n[i], Join(key) + "[" + std::to_string(i) + "]", source_);
      Visit(sub, out[i]);
      sub.Finish();
    }
    value = std::move(out);
  }

  /// Throws if the mapping holds keys that no field claimed.
  void Finish() const;

  /// Throws ConfigError "<source>: field '<path.key>' <what>".
  [[noreturn]] void Fail(const char* key, const std::string& what) const;

 private:
  YAML::Node Take(const char* key);
  std::string Scalar(const YAML::Node& n, const char* key) const;
  std::string Join(const char* key) const;

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> claimed_;
};

/// Emits fields as YAML (the resolved config).
class FieldWriter {
 public:
  explicit FieldWriter(YAML::Emitter& out) : out_(out) {}

  void Int(const char* key, int& value, int, int) {
    out_ << YAML::Key << key << YAML::Value << value;
  }
  void UInt64(const char* key, std::uint64_t& value) {
    out_ << YAML::Key << key << YAML::Value << value;
  }
  void Double(const char* key, double& value, double, double);
  void Bool(const char* key, bool& value) { out_ << YAML::Key << key << YAML::Value << value; }
  void String(const char* key, std::string& value) {
    out_ << YAML::Key << key << YAML::Value << value;
  }
  void Strings(const char* key, std::vector<std::string>& value, int, int);
  void Doubles(const char* key, std::vector<double>& value, int, int, double, double);
  void Ints(const char* key, std::vector<int>& value, int, int, int, int) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << value;
  }

  template <class E>
  void Enum(const char* key, E& value, const EnumNames<E>& names) {
    for (const auto& [name, e] : names)
      if (e == value) out_ << YAML::Key << key << YAML::Value << name;
  }
  template <class T>
  void Struct(const char* key, T& value) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    Visit(*this, value);
    out_ << YAML::EndMap;
  }
  template <class T>
  void List(const char* key, std::vector<T>& value, int) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (T& item : value) {
      out_ << YAML::BeginMap;
      Visit(*this, item);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  [[noreturn]] void Fail(const char* key, const std::string& what) const;

 private:
  YAML::Emitter& out_;
};

/// The shortest decimal text that reads back to exactly `value` (e.g. "0.1", not
/// "0.10000000000000001"); "inf", "-inf" or "nan" for non-finite values.
std::string ShortestDouble(double value);

/// Largest finite double, for open-ended ranges.
inline constexpr double kInf = std::numeric_limits<double>::max();

}  // namespace wbmppi
