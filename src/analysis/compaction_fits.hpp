#pragma once
// The classical compaction equations fitted to the loading curve of a press (the relative density
// and bed height against the upper punch pressure), as pharmaceutical and powder-metallurgy
// engineers read a compaction run:
//   Heckel:   ln(1 / (1 - D)) = K P + A,        yield pressure P_y = 1 / K;
//   Kawakita: P / C = P / a + 1 / (a b),         C = (h0 - h) / h0, the engineering strain of the
//             bed from its height h0 at the start of the press; a is the limiting strain, 1/b a
//             pressure.
// Each is a least-squares line over the points whose pressure lies within a range of fractions of
// the peak pressure (named parameters: the linear part of a Heckel plot starts after the
// rearrangement at low pressure).
#include <cstddef>
#include <string>
#include <vector>

namespace tamp::analysis {

struct LoadingPoint {
  double pressure = 0.0;         // upper punch pressure [Pa]
  double relative_density = 0.0; // [-]
  double bed_height = 0.0;       // [m]
};

struct LineFit {
  double slope = 0.0, intercept = 0.0, r2 = 0.0;
  std::size_t points = 0;
  double from = 0.0, to = 0.0; // the pressures fitted [Pa]
};

struct HeckelFit {
  LineFit line; // ln(1/(1-D)) against P [1/Pa]
  double yield_pressure() const { return line.slope > 0 ? 1.0 / line.slope : 0.0; }
};

struct KawakitaFit {
  LineFit line; // P/C against P
  double a() const { return line.slope > 0 ? 1.0 / line.slope : 0.0; }
  double b() const { return line.intercept > 0 ? line.slope / line.intercept : 0.0; }
};

// Least squares of y on x; points < 2 (or no spread in x) gives points < 2 and zeros.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// The fits over the points with pressure in [lo, hi] x the peak pressure of `loading`; `error`
// says why a fit could not be made (fewer than three points, D >= 1, no strain).
HeckelFit fit_heckel(const std::vector<LoadingPoint>& loading, double lo, double hi,
                     std::string& error);
KawakitaFit fit_kawakita(const std::vector<LoadingPoint>& loading, double initial_height, double lo,
                         double hi, std::string& error);

} // namespace tamp::analysis
