#pragma once
// FE-tabulated loading with Mesarovic-Johnson elastic unloading and stick-slip friction: the law of
// seed 004 (cemented-carbide granules), physics/contact-laws.md model M7.
//
//   loading (h >= h_max)  F = F_tab(h), a = a_tab(h), linear interpolation     (seed 004, sec. 3)
//   unloading (h < h_max) h_u = h_max - h,  h_u* = 2 p0 a0/E*,
//                         a = a0 sqrt(1 - (h_u/h_u*)^2) for h_u < h_u*, else open,
//                         F = (2 F0/pi) [asin(a/a0) - (a/a0) sqrt(1 - (a/a0)^2)]  (eqs. 18-19)
//   tangential            F_T = -k_T d_t,  |F_T| <= mu F_N (stick-slip)                 (eq. 20)
// with F0 = F_tab(h_max), a0 = a_tab(h_max) and p0 = 2.8 sigma_Y. Reloading below h_max retraces
// the unloading curve (Mesarovic-Johnson is elastic), so cycles do not drift.
// References: S.Dj. Mesarovic, K.L. Johnson, "Adhesive contact of elastic-plastic spheres",
// J. Mech. Phys. Solids 48 (2000) 2009; E. Olsson, P.-L. Larsson, Powder Technol. (2013), seed 004.
//
// RECONSTRUCTED (physics/contact-laws.md M7): 4(1 - nu^2)/E of equal spheres replaced by 2/E* for
// dissimilar ones, and p0 = 2.8 min(sigma_Y_i, sigma_Y_j) (`pressure_factor`); reloading retraces
// unloading; the table scales to other radii by geometric similarity (h, a ~ R*, F ~ R*^2; exact
// for rate-independent plasticity without a length scale), `table_radius` being the R* the table
// was computed for; beyond its last row the table is extended with its last slope. No viscous
// damping: the unloading hysteresis is the damping.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"
#include "core/arc_cosine.hpp"

namespace tamp::contact {

// The loading curve of one pair: force and contact radius at rows of increasing overlap, starting
// at (0, 0, 0), force and radius non-decreasing (validated when the table is read).
struct ContactTable {
  std::vector<double> overlap, force, radius; // [m], [N], [m] at table_radius
  double table_radius = 0.0;                  // the R* of the FE pair [m]
  std::string source;                         // the CSV it was read from

  struct Point {
    double force, radius, slope;
  };
  // Linear interpolation at overlap h of the table's own pair; past the last row, the last
  // segment extended.
  Point at(double h) const noexcept {
    const std::size_t n = overlap.size();
    std::size_t k = static_cast<std::size_t>(std::upper_bound(overlap.begin(), overlap.end(), h) -
                                             overlap.begin());
    k = std::clamp<std::size_t>(k, 1, n - 1) - 1;
    const double span = overlap[k + 1] - overlap[k];
    const double t = (h - overlap[k]) / span;
    return {force[k] + t * (force[k + 1] - force[k]), radius[k] + t * (radius[k + 1] - radius[k]),
            (force[k + 1] - force[k]) / span};
  }
  double max_slope() const noexcept {
    double s = 0.0;
    for (std::size_t k = 0; k + 1 < overlap.size(); ++k)
      s = std::max(s, (force[k + 1] - force[k]) / (overlap[k + 1] - overlap[k]));
    return s;
  }
};

struct Tabulated {
  static constexpr std::string_view kKeyword = "tabulated";
  static constexpr std::array<std::string_view, 3> kStateNames = {"h_max", "force_max",
                                                                  "radius_max"};

  struct Params {
    using Law = Tabulated;
    std::shared_ptr<const ContactTable> table; // shared by every contact of the pair
    double e_eff = 0.0;                        // E* [Pa]
    double contact_pressure = 0.0;             // p0 = pressure_factor min(sigma_Y) [Pa]
    double pressure_factor = 2.8;              // p0/sigma_Y (seed 004: 2.8), for reporting
    double kt = 0.0;                           // stick-slip stiffness k_T [N/m]
    double friction = 0.0;
    CoulombLimit coulomb_limit = CoulombLimit::total;
  };

  struct State {
    Vec3 xi;
    double h_max = 0.0; // largest overlap reached [m]
    double f0 = 0.0;    // F_tab(h_max) [N]
    double a0 = 0.0;    // a_tab(h_max) [m]
  };

  static std::array<double, 3> state_values(const State& s) noexcept {
    return {s.h_max, s.f0, s.a0};
  }

  // The steepest loading slope of the table (scaled: dF/dh ~ R*) and the initial unloading
  // stiffness 4F0/(pi h_u*) from the given overlap (at least the flat-punch 2E* a0, M7 check 1).
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    const double scale = r_eff / p.table->table_radius;
    const double loading = p.table->max_slope() * scale;
    const auto pt = p.table->at(overlap / scale);
    const double a0 = pt.radius * scale, f0 = pt.force * scale * scale;
    const double unloading =
        a0 > 0.0
            ? std::max(2.0 * p.e_eff * a0, 2.0 * f0 * p.e_eff / (M_PI * p.contact_pressure * a0))
            : 0.0;
    return 2.0 * std::sqrt(m_eff / std::max({loading, unloading, 1e-300}));
  }
};

// Mesarovic-Johnson's unloading force at h_u/h_u* = `ratio` < 1 and a/a0 = c, from the force F0 at
// h_max (the batched normal part, engine/normal_batch.cpp, calls it too: the same bits).
inline double unloading_force(double f0, double ratio, double c) noexcept {
  return 2.0 * f0 / M_PI * (arc_cosine(ratio) - c * ratio);
}

// Requires k.overlap > 0.
template <class Spring = SpringNow>
inline std::pair<ContactForce, Tabulated::State>
evaluate(const Tabulated::Params& p, const Tabulated::State& s, const Kinematics& k,
         const Spring& spring = {}) noexcept {
  const double scale = k.r_eff / p.table->table_radius; // geometric similarity
  const double h = k.overlap;
  Tabulated::State next = s;
  double fn, stiffness;
  if (h >= s.h_max) {
    const auto pt = p.table->at(h / scale);
    next.h_max = h;
    next.f0 = pt.force * scale * scale;
    next.a0 = pt.radius * scale;
    fn = next.f0, stiffness = pt.slope * scale;
  } else {
    const double hu_star = 2.0 * p.contact_pressure * s.a0 / p.e_eff; // 4 p0 a0 (1-nu^2)/E
    const double ratio = (s.h_max - h) / hu_star;                     // h_u/h_u*
    if (ratio < 1.0) {
      // asin(a/a0) = acos(h_u/h_u*) and sqrt(1 - (a/a0)^2) = h_u/h_u*: the same force, better
      // conditioned as a -> a0 (asin's slope diverges at 1), and vectorisable (arc_cosine).
      const double c = std::sqrt(1.0 - ratio * ratio); // a/a0
      fn = unloading_force(s.f0, ratio, c);
      stiffness = 4.0 * s.f0 * c / (M_PI * hu_star); // dF/dh = (dF/dc)(dc/dh)
    } else {
      fn = 0.0, stiffness = 0.0; // open: the residual overlap h_max - h_u*
    }
  }
  const auto t =
      spring(s.xi, k.normal, k.v_tangential, k.dt, p.kt, 0.0, p.friction * fn, p.coulomb_limit);
  next.xi = t.xi;
  return {ContactForce{fn, t.force, stiffness}, next};
}

} // namespace tamp::contact
