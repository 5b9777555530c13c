#include "powder/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tamp::powder {

namespace {

constexpr double kPi = 3.14159265358979323846;

double ball_volume(double d) {
  return kPi / 6.0 * d * d * d;
}

// Fills the other basis' fractions from the given one.
void complete_fractions(std::vector<SizeClass>& classes, Basis basis) {
  double sum = 0.0;
  for (const auto& c : classes)
    sum += basis == Basis::number ? c.number_fraction * c.diameter * c.diameter * c.diameter
                                  : c.mass_fraction / (c.diameter * c.diameter * c.diameter);
  for (auto& c : classes) {
    const double d3 = c.diameter * c.diameter * c.diameter;
    if (basis == Basis::number)
      c.mass_fraction = c.number_fraction * d3 / sum;
    else
      c.number_fraction = c.mass_fraction / d3 / sum;
  }
}

SizeClass with_fraction(double d, double f, Basis basis) {
  SizeClass c;
  c.diameter = d;
  (basis == Basis::number ? c.number_fraction : c.mass_fraction) = f;
  return c;
}

} // namespace

std::vector<SizeClass> classes_from_fractions(const std::vector<double>& diameters,
                                              const std::vector<double>& fractions, Basis basis) {
  std::vector<SizeClass> out;
  for (std::size_t k = 0; k < diameters.size(); ++k)
    out.push_back(with_fraction(diameters[k], fractions[k], basis));
  complete_fractions(out, basis);
  return out;
}

std::vector<SizeClass> lognormal_classes(double median, double sigma_g, Basis basis, int n,
                                         double truncation) {
  const double mu = std::log(median), s = std::log(sigma_g);
  const double lo = mu - truncation * s, width = 2.0 * truncation * s / n;
  auto cdf = [&](double x) { return 0.5 * std::erfc(-(x - mu) / (s * std::sqrt(2.0))); };
  std::vector<SizeClass> out;
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = lo + k * width, b = a + width;
    out.push_back(with_fraction(std::exp(0.5 * (a + b)), cdf(b) - cdf(a), basis));
    total += cdf(b) - cdf(a);
  }
  for (auto& c : out) (basis == Basis::number ? c.number_fraction : c.mass_fraction) /= total;
  complete_fractions(out, basis);
  return out;
}

std::vector<SizeClass> classes_from_cumulative(const std::vector<double>& sizes,
                                               const std::vector<double>& cumulative, Basis basis) {
  std::vector<SizeClass> out;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    const double w = cumulative[k + 1] - cumulative[k];
    if (w > 0.0) out.push_back(with_fraction(std::sqrt(sizes[k] * sizes[k + 1]), w, basis));
  }
  complete_fractions(out, basis);
  return out;
}

void assign_counts(std::vector<SizeClass>& classes, std::int64_t total) {
  std::int64_t assigned = 0;
  std::vector<std::pair<double, std::size_t>> remainders;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const double exact = classes[k].number_fraction * static_cast<double>(total);
    classes[k].count = static_cast<std::int64_t>(std::floor(exact));
    assigned += classes[k].count;
    remainders.emplace_back(exact - std::floor(exact), k);
  }
  // Ties go to the smaller index: deterministic.
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; assigned < total && k < remainders.size(); ++k, ++assigned)
    ++classes[remainders[k].second].count;
}

void assign_counts_by_mass(std::vector<SizeClass>& classes, double total_mass) {
  for (auto& c : classes) {
    const double m = c.density * ball_volume(c.diameter) * c.volume_factor;
    c.count = std::llround(c.mass_fraction * total_mass / m);
    if (c.count == 0 && c.mass_fraction > 0.0) c.count = 1;
  }
}

std::int64_t total_count(const std::vector<SizeClass>& classes) {
  return std::accumulate(classes.begin(), classes.end(), std::int64_t{0},
                         [](std::int64_t s, const SizeClass& c) { return s + c.count; });
}

double total_volume(const std::vector<SizeClass>& classes) {
  double v = 0.0;
  for (const auto& c : classes) {
    // Written as n (4/3) pi r^3, in this order: a monodisperse fill then draws exactly the
    // particles it drew before size distributions existed (the same region to the last bit).
    const double r = 0.5 * c.diameter;
    v += static_cast<double>(c.count) * (4.0 / 3.0) * kPi * r * r * r * c.volume_factor;
  }
  return v;
}

double total_mass(const std::vector<SizeClass>& classes) {
  double m = 0.0;
  for (const auto& c : classes)
    m += c.density * static_cast<double>(c.count) * ball_volume(c.diameter) * c.volume_factor;
  return m;
}

std::vector<SizeClass> mix(const std::vector<Component>& components) {
  std::vector<SizeClass> out;
  double number = 0.0;
  for (const auto& comp : components)
    for (SizeClass c : comp.classes) {
      c.mass_fraction *= comp.mass_fraction;
      c.material = comp.material;
      c.density = comp.density;
      c.number_fraction = c.mass_fraction / (c.density * ball_volume(c.diameter) * c.volume_factor);
      number += c.number_fraction;
      out.push_back(c);
    }
  for (auto& c : out) c.number_fraction /= number;
  return out;
}

std::vector<ParticleSpec> particle_list(const std::vector<SizeClass>& classes) {
  std::vector<ParticleSpec> out;
  for (const auto& c : classes)
    out.insert(out.end(), static_cast<std::size_t>(c.count),
               ParticleSpec{c.diameter, c.material, c.density});
  std::stable_sort(out.begin(), out.end(), [](const ParticleSpec& a, const ParticleSpec& b) {
    return a.diameter > b.diameter;
  });
  return out;
}

} // namespace tamp::powder
