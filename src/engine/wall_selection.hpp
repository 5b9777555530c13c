#pragma once
// The scan that starts each batch of a wall's batched forces (World::compute_wall_forces_batched):
// which of a run of the wall's entries touch it (engine/wall.hpp's wall_gap), and for those the
// sphere-wall kinematics (engine/contact_geometry.hpp's sphere_wall) into the batch; the entries
// that touched at the last evaluation and no longer do are listed, for the caller to open. With
// AVX-512 it takes eight entries at a time (the rows of position and radius, gathers of the
// touching ones' velocities, the gap and the kinematics, a compress),
// with the same operations in the same order, so the same bits: the scalar scan, a square root,
// two divisions and a branch the die wall's entries took at random (a third of them touch), was
// most of the walls' time, and the walls a sixth of a wide size distribution's press. Eight
// entries with one above a die's rim are taken one at a time, as is every entry without AVX-512.
#include <cstddef>
#include <cstdint>

#include "core/vec3.hpp"
#include "engine/pair_batch.hpp"
#include "engine/particle_store.hpp"
#include "engine/wall.hpp"
#include "engine/wall_contacts.hpp"

namespace tamp::engine {

struct WallSelection {
  std::size_t touching = 0; // the batch's contacts, entries 0 .. touching-1 (a scan appends)
  std::size_t opened = 0;   // entries of the scan that touched and no longer do (and are not held)
  std::uint32_t opened_entry[PairBatch::kCapacity];
  // With `holds_apart`, per contact of the batch: 1 where the entry no longer touches but touched
  // at the last evaluation, so that a cohesive law decides whether it still holds (written for the
  // scan's contacts only, and only with `holds_apart`).
  std::uint8_t held[PairBatch::kCapacity];
  double worst = 0.0; // the largest overlap / R* of the touching ones, and of the value before
};

// Entries begin .. end-1 of wc (out.touching + end - begin <= PairBatch::kCapacity), the wall
// moving at v_wall: appends to the batch, for each entry that touches, in order, what the law's
// kernels read (overlap, overlap_rate, nx .. nz, vtx .. vtz, r_eff, m_eff, aix .. aiz, ri,
// inertia_i, wix .. wiz; the particle is body i, the wall body j with R and m infinite) and its
// entry; lists the opened ones. With `holds_apart` (a law that acts beyond contact, as
// World::compute_wall_forces' scalar loop holds its contacts) an entry that touched at the last
// evaluation and no longer does is a contact of the batch too, marked `held`, not opened.
// `rows`: the particles' PositionRadiusRows (engine/position_radius_rows.hpp), as p holds them
// now; read eight at a time only (it may be null where avx512_available() is not).
void select_wall_touching(const Wall& wall, const WallContacts& wc, const ParticleStore& p,
                          const double* rows, const Vec3& v_wall, bool holds_apart,
                          std::size_t begin, std::size_t end, PairBatch& batch,
                          std::uint32_t* entry, WallSelection& out) noexcept;

// The two ways of it, for the tests: one entry at a time, and eight at a time (only where
// avx512_available(), engine/avx512.hpp).
void select_wall_touching_one_by_one(const Wall& wall, const WallContacts& wc,
                                     const ParticleStore& p, const Vec3& v_wall, bool holds_apart,
                                     std::size_t begin, std::size_t end, PairBatch& batch,
                                     std::uint32_t* entry, WallSelection& out) noexcept;
void select_wall_touching_by_eight(const Wall& wall, const WallContacts& wc, const ParticleStore& p,
                                   const double* rows, const Vec3& v_wall, bool holds_apart,
                                   std::size_t begin, std::size_t end, PairBatch& batch,
                                   std::uint32_t* entry, WallSelection& out) noexcept;

} // namespace tamp::engine
