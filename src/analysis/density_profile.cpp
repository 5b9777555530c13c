#include "analysis/density_profile.hpp"

#include <algorithm>
#include <cmath>

namespace tamp::analysis {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The area of a disc of radius a centred at distance d from the centre of a disc of radius R that
// lies inside it.
double disc_overlap(double a, double d, double R) {
  if (a <= 0.0) return 0.0;
  if (d + a <= R) return kPi * a * a;
  if (d >= R + a) return 0.0;
  if (d + R <= a) return kPi * R * R;
  const double x = std::clamp((d * d + a * a - R * R) / (2.0 * d * a), -1.0, 1.0);
  const double y = std::clamp((d * d + R * R - a * a) / (2.0 * d * R), -1.0, 1.0);
  const double k = (-d + a + R) * (d + a - R) * (d - a + R) * (d + a + R);
  return a * a * std::acos(x) + R * R * std::acos(y) - 0.5 * std::sqrt(std::max(0.0, k));
}

// 16-point Gauss-Legendre nodes and weights on [-1, 1] (positive half).
constexpr double kNode[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                             0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                             0.9445750230732326, 0.9894009349916499};
constexpr double kWeight[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                               0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                               0.0622535239386479, 0.0271524594117541};

double sphere_volume(double r) {
  return (4.0 / 3.0) * kPi * r * r * r;
}

} // namespace

double sphere_slab_volume(double zc, double r, double z1, double z2) {
  const double t1 = std::max(z1 - zc, -r), t2 = std::min(z2 - zc, r);
  if (t2 <= t1) return 0.0;
  auto primitive = [r](double t) { return r * r * t - t * t * t / 3.0; };
  return kPi * (primitive(t2) - primitive(t1));
}

double sphere_in_cylinder_volume(double rho, double r, double R) {
  if (rho + r <= R) return sphere_volume(r);
  if (rho - r >= R) return 0.0;
  // Over the sphere's height, the area of each horizontal disc inside the cylinder.
  double v = 0.0;
  for (int k = 0; k < 8; ++k)
    for (const double s : {-1.0, 1.0}) {
      const double t = s * kNode[k] * r;
      v += kWeight[k] * disc_overlap(std::sqrt(std::max(0.0, r * r - t * t)), rho, R);
    }
  return v * r;
}

std::vector<ProfileBin> axial_profile(const engine::ParticleStore& p, double z0, double z1,
                                      double area, std::size_t slices) {
  std::vector<ProfileBin> out(slices);
  const double h = (z1 - z0) / static_cast<double>(slices);
  std::vector<double> solid(slices, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], zc = p.x[i].z;
    // A clump's sphere stands for its share of the clump's volume.
    const double scale = p.volume[i] / sphere_volume(r);
    const auto first = static_cast<long>(std::floor((zc - r - z0) / h));
    const auto last = static_cast<long>(std::floor((zc + r - z0) / h));
    for (long k = std::max(0L, first); k <= std::min(static_cast<long>(slices) - 1, last); ++k) {
      const double a = z0 + static_cast<double>(k) * h;
      solid[static_cast<std::size_t>(k)] += scale * sphere_slab_volume(zc, r, a, a + h);
    }
  }
  for (std::size_t k = 0; k < slices; ++k) {
    out[k].from = static_cast<double>(k) * h;
    out[k].to = static_cast<double>(k + 1) * h;
    out[k].solid_fraction = solid[k] / (area * h);
  }
  return out;
}

std::vector<ProfileBin> radial_profile(const engine::ParticleStore& p, double radius, double z0,
                                       double z1, std::size_t rings) {
  std::vector<ProfileBin> out(rings);
  const double w = radius / static_cast<double>(rings);
  std::vector<double> solid(rings, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], rho = std::hypot(p.x[i].x, p.x[i].y);
    const double scale = p.volume[i] / sphere_volume(r);
    const auto first = static_cast<long>(std::floor((rho - r) / w));
    const auto last = static_cast<long>(std::floor((rho + r) / w));
    if (first == last && first >= 0 && first < static_cast<long>(rings)) {
      solid[static_cast<std::size_t>(first)] += p.volume[i]; // wholly in one ring
      continue;
    }
    double inside_before = 0.0;
    for (long k = std::max(0L, first); k <= std::min(static_cast<long>(rings) - 1, last); ++k) {
      const double inside = sphere_in_cylinder_volume(rho, r, static_cast<double>(k + 1) * w);
      if (k == std::max(0L, first) && k > 0)
        inside_before = sphere_in_cylinder_volume(rho, r, static_cast<double>(k) * w);
      solid[static_cast<std::size_t>(k)] += scale * (inside - inside_before);
      inside_before = inside;
    }
  }
  for (std::size_t k = 0; k < rings; ++k) {
    const double a = static_cast<double>(k) * w, b = a + w;
    out[k].from = a;
    out[k].to = b;
    out[k].solid_fraction = solid[k] / (kPi * (b * b - a * a) * (z1 - z0));
  }
  return out;
}

} // namespace tamp::analysis
