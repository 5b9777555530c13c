#include "analysis/compaction_fits.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tamp::analysis {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return f;
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= static_cast<double>(n), my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
    syy += (y[k] - my) * (y[k] - my);
  }
  if (!(sxx > 0)) return f;
  f.points = n;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
  f.from = *std::min_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
  f.to = *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
  return f;
}

namespace {

double peak_pressure(const std::vector<LoadingPoint>& loading) {
  double peak = 0.0;
  for (const auto& q : loading) peak = std::max(peak, q.pressure);
  return peak;
}

// The loaded points with pressure within [lo, hi] x the peak.
std::vector<LoadingPoint> in_range(const std::vector<LoadingPoint>& loading, double lo, double hi) {
  const double peak = peak_pressure(loading);
  std::vector<LoadingPoint> out;
  for (const auto& q : loading)
    if (q.pressure > 0 && q.pressure >= lo * peak && q.pressure <= hi * peak) out.push_back(q);
  return out;
}

} // namespace

HeckelFit fit_heckel(const std::vector<LoadingPoint>& loading, double lo, double hi,
                     std::string& error) {
  HeckelFit f;
  const double peak = peak_pressure(loading);
  std::vector<double> x, y;
  for (const auto& q : in_range(loading, lo, hi)) {
    if (!(q.relative_density < 1.0)) {
      error = fmt::format("relative density {:.4g} >= 1 at {:.4g} Pa: ln(1/(1-D)) undefined",
                          q.relative_density, q.pressure);
      return f;
    }
    x.push_back(q.pressure);
    y.push_back(std::log(1.0 / (1.0 - q.relative_density)));
  }
  if (x.size() < 3) {
    error = fmt::format("{} points between {:.3g} and {:.3g} of the peak pressure {:.4g} Pa: a "
                        "line needs three (write the time series more often)",
                        x.size(), lo, hi, peak);
    return f;
  }
  f.line = fit_line(x, y);
  return f;
}

KawakitaFit fit_kawakita(const std::vector<LoadingPoint>& loading, double initial_height, double lo,
                         double hi, std::string& error) {
  KawakitaFit f;
  const double peak = peak_pressure(loading);
  std::vector<double> x, y;
  for (const auto& q : in_range(loading, lo, hi)) {
    const double strain = (initial_height - q.bed_height) / initial_height;
    if (!(strain > 0)) continue; // the bed has not moved yet
    x.push_back(q.pressure);
    y.push_back(q.pressure / strain);
  }
  if (x.size() < 3) {
    error = fmt::format("{} points with a strained bed between {:.3g} and {:.3g} of the peak "
                        "pressure {:.4g} Pa: a line needs three",
                        x.size(), lo, hi, peak);
    return f;
  }
  f.line = fit_line(x, y);
  return f;
}

} // namespace tamp::analysis
