#include "powder/ballistic_deposition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>

#include "core/diagnostics.hpp"

namespace tamp::powder {

namespace {

const Vec3 kUp{0.0, 0.0, 1.0};

// What a falling sphere can rest on. The gap is >= 0 when clear and 0 when touching; its gradient
// is the unit normal of the contact, the direction of the force the support exerts.
struct Support {
  enum class Kind { sphere, floor, wall } kind = Kind::floor;
  std::uint32_t j = 0; // the sphere's index
  bool operator==(const Support&) const = default;
};

// Spheres already placed, in a grid of columns (x, y) of cells (z) of width d_max, so that a step
// looks only at the spheres it can reach.
class Bed {
public:
  Bed(const DepositionRegion& region, double cell) : region_(region), cell_(cell) {
    n_ = static_cast<long>(std::ceil(2.0 * region.radius / cell)) + 1;
    columns_.resize(static_cast<std::size_t>(n_ * n_));
  }

  void add(const Vec3& x, double r) {
    const auto k = static_cast<std::uint32_t>(centres.size());
    centres.push_back(x);
    radii.push_back(r);
    auto& column = columns_[index(col(x.x), col(x.y))];
    const auto iz = static_cast<std::size_t>(std::max(0L, level(x.z)));
    if (column.size() <= iz) column.resize(iz + 1);
    column[iz].push_back(k);
  }

  // The spheres with centres within `reach` of p horizontally (and vertically, unless whole
  // columns are asked for), appended to `out`.
  void near(const Vec3& p, double reach, bool whole_columns,
            std::vector<std::uint32_t>& out) const {
    out.clear();
    const long span = static_cast<long>(std::ceil(reach / cell_));
    const long cx = col(p.x), cy = col(p.y), cz = whole_columns ? 0 : level(p.z);
    for (long ix = std::max(0L, cx - span); ix <= std::min(n_ - 1, cx + span); ++ix)
      for (long iy = std::max(0L, cy - span); iy <= std::min(n_ - 1, cy + span); ++iy) {
        const auto& column = columns_[index(ix, iy)];
        const long top = static_cast<long>(column.size()) - 1;
        const long lo = whole_columns ? 0 : std::max(0L, cz - span);
        const long hi = whole_columns ? top : std::min(top, cz + span);
        for (long iz = lo; iz <= hi; ++iz)
          for (const std::uint32_t k : column[static_cast<std::size_t>(iz)]) out.push_back(k);
      }
  }

  std::vector<Vec3> centres;
  std::vector<double> radii;

private:
  long col(double x) const {
    return std::clamp(static_cast<long>(std::floor((x + region_.radius) / cell_)), 0L, n_ - 1);
  }
  long level(double z) const {
    return static_cast<long>(std::floor((z - region_.floor_z) / cell_));
  }
  std::size_t index(long ix, long iy) const { return static_cast<std::size_t>(ix * n_ + iy); }

  DepositionRegion region_;
  double cell_;
  long n_ = 0;
  std::vector<std::vector<std::vector<std::uint32_t>>> columns_;
};

// One sphere of radius r finding its rest.
class Drop {
public:
  Drop(const DepositionRegion& region, const Bed& bed, double r, double step)
      : region_(region), bed_(bed), r_(r), step_(step), tol_(1e-9 * r) {}

  double gap(const Support& s, const Vec3& p) const {
    switch (s.kind) {
    case Support::Kind::sphere:
      return norm(p - bed_.centres[s.j]) - (r_ + bed_.radii[s.j]);
    case Support::Kind::floor:
      return p.z - (region_.floor_z + r_);
    case Support::Kind::wall:
      return (region_.radius - r_) - std::hypot(p.x, p.y);
    }
    return 0.0;
  }

  Vec3 normal(const Support& s, const Vec3& p) const {
    switch (s.kind) {
    case Support::Kind::sphere: {
      const Vec3 d = p - bed_.centres[s.j];
      return d * (1.0 / norm(d));
    }
    case Support::Kind::floor:
      return kUp;
    case Support::Kind::wall: {
      const double rho = std::hypot(p.x, p.y);
      return rho > 0 ? Vec3{-p.x / rho, -p.y / rho, 0.0} : Vec3{};
    }
    }
    return {};
  }

