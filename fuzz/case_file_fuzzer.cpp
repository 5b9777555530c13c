// libFuzzer target: the case-file parser and validator must never crash, whatever the input. A
// refused input throws InputError; anything else (a signal, a sanitizer report, another
// exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tamp::io::Model model = tamp::io::parse_case(text, "fuzz.toml", "");
    (void)tamp::io::describe(model);
  } catch (const tamp::InputError&) {
  }
  return 0;
}
