#pragma once
// A contact's law history as named numbers (the single-contact lab's CSV columns, the contact
// network's VTK arrays): each law lists its state variables in kStateNames and state_values().
#include <string>
#include <type_traits>
#include <vector>

#include "contact/contact_model.hpp"

namespace tamp::contact {

inline std::vector<std::string> state_names(const Law& law) {
  return std::visit(
      [](const auto& p) {
        using L = typename std::decay_t<decltype(p)>::Law;
        std::vector<std::string> out;
        for (const auto n : L::kStateNames) out.emplace_back(n);
        return out;
      },
      law);
}

// The state variables of a contact of law `law` whose history is in `slot`.
inline std::vector<double> state_values(const Law& law, const double* slot) {
  return std::visit(
      [&](const auto& p) {
        using L = typename std::decay_t<decltype(p)>::Law;
        const auto values = L::state_values(load_state<typename L::State>(slot));
        return std::vector<double>(values.begin(), values.end());
      },
      law);
}

} // namespace tamp::contact
