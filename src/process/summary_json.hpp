#pragma once
// summary.json: the headline results of a run, the resolved laws with their references, tamp's
// version and the run's cost.
#include <string>

#include "io/model.hpp"
#include "process/simulation.hpp"

namespace tamp::process {

void write_summary(const std::string& path, const io::Model& model, const RunSummary& summary);

// A JSON string literal (quotes and escapes included).
std::string json_string(const std::string& s);

} // namespace tamp::process
