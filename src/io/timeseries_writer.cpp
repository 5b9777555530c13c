#include "io/timeseries_writer.hpp"

#include <filesystem>
#include <fmt/format.h>

#include "core/diagnostics.hpp"

namespace tamp::io {

TimeseriesWriter::TimeseriesWriter(const std::string& path, std::uint64_t resume_bytes) {
  if (resume_bytes > 0) {
    std::error_code ec;
    if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < resume_bytes)
      throw RunError(
          fmt::format("'{}' is shorter than its checkpoint says: it cannot be resumed", path));
    std::filesystem::resize_file(path, resume_bytes, ec);
    if (ec) throw RunError(fmt::format("cannot resume '{}': {}", path, ec.message()));
    out_.open(path, std::ios::app);
    if (!out_) throw RunError(fmt::format("cannot write '{}'", path));
    return;
  }
  out_.open(path, std::ios::trunc);
  if (!out_) throw RunError(fmt::format("cannot write '{}'", path));
  out_ << "time_s,stage,upper_punch_z_m,upper_punch_force_N,lower_punch_z_m,lower_punch_force_N,"
          "upper_punch_pressure_Pa,lower_punch_pressure_Pa,mean_punch_pressure_Pa,"
          "die_wall_pressure_Pa,bed_height_m,relative_density,kinetic_energy_J,"
          "particle_contacts,wall_contacts,coordination_number,platen_force_N,inertial_number,"
          "velocity_capped,tensile_force_N,kinetic_to_punch_work,stress_xx_Pa,stress_yy_Pa,"
          "stress_zz_Pa,stress_mean_Pa,stress_von_mises_Pa\n";
  out_.flush();
}

void TimeseriesWriter::write(const analysis::Measurements& m, const std::string& stage) {
  out_ << fmt::format("{:.9g},{},{:.12g},{:.9g},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.12g},"
                      "{:.9g},{:.9g},{},{},{:.6g},{:.9g},{:.6g},{},{:.9g},{:.6g},{:.9g},{:.9g},"
                      "{:.9g},{:.9g},{:.9g}\n",
                      m.time, stage, m.upper_z, m.upper_force, m.lower_z, m.lower_force,
                      m.upper_pressure, m.lower_pressure, m.mean_pressure, m.wall_pressure,
                      m.bed_height, m.relative_density, m.kinetic_energy, m.contacts,
                      m.wall_contacts, m.coordination, m.platen_force, m.inertial_number,
                      m.velocity_capped, m.tensile_force, m.kinetic_to_punch_work, m.stress.xx,
                      m.stress.yy, m.stress.zz, m.stress.mean(), m.stress.von_mises());
  out_.flush();
}

} // namespace tamp::io
