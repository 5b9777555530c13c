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

} // namespace tamp::io
