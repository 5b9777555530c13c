#pragma once
// The scan that starts each batch of the batched pair stage (World::compute_pair_forces_batched):
// which candidate pairs of a block touch. Their separations, radii and slots go into the batch;
// the pairs that touched at the last evaluation and no longer do are listed, for the caller to
// open. With AVX-512 it takes eight candidates at a time (loads of the ends' rows of position
// and radius, a transpose, a compare, a compress), with
// the same operations in the same order, so the same selection and the same bits. In a bed whose
// data outgrow the caches it prefetches what the batches read next: the candidates' States and
// pairs two batches ahead, and (ParticleSweep) the particles' data in index order, ahead of the
// farthest second particle of the candidates a batch ahead. Without AVX-512, and in a periodic
// box, it is the loop it was, one candidate at a time.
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

// The prefetches of the particles' data ahead of a thread's scans, across its batches: rows of
// position and radius, velocities, spins, masses, forces and torques, each line once, in index
// order. The candidates are in order of their first particle, so a batch's first ends come in
// order; its second ends are up to a layer of the bed further on (the particles are ordered by
// cells, z slowest), where the data first read in a step come from memory (in a bed larger than
// the L3 cache), at points the hardware prefetcher does not follow. The sweep runs ahead of the
// farthest second end of the candidates a batch ahead. It replaced the prefetches of each
// touching pair's second particle (five a pair, against about two a particle) and of the rows a
// batch ahead: 200k particles, one thread, on the AMD EPYC host of 2026-12-22, the touching pairs
// 19.9 -> 17.4 ns a contact-step and the whole run +8 % (medians of four; docs/performance.md).
struct ParticleSweep {
  std::size_t next = 0;  // the first particle not yet prefetched (whole eights)
  std::size_t reach = 0; // how far the sweep is to go
  // A sweep that starts at the first particle of a thread's first candidate.
  static ParticleSweep from(std::size_t first) noexcept {
    const std::size_t eight = first & ~std::size_t{7};
    return {eight, eight};
  }
};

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
// now; read eight at a time only (it may be null where avx512_available() is not). `sweep`: the
// thread's ParticleSweep of this evaluation, used where particle_sweep_pays().
std::size_t select_touching(const ContactStore& c, const ParticleStore& p, const double* rows,
                            std::size_t begin, std::size_t end, bool holds_apart,
                            const PeriodicXY& periodic, ParticleSweep& sweep, PairBatch& batch,
                            std::uint32_t* slot, PairSelection& out) noexcept;

// The two ways of it, for the tests: one candidate at a time (any box), and eight at a time (no
// periodic box; only where avx512_available(), engine/avx512.hpp).
std::size_t select_touching_one_by_one(const ContactStore& c, const ParticleStore& p,
                                       std::size_t begin, std::size_t end, bool holds_apart,
                                       const PeriodicXY& periodic, PairBatch& batch,
                                       std::uint32_t* slot, PairSelection& out) noexcept;
// What the scan eight at a time prefetches for the steps that follow it.
struct ScanPrefetches {
  // The particles' data, by this sweep (null: none; particle_sweep_pays()).
  ParticleSweep* particles = nullptr;
  // The States and the pairs of the candidates two batches ahead (states_prefetch_pay()).
  bool states = false;
};
std::size_t select_touching_by_eight(const ContactStore& c, const ParticleStore& p,
                                     const double* rows, std::size_t begin, std::size_t end,
                                     bool holds_apart, ScanPrefetches prefetches, PairBatch& batch,
                                     std::uint32_t* slot, PairSelection& out) noexcept;

// The bytes a step reads and writes of the particles (their positions, velocities, spins,
// forces, torques, radii, masses, kicks, positions at the last build and rows: 208 each) and of
// the candidates (the pair, its flag and its State).
std::size_t step_bytes(const ContactStore& c, const ParticleStore& p) noexcept;

// The L3 cache one core reaches, at most: sysconf reports the socket's whole L3 on AMD's EPYC
// (512 MiB on the host of 2026-12-22), where a core reaches its CCD's 32 MiB.
constexpr std::size_t kCoreL3Limit = std::size_t{32} << 20;

// Whether the particles' data are to be swept (ParticleSweep): a step's `bytes` (step_bytes())
// exceed the L3 cache (as the system reports it, at most kCoreL3Limit; 8 MiB where it does not
// say). At 200k particles (66 MB) the sweep gained 8 % on one thread; at 50k (17 MB) it cost
// 1 % (the AMD EPYC host of 2026-12-22).
bool particle_sweep_pays(std::size_t bytes) noexcept;

// Whether the candidates' States, `bytes` of them, are to be prefetched: they exceed a core's L2
// cache (as the system reports it; 1 MiB where it does not). They are read once a step, in order
// but with gaps (only the touching pairs'), and at 200k particles (18 MB of them) the gather
// waited on them: 42 % of its time, on the AMD EPYC host of 2026-12-21. Prefetched there, the
// touching pairs went from 21.7 to 18.5-19.4 ns a contact-step; in a bed whose States fit the L2
// cache (die_psd.toml, 0.4 MB) the prefetches cost its run 2.5 %. The candidate list is
// prefetched with them (the scan 2.41 / 2.45 -> 2.00 / 2.07 s over 1,000 steps at 200k).
bool states_prefetch_pay(std::size_t bytes) noexcept;

} // namespace tamp::engine
