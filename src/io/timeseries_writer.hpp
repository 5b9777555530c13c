#pragma once
// timeseries.csv: one row per output instant, flushed on every row so a killed run keeps its data.
#include <fstream>
#include <string>

#include "analysis/measurements.hpp"

namespace tamp::io {

class TimeseriesWriter {
public:
  // resume_bytes = 0: a new file with its header. Otherwise the file is cut back to that many bytes
  // (the rows a checkpoint knows of) and continued.
  TimeseriesWriter(const std::string& path, std::uint64_t resume_bytes);
  void write(const analysis::Measurements& m, const std::string& stage);
  std::uint64_t bytes() { return static_cast<std::uint64_t>(out_.tellp()); }

private:
  std::ofstream out_;
};

} // namespace tamp::io
