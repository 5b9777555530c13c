#include "io/table_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace tamp::io {

const char* type_name(toml::node_type t) {
  switch (t) {
  case toml::node_type::table:
    return "table";
  case toml::node_type::array:
    return "array";
  case toml::node_type::string:
    return "string";
  case toml::node_type::integer:
    return "integer";
  case toml::node_type::floating_point:
    return "floating-point number";
  case toml::node_type::boolean:
    return "boolean";
  case toml::node_type::date:
    return "date";
  case toml::node_type::time:
    return "time";
  case toml::node_type::date_time:
    return "date-time";
  default:
    return "nothing";
  }
}

std::string Bounds::describe() const {
  const bool has_lo = lo > -1e307, has_hi = hi < 1e307;
  if (has_lo && has_hi)
    return fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  return "finite";
}

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::optional<double> node_quantity(const toml::node& node, Dimension dim, std::string& error) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) {
    if (!std::isfinite(f->get())) {
      error = "must be a finite number";
      return std::nullopt;
    }
    return f->get();
  }
  if (const auto* s = node.as_string()) {
    const ParsedQuantity q = parse_quantity(s->get(), dim);
    if (!q.error.empty()) {
      error = q.error;
      return std::nullopt;
    }
    return q.value;
  }
  error = dim == Dimension::dimensionless
              ? fmt::format("expected a dimensionless number, got a {}", type_name(node.type()))
              : fmt::format("expected {} (or a string such as \"1.5 {}\"), got a {}",
                            expected_quantity(dim), si_unit(dim), type_name(node.type()));
  return std::nullopt;
}

TableReader::TableReader(const toml::table& table, std::string path, std::string file,
                         Diagnostics& diag)
    : table_(table), path_(std::move(path)), file_(std::move(file)), diag_(diag) {}

int TableReader::line_of(const std::string& key) const {
  if (const toml::node* n = table_.get(key)) return static_cast<int>(n->source().begin.line);
  return line();
}

void TableReader::error(const std::string& key, const std::string& message) {
  diag_.error(file_, line_of(key), full_key(key), message);
}

const toml::node* TableReader::find(const std::string& key, Need need, const char* expected) {
  known_.insert(key);
  const toml::node* n = table_.get(key);
  if (!n && need == Need::required)
    diag_.error(file_, line(), full_key(key),
                fmt::format("required key is missing ({})", expected));
  return n;
}

std::optional<double> TableReader::quantity(const std::string& key, Dimension dim, Need need,
                                            Bounds bounds) {
  const std::string expected = expected_quantity(dim);
  const toml::node* n = find(key, need, expected.c_str());
  if (!n) return std::nullopt;
  std::string err;
  const auto v = node_quantity(*n, dim, err);
  if (!v) {
    error(key, err);
    return std::nullopt;
  }
  if (!bounds.contains(*v)) {
    const std::string unit =
        dim == Dimension::dimensionless ? "" : fmt::format(" {}", si_unit(dim));
    error(key,
          fmt::format("value {:g}{} is out of range: must be {}", *v, unit, bounds.describe()));
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> TableReader::string(const std::string& key, Need need) {
  const toml::node* n = find(key, need, "a string");
  if (!n) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  error(key, fmt::format("expected a string, got a {}", type_name(n->type())));
  return std::nullopt;
}

std::optional<std::int64_t> TableReader::integer(const std::string& key, Need need, Bounds bounds) {
  const toml::node* n = find(key, need, "an integer");
  if (!n) return std::nullopt;
  const auto* i = n->as_integer();
  if (!i) {
    error(key, fmt::format("expected an integer, got a {}", type_name(n->type())));
    return std::nullopt;
  }
  if (!bounds.contains(static_cast<double>(i->get()))) {
    error(key, fmt::format("value {} is out of range: must be {}", i->get(), bounds.describe()));
    return std::nullopt;
  }
  return i->get();
}

std::optional<bool> TableReader::boolean(const std::string& key, Need need) {
  const toml::node* n = find(key, need, "true or false");
  if (!n) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  error(key, "expected true or false");
  return std::nullopt;
}

const toml::table* TableReader::table(const std::string& key, Need need) {
  const toml::node* n = find(key, need, "a table");
  if (!n) return nullptr;
  if (const auto* t = n->as_table()) return t;
  error(key, "expected a table ([section] or { key = value })");
  return nullptr;
}

const toml::array* TableReader::array(const std::string& key, Need need) {
  const toml::node* n = find(key, need, "an array");
  if (!n) return nullptr;
  if (const auto* a = n->as_array()) return a;
  error(key, "expected an array");
  return nullptr;
}

void TableReader::finish() {
  for (auto&& [k, v] : table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& cand : known_) {
      const std::size_t d = edit_distance(key, cand);
      if (d < best_d) best_d = d, best = cand;
    }
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3))
      msg += fmt::format("; did you mean '{}'?", best);
    else if (!known_.empty()) {
      std::string list;
      for (const auto& cand : known_) list += (list.empty() ? "" : ", ") + cand;
      msg += fmt::format(" (known keys here: {})", list);
    }
    diag_.error(file_, static_cast<int>(k.source().begin.line), full_key(key), msg);
  }
}

} // namespace tamp::io
