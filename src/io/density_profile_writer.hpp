#pragma once
// density_profiles.csv: the bed's relative density along its height (slices) and across the die
// (rings) at the end of every stage.
#include <string>
#include <vector>

#include "analysis/density_profile.hpp"

namespace tamp::io {

struct StageProfiles {
  std::string stage;
  double time = 0.0; // the stage's end [s]
  std::vector<analysis::ProfileBin> axial, radial;
};

void write_density_profiles(const std::string& path, const std::vector<StageProfiles>& stages);

} // namespace tamp::io
