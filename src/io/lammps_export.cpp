#include "io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "core/diagnostics.hpp"

namespace tamp::io {

namespace {

// The number of steps the single-contact lab (process/contact_lab.cpp) takes on each segment of
// the path, by the same arithmetic: a constant rate, the last step shortened to the target.
std::vector<std::size_t> segment_steps(const ContactTest& t) {
  std::vector<std::size_t> steps;
  double overlap = 0.0;
  for (const auto& seg : t.path) {
    const double dir = seg.overlap >= overlap ? 1.0 : -1.0;
    std::size_t n = 0;
    while (dir * (seg.overlap - overlap) > 0.0) {
      overlap = dir > 0 ? std::min(seg.overlap, overlap + seg.rate * t.dt)
                        : std::max(seg.overlap, overlap - seg.rate * t.dt);
      ++n;
    }
    steps.push_back(n);
  }
  return steps;
}

} // namespace

std::string lammps_contact_test_deck(const Model& model, const std::string& case_path,
                                     const std::string& table) {
  if (!model.contact_test) throw RunError("the case file has no [contact_test] section");
  const ContactTest& t = *model.contact_test;
  if (t.wall)
    throw RunError("export-lammps: a sphere-wall [contact_test] needs tamp's wall fix in LAMMPS, "
                   "which is not written yet; use geometry = \"sphere-sphere\"");
  if (t.path.empty())
    throw RunError("export-lammps: a collision [contact_test] is not exported; give a 'path'");
  const Material& a = model.materials[t.a];
  const Material& b = model.materials[t.b];
  const bool two_types = t.a != t.b;
  double deepest_pull = 0.0; // the path's most negative overlap: the neighbour skin must cover it
  for (const auto& s : t.path) deepest_pull = std::max(deepest_pull, -s.overlap);
  const double d = t.diameter;
  const std::vector<std::size_t> steps = segment_steps(t);

  std::string deck = fmt::format(
      "# Written by tamp export-lammps from {case}: its [contact_test], two {a}{and_b} spheres of\n"
      "# {d:.9g} m, atom 2 driven along x through the path at the lab's time step.\n"
      "# Run: tamp_lammps -in THIS_FILE (or lmp with `plugin load` of libtamp_lammps_plugin.so).\n"
      "units si\n"
      "atom_style sphere\n"
      "atom_modify map array\n"
      "boundary f f f\n"
      "comm_modify vel yes\n"
      "region box block {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} units box\n"
      "create_box {types} box\n"
      "create_atoms 1 single 0 0 0 units box\n"
      "create_atoms {type2} single {d:.17g} 0 0 units box\n"
      "set atom 1 diameter {d:.17g}\n"
      "set atom 2 diameter {d:.17g}\n"
      "set atom 1 density {rho_a:.17g}\n"
      "set atom 2 density {rho_b:.17g}\n"
      "pair_style tamp {case}\n"
      "pair_coeff * * {a}{b_name}\n"
      "neighbor {skin:.9g} bin\n"
      "timestep {dt:.17g}\n"
      "group first id 1\n"
      "group second id 2\n"
      "fix hold first move linear 0 0 0\n"
      "variable overlap equal {d:.17g}-(x[2]-x[1])\n"
      "variable fn equal fx[2]\n"
      "variable ft equal sqrt(fy[2]^2+fz[2]^2)\n"
      "fix table all print 1 \"${{overlap}},${{fn}},${{ft}}\" file {table} screen no "
      "title \"overlap_m,normal_force_N,tangential_force_N\"\n"
      "thermo 1000000000\n",
      fmt::arg("case", std::filesystem::absolute(case_path).string()), fmt::arg("a", a.name),
      fmt::arg("and_b", two_types ? " and " + b.name : ""), fmt::arg("d", d),
      fmt::arg("lo", -4.0 * d), fmt::arg("hi", 5.0 * d), fmt::arg("types", two_types ? 2 : 1),
      fmt::arg("type2", two_types ? 2 : 1), fmt::arg("rho_a", a.elastic.density),
      fmt::arg("rho_b", b.elastic.density), fmt::arg("b_name", two_types ? " " + b.name : ""),
      fmt::arg("skin", 0.5 * d + 2.0 * deepest_pull), fmt::arg("dt", t.dt),
      fmt::arg("table", table));
  // Atom 2's x follows the lab's overlap (fix move variable: a displacement from where the segment
  // starts): a constant rate, the segment's last step shortened to its target, the velocity the
  // lab's overlap rate; y and z stay put while the tangential velocity is the lab's sliding speed
  // (the lab slides without moving the normal).
  deck += "variable zero equal 0\n";
  deck += fmt::format("variable slide equal {:.17g}\n", t.tangential_rate);
  double overlap = 0.0;
  for (std::size_t k = 0; k < t.path.size(); ++k) {
    const auto& seg = t.path[k];
    const double dir = seg.overlap >= overlap ? 1.0 : -1.0;
    const double dx = overlap - seg.overlap; // x = d - overlap
    overlap = seg.overlap;
    if (steps[k] == 0) continue;
    deck += fmt::format(
        "# segment {k}: to an overlap of {to:.9g} m at {rate:.9g} m/s\n"
        "variable r{k} equal {sign}{step:.17g}*elapsed\n"
        "variable x{k} equal (v_r{k}{past}{dx:.17g})*{dx:.17g}+(v_r{k}{within}{dx:.17g})*v_r{k}\n"
        "variable v{k} equal {v:.17g}\n"
        "fix drive second move variable v_x{k} v_zero v_zero v_v{k} v_slide v_zero\n"
        "run {n} post no\n"
        "unfix drive\n",
        fmt::arg("k", k + 1), fmt::arg("to", seg.overlap), fmt::arg("rate", seg.rate),
        fmt::arg("past", dir > 0 ? "<=" : ">="), fmt::arg("within", dir > 0 ? ">" : "<"),
        fmt::arg("dx", dx), fmt::arg("sign", dir > 0 ? "-" : ""), fmt::arg("step", seg.rate * t.dt),
        fmt::arg("v", -dir * seg.rate), fmt::arg("n", steps[k]));
  }
  return deck;
}

std::string lammps_die_deck(const Model& model, const std::string& case_path,
                            const std::string& table) {
  const Die& die = model.die;
  const Powder& powder = model.powder;
  if (powder.packing.empty())
    throw RunError("export-lammps: the die case needs its particles from powder.packing_file (a "
                   "LAMMPS data file); a fill stage is not exported");
  if (die.periodic_box) throw RunError("export-lammps: a periodic box is not exported yet");
  if (model.simulation.mass_scaling != 1.0 || model.simulation.velocity_cap > 0.0)
    throw RunError("export-lammps: mass scaling and velocity caps are not exported");
  const Material& punch = model.materials[die.punch_material];
  const Material& wall = model.materials[die.wall_material];
  const Material& grains = model.materials[powder.material];
  double top = -1e300, largest = 0.0;
  for (const auto& p : powder.packing) {
    top = std::max(top, p.x.z + 0.5 * p.diameter);
    largest = std::max(largest, p.diameter);
  }
  const Vec3 g = model.simulation.gravity;
  const double g_norm = std::sqrt(dot(g, g));
  const double skin = model.simulation.skin > 0.0 ? model.simulation.skin : 0.1 * largest;

  std::string deck =
      fmt::format("# Written by tamp export-lammps from {case}: its die, packing and press.\n"
                  "# Run: tamp_lammps -in THIS_FILE, or mpirun -np N tamp_lammps -in THIS_FILE.\n"
                  "units si\n"
                  "atom_style sphere\n"
                  "atom_modify map array\n"
                  "boundary f f f\n"
                  "comm_modify vel yes\n"
                  "read_data {packing}\n"
                  "set type * density {rho:.17g}\n"
                  "pair_style tamp {case}\n"
                  "pair_coeff * * {grains}\n"
                  "neighbor {skin:.9g} bin\n"
                  "neigh_modify delay 0 every 1 check yes\n"
                  "timestep {dt:.17g}\n"
                  "fix integrate all nve/sphere\n",
                  fmt::arg("case", std::filesystem::absolute(case_path).string()),
                  fmt::arg("packing", std::filesystem::absolute(powder.packing_file).string()),
                  fmt::arg("rho", grains.elastic.density), fmt::arg("grains", grains.name),
                  fmt::arg("skin", skin), fmt::arg("dt", model.simulation.dt));
  if (g_norm > 0.0)
    deck += fmt::format("fix gravity all gravity {:.17g} vector {:.17g} {:.17g} {:.17g}\n", g_norm,
                        g.x / g_norm, g.y / g_norm, g.z / g_norm);
  deck += fmt::format("fix lower all tamp/wall {} plane 0 up\n"
                      "fix die all tamp/wall {} cylinder {:.17g} {:.17g}\n",
                      punch.name, wall.name, die.radius, die.height);
  double upper_z = die.upper_punch_z.value_or(die.height);
  bool header = false;
  for (std::size_t k = 0; k < model.stages.size(); ++k) {
    const auto* press = std::get_if<PressStage>(&model.stages[k].spec);
    if (!press)
      throw RunError(fmt::format("export-lammps: stage {} ({}) is not exported yet: only press "
                                 "stages at a constant speed to a target position",
                                 k + 1, model.stages[k].name));
    if (!press->velocity || !press->target_position || press->servo_response_time ||
        !press->profile.empty() || press->punch != "upper")
      throw RunError(fmt::format("export-lammps: press stage {} must move the upper punch at a "
                                 "constant velocity to a target_position to be exported",
                                 k + 1));
    upper_z = std::min(upper_z, top + press->start_gap); // tamp starts the punch above the bed
    const double v = *press->velocity;
    const auto steps = static_cast<long long>(
        std::ceil((upper_z - *press->target_position) / (v * model.simulation.dt)));
    deck += fmt::format("# stage {k}: press at {v:.9g} m/s from {z:.9g} m to {to:.9g} m\n"
                        "fix upper all tamp/wall {punch} plane {z:.17g} down velocity {mv:.17g}\n"
                        "variable upper_z equal {z:.17g}-{v:.17g}*{dt:.17g}*elapsed\n"
                        "variable upper_force equal f_upper[3]\n",
                        fmt::arg("k", k + 1), fmt::arg("v", v), fmt::arg("z", upper_z),
                        fmt::arg("to", *press->target_position), fmt::arg("punch", punch.name),
                        fmt::arg("mv", -v), fmt::arg("dt", model.simulation.dt));
    if (!header) {
      deck += fmt::format("fix table all print 1 \"${{upper_z}},${{upper_force}}\" file {} "
                          "screen no title \"upper_punch_z_m,upper_punch_force_N\"\n",
                          table);
      header = true;
    }
    deck += fmt::format("thermo 1000\nrun {} post no\nunfix upper\n", steps);
    upper_z = *press->target_position;
  }
  return deck;
}

} // namespace tamp::io
