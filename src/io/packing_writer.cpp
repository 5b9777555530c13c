#include "io/packing_writer.hpp"

#include <algorithm>

#include "io/atomic_file.hpp"

namespace tamp::io {

void write_packing(const std::string& path, const engine::ParticleStore& p, double density,
                   const Vec3& region_lo, const Vec3& region_hi) {
  double pad = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) pad = std::max(pad, 2.0 * p.radius[i]);
  Vec3 lo = region_lo, hi = region_hi;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = {std::min(lo.x, p.x[i].x), std::min(lo.y, p.x[i].y), std::min(lo.z, p.x[i].z)};
    hi = {std::max(hi.x, p.x[i].x), std::max(hi.y, p.x[i].y), std::max(hi.z, p.x[i].z)};
  }
  lo = lo - Vec3{pad, pad, pad};
  hi = hi + Vec3{pad, pad, pad};
  write_atomically(path, [&](auto& out) {
    out.print("tamp packing: {} spheres (id type diameter density x y z, SI units)\n\n", p.size());
    out.print("{} atoms\n1 atom types\n\n", p.size());
    out.print("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", lo.x,
              hi.x, lo.y, hi.y, lo.z, hi.z);
    out.print("Atoms # sphere\n\n");
    // Positions to the last bit (17 digits), so a press of the packing in tamp or in LAMMPS starts
    // from exactly the bed the fill left.
    for (std::size_t i = 0; i < p.size(); ++i)
      out.print("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i], 2.0 * p.radius[i],
                density, p.x[i].x, p.x[i].y, p.x[i].z);
  });
}

} // namespace tamp::io
