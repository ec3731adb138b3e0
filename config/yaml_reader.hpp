#pragma once
/// Strict reading of YAML configuration values, shared by the mission, scenario and daemon
/// parsers (config/ internal: only config/*.cpp include it, so yaml-cpp stays out of every
/// public header). Every failure is a ConfigError naming the file, the full dotted key, the
/// reason and, when the node is known, its line: "<file>: <key>: <reason> (line N)".

#include "config/mission_config.hpp"

#include <yaml-cpp/yaml.h>

#include <climits>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace meander::yaml {

/// The items separated by `separator`.
std::string join(const std::vector<std::string>& items, const char* separator = ", ");
/// Levenshtein distance, for "did you mean" hints on misspelt keys (case-insensitive).
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The valid name nearest to a misspelt `key`, if it is a near miss.
std::optional<std::string> closest(const std::string& key, const std::vector<std::string>& valid);
/// What a node is, for "(got ...)" in messages: "nothing", "a map", "a list of 2 elements", "'x'".
std::string describe(const YAML::Node& n);
/// "key[i]".
std::string index_key(const std::string& key, std::size_t i);
/// "prefix.key", or "key" at the top level.
std::string child_key(const std::string& prefix, const std::string& key);

/// The text of the configuration file `path`. ConfigError (file-level) when it is a directory
/// or cannot be opened or read ("cannot read the configuration: <reason>").
std::string read_config_file(const std::string& path);

/// The one YAML document of `text`. ConfigError (file-level, empty key) for a syntax error
/// ("YAML syntax error at line L, column C: ..."), several documents ("holds N YAML documents
/// (separated by ---); <what> is one document") and an empty text ("is empty: <empty_hint>").
YAML::Node load_document(const std::string& text, const std::string& source,
                         const std::string& what, const std::string& empty_hint);

// ---------------------------------------------------------------------------------------------
// Reading values. Every failure goes through Reader::fail so that each message names the file,
// the full dotted key and, when the node is known, its line.

class Reader {
 public:
  /// Reads `file`; relative paths in it are relative to its folder.
  explicit Reader(std::string file)
      : file_(std::move(file)), base_dir_(std::filesystem::path(file_).parent_path().string()) {}
  /// Reads `file`; relative paths in it are relative to `base_dir` (empty: as written).
  Reader(std::string file, std::string base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& base_dir() const noexcept { return base_dir_; }

  [[noreturn]] void fail(const std::string& key, std::string reason,
                         const YAML::Node* at = nullptr) const {
    if (at != nullptr && at->IsDefined()) {
      const YAML::Mark mark = at->Mark();
      if (!mark.is_null() && mark.line >= 0) reason += " (line " + std::to_string(mark.line + 1) + ")";
    }
    throw ConfigError(file_, key, reason);
  }

  /// A finite number. Quoted strings, booleans and other text are rejected even when they would
  /// convert, so that `speed: "0.5"` is caught as the mistake it probably is.
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a number (got " + describe(n) + ")", &n);
    if (n.Tag() == "!") fail(key, "must be a number, not the quoted text " + describe(n), &n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a number (got " + describe(n) + ")", &n);
    }
    if (!std::isfinite(v)) fail(key, "must be a finite number (got " + describe(n) + ")", &n);
    return v;
  }

