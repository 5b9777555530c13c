#include "io/density_profile_writer.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

namespace tamp::io {

void write_density_profiles(const std::string& path, const std::vector<StageProfiles>& stages) {
  auto out = fmt::output_file(path);
  out.print("stage_index,stage,time_s,direction,from_m,to_m,relative_density\n");
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const auto& s = stages[k];
    for (const auto& b : s.axial)
      out.print("{},{},{:.9g},axial,{:.9g},{:.9g},{:.6g}\n", k, s.stage, s.time, b.from, b.to,
                b.solid_fraction);
    for (const auto& b : s.radial)
      out.print("{},{},{:.9g},radial,{:.9g},{:.9g},{:.6g}\n", k, s.stage, s.time, b.from, b.to,
                b.solid_fraction);
  }
}

} // namespace tamp::io
