#pragma once
// The scan that starts each batch of the batched pair stage (World::compute_pair_forces_batched):
// which candidate pairs of a block touch. Their separations, radii and slots go into the batch;
// the pairs that touched at the last evaluation and no longer do are listed, for the caller to
// open. With AVX-512 it takes eight candidates at a time (loads of the ends' rows of position
// and radius, a transpose, a compare, a compress), with
// the same operations in the same order, so the same selection and the same bits. In a bed whose
// particles' data outgrow the last-level cache it prefetches what comes next: the rows of the
// candidates one batch ahead, and the velocities, spins, masses, forces and torques of each
// touching pair's second particle, which the batch reads and writes next. Measured:
// - the AMD host of 2026-12-17 (the positions gathered then): 200k -10 % of its run, 50k on two
//   threads -5 to -15 %, with the rule "beyond the L2 cache";
// - the Intel host of 2026-12-21 (2 MiB of L2, 300 MiB of L3): they cost the 10k bed's scan 13 %
//   and the tabulated law's whole run 2-3 %, and gained nothing at 50k or 200k within the noise;
// - the AMD host of 2026-12-21 evening (Zen 5, 1 MiB of L2; the rows): they cost the 10k
//   benchmark 5 % and the 50k one 4-7 % on one thread and on two.
// So the rule is now the last-level cache (as the system reports it: 8 MiB where it does not).
// Without AVX-512, and in a periodic box, it is the loop it was, one candidate at a time.
#include <cstddef>
#include <cstdint>

#include "engine/contact_store.hpp"
#include "engine/pair_batch.hpp"
#include "engine/particle_store.hpp"

namespace tamp::engine {

struct PairSelection {
  std::size_t touching = 0; // the batch's pairs, slots 0 .. touching-1 (a scan appends to them)
  std::size_t opened = 0;   // candidates of the last scan that touched and no longer do
  std::uint32_t opened_slot[PairBatch::kCapacity];
};

// Whether a scan may take eight more candidates: the batch and the opened list have room for
// eight more each.
constexpr bool has_room_for_eight(std::size_t touching, std::size_t opened) noexcept {
  return touching + 8 <= PairBatch::kCapacity && opened + 8 <= PairBatch::kCapacity;
}

// Candidates from begin towards end of c, eight at a time from begin while has_room_for_eight()
// (so the whole of a range of up to kCapacity - out.touching candidates); returns where the scan
// stopped: end, or the first candidate it did not take. A candidate touches where
// !(|x_j - x_i|^2 >= (r_i + r_j)^2) (so NaN counts as touching, as on the scalar path), or, with
// `holds_apart` (a cohesive law), where it touched at the last evaluation. Appends batch.dx .. dz
// (the nearest image in a periodic box), ri, rj and slot[] of the touching ones, in order, after
// the out.touching already in the batch; lists the opened ones of this scan alone.
//
// One call fills a batch: the pair stage scanned a sparse bed in calls of 16 candidates (so as
// not to overflow the batch), and those calls' own cost was a fifth of the scan there.
// `rows`: the particles' PositionRadiusRows (engine/position_radius_rows.hpp), as p holds them
// now; read eight at a time only (it may be null where avx512_available() is not).
std::size_t select_touching(const ContactStore& c, const ParticleStore& p, const double* rows,
                            std::size_t begin, std::size_t end, bool holds_apart,
                            const PeriodicXY& periodic, PairBatch& batch, std::uint32_t* slot,
                            PairSelection& out) noexcept;

// The two ways of it, for the tests: one candidate at a time (any box), and eight at a time (no
// periodic box; only where avx512_available(), engine/avx512.hpp).
std::size_t select_touching_one_by_one(const ContactStore& c, const ParticleStore& p,
                                       std::size_t begin, std::size_t end, bool holds_apart,
                                       const PeriodicXY& periodic, PairBatch& batch,
                                       std::uint32_t* slot, PairSelection& out) noexcept;
// What the scan eight at a time prefetches for the steps that follow it.
struct ScanPrefetches {
  // The rows of the candidates a batch ahead, and the touching pairs' second particles' data
  // (prefetch_pays()).
  bool particles = false;
  // The States and the pairs of the candidates two batches ahead (states_prefetch_pay()).
  bool states = false;
};
std::size_t select_touching_by_eight(const ContactStore& c, const ParticleStore& p,
                                     const double* rows, std::size_t begin, std::size_t end,
                                     bool holds_apart, ScanPrefetches prefetches, PairBatch& batch,
                                     std::uint32_t* slot, PairSelection& out) noexcept;

// Whether a bed of n particles is one to prefetch for: their data the pair stage reads and writes
// (position, velocity, spin, mass, force, torque and the row of position and radius: 160 bytes
// each) exceed the L3 cache (as the system reports it; 8 MiB where it does not).
bool prefetch_pays(std::size_t n) noexcept;

// Whether the candidates' States, `bytes` of them, are to be prefetched: they exceed a core's L2
// cache (as the system reports it; 1 MiB where it does not). They are read once a step, in order
// but with gaps (only the touching pairs'), and at 200k particles (18 MB of them) the gather
// waited on them: 42 % of its time, on the AMD EPYC host of 2026-12-21. Prefetched there, the
// touching pairs went from 21.7 to 18.5-19.4 ns a contact-step; in a bed whose States fit the L2
// cache (die_psd.toml, 0.4 MB) the prefetches cost its run 2.5 %. The candidate list is
// prefetched with them (the scan 2.41 / 2.45 -> 2.00 / 2.07 s over 1,000 steps at 200k).
bool states_prefetch_pay(std::size_t bytes) noexcept;

} // namespace tamp::engine
