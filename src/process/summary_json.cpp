#include "process/summary_json.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>

#include "core/diagnostics.hpp"
#include "tamp/version.hpp"

namespace tamp::process {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    switch (c) {
    case '"':
      o += "\\\"";
      break;
    case '\\':
      o += "\\\\";
      break;
    case '\n':
      o += "\\n";
      break;
    case '\t':
      o += "\\t";
      break;
    default:
      if (static_cast<unsigned char>(c) < 0x20)
        o += fmt::format("\\u{:04x}", static_cast<int>(c));
      else
        o += c;
    }
  }
  return o + "\"";
}

namespace {
// The papers behind each law, printed with the results (the LAMMPS citeme habit).
std::string references_of(const std::string& law) {
  if (law == "luding")
    return "S. Luding, Granular Matter 10 (2008) 235, doi:10.1007/s10035-008-0099-x; O. Walton, R. "
           "Braun, J. Rheol. 30 (1986) 949";
  if (law == "jkr")
    return "K.L. Johnson, K. Kendall, A.D. Roberts, Proc. R. Soc. Lond. A 324 (1971) 301, "
           "doi:10.1098/rspa.1971.0141; EDEM Hertz-Mindlin with JKR";
  if (law == "eepa")
    return "J.P. Morrissey, PhD thesis, Univ. of Edinburgh (2013); S.C. Thakur et al., Granular "
           "Matter 16 (2014) 383; EDEM EEPA (with reconstructed adhesion, see docs/laws/eepa.md)";
  if (law == "so_equilibrium")
    return "So et al., MethodsX 9 (2022) 101857, doi:10.1016/j.mex.2022.101857; So et al., J. "
           "Power "
           "Sources 530 (2022) 231279 (equations transcribed, see docs/laws/so_equilibrium.md)";
  if (law == "storakers")
    return "B. Storakers, S. Biwa, P.-L. Larsson, Int. J. Solids Struct. 34 (1997) 3061; Int. J. "
           "Pharm. 418 (2011) 273 (bonding law reconstructed, see docs/laws/storakers.md)";
  if (law == "tabulated")
    return "S.Dj. Mesarovic, K.L. Johnson, J. Mech. Phys. Solids 48 (2000) 2009; E. Olsson, P.-L. "
           "Larsson, Powder Technol. (2013)";
  return "Hertz 1882; Mindlin, J. Appl. Mech. 16 (1949) 259; Tsuji et al., Powder Technol. 71 "
         "(1992) 239, doi:10.1016/0032-5910(92)88030-L; EDEM Hertz-Mindlin (no slip)";
}

// JSON has no NaN or infinity.
std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null";
}
} // namespace

