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

// Every deck's first lines: SI units, spheres (radius, mass, angular velocity, torque), atoms
// found by ID, a closed box that grows with the atoms (an ejected compact rises above the die's
// rim, beyond the packing's box), and the ghost atoms' velocities (the tangential velocity needs
// them).
constexpr const char* kPreamble = "units si\n"
                                  "atom_style sphere\n"
                                  "atom_modify map array\n"
                                  "boundary m m m\n"
                                  "comm_modify vel yes\n";

// The path's most negative overlap [m]: the neighbour skin must cover it.
double deepest_pull(const ContactTest& t) {
  double pull = 0.0;
  for (const auto& s : t.path) pull = std::max(pull, -s.overlap);
  return pull;
}

// `pair_style tamp CASE KEY=VALUE ...`: each override one LAMMPS argument, quoted where it holds a
// blank, a quote, '#' or '$' (which LAMMPS would split, strip, or take as a comment or a
// variable): in single quotes unless it holds one, else in double quotes, else in triple quotes.
std::string pair_style_line(const std::string& case_path,
                            const std::vector<std::string>& overrides) {
  std::string line = "pair_style tamp " + std::filesystem::absolute(case_path).string();
  for (const auto& o : overrides) {
    line += ' ';
    if (o.find_first_of(" \t\"'#$") == std::string::npos)
      line += o;
    else if (o.find('\'') == std::string::npos)
      line += "'" + o + "'";
    else if (o.find('"') == std::string::npos)
      line += '"' + o + '"';
    else if (o.find("\"\"\"") == std::string::npos && o.back() != '"')
      line += "\"\"\"" + o + "\"\"\"";
    else
      throw RunError("export-lammps: --set " + o +
                     " cannot be one argument of a LAMMPS command (it holds both kinds of quote)");
  }
  return line;
}

// The two-body part of a sphere-wall [contact_test] deck: one atom of the test's diameter and
// material a resting on a fix tamp/wall plane of material b at z = 0, the table's normal force
// the push of the atom on the wall, its tangential force the wall's force across z.
std::string sphere_wall_header(const Model& model, const std::string& case_path,
                               const std::vector<std::string>& overrides,
                               const std::string& table) {
  const ContactTest& t = *model.contact_test;
  const Material& a = model.materials[t.a];
  const Material& b = model.materials[t.b];
  const double d = t.diameter;
  const double pull = deepest_pull(t);
  return fmt::format(
      "# Written by tamp export-lammps from {case}: its [contact_test], a {a} sphere of {d:.9g} m\n"
      "# on a {b} wall (fix tamp/wall plane at z = 0), driven along z through the path at the\n"
      "# lab's time step.\n"
      "# Run: tamp_lammps -in THIS_FILE (or lmp with `plugin load` of libtamp_lammps_plugin.so).\n"
      "{preamble}"
      "region box block {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} units box\n"
      "create_box 1 box\n"
      "create_atoms 1 single 0 0 {r:.17g} units box\n"
      "set atom 1 diameter {d:.17g}\n"
      "set atom 1 density {rho:.17g}\n"
      "{pair_style}\n"
      "pair_coeff * * {a}\n"
      "neighbor {skin:.9g} bin\n"
      "timestep {dt:.17g}\n"
      "fix wall all tamp/wall {b} plane 0 up\n"
      "variable overlap equal {r:.17g}-z[1]\n"
      "variable fn equal -f_wall[3]\n"
      "variable ft equal sqrt(f_wall[1]^2+f_wall[2]^2)\n"
      "fix table all print 1 \"${{overlap}},${{fn}},${{ft}}\" file {table} screen no "
      "title \"overlap_m,normal_force_N,tangential_force_N\"\n"
      "thermo 1000000000\n",
      fmt::arg("case", std::filesystem::absolute(case_path).string()),
      fmt::arg("preamble", kPreamble), fmt::arg("a", a.name), fmt::arg("b", b.name),
      fmt::arg("d", d), fmt::arg("r", 0.5 * d), fmt::arg("lo", -4.0 * d), fmt::arg("hi", 5.0 * d),
      fmt::arg("rho", a.elastic.density),
      fmt::arg("pair_style", pair_style_line(case_path, overrides)),
      fmt::arg("skin", 0.5 * d + 2.0 * pull), fmt::arg("dt", t.dt), fmt::arg("table", table));
}

