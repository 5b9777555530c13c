#pragma once
// Physical quantities in case files: a bare number is SI; a string "value unit" ("7 mm", "1 GPa")
// is converted here, in one place, so that no other code ever sees a non-SI value.
#include <optional>
#include <string>
#include <string_view>

namespace tamp {

enum class Dimension {
  dimensionless,
  length,
  time,
  mass,
  density,
  pressure, // also stress and elastic moduli
  velocity,
  acceleration,
  force,
  stiffness,       // N/m
  surface_energy,  // J/m^2
  power_stiffness, // N/m^n of a power-law branch: SI numbers only, no units
};

// The SI unit of a dimension, for messages ("expected m").
std::string_view si_unit(Dimension d) noexcept;

struct ParsedQuantity {
  double value = 0.0; // in SI units
  std::string error;  // empty on success
};

// "length", "pressure", ... for messages.
std::string_view dimension_name(Dimension d) noexcept;
// "a length in m", "a dimensionless number": what a key of dimension d expects.
std::string expected_quantity(Dimension d);

// Parses "value unit" (spaces optional: "7mm" works too) for a quantity of dimension d.
ParsedQuantity parse_quantity(std::string_view text, Dimension d);

} // namespace tamp
