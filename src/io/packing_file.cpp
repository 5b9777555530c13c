#include "io/packing_file.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace tamp::io {

std::vector<PackedParticle> read_packing(const std::string& path, Diagnostics& diag) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    diag.error(path, 0, "", "the packing file is not a plain file");
    return {};
  }
  std::ifstream in(path);
  if (!in) {
    diag.error(path, 0, "", "cannot open the packing file");
    return {};
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::size_t first = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::istringstream w(lines[k]);
    std::string word;
    if (w >> word && word == "Atoms") first = k + 1;
  }
  std::vector<PackedParticle> out;
  const std::size_t before = diag.problems().size();
  for (std::size_t k = first; k < lines.size(); ++k) {
    std::string l = lines[k];
    if (const auto hash = l.find('#'); hash != std::string::npos) l.resize(hash);
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream w(l);
    PackedParticle p;
    std::string extra;
    if (!(w >> p.id >> p.type >> p.diameter >> p.density >> p.x.x >> p.x.y >> p.x.z) ||
        (w >> extra)) {
      diag.error(path, static_cast<int>(k + 1), "",
                 fmt::format("expected 'id type diameter density x y z', got '{}'", lines[k]));
      if (diag.problems().size() - before > 20) return out; // the file is not a packing at all
      continue;
    }
    if (!(p.diameter > 0) || !(p.density > 0) || !std::isfinite(p.x.x) || !std::isfinite(p.x.y) ||
        !std::isfinite(p.x.z))
      diag.error(path, static_cast<int>(k + 1), "",
                 "diameter and density must be > 0, positions finite");
    out.push_back(p);
  }
  if (out.empty() && diag.problems().size() == before)
    diag.error(path, 0, "", "the packing file holds no particles");
  return out;
}

} // namespace tamp::io