// Stage k of the process in the deck: the punch's motion and the conditions that end the stage as
// tamp's do (fix_modify, looked at before every step), and at most its max_duration (run). Throws
// RunError for a stage the deck cannot run.
std::string stage_deck(const Model& model, std::size_t k) {
  const Stage& stage = model.stages[k];
  const double dt = model.simulation.dt;
  const double area = 3.14159265358979323846 * model.die.radius * model.die.radius; // punch_area
  // The step count of a stage that ends after `duration` (tamp checks after every step).
  auto steps_for = [dt](double duration) {
    return static_cast<long long>(std::ceil(duration / dt - 1e-9));
  };
  std::string motion;
  long long steps = 0;
  auto stop_if = [&](const char* quantity, const char* op, double value) {
    motion += fmt::format("fix_modify upper stop_if {} {} {:.17g}\n", quantity, op, value);
  };
  if (const auto* press = std::get_if<PressStage>(&stage.spec)) {
    if (press->punch != "upper")
      throw RunError(fmt::format("export-lammps: press stage {} moves the {} punch; only the "
                                 "upper punch's presses are exported yet",
                                 k + 1, press->punch));
    motion = fmt::format("fix_modify upper start_above_bed {:.17g}\n", press->start_gap);
    if (press->velocity)
      motion += fmt::format("fix_modify upper velocity {:.17g}\n", -*press->velocity);
    else
      motion += fmt::format("fix_modify upper profile {}\n",
                            std::filesystem::absolute(press->profile).string());
    // A servo approach ends within 0.5 % of its target, as tamp's does.
    const double reach = press->servo_response_time ? 0.995 : 1.0;
    if (press->servo_response_time) {
      const double target =
          press->target_force ? *press->target_force : *press->target_pressure * area;
      motion += fmt::format("fix_modify upper servo {:.17g} {:.17g} {:.17g}\n", target,
                            *press->velocity, *press->servo_response_time);
    }
    if (press->target_position) stop_if("z", "<=", *press->target_position);
    if (press->target_force) stop_if("fz", ">=", reach * *press->target_force);
    if (press->target_pressure) stop_if("fz", ">=", reach * *press->target_pressure * area);
    steps = steps_for(press->max_duration);
  } else if (const auto* hold = std::get_if<HoldStage>(&stage.spec)) {
    motion = "fix_modify upper hold\n";
    if (hold->pressure_control)
      motion += fmt::format("fix_modify upper servo {} {:.17g} {:.17g}\n",
                            hold->pressure ? fmt::format("{:.17g}", *hold->pressure * area)
                                           : "$(f_upper[3]:%.17g)",
                            hold->max_speed, hold->response_time);
    steps = steps_for(hold->duration);
  } else if (const auto* release = std::get_if<ReleaseStage>(&stage.spec)) {
    motion = fmt::format("fix_modify upper velocity {:.17g}\n", release->velocity);
    stop_if("free_time", ">=", release->unloaded_time);
    steps = steps_for(release->max_duration);
  } else if (const auto* eject = std::get_if<EjectStage>(&stage.spec)) {
    // The lower punch up to the rim, slowing to rest there (within 1e-4 of the die radius), the
    // upper punch withdrawing ahead of the compact. At most: the die's height at the speed, and
    // twice the time to stop, twice over.
    const double top = model.die.height, v = eject->velocity, a = eject->stop_deceleration;
    motion = fmt::format("fix_modify upper velocity {:.17g}\n"
                         "fix_modify lower rise_to {:.17g} {:.17g} {:.17g} {:.17g}\n",
                         eject->upper_velocity, top, v, a, 1e-4 * model.die.radius);
    steps = steps_for(2.0 * (top / v + 2.0 * v / a));
  } else if (const auto* relax = std::get_if<RelaxStage>(&stage.spec)) {
    motion = "fix_modify upper hold\nfix_modify lower hold\n";
    steps = steps_for(relax->duration);
  } else {
    throw RunError(fmt::format(
        "export-lammps: stage {} ({}, line {}) is not exported: the deck runs press, hold, "
        "release, eject and relax stages from the bed that a packing_file or the case's first "
        "fill and settle stages (run in tamp) give",
        k + 1, stage.name, stage.line));
  }
  return fmt::format("# stage {}: {}\nvariable stage string {}\n{}run {} post no\n"
                     "fix_modify upper hold\nfix_modify lower hold\n",
                     k + 1, stage.name, stage.name, motion, steps);
}

} // namespace

