#pragma once
// Reads back a run's timeseries.csv (the record a resumed run continues too), for the analysis
// at the end of a run.
#include <string>
#include <vector>

#include "analysis/compaction_fits.hpp"

namespace tamp::io {

struct LoadingCurve {
  std::vector<analysis::LoadingPoint> points; // the press rows up to the peak pressure
  double initial_height = 0.0;                // the bed height at the first press row [m]
};

// The loading curve of the run in `path`: the rows of its press stages, in order, up to the row
// with the highest upper punch pressure. Empty without a press stage. Throws RunError naming the
// file and line of a malformed row.
LoadingCurve read_loading_curve(const std::string& path);

} // namespace tamp::io
