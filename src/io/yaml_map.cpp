#include "io/yaml_map.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight::io {

YAML::Node load_yaml_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError::in_file(path, "file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(path, e.mark.line + 1, "malformed YAML: " + e.msg);
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string what)
    : node_(node), file_(std::move(file)), what_(std::move(what)) {
  if (!node_.IsMap()) throw InputError(where(node_) + ": " + what_ + " must be a mapping of keys");
}

std::string YamlMap::where(const YAML::Node& node) const {
  const int line = node.Mark().line;
  return line >= 0 ? file_ + ":" + std::to_string(line + 1) : file_;
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node& node = node_;
  return bool(node[key]);
}

YAML::Node YamlMap::get(const std::string& key) {
  used_.insert(key);
  const YAML::Node& node = node_;  // const lookup: never inserts the key
  return node[key];
}

double YamlMap::to_number(const YAML::Node& node, const std::string& key, double lo,
                          double hi) const {
  double v = 0.0;
  if (!node.IsScalar() || !parse_finite(node.Scalar(), v))
    throw InputError(where(node) + ": " + key + " must be a finite number");
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << where(node) << ": " << key << " = " << v << " is outside [" << lo << ", " << hi << "]";
    throw InputError(s.str());
  }
  return v;
}

double YamlMap::number(const std::string& key, double lo, double hi, double fallback) {
  const YAML::Node n = get(key);
  return n ? to_number(n, key, lo, hi) : fallback;
}

double YamlMap::number(const std::string& key, double lo, double hi) {
  const YAML::Node n = get(key);
  if (!n) throw InputError(where(node_) + ": " + what_ + " lacks required key '" + key + "'");
  return to_number(n, key, lo, hi);
}

long YamlMap::integer(const std::string& key, long lo, long hi, long fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  const double v = to_number(n, key, double(lo), double(hi));
  if (v != std::floor(v)) throw InputError(where(n) + ": " + key + " must be an integer");
  return static_cast<long>(v);
}

long YamlMap::integer(const std::string& key, long lo, long hi) {
  if (!has(key))
    throw InputError(where(node_) + ": " + what_ + " lacks required key '" + key + "'");
  return integer(key, lo, hi, 0);
}

bool YamlMap::boolean(const std::string& key, bool fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true") return true;
  if (s == "false") return false;
  throw InputError(where(n) + ": " + key + " must be true or false");
}

std::string YamlMap::text(const std::string& key, const std::string& fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (!n.IsScalar()) throw InputError(where(n) + ": " + key + " must be a string");
  return n.Scalar();
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& choices,
                            const std::string& fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  for (const auto& c : choices)
    if (s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw InputError(where(n) + ": " + key + " must be one of " + list);
}

std::vector<double> YamlMap::numbers(const std::string& key, double lo, double hi) {
  const YAML::Node n = get(key);
  if (!n) throw InputError(where(node_) + ": " + what_ + " lacks required key '" + key + "'");
  if (!n.IsSequence()) throw InputError(where(n) + ": " + key + " must be a list of numbers");
  std::vector<double> out;
  for (const auto& item : n) out.push_back(to_number(item, key, lo, hi));
  return out;
}

YamlMap YamlMap::map(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) throw InputError(where(node_) + ": " + what_ + " lacks required key '" + key + "'");
  return YamlMap(n, file_, key);
}

YAML::Node YamlMap::sequence(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) throw InputError(where(node_) + ": " + what_ + " lacks required key '" + key + "'");
  if (!n.IsSequence()) throw InputError(where(n) + ": " + key + " must be a list");
  return n;
}

std::vector<std::string> YamlMap::keys_of(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n || !n.IsMap()) throw InputError(where(node_) + ": " + key + " must be a mapping");
  std::vector<std::string> keys;
  for (const auto& kv : n) keys.push_back(kv.first.Scalar());
  return keys;
}

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key))
      throw InputError(where(kv.first) + ": unknown key '" + key + "' in " + what_);
  }
}

}  // namespace foresight::io