  // Moves p the least distance onto every support of `on` (gap 0), by Newton steps on the
  // minimum-norm correction. False if the supports are degenerate or out of reach.
  bool project(const std::vector<Support>& on, Vec3& p) const {
    const std::size_t k = on.size();
    if (k == 0) return true;
    for (int iter = 0; iter < 30; ++iter) {
      std::array<Vec3, 3> n{};
      std::array<double, 3> g{};
      double worst = 0.0;
      for (std::size_t a = 0; a < k; ++a) {
        n[a] = normal(on[a], p);
        g[a] = gap(on[a], p);
        worst = std::max(worst, std::abs(g[a]));
      }
      if (worst < 1e-13 * r_) return true;
      std::array<double, 3> mu{};
      if (!solve(n, k, g, mu)) return false;
      for (std::size_t a = 0; a < k; ++a) p -= n[a] * mu[a];
    }
    return false;
  }

  // The contact forces that best balance the weight (non-negative least squares over the subsets
  // of the supports): keeps in `on` only the supports that push, and returns the unbalanced part
  // of the weight, the direction the sphere rolls (zero: it rests).
  Vec3 balance(std::vector<Support>& on, const Vec3& p) const {
    const std::size_t k = on.size();
    std::array<Vec3, 3> n{};
    for (std::size_t a = 0; a < k; ++a) n[a] = normal(on[a], p);
    Vec3 best_residual = -kUp;
    unsigned best_mask = 0;
    double best = 1.0;
    for (unsigned mask = 1; mask < (1u << k); ++mask) {
      std::array<Vec3, 3> m{};
      std::array<std::size_t, 3> which{};
      std::size_t s = 0;
      for (std::size_t a = 0; a < k; ++a)
        if (mask & (1u << a)) m[s] = n[a], which[s++] = a;
      std::array<double, 3> b{}, lambda{};
      for (std::size_t a = 0; a < s; ++a) b[a] = dot(m[a], kUp); // normal equations
      if (!solve(m, s, b, lambda)) continue;
      bool pushes = true;
      Vec3 reaction;
      for (std::size_t a = 0; a < s; ++a) {
        pushes = pushes && lambda[a] > 0.0;
        reaction += m[a] * lambda[a];
      }
      if (!pushes) continue;
      const Vec3 residual = reaction - kUp;
      const double size = norm(residual);
      if (size < best - 1e-12) best = size, best_residual = residual, best_mask = mask;
    }
    std::vector<Support> kept;
    for (std::size_t a = 0; a < k; ++a)
      if (best_mask & (1u << a)) kept.push_back(on[a]);
    on = kept;
    return best_residual;
  }

  // Free fall from p (its supports all let go): the highest support below it.
  Support fall(Vec3& p, std::vector<std::uint32_t>& scratch) const {
    Support hit{Support::Kind::floor, 0};
    double land = region_.floor_z + r_;
    bed_.near(p, r_ + max_radius_, true, scratch);
    for (const std::uint32_t j : scratch) {
      const Vec3& c = bed_.centres[j];
      const double reach = r_ + bed_.radii[j];
      const double dxy2 = (p.x - c.x) * (p.x - c.x) + (p.y - c.y) * (p.y - c.y);
      if (dxy2 >= reach * reach) continue;
      const double z = c.z + std::sqrt(reach * reach - dxy2);
      if (z <= p.z + tol_ && z > land) land = z, hit = {Support::Kind::sphere, j};
    }
    p.z = land;
    return hit;
  }

  // The supports not in `on` that p overlaps by more than the tolerance, nearest first.
  void overlapped(const Vec3& p, const std::vector<Support>& on,
                  const std::vector<std::uint32_t>& candidates, std::vector<Support>& out,
                  double limit) const {
    out.clear();
    auto consider = [&](const Support& s) {
      if (std::find(on.begin(), on.end(), s) != on.end()) return;
      if (gap(s, p) < limit) out.push_back(s);
    };
    consider({Support::Kind::floor, 0});
    consider({Support::Kind::wall, 0});
    for (const std::uint32_t j : candidates) consider({Support::Kind::sphere, j});
  }

