#pragma once
// Effective pair properties (physics/contact-laws.md section 0.4; EDEM and LAMMPS conventions).
#include <cmath>
#include <limits>

namespace tamp::contact {

struct ElasticMaterial {
  double youngs_modulus = 0.0; // E [Pa]
  double poisson_ratio = 0.0;  // nu [-]
  double density = 0.0;        // rho [kg/m^3]
};

// 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
inline double effective_youngs_modulus(const ElasticMaterial& a,
                                       const ElasticMaterial& b) noexcept {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// 1/G* = 2(2 - nu_i)(1 + nu_i)/E_i + 2(2 - nu_j)(1 + nu_j)/E_j
inline double effective_shear_modulus(const ElasticMaterial& a, const ElasticMaterial& b) noexcept {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}

// 1/R* = 1/R_i + 1/R_j; a wall (R = infinity) gives R* = R_i.
inline double effective_radius(double ri, double rj) noexcept {
  return std::isinf(rj) ? ri : ri * rj / (ri + rj);
}

// EDEM's restitution parameter beta = ln e / sqrt(ln^2 e + pi^2), returned as |beta|.
inline double damping_beta(double restitution) noexcept {
  const double l = std::log(restitution);
  return std::abs(l) / std::sqrt(l * l + M_PI * M_PI);
}

// Rayleigh time of a sphere, the usual basis of DEM time steps (EDEM):
// T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
inline double rayleigh_time(double radius, const ElasticMaterial& m) noexcept {
  const double g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return M_PI * radius * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766);
}

} // namespace tamp::contact
