#pragma once
// The contacts of one wall: an entry for each particle that may touch it (those within its reach
// at the last list, or every particle where no list is kept), in increasing particle order, with
// its law history and the results of the last force evaluation. A die's wall meets only its outer
// layer of particles, so entries for those alone, instead of a contact per particle per wall,
// take a tenth of the memory at 200k particles.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "engine/law_state_array.hpp"

namespace tamp::engine {

struct WallContacts {
  static constexpr std::uint32_t kNone = 0xffffffffu; // entry_of(): the particle has no entry

  std::vector<std::uint32_t> particle; // per entry, increasing
  LawStateArray state;                 // per entry
  std::vector<std::uint8_t> touching;  // per entry
  std::vector<Vec3> force_on_wall;     // per entry, of the last evaluation
  std::vector<double> normal_force;    // per entry, of the last evaluation
  std::vector<double> stiffness;       // per entry, dF_n/d(delta) of the last evaluation
  // Whether the entries are every particle (cohesive laws, reference paths) rather than a reach
  // list.
  bool all = false;

  std::size_t size() const noexcept { return particle.size(); }
  // The entry of particle i, or kNone.
  std::uint32_t entry_of(std::uint32_t i) const noexcept;

  // The contact of entry e has come apart: its history is deleted and it contributes nothing.
  void open(std::size_t e) noexcept {
    touching[e] = 0;
    state.clear(e);
    force_on_wall[e] = {};
    normal_force[e] = 0.0;
    stiffness[e] = 0.0;
  }

  // New entries for `particles` (increasing), carrying over the contacts of the particles in both
  // lists; a touching particle missing from the new list keeps its entry (the reach lists never
  // leave one out, but a contact must not be lost if they did).
  void rebuild(const std::vector<std::uint32_t>& particles, bool every_particle);
  // Particles were re-numbered (new_of[old] = new, or kNone for a removed one): the entries
  // follow, in increasing order again.
  void renumber(const std::vector<std::uint32_t>& new_of);
};

} // namespace tamp::engine