  // Rolls the sphere from its drop point to rest; false if the step limit cut the roll off.
  bool settle(Vec3& p) {
    std::vector<Support> on;
    std::vector<std::uint32_t> candidates;
    std::vector<Support> hits;
    for (int iter = 0; iter < 20000; ++iter) {
      if (on.empty()) {
        const Support s = fall(p, candidates);
        if (s.kind == Support::Kind::floor) return true;
        on.push_back(s);
        continue;
      }
      Vec3 roll = balance(on, p);
      const double size = norm(roll);
      if (size < 1e-9) return true;
      if (on.empty()) continue; // nothing pushes: it falls
      roll *= 1.0 / size;
      bed_.near(p, r_ + max_radius_ + step_, false, candidates);
      // Advance along the roll (kept on the supports) until the next support is met.
      // A step along the roll, put back onto the supports; refused if the projection jumps (two
      // nearly parallel contact normals, as a sphere against the die wall, make it ill-posed).
      auto advance = [&](double s, Vec3& q) {
        const Vec3 straight = p + roll * s;
        q = straight;
        return project(on, q) && norm(q - straight) <= 0.5 * s + tol_;
      };
      Vec3 trial;
      if (advance(step_, trial)) {
        overlapped(trial, on, candidates, hits, -tol_);
        if (hits.empty()) {
          if (trial.z >= p.z - 1e-12 * r_) return true; // at the bottom of its path
          p = trial;
          continue;
        }
      }
      // Something is in the way: the last point of the step that is clear of it.
      double lo = 0.0, hi = step_;
      Vec3 at = p;
      for (int b = 0; b < 60 && hi - lo > 1e-12 * r_; ++b) {
        const double mid = 0.5 * (lo + hi);
        Vec3 q;
        const bool fine = advance(mid, q);
        if (fine) overlapped(q, on, candidates, hits, 0.0);
        if (fine && hits.empty())
          lo = mid, at = q;
        else
          hi = mid;
      }
      p = at;
      // The supports it has come to touch, nearest first; none means it is wedged where the
      // supports' geometry stops the roll (it stays, clear of everything, and is counted).
      overlapped(p, on, candidates, hits, 1e-8 * r_);
      if (hits.empty()) return false;
      std::sort(hits.begin(), hits.end(),
                [&](const Support& a, const Support& b) { return gap(a, p) < gap(b, p); });
      for (const Support& s : hits)
        if (on.size() < 3) on.push_back(s);
      Vec3 touching = p;
      if (project(on, touching) && norm(touching - p) < 1e-6 * r_) p = touching;
    }
    return false;
  }

  double max_radius_ = 0.0;

private:
  // Solves (N N^T) mu = g for k <= 3 rows of N by Gaussian elimination; false if singular.
  static bool solve(const std::array<Vec3, 3>& n, std::size_t k, const std::array<double, 3>& g,
                    std::array<double, 3>& mu) {
    double a[3][4] = {};
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = 0; j < k; ++j) a[i][j] = dot(n[i], n[j]);
      a[i][3] = g[i];
    }
    for (std::size_t c = 0; c < k; ++c) {
      std::size_t pivot = c;
      for (std::size_t i = c + 1; i < k; ++i)
        if (std::abs(a[i][c]) > std::abs(a[pivot][c])) pivot = i;
      if (std::abs(a[pivot][c]) < 1e-10) return false;
      for (std::size_t j = 0; j < 4; ++j) std::swap(a[c][j], a[pivot][j]);
      for (std::size_t i = 0; i < k; ++i) {
        if (i == c) continue;
        const double f = a[i][c] / a[c][c];
        for (std::size_t j = c; j < 4; ++j) a[i][j] -= f * a[c][j];
      }
    }
    for (std::size_t i = 0; i < k; ++i) mu[i] = a[i][3] / a[i][i];
    return true;
  }

  DepositionRegion region_;
  const Bed& bed_;
  double r_, step_, tol_;
};

} // namespace

Deposit deposit_ballistic(const DepositionRegion& region, const std::vector<double>& diameters,
                          Rng& rng) {
  Deposit out;
  if (diameters.empty()) return out;
  const double d_max = *std::max_element(diameters.begin(), diameters.end());
  const double d_min = *std::min_element(diameters.begin(), diameters.end());
  Bed bed(region, d_max);
  for (const double d : diameters) {
    const double r = 0.5 * d;
    const double rho_max = region.radius - r;
    if (rho_max <= 0)
      throw RunError(fmt::format("fill: a sphere of diameter {:g} m does not fit in the die", d));
    Vec3 p;
    do {
      p = {rng.uniform(-rho_max, rho_max), rng.uniform(-rho_max, rho_max),
           std::numeric_limits<double>::max()};
    } while (p.x * p.x + p.y * p.y > rho_max * rho_max);
    // Steps of a fifth of the smallest radius: the roll cannot pass a sphere it should meet.
    Drop drop(region, bed, r, 0.1 * d_min);
    drop.max_radius_ = 0.5 * d_max;
    if (!drop.settle(p)) ++out.unsettled;
    bed.add(p, r);
  }
  out.centres = std::move(bed.centres);
  return out;
}

} // namespace tamp::powder
