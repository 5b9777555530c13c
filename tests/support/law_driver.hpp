#pragma once
// Drives one contact law along a prescribed overlap path or through a head-on collision, for the
// law unit tests. The law is called exactly as the engine calls it: evaluate() with the committed
// state, the returned state committed. (evaluate() unqualified: found by argument-dependent
// lookup where the template is used, so a law's header may come after this one, as it may in the
// tests' unity batches.)
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "contact/kinematics.hpp"

namespace tamp::test {

inline contact::Kinematics kinematics(double overlap, double r_eff, double m_eff, double dt,
                                      double rate = 0.0) {
  contact::Kinematics k;
  k.overlap = overlap;
  k.overlap_rate = rate;
  k.normal = {0.0, 0.0, 1.0};
  k.r_eff = r_eff;
  k.m_eff = m_eff;
  k.dt = dt;
  return k;
}

// Moves the overlap through `targets` in steps of at most h (quasi-statically: rate 0), calling
// visit(overlap, force, state) after every step. At overlap <= 0 the contact is deleted (a fresh
// state), unless keep_open is set (a bond that acts beyond contact).
template <class Params, class State, class Visit>
State drive(const Params& p, State s, const std::vector<double>& targets, double h,
            const contact::Kinematics& base, Visit visit, bool keep_open = false) {
  double d = base.overlap;
  for (const double target : targets) {
    while (d != target) { // min/max stepping lands on the target exactly
      d = target > d ? std::min(target, d + h) : std::max(target, d - h);
      if (d <= 0.0 && !keep_open) {
        s = {};
        visit(d, 0.0, s);
        continue;
      }
      contact::Kinematics k = base;
      k.overlap = d;
      const auto [force, next] = evaluate(p, s, k);
      s = next;
      visit(d, force.normal, s);
    }
  }
  return s;
}

// i <-> j symmetry: the same contact seen from the other body (normal, tangential velocity and
// spring reversed) must give the opposite force. Returns |F_on_j + F_on_i| and |F_on_j|.
template <class Params, class State>
std::pair<double, double> swap_residual(const Params& p, const State& s,
                                        const contact::Kinematics& k) {
  contact::Kinematics kj = k;
  kj.normal = -k.normal;
  kj.v_tangential = -k.v_tangential;
  State sj = s;
  sj.xi = -s.xi;
  const auto a = evaluate(p, s, k).first;
  const auto c = evaluate(p, sj, kj).first;
  const Vec3 on_j = a.normal * k.normal + a.tangential;
  const Vec3 on_i = c.normal * kj.normal + c.tangential;
  return {norm(on_j + on_i), norm(on_j)};
}

// Head-on collision of the relative coordinate at speed v0 (m* d^2 delta/dt^2 = -F_n, velocity
// Verlet); returns the coefficient of restitution at the delta = 0 crossing.
template <class Params, class State>
double restitution(const Params& p, contact::Kinematics base, double v0) {
  double d = 0.0, v = v0, a = 0.0;
  State s{};
  bool touched = false;
  for (long k = 0; k < 100000000; ++k) {
    v += 0.5 * base.dt * a;
    d += v * base.dt;
    double f = 0.0;
    if (d > 0.0) {
      touched = true;
      base.overlap = d, base.overlap_rate = v;
      const auto [force, next] = evaluate(p, s, base);
      f = force.normal, s = next;
    }
    a = -f / base.m_eff;
    v += 0.5 * base.dt * a;
    if (touched && d <= 0.0) break;
  }
  return -v / v0;
}

} // namespace tamp::test
