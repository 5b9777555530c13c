#pragma once
// `tamp bench`: the reference benchmark of shared/peers (monodisperse Hertz-Mindlin die compaction
// from a settled packing), set up exactly as the LIGGGHTS and LAMMPS decks there, so the three
// codes can be timed side by side on one machine.
#include <cstdint>
#include <string>

#include "contact/hertz_mindlin.hpp"
#include "contact/tabulated.hpp"

namespace tamp::cli {

struct BenchOptions {
  std::string pack; // PREFIX of dump2pack.py output: PREFIX.data and PREFIX.vars
  int threads = 1;
  long warmup_steps = 1000;             // punch at rest, untimed (contact history builds up)
  long timed_steps = 10000;             // punch moving down, timed
  std::string coulomb_limit = "spring"; // LIGGGHTS' choice, for parity
  std::string law = "hertz_mindlin";    // or luding / eepa, to compare the cost of the laws
};

struct BenchResult {
  std::size_t particles = 0;
  double seconds = 0.0;
  double particle_steps_per_second = 0.0;
  double punch_force = 0.0;        // z-force of the particles on the punch [N]
  std::size_t contacts = 0;        // particle-particle contacts at the last step
  std::size_t candidate_pairs = 0; // in the neighbour list at the last step
  std::int64_t rebuilds = 0;       // neighbour-list builds in the timed steps
  std::int64_t cell_searches = 0;  // of them, those that searched the cells
  double punch_z = 0.0;
  double ns_per_contact_step = 0.0; // timed seconds per (particle pair + wall) contact and step
  // The pair stage alone (kinematics of every candidate pair, the law, the sums per particle)
  // per particle-pair contact and step: the law's cost without the per-particle work.
  double pair_ns_per_contact_step = 0.0;
  // The same without the scan of the candidate pairs (StageSeconds::candidate_scan): the touching
  // pairs' own cost per contact-step, which does not depend on how many candidates do not touch.
  double touching_ns_per_contact_step = 0.0;
  double candidate_scan_seconds = 0.0;
  double neighbour_seconds = 0.0; // timed seconds in each stage (engine/stage_clock.hpp)
  double pair_seconds = 0.0;
  double wall_seconds = 0.0;
  std::size_t peak_bytes = 0; // peak resident memory of the process
};

BenchResult run_peer_benchmark(const BenchOptions& options);

// The peers' law: Hertz-Mindlin of E = 1e8 Pa, nu = 0.3 spheres, restitution 0.5, friction 0.5
// (LIGGGHTS' Coulomb limit on the spring).
contact::HertzMindlin::Params peers_hertz_mindlin();

// The tabulated law `--law tabulated` puts in its place: a linear table of `segments` equal
// segments up to 0.6 R* of stiffness 5 kN/m at R* = 0.25 mm, with a^2 = 2 c^2 R* h (c^2 = 1.43) and
// p0 its mean pressure; stick-slip with k_T = 1 kN/m, friction 0.5.
contact::Tabulated::Params benchmark_tabulated(int segments);

} // namespace tamp::cli
