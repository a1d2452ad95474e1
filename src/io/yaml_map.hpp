#pragma once
// Strict reading of YAML settings files: every key known, every value typed and in range, every
// problem reported as `file:line: what`. Internal; the only header that shows yaml-cpp types.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace foresight::io {

/// Most nodes a settings file may stand for with its aliases expanded (a shipped calibration
/// holds about 2 000; a "billion laughs" file a few lines long stands for billions).
inline constexpr long kMaxYamlExpandedNodes = 1000000;
/// Largest YAML file read, in bytes (a calibration or a sweep spec is a few kB).
inline constexpr std::uint64_t kMaxYamlBytes = std::uint64_t{16} << 20;

/// Parses a whole YAML file (a UTF-8 byte-order mark and CRLF line ends are fine). Throws
/// InputError `file:line: what` for a missing file, malformed YAML, nesting deeper than
/// yaml-cpp's limit, more than one document, a key given twice in one mapping, a key that is
/// not a non-empty scalar (null, empty, a sequence, a mapping or an alias), an alias inside the
/// node it refers to, or aliases that expand beyond kMaxYamlExpandedNodes. A file with no
/// document gives a null node.
YAML::Node load_yaml_file(const std::string& path);

/// A YAML mapping being read: typed getters that record which keys were used, and finish()
/// that refuses any key that was not.
class YamlMap {
 public:
  /// Throws InputError unless `node` is a mapping. `file` names the file in messages.
  YamlMap(const YAML::Node& node, std::string file, std::string what);

  bool has(const std::string& key) const;
  /// A number in [lo, hi]; `fallback` when the key is absent.
  double number(const std::string& key, double lo, double hi, double fallback);
  /// A required number in [lo, hi].
  double number(const std::string& key, double lo, double hi);
  /// An integer in [lo, hi]; `fallback` when absent.
  long integer(const std::string& key, long lo, long hi, long fallback);
  /// A required integer in [lo, hi].
  long integer(const std::string& key, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  /// One of `choices`; `fallback` when absent.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  /// A required sequence of numbers, each in [lo, hi].
  std::vector<double> numbers(const std::string& key, double lo, double hi);
  /// A required sub-mapping.
  YamlMap map(const std::string& key);
  /// A required sequence node (its items are read by the caller).
  YAML::Node sequence(const std::string& key);
  /// The keys of the sub-mapping `key` (required), in file order.
  std::vector<std::string> keys_of(const std::string& key);
  /// Throws InputError for the first key that no getter asked for.
  void finish() const;

  const std::string& file() const { return file_; }
  /// `file:line` of `node` (1-based line), for messages.
  std::string where(const YAML::Node& node) const;

 private:
  YAML::Node get(const std::string& key);
  double to_number(const YAML::Node& node, const std::string& key, double lo, double hi) const;

  YAML::Node node_;
  std::string file_;
  std::string what_;
  std::set<std::string> used_;
};

}  // namespace foresight::io
