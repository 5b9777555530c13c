#include "io/contact_network_writer.hpp"

#include <cmath>
#include <map>
#include <type_traits>

#include "contact/law_state_fields.hpp"
#include "io/atomic_file.hpp"

namespace tamp::io {

void write_contact_network_vtp(const std::string& path, const engine::World& world) {
  const auto& p = world.particles;
  const auto& c = world.contacts();
  const engine::World::PairForces forces = world.pair_forces(); // at this instant
  std::vector<std::size_t> touching;
  for (std::size_t q = 0; q < c.size(); ++q)
    if (c.touching[q]) touching.push_back(q);
  const std::size_t n = touching.size();

  // The history variables of every law in the network, by name: a contact of another law (a
  // mixture's other pair) has 0 in a column that is not its own.
  std::map<std::string, std::vector<double>> history;
  std::map<const contact::ContactModel*, std::vector<std::string>> names_of; // per law, once
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = touching[k];
    const auto* model = &world.model(p.material[c.pairs[q].i], p.material[c.pairs[q].j]);
    auto it = names_of.find(model);
    if (it == names_of.end()) it = names_of.emplace(model, contact::state_names(model->law)).first;
    const auto& names = it->second;
    const auto values = contact::state_values(model->law, c.state[q]);
    for (std::size_t v = 0; v < names.size() && v < values.size(); ++v) {
      auto& column = history[names[v]];
      column.resize(n, 0.0);
      column[k] = values[v];
    }
  }

  write_atomically(path, [&](fmt::ostream& o) {
    o.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
            "byte_order=\"LittleEndian\">\n");
    o.print("<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfLines=\"{}\">\n", 2 * n, n);
    o.print("<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (const std::size_t q : touching) {
      const Vec3 a = p.x[c.pairs[q].i];
      const Vec3 b = a + world.settings().periodic.image(p.x[c.pairs[q].j] - a);
      o.print("{:.10g} {:.10g} {:.10g}\n{:.10g} {:.10g} {:.10g}\n", a.x, a.y, a.z, b.x, b.y, b.z);
    }
    o.print("</DataArray>\n</Points>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
            "format=\"ascii\">\n");
    for (std::size_t k = 0; k < n; ++k) o.print("{} {}\n", 2 * k, 2 * k + 1);
    o.print("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t k = 0; k < n; ++k) o.print("{}\n", 2 * (k + 1));
    o.print("</DataArray>\n</Lines>\n<CellData Scalars=\"normal_force\" Vectors=\"force\">\n");
    auto scalars = [&](const char* type, const std::string& name, auto value) {
      o.print("<DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
      for (std::size_t k = 0; k < n; ++k) {
        const auto v = value(k, touching[k]);
        if constexpr (std::is_floating_point_v<decltype(v)>)
          o.print("{:.8g}\n", v);
        else
          o.print("{}\n", static_cast<long long>(v));
      }
      o.print("</DataArray>\n");
    };
    // The unit normal from i to j, and the overlap (negative: an adhesive contact pulled apart).
    auto normal = [&](std::size_t q) {
      return world.settings().periodic.image(p.x[c.pairs[q].j] - p.x[c.pairs[q].i]);
    };
    scalars("Float64", "normal_force",
            [&](std::size_t, std::size_t q) { return forces.normal_force[q]; });
    scalars("Float64", "tangential_force", [&](std::size_t, std::size_t q) {
      const Vec3 d = normal(q);
      const Vec3 e = (1.0 / norm(d)) * d;
      const Vec3 f = forces.force_on_j[q];
      return norm(f - dot(f, e) * e);
    });
    scalars("Float64", "overlap", [&](std::size_t, std::size_t q) {
      return p.radius[c.pairs[q].i] + p.radius[c.pairs[q].j] - norm(normal(q));
    });
    o.print("<DataArray type=\"Float64\" Name=\"force\" NumberOfComponents=\"3\" "
            "format=\"ascii\">\n");
    for (const std::size_t q : touching) {
      const Vec3 f = forces.force_on_j[q];
      o.print("{:.8g} {:.8g} {:.8g}\n", f.x, f.y, f.z);
    }
    o.print("</DataArray>\n");
    scalars("Int32", "material_i",
            [&](std::size_t, std::size_t q) { return p.material[c.pairs[q].i]; });
    scalars("Int32", "material_j",
            [&](std::size_t, std::size_t q) { return p.material[c.pairs[q].j]; });
    scalars("Int64", "id_i", [&](std::size_t, std::size_t q) { return p.id[c.pairs[q].i]; });
    scalars("Int64", "id_j", [&](std::size_t, std::size_t q) { return p.id[c.pairs[q].j]; });
    for (const auto& entry : history) { // (clang 14 cannot capture a structured binding)
      const std::vector<double>& column = entry.second;
      scalars("Float64", entry.first, [&](std::size_t k, std::size_t) { return column[k]; });
    }
    o.print("</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  });
}

} // namespace tamp::io