  /// A finite number in [lo, hi].
  double number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    const double v = number(n, key);
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "must be between " << lo << " and " << hi << " (got " << describe(n) << ")";
      fail(key, os.str(), &n);
    }
    return v;
  }

  /// A whole number in [lo, hi].
  int integer(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
    const double v = number(n, key);
    if (v != std::floor(v)) fail(key, "must be a whole number (got " + describe(n) + ")", &n);
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(key, "must be " + range_text(lo, hi) + " (got " + describe(n) + ")", &n);
    return static_cast<int>(v);
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    const std::string got = "(got " + describe(n) + ")";
    if (!n.IsScalar() || n.Tag() == "!") fail(key, "must be true or false " + got, &n);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "must be true or false " + got, &n);
    }
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty())
      fail(key, "must be a name (got " + describe(n) + ")", &n);
    return n.Scalar();
  }

  /// A list of exactly `count` finite numbers, written like `shape` in messages ("[x, y]").
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count,
                              const std::string& shape) const {
    if (!n.IsSequence())
      fail(key, "must be a list " + shape + " (got " + describe(n) + ")", &n);
    if (n.size() != count)
      fail(key, "must be a list " + shape + " of " + std::to_string(count) + " numbers (got " +
                    std::to_string(n.size()) + " elements)",
           &n);
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(n[i], index_key(key, i)));
    return out;
  }

  /// One item or a non-empty list of them: the item nodes with their keys ("files" for a
  /// single item, "files[i]" in a list). Otherwise fails with "must be <one> or a non-empty list
  /// of <many>", e.g. one "a file name", many "file names".
  std::vector<std::pair<YAML::Node, std::string>> one_or_more(const YAML::Node& n,
                                                              const std::string& key,
                                                              const std::string& one,
                                                              const std::string& many) const {
    std::vector<std::pair<YAML::Node, std::string>> out;
    if (n.IsScalar()) {
      out.emplace_back(n, key);
    } else if (n.IsSequence() && n.size() > 0) {
      for (std::size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], index_key(key, i));
    } else {
      fail(key, "must be " + one + " or a non-empty list of " + many + " (got " + describe(n) + ")", &n);
    }
    return out;
  }

  /// A path as written in the file being read: absolute as it is, relative to base_dir() (by
  /// default that file's folder).
  std::string resolve_path(const std::string& name) const {
    const std::filesystem::path p(name);
    const std::filesystem::path base(base_dir_);
    return (p.is_absolute() || base.empty() ? p : base / p).string();
  }

  /// Checks that `n` is a map whose keys are distinct names from `allowed`. `unknown` starts the
  /// message for any other key ("unknown key", "not a key of field kind uniform").
  void check_keys(const YAML::Node& n, const std::string& prefix,
                  const std::vector<std::string>& allowed,
                  const std::string& unknown = "unknown key",
                  const std::string& noun = "keys") const {
    const std::string self = prefix.empty() ? std::string("the top level") : prefix;
    if (!n.IsMap())
      fail(prefix,
           std::string(prefix.empty() ? "the top level " : "") + "must be a map of " + noun + " (" +
               join(allowed) + "), got " + describe(n),
           &n);
    std::vector<std::string> seen;
    for (const auto& entry : n) {
      const YAML::Node& k = entry.first;
      if (!k.IsScalar())
        fail(child_key(prefix, "?"), "keys must be plain names (got " + describe(k) + ")", &k);
      const std::string name = k.Scalar();
      const std::string full = child_key(prefix, name);
      if (std::find(seen.begin(), seen.end(), name) != seen.end())
        fail(full, "appears more than once in " + self, &k);
      seen.push_back(name);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string reason = unknown + " (valid " + noun + ": " + join(allowed) + ")";
        if (const auto hint = closest(name, allowed)) reason += "; did you mean '" + *hint + "'?";
        fail(full, reason, &k);
      }
    }
  }

 private:
  static std::string range_text(long long lo, long long hi) {
    if (hi >= INT_MAX) return ">= " + std::to_string(lo);
    return "between " + std::to_string(lo) + " and " + std::to_string(hi);
  }

  std::string file_;
  std::string base_dir_;
};

/// A map section being read. A null section (a key with nothing after it) reads as empty.
class Section {
 public:
  Section(const Reader& r, YAML::Node node, std::string prefix)
      : r_(r), node_(std::move(node)), prefix_(std::move(prefix)) {}

  std::string key(const std::string& k) const { return child_key(prefix_, k); }
  const YAML::Node& node() const noexcept { return node_; }

  /// The value of `k`, undefined when absent.
  YAML::Node find(const std::string& k) const {
    if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& self = node_;  // const access never inserts
    return self[k];
  }
  bool has(const std::string& k) const { return find(k).IsDefined(); }

  YAML::Node require(const std::string& k, const std::string& what) const {
    YAML::Node n = find(k);
    if (!n.IsDefined()) r_.fail(key(k), "required key is missing (" + what + ")", &node_);
    return n;
  }

  double number(const std::string& k, double fallback) const {
    const YAML::Node n = find(k);
    return n.IsDefined() ? r_.number(n, key(k)) : fallback;
  }
  double required_number(const std::string& k, const std::string& what) const {
    return r_.number(require(k, what), key(k));
  }
  int integer(const std::string& k, int fallback, long long lo, long long hi = INT_MAX) const {
    const YAML::Node n = find(k);
    return n.IsDefined() ? r_.integer(n, key(k), lo, hi) : fallback;
  }

  /// Fails for `k` unless `ok`, pointing at the value's line.
  void check(bool ok, const std::string& k, const std::string& reason) const {
    if (ok) return;
    const YAML::Node n = find(k);
    r_.fail(key(k), reason, n.IsDefined() ? &n : &node_);
  }

 private:
  const Reader& r_;
  YAML::Node node_;
  std::string prefix_;
};

}  // namespace meander::yaml
