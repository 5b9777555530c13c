// Throughput of the contact-law kernels and of the neighbour search (Google Benchmark).
// Run: build/release/bench/tamp_microbench
#include <benchmark/benchmark.h>

#include "contact/contact_model.hpp"
#include "contact/effective.hpp"
#include "core/rng.hpp"
#include "engine/neighbour_search.hpp"

using namespace tamp;

namespace {

std::vector<contact::Kinematics> random_contacts() {
  Rng rng(1);
  std::vector<contact::Kinematics> ks(1024);
  for (auto& k : ks) {
    k.overlap = rng.uniform(1e-7, 1e-5);
    k.overlap_rate = rng.uniform(-1e-3, 1e-3);
    k.normal = {0.0, 0.0, 1.0};
    k.v_tangential = {rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 0.0};
    k.r_eff = 2.5e-4;
    k.m_eff = 6.5e-7;
    k.dt = 2.5e-6;
  }
  return ks;
}

// Evaluates one law on 1024 random contacts through the engine's dispatch, with the histories in
// slots of the law's width, as the force loop does.
void run_law(benchmark::State& state, const contact::ContactModel& model) {
  const auto ks = random_contacts();
  const std::size_t words = contact::state_words(model.law);
  std::vector<double> s(ks.size() * words, 0.0);
  for (auto _ : state) {
    for (std::size_t c = 0; c < ks.size(); ++c) {
      const auto f = contact::evaluate_and_commit(model, s.data() + c * words, ks[c]);
      benchmark::DoNotOptimize(f);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ks.size()));
}

} // namespace

static void BM_HertzMindlinEvaluate(benchmark::State& state) {
  const contact::ElasticMaterial m{1e8, 0.3, 2500.0};
  contact::HertzMindlin::Params p;
  p.e_eff = contact::effective_youngs_modulus(m, m);
  p.g_eff = contact::effective_shear_modulus(m, m);
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_HertzMindlinEvaluate);

static void BM_LudingEvaluate(benchmark::State& state) {
  contact::Luding::Params p;
  p.k1 = 1e4;
  p.k2_max = 5e4;
  p.kc = 2e3;
  p.phi_f = 0.05;
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_LudingEvaluate);

static void BM_EepaEvaluate(benchmark::State& state) {
  contact::Eepa::Params p;
  p.e_eff = 5.5e7;
  p.n = 1.5;
  p.chi = 1.5;
  p.lambda_p = 0.5;
  p.f0 = -1e-5;
  p.surface_energy = 0.05;
  p.mt = 2.0 / 7.0;
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_EepaEvaluate);

static void BM_SoEquilibriumEvaluate(benchmark::State& state) {
  contact::SoEquilibrium::Params p; // LPS-like (seed 000) on the 1e8 Pa test material's scale
  p.e_eff = 5.5e7;
  p.g_eff = 2.2e7;
  p.hardness = 2.0 * p.e_eff * std::sqrt(0.005) / M_PI; // first yield at h/R* = 0.005
  p.c_area = 2.0;
  p.c_spring = 5.0;
  p.fusion = true;
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_SoEquilibriumEvaluate);

static void BM_StorakersEvaluate(benchmark::State& state) {
  contact::Storakers::Params p;
  p.e_eff = 5.5e7;
  p.g_eff = 2.2e7;
  p.alpha = 10.0;
  p.sigma_ref = contact::storakers_reference_stress(10.0, 1e8, 1e6, 1e8, 1e6);
  p.bond_ratio = 0.02;
  p.bond_length = 0.005;
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  p.derive();
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_StorakersEvaluate);

static void BM_TabulatedEvaluate(benchmark::State& state) {
  auto table = std::make_shared<contact::ContactTable>();
  table->table_radius = 2.5e-4;
  for (int k = 0; k <= 300; ++k) { // "a few hundred points" (seed 004)
    const double h = 0.6 * table->table_radius * k / 300.0;
    table->overlap.push_back(h);
    table->force.push_back(5e3 * h);
    table->radius.push_back(std::sqrt(2.0 * 1.43 * table->table_radius * h));
  }
  contact::Tabulated::Params p;
  p.table = std::move(table);
  p.e_eff = 5.5e7;
  p.contact_pressure = 5e3 / (M_PI * 2.0 * 1.43 * 2.5e-4);
  p.kt = 1e3;
  p.friction = 0.5;
  run_law(state, {p, 0.0});
}
BENCHMARK(BM_TabulatedEvaluate);

static void BM_NeighbourCells(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Rng rng(2);
  std::vector<Vec3> x(n);
  std::vector<double> r(n, 5e-4);
  const double box = 1e-3 * std::cbrt(static_cast<double>(n)) * 1.2;
  for (auto& p : x) p = {rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)};
  for (auto _ : state) benchmark::DoNotOptimize(engine::find_pairs_cells(x, r, 1e-4));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_NeighbourCells)->Arg(10000)->Arg(50000);

BENCHMARK_MAIN();
