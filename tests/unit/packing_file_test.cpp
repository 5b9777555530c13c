// The packing file: what tamp writes ([output] packing) it reads back to the last bit, as a
// LAMMPS data file (the die case's packing for `tamp export-lammps`).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/diagnostics.hpp"
#include "engine/particle_store.hpp"
#include "io/packing_file.hpp"
#include "io/packing_writer.hpp"

namespace tamp_tests::unit_packing_file_test {

using namespace tamp;

TEST(PackingFile, WrittenBedIsReadBackToTheLastBit) {
  engine::ParticleStore p;
  p.add(7, {1.0 / 3.0 * 1e-3, -2.0 / 7.0 * 1e-3, 0.5e-3}, 0.5e-3, 2500.0, 0);
  p.add(12, {0.1e-3, 0.2e-3, std::nextafter(1.5e-3, 1.0)}, 0.4e-3, 2500.0, 0);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tamp_packing_" + std::to_string(::getpid()) + ".data"))
                               .string();
  io::write_packing(path, p, 2500.0, {-4e-3, -4e-3, 0.0}, {4e-3, 4e-3, 30e-3});
  Diagnostics diag;
  const auto read = io::read_packing(path, diag);
  ASSERT_TRUE(diag.ok()) << diag.format();
  ASSERT_EQ(read.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(read[i].id, p.id[i]);
    EXPECT_EQ(read[i].diameter, 2.0 * p.radius[i]);
    EXPECT_EQ(read[i].density, 2500.0);
    EXPECT_EQ(read[i].x.x, p.x[i].x);
    EXPECT_EQ(read[i].x.y, p.x[i].y);
    EXPECT_EQ(read[i].x.z, p.x[i].z);
  }
  // The box holds the die (LAMMPS' read_data drops atoms outside it).
  std::ifstream in(path);
  std::string line;
  double zlo = 1.0, zhi = -1.0, xhi = -1.0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    double lo = 0.0, hi = 0.0;
    std::string a, b;
    if (words >> lo >> hi >> a >> b) {
      if (a == "zlo") zlo = lo, zhi = hi;
      if (a == "xlo") xhi = hi;
    }
  }
  EXPECT_LE(zlo, 0.0);
  EXPECT_GE(zhi, 30e-3);
  EXPECT_GE(xhi, 4e-3);
  std::filesystem::remove(path);
}

} // namespace tamp_tests::unit_packing_file_test
