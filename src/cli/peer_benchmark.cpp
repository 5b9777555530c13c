#include "cli/peer_benchmark.hpp"

#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <omp.h>
#include <sstream>

#include "cli/peak_memory.hpp"
#include "contact/effective.hpp"
#include "core/diagnostics.hpp"
#include "engine/world.hpp"
#include "io/packing_file.hpp"

namespace tamp::cli {

namespace {

std::map<std::string, double> read_vars(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw RunError(
        fmt::format("cannot open '{}' (written by dump2pack.py next to the .data file)", path));
  std::map<std::string, double> vars;
  for (std::string line; std::getline(in, line);) {
    std::istringstream w(line);
    std::string kw, name, style;
    double value = 0.0;
    if (w >> kw >> name >> style >> value && kw == "variable" && style == "equal")
      vars[name] = value;
  }
  for (const char* need : {"Rdie", "zp0", "vp"})
    if (!vars.count(need))
      throw RunError(fmt::format("'{}' does not define variable {}", path, need));
  return vars;
}

// The peers' spheres and walls: E = 1e8 Pa, nu = 0.3, rho = 2500 kg/m^3.
constexpr contact::ElasticMaterial kGlass{1.0e8, 0.3, 2500.0};

} // namespace

contact::HertzMindlin::Params peers_hertz_mindlin() {
  contact::HertzMindlin::Params hm;
  hm.e_eff = contact::effective_youngs_modulus(kGlass, kGlass);
  hm.g_eff = contact::effective_shear_modulus(kGlass, kGlass);
  hm.beta = contact::damping_beta(0.5);
  hm.friction = 0.5;
  hm.coulomb_limit = contact::CoulombLimit::spring;
  return hm;
}

contact::Tabulated::Params benchmark_tabulated(int segments) {
  auto table = std::make_shared<contact::ContactTable>();
  table->table_radius = 2.5e-4;
  for (int k = 0; k <= segments; ++k) {
    const double h = 0.6 * table->table_radius * k / segments;
    table->overlap.push_back(h);
    table->force.push_back(5e3 * h);
    table->radius.push_back(std::sqrt(2.0 * 1.43 * table->table_radius * h));
  }
  contact::Tabulated::Params tb;
  tb.table = std::move(table);
  tb.e_eff = peers_hertz_mindlin().e_eff;
  tb.contact_pressure = 5e3 / (M_PI * 2.0 * 1.43 * 2.5e-4);
  tb.kt = 1e3;
  tb.friction = 0.5;
  tb.coulomb_limit = contact::CoulombLimit::spring;
  return tb;
}

BenchResult run_peer_benchmark(const BenchOptions& o) {
  omp_set_num_threads(o.threads);
  const auto vars = read_vars(o.pack + ".vars");
  Diagnostics diag;
  const auto packing = io::read_packing(o.pack + ".data", diag);
  if (!diag.ok()) throw InputError(diag);

  // The peers' case: E = 1e8 Pa, nu = 0.3, rho = 2500 kg/m^3, e = 0.5, mu = 0.5, same material for
  // particles and walls, dt = 2.5e-6 s, skin 0.1 mm, gravity 9.81 m/s^2 along -z.
  const contact::ElasticMaterial& glass = kGlass;
  contact::HertzMindlin::Params hm = peers_hertz_mindlin();
  hm.coulomb_limit =
      o.coulomb_limit == "total" ? contact::CoulombLimit::total : contact::CoulombLimit::spring;
  engine::EngineSettings settings;
  settings.dt = 2.5e-6;
  settings.gravity = {0.0, 0.0, -9.81};
  settings.skin = 1.0e-4;
  contact::Law law = hm;
  if (o.law == "luding") {
    // Linear hysteresis of comparable stiffness (the Hertz S_n at 1 % overlap is ~3.9 kN/m).
    contact::Luding::Params lu;
    lu.k1 = 1e4;
    lu.k2_max = 5e4;
    lu.kc = 0.0;
    lu.phi_f = 0.05;
    lu.beta = hm.beta;
    lu.friction = hm.friction;
    lu.coulomb_limit = hm.coulomb_limit;
    law = lu;
  } else if (o.law == "eepa") {
    // Non-linear EEPA with the Hertz loading stiffness (n = 3/2, k1 = (4/3) E* sqrt(R*)).
    contact::Eepa::Params ep;
    ep.e_eff = hm.e_eff;
    ep.n = 1.5;
    ep.chi = 1.5;
    ep.lambda_p = 0.5;
    ep.mt = 2.0 / 7.0;
    ep.beta = hm.beta;
    ep.friction = hm.friction;
    ep.coulomb_limit = hm.coulomb_limit;
    law = ep;
  } else if (o.law == "so_equilibrium") {
    // Rate-independent So et al. with first yield at h/R* = 0.005 (H = 2E* sqrt(0.005)/pi),
    // MethodsX's area and spring factors, fusion bonds on: every branch of the law is exercised.
    contact::SoEquilibrium::Params so;
    so.e_eff = hm.e_eff;
    so.g_eff = hm.g_eff;
    so.hardness = 2.0 * hm.e_eff * std::sqrt(0.005) / M_PI;
    so.t_rel = 0.0;
    so.c_area = 2.0;
    so.c_spring = 5.0;
    so.fusion = true;
    so.beta = hm.beta;
    so.friction = hm.friction;
    so.coulomb_limit = hm.coulomb_limit;
    law = so;
  } else if (o.law == "storakers") {
    // Seed 001's hardening exponent 10, sigma_y = E/100, bonding on.
    contact::Storakers::Params st;
    st.e_eff = hm.e_eff;
    st.g_eff = hm.g_eff;
    st.alpha = 10.0;
    st.sigma_ref = contact::storakers_reference_stress(10.0, glass.youngs_modulus, 1e6,
                                                       glass.youngs_modulus, 1e6);
    st.bond_ratio = 0.02;
    st.bond_length = 0.005;
    st.beta = hm.beta;
    st.friction = hm.friction;
    st.coulomb_limit = hm.coulomb_limit;
    st.derive();
    law = st;
  } else if (o.law == "tabulated") {
    contact::Tabulated::Params tb = benchmark_tabulated(60);
    tb.coulomb_limit = hm.coulomb_limit;
    law = tb;
  }
  engine::World world(settings, 1, {contact::ContactModel{law, 0.0}}, {0});
  for (const auto& p : packing) world.add_particle(p.id, p.x, 0.5 * p.diameter, 2500.0, 0);

  engine::Wall floor;
  floor.name = "floor";
  floor.inward = {0.0, 0.0, 1.0};
  floor.set_motion({}, 0.0);
  engine::Wall die;
  die.name = "die";
  die.shape = engine::WallShape::cylinder_inner;
  die.radius = vars.at("Rdie");
  die.set_motion({}, 0.0);
  engine::Wall punch;
  punch.name = "punch";
  punch.point = {0.0, 0.0, vars.at("zp0")};
  punch.inward = {0.0, 0.0, -1.0};
  punch.set_motion({}, 0.0);
  world.add_wall(floor);
  world.add_wall(die);
  world.add_wall(punch);
  const std::size_t ip = 2;

  for (long s = 0; s < o.warmup_steps; ++s) world.step();
  engine::WallMotion down;
  down.kind = engine::WallMotion::Kind::velocity;
  down.velocity = -vars.at("vp");
  world.walls[ip].set_motion(down, world.time());
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t rebuilds_before = world.rebuilds();
  const std::int64_t searches_before = world.cell_searches();
  double contact_steps = 0.0, pair_contact_steps = 0.0;
  world.time_stages(true);
  for (long s = 0; s < o.timed_steps; ++s) {
    world.advance(); // as run_stages() steps (World::advance())
    double contacts = static_cast<double>(world.touching_pairs());
    pair_contact_steps += contacts;
    for (const auto& w : world.walls) contacts += static_cast<double>(w.contacts);
    contact_steps += contacts;
  }
  world.finish_step();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const engine::StageSeconds stages = world.stage_seconds();

  BenchResult r;
  r.particles = world.particles.size();
  r.seconds = secs;
  r.particle_steps_per_second =
      static_cast<double>(r.particles) * static_cast<double>(o.timed_steps) / secs;
  r.punch_force = world.walls[ip].force.z;
  r.contacts = world.touching_pairs();
  r.candidate_pairs = world.contacts().size();
  r.rebuilds = world.rebuilds() - rebuilds_before;
  r.cell_searches = world.cell_searches() - searches_before;
  r.punch_z = world.walls[ip].point.z;
  r.ns_per_contact_step = 1e9 * secs / contact_steps;
  r.pair_ns_per_contact_step = 1e9 * stages.pairs / pair_contact_steps;
  r.touching_ns_per_contact_step =
      1e9 * (stages.pairs - stages.candidate_scan) / pair_contact_steps;
  r.candidate_scan_seconds = stages.candidate_scan;
  r.neighbour_seconds = stages.neighbours;
  r.pair_seconds = stages.pairs;
  r.wall_seconds = stages.walls;
  r.peak_bytes = peak_resident_bytes();
  return r;
}

} // namespace tamp::cli
