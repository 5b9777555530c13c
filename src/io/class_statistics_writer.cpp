#include "io/class_statistics_writer.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

namespace tamp::io {

void write_class_statistics(const std::string& path, const std::vector<StageClasses>& stages,
                            const std::vector<std::string>& material_names) {
  auto out = fmt::output_file(path);
  out.print("stage_index,stage,time_s,diameter_m,material,particles,coordination,"
            "wall_coordination,mean_normal_force_N,max_normal_force_N\n");
  for (std::size_t k = 0; k < stages.size(); ++k)
    for (const auto& c : stages[k].classes)
      out.print("{},{},{:.9g},{:.9g},{},{},{:.6g},{:.6g},{:.9g},{:.9g}\n", k, stages[k].stage,
                stages[k].time, c.diameter, material_names.at(c.material), c.particles,
                c.coordination, c.wall_coordination, c.mean_normal_force, c.max_normal_force);
}

} // namespace tamp::io
