#pragma once
// timeseries.csv: one row per output instant, flushed on every row so a killed run keeps its data.
#include <fstream>
#include <string>

#include "analysis/measurements.hpp"

namespace tamp::io {

class TimeseriesWriter {
public:
  explicit TimeseriesWriter(const std::string& path);
  void write(const analysis::Measurements& m, const std::string& stage);

private:
  std::ofstream out_;
};

} // namespace tamp::io
