#pragma once
// Schema-checked reading of one TOML table. Every key a reader asks for becomes a known key;
// finish() reports the rest as unknown, with a "did you mean" suggestion. Each problem names the
// file, line, full key and expected unit, and all problems are collected before anything runs.
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>

#include "core/diagnostics.hpp"
#include "core/units.hpp"

namespace tamp::io {

// An interval check for numbers: lo/hi with open or closed ends.
struct Bounds {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  static Bounds positive() { return {0.0, 1e308, true, false}; }
  static Bounds non_negative() { return {0.0, 1e308, false, false}; }
  static Bounds any() { return {}; }
  std::string describe() const;
  bool contains(double v) const;
};

enum class Need { required, optional };

class TableReader {
public:
  TableReader(const toml::table& table, std::string path, std::string file, Diagnostics& diag);

  std::optional<double> quantity(const std::string& key, Dimension dim, Need need, Bounds bounds);
  std::optional<std::string> string(const std::string& key, Need need);
  std::optional<std::int64_t> integer(const std::string& key, Need need, Bounds bounds);
  std::optional<bool> boolean(const std::string& key, Need need);
  const toml::table* table(const std::string& key, Need need);
  const toml::array* array(const std::string& key, Need need);
  // Marks a key as known without reading it (read by other code).
  void allow(const std::string& key) { known_.insert(key); }
  bool has(const std::string& key) const { return table_.contains(key); }

  // Reports unknown keys. Call after all keys have been asked for.
  void finish();

  std::string full_key(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  int line_of(const std::string& key) const;
  int line() const { return static_cast<int>(table_.source().begin.line); }
  const std::string& file() const { return file_; }
  Diagnostics& diagnostics() { return diag_; }
  void error(const std::string& key, const std::string& message);

private:
  const toml::node* find(const std::string& key, Need need, const char* expected);
  const toml::table& table_;
  std::string path_, file_;
  Diagnostics& diag_;
  std::set<std::string> known_;
};

const char* type_name(toml::node_type t);

// Damerau-free Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);

// A quantity from a node: a number (SI) or a "value unit" string.
std::optional<double> node_quantity(const toml::node& node, Dimension dim, std::string& error);

} // namespace tamp::io
