#include "analysis/measurements.hpp"

#include <tuple>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/deterministic_sum.hpp"

namespace tamp::analysis {

double solid_volume(const engine::ParticleStore& p) {
  // Each sphere's volume, or a clump member's share of its clump's (overlaps counted once).
  return engine::deterministic_sum<double>(p.size(), [&](std::size_t i) { return p.volume[i]; });
}

double bed_top(const engine::ParticleStore& p) {
  double top = -std::numeric_limits<double>::infinity();
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(max : top) if (n >= 4096)
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, p.x[i].z + p.radius[i]);
  return top;
}

double compact_radius(const engine::ParticleStore& p) {
  const std::size_t n = p.size();
  if (n == 0) return 0.0;
  auto volume = [&](std::size_t i) { return p.radius[i] * p.radius[i] * p.radius[i]; };
  const Vec3 first = engine::deterministic_sum<Vec3>(n, [&](std::size_t i) {
    return Vec3{volume(i) * p.x[i].x, volume(i) * p.x[i].y, volume(i)};
  });
  const double cx = first.x / first.z, cy = first.y / first.z;
  const Vec3 second = engine::deterministic_sum<Vec3>(n, [&](std::size_t i) {
    const double dx = p.x[i].x - cx, dy = p.x[i].y - cy;
    return Vec3{volume(i) * (dx * dx + dy * dy), volume(i) * p.radius[i], 0.0};
  });
  return std::sqrt(2.0 * second.x / first.z) + second.y / first.z;
}

double potential_energy(const engine::World& w, double z_ref) {
  const auto& p = w.particles;
  const Vec3 g = (1.0 / w.settings().mass_scale) * w.settings().gravity; // on the real mass
  return engine::deterministic_sum<double>(p.size(), [&](std::size_t i) {
    // A clump member carries its share of the clump's mass (p.mass is the clump's).
    return -p.mass[i] * p.share[i] * dot(g, p.x[i] - Vec3{0.0, 0.0, z_ref});
  });
}

std::vector<ClassStatistics> class_statistics(const engine::World& world) {
  const auto& p = world.particles;
  std::vector<ClassStatistics> out;
  std::vector<std::size_t> class_of(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = 2.0 * p.radius[i];
    std::size_t k = 0;
    while (k < out.size() && !(out[k].diameter == d && out[k].material == p.material[i])) ++k;
    if (k == out.size()) out.push_back({d, p.material[i]});
    class_of[i] = k;
    ++out[k].particles;
  }
  std::vector<double> force_sum(out.size(), 0.0);
  std::vector<std::size_t> ends(out.size(), 0);
  const auto& c = world.contacts();
  const std::vector<double> normal_force = world.pair_forces().normal_force;
  for (std::size_t q = 0; q < c.size(); ++q) {
    if (!c.touching[q]) continue;
    for (const std::uint32_t i : {c.pairs[q].i, c.pairs[q].j}) {
      const std::size_t k = class_of[i];
      ++ends[k];
      force_sum[k] += normal_force[q];
      out[k].max_normal_force = std::max(out[k].max_normal_force, normal_force[q]);
    }
  }
  std::vector<std::size_t> walls(out.size(), 0);
  for (std::size_t w = 0; w < world.walls.size(); ++w) {
    const auto& wc = world.wall_contacts(w);
    for (std::size_t e = 0; e < wc.size(); ++e) walls[class_of[wc.particle[e]]] += wc.touching[e];
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto n = static_cast<double>(out[k].particles);
    out[k].coordination = static_cast<double>(ends[k]) / n;
    out[k].wall_coordination = static_cast<double>(walls[k]) / n;
    out[k].mean_normal_force = ends[k] > 0 ? force_sum[k] / static_cast<double>(ends[k]) : 0.0;
  }
  std::sort(out.begin(), out.end(), [](const ClassStatistics& a, const ClassStatistics& b) {
    return a.diameter != b.diameter ? a.diameter < b.diameter : a.material < b.material;
  });
  return out;
}

std::vector<PairStatistics> pair_statistics(const engine::World& world) {
  const auto& p = world.particles;
  std::vector<PairStatistics> out;
  auto add = [&](std::uint16_t a, std::uint16_t b, bool wall, double f) {
    if (!wall && a > b) std::swap(a, b);
    std::size_t k = 0;
    while (k < out.size() && !(out[k].a == a && out[k].b == b && out[k].wall == wall)) ++k;
    if (k == out.size()) out.push_back({a, b, wall});
    ++out[k].contacts;
    out[k].mean_normal_force += f; // the sum until the end
    out[k].max_normal_force = std::max(out[k].max_normal_force, f);
  };
  const auto& c = world.contacts();
  const std::vector<double> normal_force = world.pair_forces().normal_force;
  for (std::size_t q = 0; q < c.size(); ++q)
    if (c.touching[q])
      add(p.material[c.pairs[q].i], p.material[c.pairs[q].j], false, normal_force[q]);
  for (std::size_t w = 0; w < world.walls.size(); ++w) {
    const auto& wc = world.wall_contacts(w);
    for (std::size_t e = 0; e < wc.size(); ++e)
      if (wc.touching[e])
        add(p.material[wc.particle[e]], world.walls[w].material, true, wc.normal_force[e]);
  }
  for (auto& s : out) s.mean_normal_force /= static_cast<double>(s.contacts);
  std::sort(out.begin(), out.end(), [](const PairStatistics& x, const PairStatistics& y) {
    return std::tie(x.wall, x.a, x.b) < std::tie(y.wall, y.a, y.b);
  });
  return out;
}

