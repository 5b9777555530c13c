// Throughput of the contact-law kernels and of the neighbour search (Google Benchmark).
// Run: build/release/bench/tamp_microbench
#include <algorithm>
#include <array>
#include <benchmark/benchmark.h>

#include "cli/peer_benchmark.hpp"
#include "contact/contact_model.hpp"
#include "contact/effective.hpp"
#include "core/rng.hpp"
#include "engine/neighbour_search.hpp"
#include "engine/normal_batch.hpp"
#include "engine/pair_batch.hpp"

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

// A batch of `count` touching pairs of 0.5 mm spheres at random overlaps up to 4 % of R*, random
// velocities and spins, springs and (for the tabulated law) histories: a fraction `loading` of
// them on the loading curve, the others unloading.
void fill_batch(engine::PairBatch& b, std::size_t count, double loading = 0.5) {
  Rng rng(2);
  b.size = count;
  for (std::size_t q = 0; q < count; ++q) {
    const double overlap = rng.uniform(1e-7, 1e-5);
    b.dx[q] = 0.0, b.dy[q] = 0.0, b.dz[q] = 1e-3 - overlap;
    b.ri[q] = b.rj[q] = 5e-4;
    b.mi[q] = b.mj[q] = 1.3e-6;
    b.vix[q] = rng.uniform(-1e-3, 1e-3), b.viy[q] = rng.uniform(-1e-3, 1e-3), b.viz[q] = 0.0;
    b.vjx[q] = rng.uniform(-1e-3, 1e-3), b.vjy[q] = rng.uniform(-1e-3, 1e-3), b.vjz[q] = 0.0;
    b.wix[q] = b.wiy[q] = b.wiz[q] = b.wjx[q] = b.wjy[q] = b.wjz[q] = rng.uniform(-1.0, 1.0);
    b.xix[q] = rng.uniform(-1e-7, 1e-7), b.xiy[q] = rng.uniform(-1e-7, 1e-7), b.xiz[q] = 0.0;
    const double h_max = overlap * (rng.uniform() < loading ? 1.0 : 1.05);
    b.history[0][q] = h_max;
    b.history[1][q] = 5e3 * h_max;
    b.history[2][q] = std::sqrt(2.0 * 1.43 * 2.5e-4 * h_max);
  }
}

} // namespace

// The engine's batched kernels on one batch (as the pair loop calls them, per 64 candidates):
// Hertz-Mindlin's whole-law kernel against the kinematics, the tabulated law's normal part and the
// springs, at batch sizes the die runs see (arg: touching pairs in the batch).
static void BM_HertzMindlinBatch(benchmark::State& state) {
  const contact::HertzMindlin::Params p = cli::peers_hertz_mindlin();
  engine::PairBatch b;
  fill_batch(b, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    engine::evaluate_hertz_mindlin_batch(p, 2.5e-6, b);
    benchmark::DoNotOptimize(b.fx[0]);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_HertzMindlinBatch)->Arg(16)->Arg(23)->Arg(24)->Arg(31)->Arg(32)->Arg(64);

static void BM_TabulatedBatch(benchmark::State& state) {
  const contact::Tabulated::Params p = cli::benchmark_tabulated(static_cast<int>(state.range(1)));
  engine::PairBatch b;
  // (third argument: the loading contacts in percent; the die benchmark's bed: about a fifth)
  fill_batch(b, static_cast<std::size_t>(state.range(0)),
             state.range(2) > 0 ? static_cast<double>(state.range(2)) / 100.0 : 0.5);
  double history[engine::PairBatch::kHistoryValues][engine::PairBatch::kCapacity];
  std::copy(&b.history[0][0], &b.history[0][0] + sizeof(history) / sizeof(double), &history[0][0]);
  for (auto _ : state) {
    // (the histories as drawn at each iteration: half the contacts stay on the unloading curve)
    std::copy(&history[0][0], &history[0][0] + sizeof(history) / sizeof(double), &b.history[0][0]);
    engine::compute_batch_kinematics(b);
    engine::evaluate_tabulated_normal_batch(p, b);
    engine::finish_tangential_batch(2.5e-6, p.coulomb_limit, false, b);
    benchmark::DoNotOptimize(b.fx[0]);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_TabulatedBatch)
    ->Args({23, 60, 50})
    ->Args({24, 60, 50})
    ->Args({32, 1, 50})
    ->Args({32, 60, 50})
    ->Args({32, 300, 50})
    ->Args({16, 60, 20}) // the die benchmark's batches: 16 pairs, a fifth of them loading
    ->Args({17, 60, 20});

static void BM_HertzMindlinEvaluate(benchmark::State& state) {
  run_law(state, {cli::peers_hertz_mindlin(), 0.0});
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
  run_law(state, {cli::benchmark_tabulated(300), 0.0}); // "a few hundred points" (seed 004)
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

// Seed 002's PSD 10 (a tenth of the mass in each of ten classes, 303-2049 um: 81 % of the spheres
// in the smallest), at its die's number density in a cylinder of 10 mm and in tamp's order (cells
// of the largest diameter, z then y then x): the search with one grid per size level
// (docs/performance.md).
static void BM_NeighbourCellsPsd10(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::array<double, 10> d{303, 681, 840, 969, 1086, 1206, 1338, 1494, 1713, 2049}; // um
  std::array<double, 10> weight{};
  double total = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) total += weight[k] = 1.0 / (d[k] * d[k] * d[k]);
  Rng rng(3);
  const double height = 8e-3 * static_cast<double>(n) / 3255.0;
  std::vector<Vec3> x;
  std::vector<double> r;
  while (x.size() < n) {
    const double a = rng.uniform(-5e-3, 5e-3), b = rng.uniform(-5e-3, 5e-3);
    if (a * a + b * b > 25e-6) continue;
    double u = rng.uniform() * total;
    std::size_t k = 0;
    while (k + 1 < d.size() && u > weight[k]) u -= weight[k++];
    x.push_back({a, b, rng.uniform(0.0, height)});
    r.push_back(0.5e-6 * d[k]);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  const auto cell = [](double v) { return static_cast<long>((v + 6e-3) / 2.05e-3); };
  const auto key = [&](std::size_t k) {
    return (cell(x[k].z) * 64 + cell(x[k].y)) * 64 + cell(x[k].x);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<Vec3> xs;
  std::vector<double> rs;
  for (const std::size_t k : order) xs.push_back(x[k]), rs.push_back(r[k]);
  engine::CellSearch search;
  std::vector<engine::PairIndex> pairs;
  for (auto _ : state) {
    search.find(xs, rs, 3.03e-5, {}, pairs); // the default skin, 0.2 r_min
    benchmark::DoNotOptimize(pairs.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_NeighbourCellsPsd10)->Arg(3255);

BENCHMARK_MAIN();