void check_lammps_stages(const Model& model, std::size_t first_stage) {
  for (std::size_t k = first_stage; k < model.stages.size(); ++k) stage_deck(model, k);
}

std::string lammps_contact_test_deck(const Model& model, const std::string& case_path,
                                     const std::vector<std::string>& overrides,
                                     const std::string& table) {
  if (!model.contact_test) throw RunError("the case file has no [contact_test] section");
  const ContactTest& t = *model.contact_test;
  if (t.path.empty())
    throw RunError("export-lammps: a collision [contact_test] is not exported; give a 'path'");
  const Material& a = model.materials[t.a];
  const Material& b = model.materials[t.b];
  const bool two_types = t.a != t.b;
  const double pull = deepest_pull(t);
  const double d = t.diameter;
  const std::vector<std::size_t> steps = segment_steps(t);

  std::string deck =
      t.wall
          ? sphere_wall_header(model, case_path, overrides, table)
          : fmt::format(
                "# Written by tamp export-lammps from {case}: its [contact_test], two {a}{and_b} "
                "spheres of\n"
                "# {d:.9g} m, atom 2 driven along x through the path at the lab's time step.\n"
                "# Run: tamp_lammps -in THIS_FILE (or lmp with `plugin load` of "
                "libtamp_lammps_plugin.so).\n"
                "{preamble}"
                "region box block {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} {lo:.9g} {hi:.9g} units box\n"
                "create_box {types} box\n"
                "create_atoms 1 single 0 0 0 units box\n"
                "create_atoms {type2} single {d:.17g} 0 0 units box\n"
                "set atom 1 diameter {d:.17g}\n"
                "set atom 2 diameter {d:.17g}\n"
                "set atom 1 density {rho_a:.17g}\n"
                "set atom 2 density {rho_b:.17g}\n"
                "{pair_style}\n"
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
                fmt::arg("case", std::filesystem::absolute(case_path).string()),
                fmt::arg("preamble", kPreamble), fmt::arg("a", a.name),
                fmt::arg("and_b", two_types ? " and " + b.name : ""), fmt::arg("d", d),
                fmt::arg("lo", -4.0 * d), fmt::arg("hi", 5.0 * d),
                fmt::arg("types", two_types ? 2 : 1), fmt::arg("type2", two_types ? 2 : 1),
                fmt::arg("rho_a", a.elastic.density), fmt::arg("rho_b", b.elastic.density),
                fmt::arg("b_name", two_types ? " " + b.name : ""),
                fmt::arg("skin", 0.5 * d + 2.0 * pull), fmt::arg("dt", t.dt),
                fmt::arg("table", table),
                fmt::arg("pair_style", pair_style_line(case_path, overrides)));
  // The driven atom's x (a sphere: atom 2) or z (a wall: atom 1) follows the lab's overlap (fix
  // move variable: a displacement from where the segment starts): a constant rate, the segment's
  // last step shortened to its target, the velocity the lab's overlap rate; the other coordinates
  // stay put while the tangential velocity is the lab's sliding speed (the lab slides without
  // moving the normal).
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
        "fix drive {driven} move variable {moves}\n"
        "run {n} post no\n"
        "unfix drive\n",
        fmt::arg("k", k + 1), fmt::arg("to", seg.overlap), fmt::arg("rate", seg.rate),
        fmt::arg("past", dir > 0 ? "<=" : ">="), fmt::arg("within", dir > 0 ? ">" : "<"),
        fmt::arg("dx", dx), fmt::arg("sign", dir > 0 ? "-" : ""), fmt::arg("step", seg.rate * t.dt),
        fmt::arg("v", -dir * seg.rate), fmt::arg("n", steps[k]),
        fmt::arg("driven", t.wall ? "all" : "second"),
        fmt::arg("moves", t.wall
                              ? fmt::format("v_zero v_zero v_x{0} v_slide v_zero v_v{0}", k + 1)
                              : fmt::format("v_x{0} v_zero v_zero v_v{0} v_slide v_zero", k + 1)));
  }
  return deck;
}

