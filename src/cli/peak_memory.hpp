#pragma once
// The process's peak resident memory (Linux: VmHWM of /proc/self/status), for the benchmarks'
// bytes per particle. 0 where it cannot be read.
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>

namespace tamp::cli {

inline std::size_t peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream w(line.substr(6));
      std::size_t kib = 0;
      w >> kib;
      return kib * 1024;
    }
  return 0;
}

} // namespace tamp::cli
