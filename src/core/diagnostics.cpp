#include "core/diagnostics.hpp"

#include <fmt/format.h>

namespace tamp {

std::string Diagnostics::format() const {
  std::string out;
  for (const auto& p : problems_) {
    const std::string where = p.line > 0 ? fmt::format("{}:{}", p.file, p.line) : p.file;
    out += p.key.empty() ? fmt::format("{}: error: {}\n", where, p.message)
                         : fmt::format("{}: error: '{}': {}\n", where, p.key, p.message);
  }
  out += fmt::format("{} problem{} found\n", problems_.size(), problems_.size() == 1 ? "" : "s");
  return out;
}

} // namespace tamp