void write_summary(const std::string& path, const io::Model& model, const RunSummary& s) {
  std::string o = "{\n";
  o += fmt::format("  \"tamp_version\": {},\n", json_string(kVersion));
  o += fmt::format("  \"case\": {},\n", json_string(model.source));
  std::string sets;
  for (const auto& ov : model.overrides) sets += (sets.empty() ? "" : ", ") + json_string(ov);
  o += fmt::format("  \"overrides\": [{}],\n", sets);
  o += fmt::format("  \"particles\": {},\n  \"lost_particles\": {},\n  \"total_mass_kg\": {},\n",
                   s.particles, s.lost_particles, num(s.total_mass));
  if (s.clumps > 0) o += fmt::format("  \"clumps\": {},\n", s.clumps);
  // The size classes as resolved (a packing file brings its own particles).
  if (model.powder.packing.empty()) {
    o += "  \"size_classes\": [";
    // count: in the die at the end; supplied: the resolved count, when a fill to a height
    // struck off part of it (or particles were lost).
    for (std::size_t k = 0; k < model.powder.classes.size(); ++k) {
      const auto& c = model.powder.classes[k];
      const std::int64_t n = k < s.class_counts.size() ? s.class_counts[k] : c.count;
      o += fmt::format("{}\n    {{\"material\": {}, \"diameter_m\": {}, \"count\": {}, "
                       "\"mass_kg\": {}{}}}",
                       k ? "," : "", json_string(model.materials[c.material].name), num(c.diameter),
                       n,
                       num(c.density * M_PI / 6.0 * c.diameter * c.diameter * c.diameter *
                           c.volume_factor * static_cast<double>(n)),
                       n != c.count ? fmt::format(", \"supplied\": {}", c.count) : "");
    }
    o += "\n  ],\n";
  }
  o += fmt::format("  \"time_step_s\": {},\n  \"steps\": {},\n", num(model.simulation.dt), s.steps);
  o += fmt::format("  \"wall_clock_s\": {},\n  \"particle_steps_per_second\": {},\n",
                   num(s.wall_clock), num(s.particle_steps_per_second));
  // The threads: the most allowed and, where the run chose among them by timing its steps, the
  // steps on each count it tried (the results do not depend on them).
  o += fmt::format("  \"threads\": {{\"most\": {}, \"adapted\": {}", s.threads_most,
                   s.threads_adapted);
  if (!s.steps_on_threads.empty()) {
    o += ", \"steps_on\": {";
    for (std::size_t k = 0; k < s.steps_on_threads.size(); ++k)
      o += fmt::format("{}\"{}\": {}", k ? ", " : "", s.steps_on_threads[k].first,
                       s.steps_on_threads[k].second);
    o += "}";
  }
  o += "},\n";
  o += fmt::format("  \"peak_punch_pressure_Pa\": {},\n  \"peak_punch_force_N\": {},\n",
                   num(s.peak_pressure), num(s.peak_force));
  o += fmt::format("  \"max_relative_density\": {},\n  \"final_relative_density\": {},\n",
                   num(s.max_relative_density), num(s.final_relative_density));
  o += fmt::format("  \"min_bed_height_m\": {},\n  \"final_bed_height_m\": {},\n",
                   num(s.min_bed_height), num(s.final_bed_height));
  o += fmt::format("  \"axial_elastic_recovery\": {},\n", num(s.axial_elastic_recovery));
  if (s.pressed) {
    // The compaction equations over the loading curve (docs/case-file.md, [analysis]).
    auto line = [](const analysis::LineFit& f) {
      return fmt::format("\"r2\": {}, \"points\": {}, \"from_Pa\": {}, \"to_Pa\": {}", num(f.r2),
                         f.points, num(f.from), num(f.to));
    };
    const std::string heckel =
        s.heckel_error.empty()
            ? fmt::format("{{\"K_per_Pa\": {}, \"A\": {}, \"yield_pressure_Pa\": {}, {}}}",
                          num(s.heckel.line.slope), num(s.heckel.line.intercept),
                          num(s.heckel.yield_pressure()), line(s.heckel.line))
            : fmt::format("{{\"error\": {}}}", json_string(s.heckel_error));
    const std::string kawakita =
        s.kawakita_error.empty()
            ? fmt::format("{{\"a\": {}, \"b_per_Pa\": {}, \"one_over_b_Pa\": {}, {}}}",
                          num(s.kawakita.a()), num(s.kawakita.b()),
                          num(s.kawakita.b() > 0 ? 1.0 / s.kawakita.b() : 0.0),
                          line(s.kawakita.line))
            : fmt::format("{{\"error\": {}}}", json_string(s.kawakita_error));
    o += fmt::format("  \"heckel\": {},\n  \"kawakita\": {},\n", heckel, kawakita);
  }
  o += "  \"stages\": [\n";
  for (std::size_t k = 0; k < s.stages.size(); ++k) {
    const auto& st = s.stages[k];
    std::string results;
    for (std::size_t j = 0; j < st.results.size(); ++j)
      results += fmt::format("{}{}: {}", j ? ", " : "", json_string(st.results[j].name),
                             num(st.results[j].value));
    std::string classes;
    for (std::size_t j = 0; j < st.classes.size(); ++j) {
      const auto& c = st.classes[j];
      classes += fmt::format(
          "{}{{\"diameter_m\": {}, \"material\": {}, \"particles\": {}, \"coordination\": {}, "
          "\"wall_coordination\": {}, \"mean_normal_force_N\": {}, \"max_normal_force_N\": {}}}",
          j ? ", " : "", num(c.diameter), json_string(model.materials[c.material].name),
          c.particles, num(c.coordination), num(c.wall_coordination), num(c.mean_normal_force),
          num(c.max_normal_force));
    }
    std::string pairs;
    for (std::size_t j = 0; j < st.pairs.size(); ++j) {
      const auto& c = st.pairs[j];
      pairs += fmt::format("{}{{\"pair\": [{}, {}], \"with_wall\": {}, \"contacts\": {}, "
                           "\"mean_normal_force_N\": {}, \"max_normal_force_N\": {}}}",
                           j ? ", " : "", json_string(model.materials[c.a].name),
                           json_string(model.materials[c.b].name), c.wall ? "true" : "false",
                           c.contacts, num(c.mean_normal_force), num(c.max_normal_force));
    }
    o += fmt::format("    {{\"stage\": {}, \"start_s\": {}, \"end_s\": {}, \"steps\": {}, "
                     "\"ended_by\": {}, \"results\": {{{}}},\n      \"size_classes\": [{}],\n"
                     "      \"material_pairs\": [{}]}}{}\n",
                     json_string(st.name), num(st.start), num(st.end), st.steps,
                     json_string(st.ended_by), results, classes, pairs,
                     k + 1 < s.stages.size() ? "," : "");
  }
  o += "  ],\n  \"contact_laws\": [\n";
  for (std::size_t k = 0; k < model.pairs.size(); ++k) {
    const auto& cp = model.pairs[k];
    o += fmt::format("    {{\"pair\": [{}, {}], \"normal\": {}, \"restitution\": "
                     "{}, "
                     "\"friction\": {}, \"rolling_friction\": {}, \"references\": {}}}{}\n",
                     json_string(model.materials[cp.a].name),
                     json_string(model.materials[cp.b].name), json_string(cp.normal),
                     num(cp.restitution), num(cp.friction), num(cp.rolling_friction),
                     json_string(references_of(cp.normal)), k + 1 < model.pairs.size() ? "," : "");
  }
  o += "  ],\n  \"warnings\": [";
  for (std::size_t k = 0; k < s.warnings.size(); ++k)
    o += fmt::format("{}{}", k ? ", " : "", json_string(s.warnings[k]));
  o += "]\n}\n";
  const std::string tmp = path + ".tmp";
  {
    auto f = fmt::output_file(tmp);
    f.print("{}", o);
  }
  std::filesystem::rename(tmp, path);
}

} // namespace tamp::process
