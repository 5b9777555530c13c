#include "core/units.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace tamp {

namespace {

struct UnitRow {
  std::string_view symbol;
  Dimension dimension;
  double to_si;
};

// clang-format off
constexpr std::array kUnits = {
  UnitRow{"m", Dimension::length, 1.0},        UnitRow{"cm", Dimension::length, 1e-2},
  UnitRow{"mm", Dimension::length, 1e-3},      UnitRow{"um", Dimension::length, 1e-6},
  UnitRow{"µm", Dimension::length, 1e-6},      UnitRow{"nm", Dimension::length, 1e-9},
  UnitRow{"s", Dimension::time, 1.0},          UnitRow{"ms", Dimension::time, 1e-3},
  UnitRow{"us", Dimension::time, 1e-6},        UnitRow{"µs", Dimension::time, 1e-6},
  UnitRow{"kg", Dimension::mass, 1.0},         UnitRow{"g", Dimension::mass, 1e-3},
  UnitRow{"mg", Dimension::mass, 1e-6},
  UnitRow{"kg/m3", Dimension::density, 1.0},   UnitRow{"kg/m^3", Dimension::density, 1.0},
  UnitRow{"g/cm3", Dimension::density, 1e3},   UnitRow{"g/cm^3", Dimension::density, 1e3},
  UnitRow{"Pa", Dimension::pressure, 1.0},     UnitRow{"kPa", Dimension::pressure, 1e3},
  UnitRow{"MPa", Dimension::pressure, 1e6},    UnitRow{"GPa", Dimension::pressure, 1e9},
  UnitRow{"m/s", Dimension::velocity, 1.0},    UnitRow{"mm/s", Dimension::velocity, 1e-3},
  UnitRow{"m/s2", Dimension::acceleration, 1.0}, UnitRow{"m/s^2", Dimension::acceleration, 1.0},
  UnitRow{"N", Dimension::force, 1.0},         UnitRow{"kN", Dimension::force, 1e3},
  UnitRow{"mN", Dimension::force, 1e-3},      UnitRow{"uN", Dimension::force, 1e-6},
  UnitRow{"µN", Dimension::force, 1e-6},
  UnitRow{"N/m", Dimension::stiffness, 1.0},   UnitRow{"kN/m", Dimension::stiffness, 1e3},
  UnitRow{"N/mm", Dimension::stiffness, 1e3},
  UnitRow{"J/m2", Dimension::surface_energy, 1.0}, UnitRow{"J/m^2", Dimension::surface_energy, 1.0},
  UnitRow{"mJ/m2", Dimension::surface_energy, 1e-3}, UnitRow{"mJ/m^2", Dimension::surface_energy, 1e-3},
};
// clang-format on

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

} // namespace

std::string_view si_unit(Dimension d) noexcept {
  switch (d) {
  case Dimension::dimensionless:
    return "1";
  case Dimension::length:
    return "m";
  case Dimension::time:
    return "s";
  case Dimension::mass:
    return "kg";
  case Dimension::density:
    return "kg/m^3";
  case Dimension::pressure:
    return "Pa";
  case Dimension::velocity:
    return "m/s";
  case Dimension::acceleration:
    return "m/s^2";
  case Dimension::force:
    return "N";
  case Dimension::stiffness:
    return "N/m";
  case Dimension::surface_energy:
    return "J/m^2";
  case Dimension::power_stiffness:
    return "N/m^n";
  }
  return "?";
}

std::string_view dimension_name(Dimension d) noexcept {
  switch (d) {
  case Dimension::dimensionless:
    return "a pure number";
  case Dimension::length:
    return "length";
  case Dimension::time:
    return "time";
  case Dimension::mass:
    return "mass";
  case Dimension::density:
    return "density";
  case Dimension::pressure:
    return "pressure";
  case Dimension::velocity:
    return "velocity";
  case Dimension::acceleration:
    return "acceleration";
  case Dimension::force:
    return "force";
  case Dimension::stiffness:
    return "stiffness";
  case Dimension::surface_energy:
    return "surface energy";
  case Dimension::power_stiffness:
    return "power-law stiffness";
  }
  return "?";
}

std::string expected_quantity(Dimension d) {
  if (d == Dimension::dimensionless) return "a dimensionless number";
  if (d == Dimension::power_stiffness)
    return "a power-law stiffness in N/m^n (a plain SI number: its unit depends on the exponent)";
  return fmt::format("a {} in {}", dimension_name(d), si_unit(d));
}

ParsedQuantity parse_quantity(std::string_view text, Dimension d) {
  text = trim(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end == text.data())
    return {0.0, fmt::format("'{}' does not start with a number", text)};
  if (!std::isfinite(value)) return {0.0, fmt::format("'{}' is not a finite number", text)};
  const std::string_view unit = trim(std::string_view(end, text.data() + text.size() - end));
  if (unit.empty()) return {value, {}};
  for (const auto& row : kUnits) {
    if (row.symbol != unit) continue;
    if (row.dimension != d)
      return {0.0, fmt::format("'{}' is a unit of {}, but this key expects {}", unit,
                               dimension_name(row.dimension), expected_quantity(d))};
    return {value * row.to_si, {}};
  }
  return {0.0, fmt::format("unknown unit '{}' (expected {}; units such as mm, MPa, ms, g/cm3 "
                           "are understood)",
                           unit, expected_quantity(d))};
}

} // namespace tamp
