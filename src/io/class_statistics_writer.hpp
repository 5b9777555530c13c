#pragma once
// size_classes.csv: the contacts by size class at the end of every stage (seed 002's
// coordination number and contact force by particle size), one row per stage and class.
#include <string>
#include <vector>

#include "analysis/measurements.hpp"

namespace tamp::io {

struct StageClasses {
  std::string stage;
  double time = 0.0; // the stage's end [s]
  std::vector<analysis::ClassStatistics> classes;
};

void write_class_statistics(const std::string& path, const std::vector<StageClasses>& stages,
                            const std::vector<std::string>& material_names);

} // namespace tamp::io
