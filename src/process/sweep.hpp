#pragma once
// A parameter sweep ([sweep] in the case): the case run once per value, each point into
// OUTDIR/point_NN/ as an ordinary run, then OUTDIR/sweep.csv with every stage result per point
// and, for a case with an unconfined compression test, OUTDIR/flow_function.csv. A point that
// stops with a run error (an instability, a target never reached) does not stop the sweep: its
// message goes to OUTDIR/point_NN/point_failed.txt and its row of sweep.csv says "failed".
#include <string>
#include <vector>

#include "io/model.hpp"
#include "process/simulation.hpp"

namespace tamp::process {

struct SweepPoint {
  double value = 0.0; // the swept parameter [SI]
  double peak_pressure = 0.0, max_relative_density = 0.0;
  std::vector<std::pair<std::string, double>> results; // "process[k].stage.result", value
  std::string failure; // the run error that stopped this point; empty: it finished
};

// Runs every point (resuming the unfinished ones with options.resume, failed ones included) and
// writes the tables.
std::vector<SweepPoint> run_sweep(const io::Model& model, const RunOptions& options);

} // namespace tamp::process
