#include "io/yaml_map.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <utility>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/input_file.hpp"

namespace foresight::io {

namespace {

/// Checks the events of a YAML file before it becomes a node tree, for what yaml-cpp accepts
/// silently: a second document (ignored by YAML::Load), a key given twice in one mapping (the
/// first value kept), a key that is not a plain non-empty scalar (null, empty, a sequence, a
/// mapping or an alias), an alias to a node that contains it (a cycle), and aliases that
/// expand to more nodes than kMaxYamlExpandedNodes (the "billion laughs": a few lines that
/// stand for billions of nodes to anything that walks the tree). Throws InputError
/// `file:line: what`.
class YamlEventCheck final : public YAML::EventHandler {
 public:
  explicit YamlEventCheck(std::string file) : file_(std::move(file)) {}

  int documents() const { return documents_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(mark, "holds more than one YAML document; a settings file holds exactly one");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (at_key()) fail(mark, "a key is null or missing; keys must be non-empty names");
    leaf(anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (at_key()) fail(mark, "a key is an alias; keys must be plain names");
    const auto it = anchor_nodes_.find(anchor);
    if (it == anchor_nodes_.end()) fail(mark, "alias to an anchor that contains it (a cycle)");
    add_nodes(mark, it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    if (at_key()) {
      if (value.empty()) fail(mark, "a key is empty; keys must be non-empty names");
      const auto [it, inserted] = open_.back().key_lines.emplace(value, mark.line + 1);
      if (!inserted)
        fail(mark, "duplicate key '" + value + "' (first given at line " +
                       std::to_string(it->second) + ")");
    }
    leaf(anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct OpenNode {
    bool mapping = false;
    bool next_is_key = true;  // mappings alternate key, value
    YAML::anchor_t anchor = 0;
    double nodes = 1.0;  // itself and, expanded, what it holds so far
    std::map<std::string, long> key_lines;
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    if (mark.line >= 0) throw InputError::at_line(file_, mark.line + 1, what);
    throw InputError::in_file(file_, what);
  }

  // Whether the node now starting is a mapping's key (and moves the mapping on to its value).
  bool at_key() {
    if (open_.empty() || !open_.back().mapping) return false;
    OpenNode& m = open_.back();
    m.next_is_key = !m.next_is_key;
    return !m.next_is_key;
  }

  void add_nodes(const YAML::Mark& mark, double n) {
    total_ += n;
    if (!open_.empty()) open_.back().nodes += n;
    if (total_ > double(kMaxYamlExpandedNodes))
      fail(mark, "aliases expand to more than " + std::to_string(kMaxYamlExpandedNodes) + " nodes");
  }

  void leaf(YAML::anchor_t anchor) {
    if (anchor != 0) anchor_nodes_[anchor] = 1.0;
    total_ += 1.0;
    if (!open_.empty()) open_.back().nodes += 1.0;
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool mapping) {
    if (at_key())
      fail(mark, std::string("a key is a ") + (mapping ? "mapping" : "sequence") +
                     "; keys must be plain names");
    total_ += 1.0;
    OpenNode n;
    n.mapping = mapping;
    n.anchor = anchor;
    open_.push_back(std::move(n));
  }

  void close() {
    const OpenNode n = std::move(open_.back());
    open_.pop_back();
    if (n.anchor != 0) anchor_nodes_[n.anchor] = n.nodes;
    if (!open_.empty()) {
      // The parent counts the whole subtree; total_ already holds its nodes.
      open_.back().nodes += n.nodes;
    }
  }

  std::string file_;
  int documents_ = 0;
  std::vector<OpenNode> open_;
  std::map<YAML::anchor_t, double> anchor_nodes_;  // anchors of finished nodes: their size
  double total_ = 0.0;                             // nodes so far, aliases expanded
};

}  // namespace

YAML::Node load_yaml_file(const std::string& path) {
  const std::string content = read_whole_file(path, kMaxYamlBytes, "the most a YAML file may hold");
  try {
    // yaml-cpp first, so that malformed YAML gets its message; then what it lets through.
    YAML::Node root = YAML::Load(content);
    std::istringstream events_in(content);
    YAML::Parser parser(events_in);
    YamlEventCheck check(path);
    while (parser.HandleNextDocument(check)) {
    }
    return check.documents() == 0 ? YAML::Node() : root;  // empty: the reader says what it lacks
  } catch (const YAML::DeepRecursion& e) {
    throw InputError::at_line(
        path, e.mark.line + 1,
        "malformed YAML: nested deeper than " + std::to_string(e.depth()) + " levels");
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
