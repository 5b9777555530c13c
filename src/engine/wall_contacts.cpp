#include "engine/wall_contacts.hpp"

#include <algorithm>
#include <numeric>

namespace tamp::engine {

namespace {
// `out` takes the entries of `in` listed in `source`, in that order.
void take(WallContacts& out, const WallContacts& in, const std::vector<std::uint32_t>& source) {
  const std::size_t n = source.size();
  out.state = LawStateArray(in.state.words());
  out.state.assign(n);
  out.touching.resize(n);
  out.force_on_wall.resize(n);
  out.normal_force.resize(n);
  out.stiffness.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const std::uint32_t s = source[e];
    if (s == WallContacts::kNone) { // a new entry: no contact yet
      out.touching[e] = 0;
      out.force_on_wall[e] = {};
      out.normal_force[e] = 0.0;
      out.stiffness[e] = 0.0;
      continue;
    }
    out.state.copy_from(e, in.state, s);
    out.touching[e] = in.touching[s];
    out.force_on_wall[e] = in.force_on_wall[s];
    out.normal_force[e] = in.normal_force[s];
    out.stiffness[e] = in.stiffness[s];
  }
}
} // namespace

std::uint32_t WallContacts::entry_of(std::uint32_t i) const noexcept {
  const auto it = std::lower_bound(particle.begin(), particle.end(), i);
  return it != particle.end() && *it == i ? static_cast<std::uint32_t>(it - particle.begin())
                                          : kNone;
}

void WallContacts::rebuild(const std::vector<std::uint32_t>& particles, bool every_particle) {
  std::vector<std::uint32_t> merged, source; // source: the old entry of each, or kNone
  merged.reserve(particles.size());
  source.reserve(particles.size());
  std::size_t a = 0; // old entries
  for (const std::uint32_t i : particles) {
    for (; a < size() && particle[a] < i; ++a)
      if (touching[a]) { // not in the new list, but in contact: kept
        merged.push_back(particle[a]);
        source.push_back(static_cast<std::uint32_t>(a));
      }
    merged.push_back(i);
    const bool old = a < size() && particle[a] == i;
    source.push_back(old ? static_cast<std::uint32_t>(a++) : kNone);
  }
  for (; a < size(); ++a)
    if (touching[a]) {
      merged.push_back(particle[a]);
      source.push_back(static_cast<std::uint32_t>(a));
    }
  WallContacts out;
  take(out, *this, source);
  out.particle = std::move(merged);
  out.all = every_particle;
  *this = std::move(out);
}

void WallContacts::renumber(const std::vector<std::uint32_t>& new_of) {
  std::vector<std::uint32_t> source;
  source.reserve(size());
  for (std::uint32_t e = 0; e < size(); ++e)
    if (new_of[particle[e]] != kNone) source.push_back(e);
  std::sort(source.begin(), source.end(), [&](std::uint32_t x, std::uint32_t y) {
    return new_of[particle[x]] < new_of[particle[y]];
  });
  std::vector<std::uint32_t> renamed(source.size());
  for (std::size_t e = 0; e < source.size(); ++e) renamed[e] = new_of[particle[source[e]]];
  WallContacts out;
  take(out, *this, source);
  out.particle = std::move(renamed);
  out.all = all;
  *this = std::move(out);
}

} // namespace tamp::engine