std::string lammps_die_deck(const Model& model, const std::string& case_path,
                            const std::vector<std::string>& overrides, const std::string& table,
                            std::size_t first_stage) {
  const Die& die = model.die;
  const Powder& powder = model.powder;
  if (powder.packing.empty())
    throw RunError("export-lammps: the die case needs its particles from powder.packing_file (a "
                   "LAMMPS data file; cli/export_lammps.cpp makes one from the fill and settle)");
  if (die.periodic_box) throw RunError("export-lammps: a periodic box is not exported yet");
  if (model.simulation.mass_scaling != 1.0 || model.simulation.velocity_cap > 0.0)
    throw RunError("export-lammps: mass scaling and velocity caps are not exported");
  const Material& punch = model.materials[die.punch_material];
  const Material& wall = model.materials[die.wall_material];
  const Material& grains = model.materials[powder.material];
  double largest = 0.0;
  for (const auto& p : powder.packing) largest = std::max(largest, p.diameter);
  const Vec3 g = model.simulation.gravity;
  const double g_norm = std::sqrt(dot(g, g));
  const double skin = model.simulation.skin > 0.0 ? model.simulation.skin : 0.1 * largest;
  const double dt = model.simulation.dt;

  std::string deck =
      fmt::format("# Written by tamp export-lammps from {case}: its die, packing and process.\n"
                  "# Run: tamp_lammps -in THIS_FILE, or mpirun -np N tamp_lammps -in THIS_FILE.\n"
                  "{preamble}"
                  "read_data {packing}\n"
                  "set type * density {rho:.17g}\n"
                  "{pair_style}\n"
                  "pair_coeff * * {grains}\n"
                  "neighbor {skin:.9g} bin\n"
                  "neigh_modify delay 0 every 1 check yes\n"
                  "timestep {dt:.17g}\n"
                  "fix integrate all nve/sphere\n",
                  fmt::arg("case", std::filesystem::absolute(case_path).string()),
                  fmt::arg("preamble", kPreamble),
                  fmt::arg("packing", std::filesystem::absolute(powder.packing_file).string()),
                  fmt::arg("rho", grains.elastic.density), fmt::arg("grains", grains.name),
                  fmt::arg("pair_style", pair_style_line(case_path, overrides)),
                  fmt::arg("skin", skin), fmt::arg("dt", dt));
  if (g_norm > 0.0)
    deck += fmt::format("fix gravity all gravity {:.17g} vector {:.17g} {:.17g} {:.17g}\n", g_norm,
                        g.x / g_norm, g.y / g_norm, g.z / g_norm);
  // The walls, each for the whole run, so that every contact keeps its history across stages;
  // then fix tamp/carry, after every force, so that each stage goes on from the last step's
  // forces as in tamp.
  deck += fmt::format(
      "fix lower all tamp/wall {punch} plane 0 up\n"
      "fix die all tamp/wall {wall} cylinder {r:.17g} {h:.17g}\n"
      "fix upper all tamp/wall {punch} plane {z:.17g} down\n"
      "fix carry all tamp/carry\n"
      "variable t equal time\n"
      "variable upper_z equal f_upper[5]\n"
      "variable upper_force equal f_upper[3]\n"
      "variable lower_z equal f_lower[5]\n"
      "variable lower_force equal -f_lower[3]\n"
      "variable stage string {first}\n"
      "fix table all print 1 \"${{t}},${{stage}},${{upper_z}},${{upper_force}},${{lower_z}},"
      "${{lower_force}}\" file {table} screen no title \"time_s,stage,upper_punch_z_m,"
      "upper_punch_force_N,lower_punch_z_m,lower_punch_force_N\"\n"
      "thermo 1000\n",
      fmt::arg("punch", punch.name), fmt::arg("wall", wall.name), fmt::arg("r", die.radius),
      fmt::arg("h", die.height), fmt::arg("z", die.upper_punch_z.value_or(die.height)),
      fmt::arg("first",
               first_stage < model.stages.size() ? model.stages[first_stage].name : "none"),
      fmt::arg("table", table));

  for (std::size_t k = first_stage; k < model.stages.size(); ++k) deck += stage_deck(model, k);
  return deck;
}

} // namespace tamp::io