BedStress bed_stress(const engine::World& world, double volume) {
  BedStress s;
  if (!(volume > 0)) return s;
  double t[3][3] = {};
  auto add = [&](const Vec3& f, const Vec3& l) {
    const double fv[3] = {f.x, f.y, f.z}, lv[3] = {l.x, l.y, l.z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] += fv[a] * lv[b];
  };
  const auto& c = world.contacts();
  const auto& p = world.particles;
  const std::vector<Vec3> force_on_j = world.pair_forces().force_on_j;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.touching[k])
      add(force_on_j[k], world.settings().periodic.image(p.x[c.pairs[k].j] - p.x[c.pairs[k].i]));
  for (std::size_t w = 0; w < world.walls.size(); ++w) {
    const auto& wc = world.wall_contacts(w);
    for (std::size_t e = 0; e < wc.size(); ++e) {
      if (!wc.touching[e]) continue;
      const std::size_t i = wc.particle[e];
      const engine::WallGap g = engine::wall_gap(world.walls[w], p.x[i], p.radius[i]);
      add(wc.force_on_wall[e], (p.radius[i] - 0.5 * g.overlap) * g.normal);
    }
  }
  s.xx = t[0][0] / volume, s.yy = t[1][1] / volume, s.zz = t[2][2] / volume;
  s.xy = 0.5 * (t[0][1] + t[1][0]) / volume;
  s.xz = 0.5 * (t[0][2] + t[2][0]) / volume;
  s.yz = 0.5 * (t[1][2] + t[2][1]) / volume;
  return s;
}

Measurements measure(const engine::World& world, const DieWalls& die, double solid) {
  Measurements m;
  const auto& walls = world.walls;
  m.time = world.time();
  m.upper_z = walls[die.upper].point.z;
  m.lower_z = walls[die.lower].point.z;
  m.upper_force = walls[die.upper].force.z;  // particles push the upper punch up
  m.lower_force = -walls[die.lower].force.z; // and the lower punch down
  const double area = die.punch_area();
  m.upper_pressure = m.upper_force / area;
  m.lower_pressure = m.lower_force / area;
  m.mean_pressure = 0.5 * (m.upper_pressure + m.lower_pressure);
  const std::size_t n = world.particles.size();
  if (n > 0) {
    m.bed_height = std::max(0.0, bed_top(world.particles) - m.lower_z);
    if (m.bed_height > 0) m.relative_density = solid / (area * m.bed_height);
    if (m.bed_height > 0) m.stress = bed_stress(world, area * m.bed_height);
    if (m.bed_height > 0 && die.box_area > 0.0)
      m.wall_pressure = 0.5 * (m.stress.xx + m.stress.yy); // the periodic box's lateral pressure
    else if (m.bed_height > 0)
      m.wall_pressure = walls[die.die].normal_force_sum /
                        (2.0 * 3.14159265358979323846 * die.radius * m.bed_height);
  }
  m.kinetic_energy = world.kinetic_energy();
  m.velocity_capped = world.capped_particles();
  m.tensile_force = -world.attached_force(die.upper).z;
  // The inertial number I = gamma_dot d sqrt(rho / p) of the bed's compression (gamma_dot the
  // punches' closing speed over the bed height, d the mean diameter, rho the particles' density
  // as the dynamics see it, with mass scaling): I < 1e-3 is quasi-static.
  const double p_max = std::max(m.upper_pressure, m.lower_pressure);
  if (n > 0 && m.bed_height > 0 && p_max > 0) {
    const auto& q = world.particles;
    const Vec3 sums = engine::deterministic_sum<Vec3>(n, [&](std::size_t i) {
      return Vec3{q.mass[i], 2.0 * q.radius[i], 0.0};
    });
    const double rho = sums.x / solid, d = sums.y / static_cast<double>(n);
    const double rate = std::abs(walls[die.upper].speed - walls[die.lower].speed) / m.bed_height;
    m.inertial_number = rate * d * std::sqrt(rho / p_max);
  }
  m.potential_energy = potential_energy(world, m.lower_z);
  m.contacts = world.touching_pairs();
  for (const auto& w : walls) m.wall_contacts += w.contacts;
  if (die.platens[0] != DieWalls::none)
    m.platen_force = 0.5 * (walls[die.platens[1]].force.x - walls[die.platens[0]].force.x);
  m.coordination = n > 0 ? 2.0 * static_cast<double>(m.contacts) / static_cast<double>(n) : 0.0;
  return m;
}

} // namespace tamp::analysis
