#include "io/timeseries_reader.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "core/diagnostics.hpp"

namespace tamp::io {

LoadingCurve read_loading_curve(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunError(fmt::format("cannot read '{}'", path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) header.push_back(cell);
  }
  auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw RunError(fmt::format("'{}' has no column '{}'", path, name));
  };
  const std::size_t stage = column("stage"), pressure = column("upper_punch_pressure_Pa"),
                    density = column("relative_density"), height = column("bed_height_m");
  LoadingCurve curve;
  std::vector<std::string> cells;
  for (int number = 2; std::getline(in, line); ++number) {
    cells.clear();
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (cells.size() != header.size())
      throw RunError(fmt::format("{}:{}: {} cells, the header has {}", path, number, cells.size(),
                                 header.size()));
    if (cells[stage] != "press") continue;
    try {
      curve.points.push_back(
          {std::stod(cells[pressure]), std::stod(cells[density]), std::stod(cells[height])});
    } catch (const std::exception&) {
      throw RunError(fmt::format("{}:{}: a cell is not a number", path, number));
    }
  }
  if (curve.points.empty()) return curve;
  curve.initial_height = curve.points.front().bed_height;
  std::size_t peak = 0;
  for (std::size_t k = 0; k < curve.points.size(); ++k)
    if (curve.points[k].pressure > curve.points[peak].pressure) peak = k;
  curve.points.resize(peak + 1);
  return curve;
}

} // namespace tamp::io
