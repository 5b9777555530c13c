#include "powder/clump.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tamp::powder {

void symmetric_eigen(const std::array<std::array<double, 3>, 3>& in, std::array<double, 3>& values,
                     std::array<Vec3, 3>& vectors) {
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      a[i][j] = in[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double scale = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-30 * scale || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        // The rotation in the (p, q) plane that zeroes a[p][q].
        const double theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1.0 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) { // columns p, q of a
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) { // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int x, int y) { return a[x][x] < a[y][y]; });
  for (std::size_t k = 0; k < 3; ++k) {
    const int o = order[k];
    values[k] = a[o][o];
    vectors[k] = {v[0][o], v[1][o], v[2][o]};
  }
}

ClumpShape clump_shape(const std::vector<ClumpMember>& members, int cells) {
  if (members.empty()) throw std::invalid_argument("a clump needs at least one sphere");
  Vec3 lo = members[0].centre, hi = members[0].centre;
  for (const auto& m : members) {
    if (!(m.diameter > 0)) throw std::invalid_argument("a clump sphere needs a diameter > 0");
    const double r = 0.5 * m.diameter;
    lo = {std::min(lo.x, m.centre.x - r), std::min(lo.y, m.centre.y - r),
          std::min(lo.z, m.centre.z - r)};
    hi = {std::max(hi.x, m.centre.x + r), std::max(hi.y, m.centre.y + r),
          std::max(hi.z, m.centre.z + r)};
  }
  // Midpoint quadrature of the union's indicator: volume, first and second moments.
  const Vec3 h{(hi.x - lo.x) / cells, (hi.y - lo.y) / cells, (hi.z - lo.z) / cells};
  const double dv = h.x * h.y * h.z;
  double volume = 0.0;
  Vec3 first;
  double second[3][3] = {};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k) {
        const Vec3 x{lo.x + (i + 0.5) * h.x, lo.y + (j + 0.5) * h.y, lo.z + (k + 0.5) * h.z};
        bool inside = false;
        for (const auto& m : members)
          if (norm2(x - m.centre) < 0.25 * m.diameter * m.diameter) {
            inside = true;
            break;
          }
        if (!inside) continue;
        volume += dv;
        first += dv * x;
        const double r[3] = {x.x, x.y, x.z};
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) second[a][b] += dv * r[a] * r[b];
      }
  ClumpShape s;
  s.volume = volume;
  const Vec3 c = (1.0 / volume) * first;
  const double cv[3] = {c.x, c.y, c.z};
  // Second moments about the centroid, then the inertia tensor I = tr(S) 1 - S.
  double central[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) central[a][b] = second[a][b] - volume * cv[a] * cv[b];
  const double trace = central[0][0] + central[1][1] + central[2][2];
  std::array<std::array<double, 3>, 3> inertia{};
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < 3; ++b) inertia[a][b] = (a == b ? trace : 0.0) - central[a][b];
  std::array<double, 3> moments{};
  std::array<Vec3, 3> axes{};
  symmetric_eigen(inertia, moments, axes);
  if (dot(cross(axes[0], axes[1]), axes[2]) < 0) axes[2] = -axes[2]; // a right-handed frame
  s.inertia = {moments[0], moments[1], moments[2]};
  double spheres = 0.0;
  for (const auto& m : members) spheres += m.diameter * m.diameter * m.diameter;
  for (const auto& m : members) {
    const Vec3 d = m.centre - c;
    s.offsets.push_back({dot(d, axes[0]), dot(d, axes[1]), dot(d, axes[2])});
    s.diameters.push_back(m.diameter);
    s.shares.push_back(m.diameter * m.diameter * m.diameter / spheres);
    s.bounding_radius = std::max(s.bounding_radius, norm(d) + 0.5 * m.diameter);
  }
  return s;
}

} // namespace tamp::powder
