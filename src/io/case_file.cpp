#include "io/case_file.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/binary_stream.hpp"
#include "io/case_overrides.hpp"
#include "io/contact_table_reader.hpp"
#include "io/packing_file.hpp"
#include "io/table_reader.hpp"
#include "powder/size_distribution.hpp"

namespace tamp::io {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Overlap (relative to R*) at which a law's stiffness is taken for the critical time step: a
// strongly compacted contact. Hertz stiffness grows with sqrt(overlap).
constexpr double kReferenceOverlap = 0.1;

const std::vector<std::string> kStageNames = {"fill",       "settle", "press", "hold",
                                              "release",    "eject",  "relax", "diametral",
                                              "unconfined", "tensile"};
const std::vector<std::string> kLawNames = {"hertz_mindlin",  "luding",    "eepa",     "jkr",
                                            "so_equilibrium", "storakers", "tabulated"};

std::string list(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + ("'" + s + "'");
  return out;
}

// The tangential law each normal law comes with: Hertz-type laws have the Mindlin spring, the
// hysteretic linear laws a linear spring (Walton-Braun), the tabulated law stick-slip (seed 004).
std::string tangential_law_of(const std::string& normal) {
  if (normal == "luding" || normal == "eepa") return "linear";
  if (normal == "tabulated") return "stick_slip";
  return "mindlin";
}

// A named option of a law: one of the listed words, or an error that lists them.
template <class T>
std::optional<T> choice(TableReader& r, const std::string& key,
                        std::initializer_list<std::pair<std::string_view, T>> options) {
  const auto v = r.string(key, Need::optional);
  if (!v) return std::nullopt;
  std::string names;
  for (const auto& [name, value] : options) {
    if (*v == name) return value;
    names += fmt::format("{}'{}'", names.empty() ? "" : " or ", name);
  }
  r.error(key, fmt::format("expected {}, got '{}'", names, *v));
  return std::nullopt;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& options) {
  std::string best;
  std::size_t best_d = 1000;
  for (const auto& o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d) best_d = d, best = o;
  }
  if (best_d <= std::max<std::size_t>(2, word.size() / 3))
    return fmt::format("; did you mean '{}'?", best);
  return fmt::format(" (expected one of {})", list(options));
}

class CaseParser {
public:
  CaseParser(const toml::table& root, std::string file, std::string base_dir,
             const std::vector<std::pair<std::string, std::string>>& origins = {})
      : root_(root), file_(std::move(file)), base_dir_(std::move(base_dir)) {
    for (const auto& [key, where] : origins) diag_.set_origin(key, where);
  }

  Model parse() {
    model_.source = file_;
    TableReader top(root_, "", file_, diag_);
    const toml::table* sim = top.table("simulation", Need::optional);
    const toml::table* mats = top.table("materials", Need::required);
    const toml::array* contacts = top.array("contacts", Need::required);
    const toml::table* powder = top.table("powder", Need::required);
    const toml::table* die = top.table("die", Need::required);
    const toml::array* process = top.array("process", Need::required);
    const toml::table* output = top.table("output", Need::optional);
    const toml::table* lab = top.table("contact_test", Need::optional);
    const toml::table* sweep = top.table("sweep", Need::optional);
    const toml::table* analysis = top.table("analysis", Need::optional);
    top.finish();

    if (mats) parse_materials(*mats);
    if (powder) parse_powder(*powder);
    if (die) parse_die(*die);
    if (contacts) parse_contacts(*contacts, top.line_of("contacts"));
    if (process) parse_process(*process, top.line_of("process"));
    parse_output(output);
    if (analysis) parse_analysis(*analysis);
    parse_simulation(sim); // the time-step check needs the powder and the laws
    resolve_stop_deceleration();
    check_pour_gravity();
    if (lab && diag_.ok()) parse_contact_test(*lab);
    if (sweep && diag_.ok()) parse_sweep(*sweep);
    if (!diag_.ok()) throw InputError(diag_);
    return std::move(model_);
  }

private:
  std::string resolve_path(const std::string& p) const {
    const std::filesystem::path path(p);
    if (path.is_absolute() || base_dir_.empty()) return p;
    return (std::filesystem::path(base_dir_) / path).string();
  }

  std::optional<std::uint16_t> material_index(TableReader& r, const std::string& key,
                                              const std::string& name) {
    for (std::size_t m = 0; m < model_.materials.size(); ++m)
      if (model_.materials[m].name == name) return static_cast<std::uint16_t>(m);
    std::vector<std::string> names;
    for (const auto& m : model_.materials) names.push_back(m.name);
    r.error(key, fmt::format("no material named '{}'{}", name,
                             names.empty() ? std::string(" (no [materials] defined)")
                                           : suggestion(name, names)));
    return std::nullopt;
  }

  void parse_materials(const toml::table& mats) {
    for (auto&& [k, v] : mats) {
      const std::string name(k.str());
      const auto* t = v.as_table();
      if (!t) {
        diag_.error(file_, static_cast<int>(v.source().begin.line), "materials." + name,
                    "expected a table of material properties ([materials." + name + "])");
        continue;
      }
      TableReader r(*t, "materials." + name, file_, diag_);
      Material m;
      m.name = name;
      m.elastic.density =
          r.quantity("density", Dimension::density, Need::required, Bounds::positive()).value_or(0);
      m.elastic.youngs_modulus =
          r.quantity("youngs_modulus", Dimension::pressure, Need::required, Bounds::positive())
              .value_or(0);
      m.elastic.poisson_ratio = r.quantity("poisson_ratio", Dimension::dimensionless,
                                           Need::required, Bounds{-1.0, 0.5, true, true})
                                    .value_or(0);
      m.hardness = r.quantity("hardness", Dimension::pressure, Need::optional, Bounds::positive());
      m.yield_stress =
          r.quantity("yield_stress", Dimension::pressure, Need::optional, Bounds::positive());
      m.fuses = r.boolean("fuses", Need::optional).value_or(false);
      m.line = r.line();
      for (const char* key : {"hardness", "yield_stress"})
        if (r.has(key)) m.given.insert(key);
      r.finish();
      model_.materials.push_back(m);
    }
    if (model_.materials.empty())
      diag_.error(file_, 0, "materials", "at least one material is needed");
  }

  void parse_powder(const toml::table& t) {
    TableReader r(t, "powder", file_, diag_);
    powder_line_ = r.line();
    Powder& p = model_.powder;
    const auto file = r.string("packing_file", Need::optional);
    if (const toml::array* components = r.array("components", Need::optional)) {
      for (const char* key : {"material", "diameter", "size_classes", "lognormal",
                              "size_distribution_file", "fraction_basis"})
        if (r.has(key)) {
          r.error(key, "with 'components', give the material and the sizes per component");
          r.allow(key);
        }
      if (file) r.error("components", "give either a packing file or components, not both");
      parse_components(*components);
    } else {
      if (const auto name = r.string("material", Need::required))
        p.material = material_index(r, "material", *name).value_or(0);
      if (!file) read_sizes(r, p.diameter);
    }
    if (const toml::array* clump = r.array("clump", Need::optional)) parse_clump(r, *clump);
    const auto count = r.integer("count", Need::optional, Bounds{1.0, 1e8, false, false});
    const auto mass = r.quantity("mass", Dimension::mass, Need::optional, Bounds::positive());
    if (file) {
      p.packing_file = resolve_path(*file);
      if (!std::filesystem::exists(p.packing_file))
        r.error("packing_file", fmt::format("file '{}' does not exist", p.packing_file));
      else {
        const std::size_t first = diag_.problems().size();
        p.packing = read_packing(p.packing_file, diag_);
        diag_.attribute_since(first, "powder.packing_file",
                              fmt::format("the file of powder.packing_file, {}:{}", file_,
                                          r.line_of("packing_file")));
      }
      const double rho =
          model_.materials.empty() ? 0.0 : model_.materials[p.material].elastic.density;
      for (const auto& q : p.packing)
        if (rho > 0 && std::abs(q.density - rho) > 1e-9 * rho) {
          r.error("packing_file",
                  fmt::format("particle {} has density {:g} kg/m^3 but material '{}' has "
                              "{:g} kg/m^3",
                              q.id, q.density, model_.materials[p.material].name, rho));
          break;
        }
      if (count || mass)
        r.error("packing_file", "give either a packing file or count/mass, not both");
    } else if (count && mass) {
      r.error("count", "give either 'count' or 'mass' of the powder, not both");
    } else if (!count && !mass && !r.has("count") && !r.has("mass")) {
      // Allowed only for a fill to a height: checked with the process (resolve_fill_supply).
      p.supply_from_fill_height = true;
    }
    p.count = count;
    p.mass = mass;
    r.finish();
    if (!file && !p.supply_from_fill_height && diag_.ok()) resolve_size_classes();
  }

  // clump = [{ x, y, z, diameter }, ...]: non-spherical particles as rigid clumps of spheres, in
  // units of the particle's size (its class's diameter).
  void parse_clump(TableReader& r, const toml::array& arr) {
    Powder& p = model_.powder;
    each_table(arr, r.full_key("clump"),
               "expected a table { x = ..., y = ..., z = ..., diameter = ... }",
               [&](TableReader& m) {
                 powder::ClumpMember c;
                 const auto coordinate = [&](const char* key) {
                   return m
                       .quantity(key, Dimension::dimensionless, Need::required,
                                 Bounds{-10.0, 10.0, false, false})
                       .value_or(0.0);
                 };
                 c.centre = {coordinate("x"), coordinate("y"), coordinate("z")};
                 c.diameter = m.quantity("diameter", Dimension::dimensionless, Need::required,
                                         Bounds{0.0, 10.0, true, false})
                                  .value_or(1.0);
                 p.clump.push_back(c);
               });
    if (arr.size() < 2) {
      r.error("clump", "a clump needs at least two spheres (one sphere is the default particle)");
      return;
    }
    if (!diag_.ok()) return;
    // The shape's quadrature resolves every sphere: none smaller than 0.15 of the clump's extent.
    Vec3 lo = p.clump[0].centre, hi = lo;
    double smallest = p.clump[0].diameter;
    for (const auto& m : p.clump) {
      const double half = 0.5 * m.diameter;
      lo = {std::min(lo.x, m.centre.x - half), std::min(lo.y, m.centre.y - half),
            std::min(lo.z, m.centre.z - half)};
      hi = {std::max(hi.x, m.centre.x + half), std::max(hi.y, m.centre.y + half),
            std::max(hi.z, m.centre.z + half)};
      smallest = std::min(smallest, m.diameter);
    }
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    if (smallest < 0.15 * extent) {
      r.error("clump", fmt::format("a sphere of diameter {:g} in a clump {:g} across: give spheres "
                                   "of at least 0.15 of the clump's extent",
                                   smallest, extent));
      return;
    }
    // One rigid body: every sphere overlaps or touches another, all linked together.
    std::vector<int> group(p.clump.size());
    for (std::size_t i = 0; i < group.size(); ++i) group[i] = static_cast<int>(i);
    auto root = [&](int i) {
      while (group[static_cast<std::size_t>(i)] != i) i = group[static_cast<std::size_t>(i)];
      return i;
    };
    for (std::size_t i = 0; i < p.clump.size(); ++i)
      for (std::size_t j = i + 1; j < p.clump.size(); ++j)
        if (norm(p.clump[i].centre - p.clump[j].centre) <=
            0.5 * (p.clump[i].diameter + p.clump[j].diameter) * (1.0 + 1e-9))
          group[static_cast<std::size_t>(root(static_cast<int>(j)))] = root(static_cast<int>(i));
    for (std::size_t i = 1; i < p.clump.size(); ++i)
      if (root(static_cast<int>(i)) != root(0)) {
        r.error("clump", fmt::format("sphere {} does not touch the others: a clump is one body, "
                                     "each sphere overlapping or touching another",
                                     i));
        return;
      }
    p.clump_shape = powder::clump_shape(p.clump);
  }

  // A powder without count or mass is the supply of a fill to a height: enough to fill the die to
  // that height at a solid fraction of 0.8 (above any random packing); the fill strikes off the
  // rest.
  void resolve_fill_supply() {
    Powder& p = model_.powder;
    if (!p.supply_from_fill_height) return;
    const FillStage* f =
        model_.stages.empty() ? nullptr : std::get_if<FillStage>(&model_.stages.front().spec);
    if (!f || !f->height) {
      diag_.error(file_, powder_line_, "powder.count",
                  "required key is missing: give the number of particles 'count' or the total "
                  "'mass' in kg (or fill the die to a 'height' in the fill stage)");
      return;
    }
    if (!diag_.ok() || model_.die.radius <= 0) return;
    // The mass of solid volume 0.8 pi R^2 h, at the mixture's density (its components' mass
    // fractions over their densities).
    double specific_volume = 0.0; // [m^3/kg]
    if (p.components == 0) {
      specific_volume = 1.0 / model_.materials[p.material].elastic.density;
    } else {
      for (const auto& c : p.classes) specific_volume += c.mass_fraction / c.density;
    }
    p.mass = 0.8 * model_.die.area() * *f->height / specific_volume;
    resolve_size_classes();
  }

  // The sizes of a powder or of a component: one 'diameter', or a size distribution (into
  // model_.powder.classes, fractions within it).
  void read_sizes(TableReader& r, double& diameter) {
    const int sources = r.has("diameter") + r.has("size_classes") + r.has("lognormal") +
                        r.has("size_distribution_file");
    if (sources == 0)
      diag_.error(file_, r.line(), r.full_key("diameter"),
                  "required key is missing: give the particle 'diameter' (a length in m) or a size "
                  "distribution: 'size_classes', 'lognormal' or 'size_distribution_file'");
    if (sources > 1)
      r.error("diameter", "give one of 'diameter', 'size_classes', 'lognormal' and "
                          "'size_distribution_file'");
    diameter =
        r.quantity("diameter", Dimension::length, Need::optional, Bounds::positive()).value_or(0);
    parse_size_distribution(r);
  }

  // A mixture (seed 000's active material and solid electrolyte): each component has its own
  // material and sizes, and a share of the powder's mass.
  void parse_components(const toml::array& arr) {
    Powder& p = model_.powder;
    std::vector<powder::Component> components;
    double sum = 0.0;
    each_table(arr, "powder.components",
               "expected a table { material = \"...\", mass_fraction = ..., diameter = ... }",
               [&](TableReader& c) {
                 powder::Component comp;
                 if (const auto name = c.string("material", Need::required))
                   comp.material = material_index(c, "material", *name).value_or(0);
                 comp.mass_fraction = c.quantity("mass_fraction", Dimension::dimensionless,
                                                 Need::required, Bounds{0.0, 1.0, true, false})
                                          .value_or(0.0);
                 sum += comp.mass_fraction;
                 p.classes.clear();
                 double diameter = 0.0;
                 read_sizes(c, diameter);
                 comp.classes =
                     p.classes.empty() && diameter > 0
                         ? powder::classes_from_fractions({diameter}, {1.0}, powder::Basis::number)
                         : p.classes;
                 if (!model_.materials.empty())
                   comp.density = model_.materials[comp.material].elastic.density;
                 for (const auto& other : components)
                   if (other.material == comp.material)
                     c.error("material", fmt::format("material '{}' is in two components: give "
                                                     "it one size distribution",
                                                     model_.materials[comp.material].name));
                 components.push_back(std::move(comp));
               });
    if (arr.empty()) diag_.error(file_, 0, "powder.components", "give at least one component");
    if (!components.empty() && std::abs(sum - 1.0) > 1e-6)
      diag_.error(file_, static_cast<int>(arr.source().begin.line), "powder.components",
                  fmt::format("the components' mass fractions sum to {:.9g}, expected 1", sum));
    p.classes.clear();
    if (!diag_.ok()) return;
    p.material = components.front().material;
    p.components = components.size();
    p.classes = powder::mix(components);
  }

  // Reads every element of an array of inline tables with `read`, each under the key PREFIX[k];
  // an element that is not a table is reported with `expected`.
  template <class Read>
  void each_table(const toml::array& arr, const std::string& prefix, const char* expected,
                  Read read) {
    std::size_t k = 0;
    for (const auto& node : arr) {
      const std::string key = fmt::format("{}[{}]", prefix, k++);
      const auto* t = node.as_table();
      if (!t) {
        diag_.error(file_, static_cast<int>(node.source().begin.line), key, expected);
        continue;
      }
      TableReader reader(*t, key, file_, diag_);
      read(reader);
      reader.finish();
    }
  }

  // A size distribution as classes with fractions in one basis (counts come later, from the
  // powder's count or mass).
  void parse_size_distribution(TableReader& r) {
    Powder& p = model_.powder;
    auto basis_of = [&](TableReader& t, const std::string& key, const char* mass_word) {
      return choice<powder::Basis>(
          t, key, {{"number", powder::Basis::number}, {mass_word, powder::Basis::mass}});
    };
    if (const toml::array* arr = r.array("size_classes", Need::optional)) {
      std::vector<double> d, f;
      each_table(*arr, r.full_key("size_classes"),
                 "expected a table { diameter = \"...\", fraction = ... }", [&](TableReader& c) {
                   d.push_back(
                       c.quantity("diameter", Dimension::length, Need::required, Bounds::positive())
                           .value_or(1.0));
                   f.push_back(c.quantity("fraction", Dimension::dimensionless, Need::required,
                                          Bounds{0.0, 1.0, false, false})
                                   .value_or(0.0));
                 });
      const auto basis = basis_of(r, "fraction_basis", "mass");
      if (!basis && !r.has("fraction_basis"))
        r.error("fraction_basis", "required with size_classes: 'number' or 'mass' (the basis of "
                                  "the fractions)");
      if (arr->empty()) r.error("size_classes", "give at least one class");
      check_fractions_sum(r, "size_classes", f);
      for (std::size_t i = 1; i < d.size(); ++i)
        if (!(d[i] > d[i - 1]))
          r.error("size_classes", "list the classes by increasing diameter, each once");
      p.basis = basis.value_or(powder::Basis::number);
      p.classes = powder::classes_from_fractions(d, f, p.basis);
      return;
    }
    if (const toml::table* t = r.table("lognormal", Need::optional)) {
      TableReader L(*t, r.full_key("lognormal"), file_, diag_);
      const double median =
          L.quantity("median", Dimension::length, Need::required, Bounds::positive()).value_or(1);
      const double sigma = L.quantity("geometric_std", Dimension::dimensionless, Need::required,
                                      Bounds{1.0, 10.0, true, false})
                               .value_or(1.5);
      const auto basis = basis_of(L, "basis", "mass");
      if (!basis && !L.has("basis"))
        L.error("basis", "required: 'number' or 'mass' (the basis of the median)");
      const auto n = L.integer("classes", Need::required, Bounds{1.0, 1000.0, false, false});
      const double trunc = L.quantity("truncation", Dimension::dimensionless, Need::optional,
                                      Bounds{0.5, 6.0, false, false})
                               .value_or(3.0);
      L.finish();
      p.basis = basis.value_or(powder::Basis::number);
      if (n)
        p.classes = powder::lognormal_classes(median, sigma, p.basis, static_cast<int>(*n), trunc);
      return;
    }
    if (const auto f = r.string("size_distribution_file", Need::optional)) {
      const auto basis = basis_of(r, "fraction_basis", "volume");
      if (!basis && !r.has("fraction_basis"))
        r.error("fraction_basis", "required with size_distribution_file: 'number' or 'volume' "
                                  "(Q0 or Q3 of the instrument)");
      const std::string path = resolve_path(*f);
      const std::size_t first = diag_.problems().size();
      CsvColumns c = read_csv_columns(path, 2, diag_);
      const auto& q = c.values[1];
      for (std::size_t k = 0; k < q.size(); ++k) {
        if (q[k] < 0.0 || q[k] > 1.0 + 1e-9)
          diag_.error(path, c.lines[k], "",
                      fmt::format("cumulative fraction {} is outside [0, 1] (give fractions, "
                                  "not percent)",
                                  q[k]));
        else if (k > 0 && q[k] < q[k - 1])
          diag_.error(
              path, c.lines[k], "",
              fmt::format("the cumulative fraction decreases ({} after {})", q[k], q[k - 1]));
      }
      if (c.lines.size() >= 2 && (q.front() != 0.0 || std::abs(q.back() - 1.0) > 1e-6))
        diag_.error(path, c.lines.front(), "",
                    fmt::format("a cumulative distribution runs from 0 (first row) to 1 (last "
                                "row), got {} to {}",
                                q.front(), q.back()));
      diag_.attribute_since(first, r.full_key("size_distribution_file"),
                            fmt::format("the file of {}, {}:{}",
                                        r.full_key("size_distribution_file"), file_,
                                        r.line_of("size_distribution_file")));
      p.basis = basis.value_or(powder::Basis::number);
      if (diag_.problems().size() == first)
        p.classes = powder::classes_from_cumulative(c.values[0], q, p.basis);
      return;
    }
  }

  void check_fractions_sum(TableReader& r, const std::string& key, const std::vector<double>& f) {
    double sum = 0.0;
    for (const double x : f) sum += x;
    if (!f.empty() && std::abs(sum - 1.0) > 1e-6)
      r.error(key, fmt::format("the fractions sum to {:.9g}, expected 1 (give fractions, not "
                               "percent)",
                               sum));
  }

  // Integer particle counts per class: from the total count (number fractions, largest
  // remainder) or the total mass (each class within one particle's mass of its share).
  void resolve_size_classes() {
    Powder& p = model_.powder;
    if (p.classes.empty())
      p.classes = powder::classes_from_fractions({p.diameter}, {1.0}, powder::Basis::number);
    if (p.components == 0)
      for (auto& c : p.classes) {
        c.material = p.material;
        c.density = model_.materials[p.material].elastic.density;
      }
    if (!p.clump.empty())
      for (auto& c : p.classes) c.volume_factor = p.clump_shape.volume_factor();
    if (p.count)
      powder::assign_counts(p.classes, *p.count);
    else if (p.mass)
      powder::assign_counts_by_mass(p.classes, *p.mass);
    if (p.mass && powder::total_count(p.classes) == 0)
      diag_.error(file_, 0, "powder.mass", "the mass is less than half a particle's");
  }

  void parse_die(const toml::table& t) {
    TableReader r(t, "die", file_, diag_);
    Die& d = model_.die;
    const std::string shape = r.string("shape", Need::optional).value_or("cylinder");
    if (shape == "periodic_box") {
      // Seed 000: a box periodic in x and y between the punches, no die wall.
      d.periodic_box = true;
      if (r.has("radius")) {
        r.error("radius", "a periodic box has no radius: give width_x (and width_y)");
        r.quantity("radius", Dimension::length, Need::optional, Bounds::positive());
      }
      d.width_x =
          r.quantity("width_x", Dimension::length, Need::required, Bounds::positive()).value_or(0);
      d.width_y = r.quantity("width_y", Dimension::length, Need::optional, Bounds::positive())
                      .value_or(d.width_x);
      if (const double dmax = largest_diameter(model_); dmax > 0 &&
                                                        std::min(d.width_x, d.width_y) > 0 &&
                                                        std::min(d.width_x, d.width_y) < 4 * dmax)
        r.error(d.width_x < 4 * dmax ? "width_x" : "width_y",
                fmt::format("a periodic box {:g} x {:g} m is narrower than 4 particles (largest "
                            "diameter {:g} m): a particle would touch its own images",
                            d.width_x, d.width_y, dmax));
    } else if (shape != "cylinder") {
      r.error("shape", fmt::format("unknown die shape '{}'{}", shape,
                                   suggestion(shape, {"cylinder", "periodic_box"})));
      for (const char* key : {"radius", "width_x", "width_y"}) // not reported as unknown too
        r.quantity(key, Dimension::length, Need::optional, Bounds::positive());
    } else {
      for (const char* key : {"width_x", "width_y"})
        if (r.has(key)) r.error(key, fmt::format("'{}' is a key of shape = \"periodic_box\"", key));
      d.radius =
          r.quantity("radius", Dimension::length, Need::required, Bounds::positive()).value_or(0);
    }
    d.height =
        r.quantity("height", Dimension::length, Need::required, Bounds::positive()).value_or(0);
    if (const auto m = r.string("material", Need::required))
      d.wall_material = material_index(r, "material", *m).value_or(0);
    d.punch_material = d.wall_material;
    if (const auto m = r.string("punch_material", Need::optional))
      d.punch_material = material_index(r, "punch_material", *m).value_or(0);
    d.upper_punch_z =
        r.quantity("upper_punch_start", Dimension::length, Need::optional, Bounds::positive());
    if (d.upper_punch_z && d.height > 0 && *d.upper_punch_z > d.height)
      r.error(
          "upper_punch_start",
          fmt::format("the upper punch must start inside the die (<= height {:g} m)", d.height));
    if (const double dmax = largest_diameter(model_);
        dmax > 0 && d.radius > 0 && dmax >= 2 * d.radius)
      r.error("radius",
              fmt::format("the die (radius {:g} m) is narrower than one particle (diameter {:g} m)",
                          d.radius, dmax));
    r.finish();
  }

  void parse_contacts(const toml::array& arr, int array_line) {
    const std::size_t nm = model_.materials.size();
    model_.model_of_pair.assign(nm * nm, -1);
    std::size_t index = 0;
    for (const auto& node : arr) {
      const std::string path = fmt::format("contacts[{}]", index++);
      const auto* t = node.as_table();
      if (!t) {
        diag_.error(file_, static_cast<int>(node.source().begin.line), path,
                    "expected a [[contacts]] table");
        continue;
      }
      TableReader r(*t, path, file_, diag_);
      ContactPair cp;
      cp.line = r.line();
      bool pair_ok = false;
      if (const toml::array* pair = r.array("pair", Need::required)) {
        if (pair->size() != 2 || !(*pair)[0].is_string() || !(*pair)[1].is_string()) {
          r.error("pair", "expected two material names, e.g. pair = [\"powder\", \"steel\"]");
        } else {
          const auto a = material_index(r, "pair", *(*pair)[0].value<std::string>());
          const auto b = material_index(r, "pair", *(*pair)[1].value<std::string>());
          if (a && b) cp.a = *a, cp.b = *b, pair_ok = true;
        }
      }
      if (const auto law = r.string("normal", Need::required)) {
        cp.normal = *law;
        if (std::find(kLawNames.begin(), kLawNames.end(), *law) == kLawNames.end())
          r.error("normal",
                  fmt::format("unknown contact law '{}'{}", *law, suggestion(*law, kLawNames)));
      }
      // Hertz-Mindlin has the Mindlin spring; the hysteretic laws a linear spring (Walton-Braun).
      const std::string tangential = tangential_law_of(cp.normal);
      if (const auto tan = r.string("tangential", Need::optional); tan && *tan != tangential)
        r.error("tangential", fmt::format("the tangential law of '{}' is '{}', got '{}'", cp.normal,
                                          tangential, *tan));
      if (cp.normal == "tabulated") {
        // Seed 004's law has no dashpot: the unloading hysteresis is its damping.
        if (r.has("restitution")) {
          r.error("restitution", "the tabulated law has no viscous damping (its Mesarovic-Johnson "
                                 "unloading dissipates): remove 'restitution'");
          r.allow("restitution");
        }
        cp.restitution = 1.0;
      } else {
        cp.restitution = r.quantity("restitution", Dimension::dimensionless, Need::required,
                                    Bounds{0.0, 1.0, true, false})
                             .value_or(0.5);
      }
      cp.friction =
          r.quantity("friction", Dimension::dimensionless, Need::required, Bounds::non_negative())
              .value_or(0);
      cp.rolling_friction = r.quantity("rolling_friction", Dimension::dimensionless, Need::required,
                                       Bounds::non_negative())
                                .value_or(0);
      cp.clip_tensile = r.boolean("clip_tensile", Need::optional).value_or(false);
      if (const auto lim = r.string("coulomb_limit", Need::optional)) {
        if (*lim == "total")
          cp.coulomb_limit = contact::CoulombLimit::total;
        else if (*lim == "spring")
          cp.coulomb_limit = contact::CoulombLimit::spring;
        else
          r.error("coulomb_limit", fmt::format("expected 'total' or 'spring', got '{}'", *lim));
      }
      std::optional<contact::Law> law;
      const bool known_law =
          std::find(kLawNames.begin(), kLawNames.end(), cp.normal) != kLawNames.end();
      if (pair_ok && known_law)
        law = parse_law(r, path, cp);
      else
        r.allow(cp.normal); // its parameters cannot be checked without a valid pair and law
      r.finish();
      if (!pair_ok || !law) continue;
      if (model_.model_of_pair[cp.a * nm + cp.b] >= 0) {
        r.error("pair", fmt::format("the pair ({}, {}) is defined twice",
                                    model_.materials[cp.a].name, model_.materials[cp.b].name));
        continue;
      }
      const int idx = static_cast<int>(model_.models.size());
      model_.models.push_back({*law, cp.rolling_friction});
      model_.model_of_pair[cp.a * nm + cp.b] = idx;
      model_.model_of_pair[cp.b * nm + cp.a] = idx;
      model_.pairs.push_back(cp);
    }
    // Every pair that can meet needs a law: no silent default for physics.
    if (nm == 0 || !diag_.ok()) return;
    std::vector<std::uint16_t> others = powder_materials();
    others.push_back(model_.die.wall_material);
    others.push_back(model_.die.punch_material);
    std::set<std::pair<std::uint16_t, std::uint16_t>> reported;
    for (const std::uint16_t pm : powder_materials())
      for (const std::uint16_t other : others)
        if (model_.model_of_pair[pm * nm + other] < 0 &&
            reported.insert({std::min(pm, other), std::max(pm, other)}).second)
          missing_pair(array_line, "contacts", pm, other);
  }

  void missing_pair(int line, const std::string& key, std::uint16_t a, std::uint16_t b) {
    const std::string& na = model_.materials[a].name;
    const std::string& nb = model_.materials[b].name;
    diag_.error(file_, line, key,
                fmt::format("no [[contacts]] entry for the pair (\"{}\", \"{}\"): add one with "
                            "pair = [\"{}\", \"{}\"] and its law",
                            na, nb, na, nb));
  }

  // The materials of the powder's particles (one, or a mixture's components), each once.
  std::vector<std::uint16_t> powder_materials() const {
    std::vector<std::uint16_t> out{model_.powder.material};
    for (const auto& c : model_.powder.classes)
      if (std::find(out.begin(), out.end(), c.material) == out.end()) out.push_back(c.material);
    return out;
  }

  // The law of one pair from its keyword and (for the hysteretic laws) its parameter table.
  std::optional<contact::Law> parse_law(TableReader& r, const std::string& path,
                                        const ContactPair& cp) {
    const auto& ma = model_.materials[cp.a].elastic;
    const auto& mb = model_.materials[cp.b].elastic;
    const double beta = contact::damping_beta(cp.restitution);
    if (cp.clip_tensile && cp.normal != "hertz_mindlin")
      r.error("clip_tensile", "clip_tensile applies to hertz_mindlin only");
    if (cp.normal == "hertz_mindlin") {
      contact::HertzMindlin::Params hm;
      hm.e_eff = contact::effective_youngs_modulus(ma, mb);
      hm.g_eff = contact::effective_shear_modulus(ma, mb);
      hm.beta = beta;
      hm.friction = cp.friction;
      hm.clip_tensile = cp.clip_tensile;
      hm.coulomb_limit = cp.coulomb_limit;
      return hm;
    }
    const toml::table* t = r.table(cp.normal, Need::required);
    if (!t) return std::nullopt;
    TableReader L(*t, path + "." + cp.normal, file_, diag_);
    if (cp.normal == "jkr") {
      contact::Jkr::Params p;
      p.e_eff = contact::effective_youngs_modulus(ma, mb);
      p.g_eff = contact::effective_shear_modulus(ma, mb);
      p.gamma = L.quantity("surface_energy", Dimension::surface_energy, Need::required,
                           Bounds::non_negative())
                    .value_or(0.0);
      if (const auto f = L.string("friction_limit", Need::optional)) {
        if (*f == "edem")
          p.friction_limit = contact::JkrFrictionLimit::edem;
        else if (*f == "lammps")
          p.friction_limit = contact::JkrFrictionLimit::lammps;
        else
          L.error("friction_limit", fmt::format("expected 'edem' or 'lammps', got '{}'", *f));
      }
      p.beta = beta;
      p.friction = cp.friction;
      p.coulomb_limit = cp.coulomb_limit;
      L.finish();
      return p;
    }
    if (cp.normal == "so_equilibrium") return parse_so(L, cp, ma, mb, beta);
    if (cp.normal == "storakers") return parse_storakers(L, cp, ma, mb, beta);
    if (cp.normal == "tabulated") return parse_tabulated(L, cp, ma, mb);
    if (cp.normal == "luding") {
      contact::Luding::Params p;
      p.k1 = L.quantity("k1", Dimension::stiffness, Need::required, Bounds::positive()).value_or(1);
      p.k2_max = L.quantity("k2_max", Dimension::stiffness, Need::required, Bounds::positive())
                     .value_or(1);
      p.kc = L.quantity("kc", Dimension::stiffness, Need::required, Bounds::non_negative())
                 .value_or(0);
      p.phi_f = L.quantity("phi_f", Dimension::dimensionless, Need::required,
                           Bounds{0.0, 1.0, true, false})
                    .value_or(0.05);
      p.f0 = L.quantity("f0", Dimension::force, Need::optional, Bounds{-1e308, 0.0, false, false})
                 .value_or(0.0);
      p.kt_ratio =
          L.quantity("kt_ratio", Dimension::dimensionless, Need::optional, Bounds::positive())
              .value_or(p.kt_ratio);
      if (const auto d = L.string("damping", Need::optional)) {
        if (*d == "k1")
          p.damping = contact::DampingStiffness::k1;
        else if (*d == "branch")
          p.damping = contact::DampingStiffness::branch;
        else
          L.error("damping", fmt::format("expected 'k1' or 'branch', got '{}'", *d));
      }
      if (L.has("k1") && L.has("k2_max") && p.k2_max < p.k1)
        L.error("k2_max",
                fmt::format("k2_max ({:g} N/m) must be >= k1 ({:g} N/m)", p.k2_max, p.k1));
      p.beta = beta;
      p.friction = cp.friction;
      p.coulomb_limit = cp.coulomb_limit;
      L.finish();
      return p;
    }
    contact::Eepa::Params p;
    p.e_eff = contact::effective_youngs_modulus(ma, mb);
    p.n = L.quantity("slope_exponent", Dimension::dimensionless, Need::required,
                     Bounds{1.0, 3.0, false, false})
              .value_or(1.0);
    p.chi = L.quantity("tensile_exponent", Dimension::dimensionless, Need::required,
                       Bounds{0.0, 3.0, true, false})
                .value_or(1.0);
    p.lambda_p = L.quantity("plasticity_ratio", Dimension::dimensionless, Need::required,
                            Bounds{0.0, 1.0, false, true})
                     .value_or(0.0);
    p.f0 = L.quantity("pull_off_force", Dimension::force, Need::required,
                      Bounds{-1e308, 0.0, false, false})
               .value_or(0.0);
    p.k1 = L.quantity("loading_stiffness", Dimension::power_stiffness, Need::optional,
                      Bounds::positive())
               .value_or(0.0);
    p.surface_energy = L.quantity("surface_energy", Dimension::surface_energy, Need::optional,
                                  Bounds::non_negative())
                           .value_or(0.0);
    p.k_adh = L.quantity("adhesive_stiffness", Dimension::power_stiffness, Need::optional,
                         Bounds::non_negative())
                  .value_or(0.0);
    if (L.has("surface_energy") && L.has("adhesive_stiffness"))
      L.error("adhesive_stiffness",
              "give either 'surface_energy' (J/m^2) or 'adhesive_stiffness', not both");
    p.mt = L.quantity("tangential_stiffness_multiplier", Dimension::dimensionless, Need::required,
                      Bounds::positive())
               .value_or(2.0 / 7.0);
    if (const auto d = L.string("damping", Need::optional)) {
      if (*d == "tangent")
        p.damping = contact::EepaDamping::tangent;
      else if (*d == "virgin")
        p.damping = contact::EepaDamping::virgin;
      else
        L.error("damping", fmt::format("expected 'tangent' or 'virgin', got '{}'", *d));
    }
    p.beta = beta;
    p.friction = cp.friction;
    p.coulomb_limit = cp.coulomb_limit;
    L.finish();
    return p;
  }

  // A plastic property that a pair's law needs from one of its materials: reported at the
  // material's table, naming the law that needs it.
  std::optional<double> material_property(const Material& m, const std::optional<double>& value,
                                          const std::string& key, const ContactPair& cp,
                                          const std::string& example) {
    if (value) return value;
    if (m.given.count(key)) return std::nullopt; // given but invalid: reported where it was read
    diag_.error(file_, m.line, fmt::format("materials.{}.{}", m.name, key),
                fmt::format("required by the '{}' law of the pair (\"{}\", \"{}\") (line {}): "
                            "give e.g. {} = \"{}\"",
                            cp.normal, model_.materials[cp.a].name, model_.materials[cp.b].name,
                            cp.line, key, example));
    return std::nullopt;
  }

  contact::Law parse_so(TableReader& L, const ContactPair& cp, const contact::ElasticMaterial& ma,
                        const contact::ElasticMaterial& mb, double beta) {
    using contact::SoEquilibrium;
    SoEquilibrium::Params p;
    p.e_eff = contact::effective_youngs_modulus(ma, mb);
    p.g_eff = contact::effective_shear_modulus(ma, mb);
    p.mode = choice<contact::SoMode>(L, "mode",
                                     {{"plastic", contact::SoMode::plastic},
                                      {"viscoelastic", contact::SoMode::viscoelastic}})
                 .value_or(p.mode);
    p.update = choice<contact::SoUpdate>(L, "update",
                                         {{"exponential", contact::SoUpdate::exponential},
                                          {"explicit", contact::SoUpdate::explicit_euler}})
                   .value_or(p.update);
    p.tension_friction =
        choice<contact::SoTensionFriction>(L, "tension_friction",
                                           {{"literal", contact::SoTensionFriction::literal},
                                            {"none", contact::SoTensionFriction::none}})
            .value_or(p.tension_friction);
    const bool needs_positive_time =
        p.mode == contact::SoMode::viscoelastic || p.update == contact::SoUpdate::explicit_euler;
    p.t_rel = L.quantity("relaxation_time", Dimension::time, Need::required,
                         needs_positive_time ? Bounds::positive() : Bounds::non_negative())
                  .value_or(1.0);
    p.c_area =
        L.quantity("area_factor", Dimension::dimensionless, Need::required, Bounds::non_negative())
            .value_or(0.0);
    p.c_spring = L.quantity("spring_factor", Dimension::dimensionless, Need::required,
                            Bounds::non_negative())
                     .value_or(0.0);
    p.h_lim = L.quantity("consolidation_limit", Dimension::dimensionless, Need::required,
                         Bounds{0.0, 1.0, true, false})
                  .value_or(0.6);
    p.roughness =
        L.quantity("roughness_factor", Dimension::dimensionless, Need::optional, Bounds::positive())
            .value_or(1.0);
    const Material& a = model_.materials[cp.a];
    const Material& b = model_.materials[cp.b];
    if (p.mode == contact::SoMode::plastic) {
      const auto ha = material_property(a, a.hardness, "hardness", cp, "1.9 GPa");
      const auto hb =
          cp.a == cp.b ? ha : material_property(b, b.hardness, "hardness", cp, "1.9 GPa");
      if (ha && hb) p.hardness = std::min(*ha, *hb);
    }
    p.fusion = a.fuses && b.fuses;
    p.beta = beta;
    p.friction = cp.friction;
    p.coulomb_limit = cp.coulomb_limit;
    L.finish();
    return p;
  }

  contact::Law parse_storakers(TableReader& L, const ContactPair& cp,
                               const contact::ElasticMaterial& ma,
                               const contact::ElasticMaterial& mb, double beta) {
    contact::Storakers::Params p;
    p.e_eff = contact::effective_youngs_modulus(ma, mb);
    p.g_eff = contact::effective_shear_modulus(ma, mb);
    p.alpha = L.quantity("hardening_exponent", Dimension::dimensionless, Need::required,
                         Bounds{1.0, 1e6, false, false})
                  .value_or(1.0);
    p.bond_ratio = L.quantity("bond_strength_ratio", Dimension::dimensionless, Need::required,
                              Bounds::non_negative())
                       .value_or(0.0);
    const Need bond_need = p.bond_ratio > 0.0 ? Need::required : Need::optional;
    p.bond_length = L.quantity("bond_length", Dimension::dimensionless, bond_need,
                               Bounds{0.0, 1.0, true, false})
                        .value_or(0.01);
    p.bond_cutoff = L.quantity("bond_cutoff", Dimension::dimensionless, Need::optional,
                               Bounds{1.0, 100.0, true, false})
                        .value_or(p.bond_cutoff);
    p.bond_function =
        choice<contact::BondFunction>(L, "bond_function",
                                      {{"universal", contact::BondFunction::universal},
                                       {"exponential", contact::BondFunction::exponential}})
            .value_or(p.bond_function);
    p.bond_pressure =
        choice<contact::BondPressure>(L, "bond_pressure",
                                      {{"branch", contact::BondPressure::branch},
                                       {"history_max", contact::BondPressure::history_max}})
            .value_or(p.bond_pressure);
    p.bond_area =
        choice<contact::BondArea>(L, "bond_area",
                                  {{"effective_radius", contact::BondArea::effective_radius},
                                   {"contact", contact::BondArea::contact}})
            .value_or(p.bond_area);
    const Material& a = model_.materials[cp.a];
    const Material& b = model_.materials[cp.b];
    const auto sa = material_property(a, a.yield_stress, "yield_stress", cp, "47.5 MPa");
    const auto sb =
        cp.a == cp.b ? sa : material_property(b, b.yield_stress, "yield_stress", cp, "47.5 MPa");
    if (sa && sb)
      p.sigma_ref = contact::storakers_reference_stress(p.alpha, ma.youngs_modulus, *sa,
                                                        mb.youngs_modulus, *sb);
    p.beta = beta;
    p.friction = cp.friction;
    p.coulomb_limit = cp.coulomb_limit;
    p.derive();
    L.finish();
    return p;
  }

  contact::Law parse_tabulated(TableReader& L, const ContactPair& cp,
                               const contact::ElasticMaterial& ma,
                               const contact::ElasticMaterial& mb) {
    contact::Tabulated::Params p;
    p.e_eff = contact::effective_youngs_modulus(ma, mb);
    auto table = std::make_shared<contact::ContactTable>();
    if (const auto file = L.string("table", Need::required)) {
      const std::size_t before = diag_.problems().size();
      *table = read_contact_table(resolve_path(*file), diag_);
      table->source = std::filesystem::absolute(resolve_path(*file)).string();
      if (diag_.problems().size() > before)
        L.error("table", fmt::format("the contact table '{}' is not usable (see above)", *file));
    }
    table->table_radius =
        L.quantity("table_radius", Dimension::length, Need::required, Bounds::positive())
            .value_or(1.0);
    p.kt =
        L.quantity("tangential_stiffness", Dimension::stiffness, Need::required, Bounds::positive())
            .value_or(1.0);
    const double factor =
        L.quantity("pressure_factor", Dimension::dimensionless, Need::optional, Bounds::positive())
            .value_or(2.8);
    const Material& a = model_.materials[cp.a];
    const Material& b = model_.materials[cp.b];
    const auto sa = material_property(a, a.yield_stress, "yield_stress", cp, "5.8 MPa");
    const auto sb =
        cp.a == cp.b ? sa : material_property(b, b.yield_stress, "yield_stress", cp, "5.8 MPa");
    if (sa && sb) p.contact_pressure = factor * std::min(*sa, *sb);
    p.pressure_factor = factor;
    p.table = std::move(table);
    p.friction = cp.friction;
    p.coulomb_limit = cp.coulomb_limit;
    L.finish();
    return p;
  }

  void parse_process(const toml::array& arr, int array_line) {
    std::size_t index = 0;
    for (const auto& node : arr) {
      const std::string path = fmt::format("process[{}]", index++);
      const auto* t = node.as_table();
      if (!t) {
        diag_.error(file_, static_cast<int>(node.source().begin.line), path,
                    "expected a [[process]] table");
        continue;
      }
      TableReader r(*t, path, file_, diag_);
      const auto name = r.string("stage", Need::required);
      if (!name) continue;
      Stage st;
      st.name = *name;
      st.line = r.line();
      const double d = model_.powder.diameter;
      if (*name == "fill") {
        st.spec = parse_fill(r);
      } else if (*name == "settle") {
        SettleStage s;
        if (const toml::table* until = r.table("until", Need::optional)) {
          TableReader u(*until, path + ".until", file_, diag_);
          s.kinetic_to_potential = u.quantity("kinetic_to_potential", Dimension::dimensionless,
                                              Need::required, Bounds::positive())
                                       .value_or(s.kinetic_to_potential);
          u.finish();
        }
        s.max_duration =
            r.quantity("max_duration", Dimension::time, Need::optional, Bounds::positive())
                .value_or(s.max_duration);
        s.check_interval =
            r.quantity("check_interval", Dimension::time, Need::optional, Bounds::positive())
                .value_or(s.check_interval);
        st.spec = s;
      } else if (*name == "press") {
        PressStage p;
        p.punch = choice<std::string>(r, "punch",
                                      {{"upper", "upper"}, {"lower", "lower"}, {"both", "both"}})
                      .value_or("upper");
        p.velocity =
            r.quantity("velocity", Dimension::velocity, Need::optional, Bounds::positive());
        if (const auto prof = r.string("profile", Need::optional)) {
          p.profile = resolve_path(*prof);
          const std::size_t first = diag_.problems().size();
          p.profile_table = Table1D::read_csv(p.profile, diag_);
          diag_.attribute_since(
              first, path + ".profile",
              fmt::format("the file of {}.profile, {}:{}", path, file_, r.line_of("profile")));
        }
        if (p.velocity && !p.profile.empty())
          r.error("profile", "give either 'velocity' or 'profile', not both");
        if (!p.velocity && p.profile.empty() && !r.has("velocity") && !r.has("profile"))
          diag_.error(file_, r.line(), path + ".velocity",
                      "required key is missing: the press needs a punch 'velocity' in m/s or a "
                      "'profile' CSV (time s, displacement m)");
        p.target_position =
            r.quantity("target_position", Dimension::length, Need::optional, Bounds::any());
        p.target_force =
            r.quantity("target_force", Dimension::force, Need::optional, Bounds::positive());
        p.target_pressure =
            r.quantity("target_pressure", Dimension::pressure, Need::optional, Bounds::positive());
        if (p.velocity && !p.target_position && !p.target_force && !p.target_pressure &&
            !r.has("target_position") && !r.has("target_force") && !r.has("target_pressure"))
          diag_.error(file_, r.line(), path + ".target_pressure",
                      "a press at constant velocity needs a target: 'target_position' (m), "
                      "'target_force' (N) or 'target_pressure' (Pa)");
        p.start_gap =
            r.quantity("start_gap", Dimension::length, Need::optional, Bounds::non_negative())
                .value_or(0.1 * d);
        p.servo_response_time =
            r.quantity("servo_response_time", Dimension::time, Need::optional, Bounds::positive());
        if (p.servo_response_time && (!p.velocity || !(p.target_force || p.target_pressure)))
          r.error("servo_response_time",
                  "a servo approach needs a 'velocity' (its maximum speed) and a "
                  "'target_force' or 'target_pressure'");
        if (p.punch != "upper" && p.servo_response_time)
          r.error("servo_response_time",
                  "the servo drives the upper punch only: punch = \"upper\"");
        if (p.punch != "upper" && p.target_position)
          r.error("target_position",
                  fmt::format("is the upper punch's height: a press with punch = \"{}\" needs a "
                              "'target_force' or 'target_pressure'",
                              p.punch));
        p.max_duration =
            r.quantity("max_duration", Dimension::time, Need::optional, Bounds::positive())
                .value_or(p.max_duration);
        if (!p.profile_table.empty() && !r.has("max_duration"))
          p.max_duration = p.profile_table.x_back();
        st.spec = std::move(p);
      } else if (*name == "hold") {
        HoldStage h;
        h.duration =
            r.quantity("duration", Dimension::time, Need::required, Bounds::positive()).value_or(0);
        h.pressure_control =
            choice<bool>(r, "control", {{"position", false}, {"pressure", true}}).value_or(false);
        const Need servo = h.pressure_control ? Need::required : Need::optional;
        h.pressure =
            r.quantity("pressure", Dimension::pressure, Need::optional, Bounds::positive());
        h.max_speed =
            r.quantity("max_speed", Dimension::velocity, servo, Bounds::positive()).value_or(0);
        h.response_time =
            r.quantity("response_time", Dimension::time, servo, Bounds::positive()).value_or(0);
        if (!h.pressure_control)
          for (const char* key : {"pressure", "max_speed", "response_time"})
            if (r.has(key))
              r.error(key,
                      "applies to a pressure-controlled hold only: add control = \"pressure\"");
        st.spec = h;
      } else if (*name == "release") {
        ReleaseStage rel;
        rel.velocity =
            r.quantity("velocity", Dimension::velocity, Need::required, Bounds::positive())
                .value_or(0);
        rel.unloaded_time =
            r.quantity("unloaded_time", Dimension::time, Need::optional, Bounds::positive())
                .value_or(rel.unloaded_time);
        rel.max_duration =
            r.quantity("max_duration", Dimension::time, Need::optional, Bounds::positive())
                .value_or(rel.max_duration);
        st.spec = rel;
      } else if (*name == "eject") {
        EjectStage e;
        e.velocity = r.quantity("velocity", Dimension::velocity, Need::required, Bounds::positive())
                         .value_or(0);
        // The upper punch only has to keep ahead of the rising compact.
        e.upper_velocity =
            r.quantity("upper_velocity", Dimension::velocity, Need::optional, Bounds::positive())
                .value_or(2.0 * e.velocity);
        // 0 until resolve_stop_deceleration(), which needs the gravity of [simulation].
        e.stop_deceleration = r.quantity("stop_deceleration", Dimension::acceleration,
                                         Need::optional, Bounds::positive())
                                  .value_or(0.0);
        st.spec = e;
      } else if (*name == "relax") {
        RelaxStage x;
        x.duration =
            r.quantity("duration", Dimension::time, Need::required, Bounds::positive()).value_or(0);
        st.spec = x;
      } else if (*name == "diametral") {
        DiametralStage test;
        test.velocity =
            r.quantity("velocity", Dimension::velocity, Need::required, Bounds::positive())
                .value_or(0);
        test.end_fraction = r.quantity("end_fraction", Dimension::dimensionless, Need::optional,
                                       Bounds{0.0, 1.0, true, true})
                                .value_or(test.end_fraction);
        test.max_strain = r.quantity("max_strain", Dimension::dimensionless, Need::optional,
                                     Bounds{0.0, 1.0, true, false})
                              .value_or(test.max_strain);
        test.platen_material = model_.die.punch_material;
        if (const auto m = r.string("platen_material", Need::optional))
          test.platen_material = material_index(r, "platen_material", *m).value_or(0);
        const std::size_t nm = model_.materials.size();
        if (!model_.model_of_pair.empty())
          for (const std::uint16_t pm : powder_materials())
            if (model_.model_of_pair[pm * nm + test.platen_material] < 0)
              missing_pair(r.line_of("platen_material"), r.full_key("platen_material"), pm,
                           test.platen_material);
        st.spec = test;
      } else if (*name == "unconfined") {
        UnconfinedStage u;
        u.velocity = r.quantity("velocity", Dimension::velocity, Need::required, Bounds::positive())
                         .value_or(0);
        u.end_fraction = r.quantity("end_fraction", Dimension::dimensionless, Need::optional,
                                    Bounds{0.0, 1.0, true, true})
                             .value_or(u.end_fraction);
        u.max_strain = r.quantity("max_strain", Dimension::dimensionless, Need::optional,
                                  Bounds{0.0, 1.0, true, false})
                           .value_or(u.max_strain);
        st.spec = u;
      } else if (*name == "tensile") {
        TensileStage ts;
        ts.velocity =
            r.quantity("velocity", Dimension::velocity, Need::required, Bounds::positive())
                .value_or(0);
        ts.end_fraction = r.quantity("end_fraction", Dimension::dimensionless, Need::optional,
                                     Bounds{0.0, 1.0, true, true})
                              .value_or(ts.end_fraction);
        ts.max_strain = r.quantity("max_strain", Dimension::dimensionless, Need::optional,
                                   Bounds{0.0, 1.0, true, false})
                            .value_or(ts.max_strain);
        ts.glue_depth =
            r.quantity("glue_depth", Dimension::length, Need::optional, Bounds::non_negative())
                .value_or(ts.glue_depth);
        st.spec = ts;
      } else {
        // The other keys of an unknown stage cannot be checked: report the stage name only.
        r.error("stage",
                fmt::format("unknown stage '{}'{}", *name, suggestion(*name, kStageNames)));
        continue;
      }
      r.finish();
      model_.stages.push_back(std::move(st));
    }
    if (model_.stages.empty() && diag_.ok())
      diag_.error(file_, array_line, "process", "the process needs at least one stage");
    const bool from_file = !model_.powder.packing_file.empty();
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      const Stage& st = model_.stages[s];
      const std::string key = fmt::format("process[{}].stage", s);
      if (st.name == "fill" && (s != 0 || from_file))
        diag_.error(file_, st.line, key,
                    from_file ? "the powder comes from 'packing_file': remove the fill stage"
                              : "'fill' must be the first stage");
    }
    if (!from_file && !model_.stages.empty() && model_.stages.front().name != "fill")
      diag_.error(file_, model_.stages.front().line, "process[0].stage",
                  "the first stage must be 'fill' (or give powder.packing_file)");
    resolve_fill_supply();
    check_box_stages();
    check_clump_support();
    check_stage_order();
    check_fill_fits();
    check_press_targets();
  }

  FillStage parse_fill(TableReader& r) {
    FillStage f;
    const std::string method = r.string("method", Need::optional).value_or("random");
    if (method == "ballistic")
      f.method = FillStage::Method::ballistic;
    else if (method == "pour")
      f.method = FillStage::Method::pour;
    else if (method != "random")
      r.error("method", fmt::format("unknown fill method '{}': expected \"random\", "
                                    "\"ballistic\" or \"pour\"{}",
                                    method, suggestion(method, {"random", "ballistic", "pour"})));
    const bool pour = f.method == FillStage::Method::pour;
    if (f.method == FillStage::Method::ballistic && r.has("packing_fraction"))
      r.error("packing_fraction", "a ballistic fill packs as densely as the spheres roll: "
                                  "remove packing_fraction");
    f.packing_fraction = r.quantity("packing_fraction", Dimension::dimensionless, Need::optional,
                                    Bounds{0.0, 0.55, true, false})
                             .value_or(f.packing_fraction);
    if (f.method == FillStage::Method::random && r.has("height"))
      r.error("height", "a random fill places a dilute cloud: fill to a height with method = "
                        "\"ballistic\" or \"pour\"");
    f.height = r.quantity("height", Dimension::length, Need::optional, Bounds::positive());
    const double d_max =
        model_.powder.classes.empty() ? model_.powder.diameter : largest_diameter(model_);
    if (!pour)
      for (const char* key : {"velocity", "layer_thickness", "until", "max_duration"})
        if (r.has(key)) r.error(key, fmt::format("'{}' is a key of method = \"pour\"", key));
    f.velocity = r.quantity("velocity", Dimension::velocity, Need::optional, Bounds::non_negative())
                     .value_or(0.0);
    f.layer_thickness =
        r.quantity("layer_thickness", Dimension::length, Need::optional, Bounds::positive())
            .value_or(5.0 * d_max);
    if (pour && f.layer_thickness < 2.0 * d_max)
      r.error("layer_thickness",
              fmt::format("a layer of {:g} m does not hold the largest particle (diameter {:g} m) "
                          "with room to spare: give at least twice its diameter",
                          f.layer_thickness, d_max));
    if (const toml::table* until = r.table("until", Need::optional)) {
      TableReader u(*until, r.full_key("until"), file_, diag_);
      f.kinetic_to_potential = u.quantity("kinetic_to_potential", Dimension::dimensionless,
                                          Need::required, Bounds::positive())
                                   .value_or(f.kinetic_to_potential);
      u.finish();
    }
    f.max_duration = r.quantity("max_duration", Dimension::time, Need::optional, Bounds::positive())
                         .value_or(f.max_duration);
    return f;
  }

  // Clumps are filled at random into the die; the ballistic and poured fills, the periodic box,
  // a packing file and the tensile test's glued layers are built for spheres.
  void check_clump_support() {
    if (model_.powder.clump.empty()) return;
    auto refuse = [&](int line, const std::string& key, const std::string& what) {
      diag_.error(file_, line, key,
                  fmt::format("{} is not available for clumps (powder.clump)", what));
    };
    if (!model_.powder.packing_file.empty())
      refuse(powder_line_, "powder.packing_file", "a packing file (its particles are spheres)");
    if (model_.die.periodic_box) refuse(powder_line_, "die.shape", "the periodic box");
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      const Stage& st = model_.stages[s];
      if (const auto* f = std::get_if<FillStage>(&st.spec);
          f && f->method != FillStage::Method::random)
        refuse(st.line, fmt::format("process[{}].method", s), "a ballistic or poured fill");
      if (st.name == "tensile")
        refuse(st.line, fmt::format("process[{}].stage", s), "the tensile test");
    }
  }

  // A periodic box has no die to eject from and no wall to take away: its process presses, holds
  // and releases.
  void check_box_stages() {
    if (!model_.die.periodic_box) return;
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      const std::string& n = model_.stages[s].name;
      if (n == "eject" || n == "relax" || n == "diametral" || n == "unconfined" || n == "tensile")
        diag_.error(file_, model_.stages[s].line, fmt::format("process[{}].stage", s),
                    fmt::format("'{}' needs the cylindrical die: a periodic box (die.shape) "
                                "has fill, settle, press, hold and release",
                                n));
    }
  }

  // A process must make sense as a sequence before it runs: a punch can only hold or release a
  // bed it pressed, a compact is ejected once the upper punch has let go of it, and the tests of
  // an ejected compact come after its ejection.
  void check_stage_order() {
    bool pressed = false, loaded = false, ejected = false;
    std::string broken;    // the test that broke the compact
    std::string last_load; // the stage that left the upper punch on the compact
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      const Stage& st = model_.stages[s];
      const std::string key = fmt::format("process[{}].stage", s);
      auto refuse = [&](const std::string& why) {
        diag_.error(file_, st.line, key, fmt::format("'{}' {}", st.name, why));
      };
      const std::string& n = st.name;
      if (ejected && (n == "press" || n == "hold" || n == "release" || n == "eject")) {
        refuse("comes after 'eject': the compact is out of the die");
        continue;
      }
      if (!broken.empty() && n != "settle") {
        refuse(fmt::format("comes after '{}': the compact is broken", broken));
        continue;
      }
      if (n == "press") {
        pressed = loaded = true;
        last_load = fmt::format("process[{}] ('press')", s);
      } else if (n == "hold") {
        if (!pressed) refuse("needs a 'press' before it: there is nothing to hold");
        if (!loaded) refuse("comes after a 'release': the punch no longer touches the compact");
        last_load = fmt::format("process[{}] ('hold')", s);
      } else if (n == "release") {
        if (!pressed) refuse("needs a 'press' before it: there is nothing to release");
        loaded = false;
      } else if (n == "eject") {
        if (!pressed)
          refuse("needs a 'press' (and a 'release') before it: there is no compact to eject");
        else if (loaded)
          refuse(fmt::format("needs a 'release' before it: the upper punch still rests on the "
                             "compact after {}",
                             last_load));
        ejected = true;
      } else if (n == "relax" || n == "diametral") {
        if (!ejected) refuse("needs an 'eject' before it: it tests the compact outside the die");
        if (n == "diametral") broken = n;
      } else if (n == "tensile") {
        if (ejected)
          refuse("comes after 'eject': the tensile test pulls the compact apart in the die");
        else if (!loaded)
          refuse("needs the punches on the compact: a 'press' or 'hold' just before it, without a "
                 "'release' (the particles touching the punches are glued to them)");
        broken = n;
      } else if (n == "unconfined") {
        if (ejected)
          refuse("comes after 'eject': it compresses the consolidated column standing on the "
                 "lower punch, in place of the die wall");
        else if (!pressed)
          refuse("needs a 'press' (the consolidation) and a 'release' before it");
        else if (loaded)
          refuse(fmt::format("needs a 'release' before it: the consolidation load is still on "
                             "the column after {}",
                             last_load));
        broken = n;
      }
    }
  }

  // A poured or deposited bed builds up under gravity (a pour's layers would wait forever).
  void check_pour_gravity() {
    if (model_.stages.empty() || norm2(model_.simulation.gravity) > 0) return;
    const auto* f = std::get_if<FillStage>(&model_.stages.front().spec);
    if (f && f->method != FillStage::Method::random)
      diag_.error(file_, model_.stages.front().line, "process[0].method",
                  fmt::format("a {} fill builds the bed under gravity, and simulation.gravity is "
                              "zero: give gravity or use method = \"random\"",
                              f->method == FillStage::Method::pour ? "poured" : "ballistic"));
  }

  // An ejection ends with the punch decelerating at half of gravity unless told otherwise.
  void resolve_stop_deceleration() {
    const double g = std::sqrt(norm2(model_.simulation.gravity));
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      auto* e = std::get_if<EjectStage>(&model_.stages[s].spec);
      if (!e || e->stop_deceleration > 0) continue;
      if (g > 0)
        e->stop_deceleration = 0.5 * g;
      else
        diag_.error(file_, model_.stages[s].line, fmt::format("process[{}].stop_deceleration", s),
                    "required key is missing: with no gravity, give the deceleration (m/s^2) "
                    "with which the lower punch comes to rest at the die top");
    }
  }

  // A target position below the height of the fully dense powder cannot be reached.
  void check_press_targets() {
    const Die& d = model_.die;
    if (d.area() <= 0 || model_.powder.classes.empty()) return;
    const double dense = powder::total_volume(model_.powder.classes) / d.area();
    for (std::size_t s = 0; s < model_.stages.size(); ++s) {
      const auto* p = std::get_if<PressStage>(&model_.stages[s].spec);
      if (!p || !p->target_position) continue;
      if (*p->target_position < d.lower_punch_z + dense)
        diag_.error(file_, model_.stages[s].line, fmt::format("process[{}].target_position", s),
                    fmt::format("{:.6g} m is below {:.6g} m, the height of the fully dense powder "
                                "(relative density 1) above the lower punch: the punch cannot "
                                "travel that far",
                                *p->target_position, d.lower_punch_z + dense));
    }
  }

  void check_fill_fits() {
    const Die& d = model_.die;
    if (model_.stages.empty() || model_.stages.front().name != "fill" || d.area() <= 0 ||
        model_.powder.classes.empty() || !diag_.ok())
      return;
    const auto& f = std::get<FillStage>(model_.stages.front().spec);
    const double r = 0.5 * largest_diameter(model_);
    const double solid = powder::total_volume(model_.powder.classes);
    const double top = d.upper_punch_z.value_or(d.height);
    if (d.periodic_box) {
      if (f.method != FillStage::Method::random)
        diag_.error(file_, model_.stages.front().line, "process[0].method",
                    "a periodic box is filled by method = \"random\" (the ballistic and poured "
                    "fills are built for the die)");
      const double height = solid / (f.packing_fraction * d.area()) + 2 * r;
      if (d.lower_punch_z + height > top)
        diag_.error(file_, model_.stages.front().line, "die.height",
                    fmt::format("the fill needs a box {:.4g} m high at packing_fraction {:g} (the "
                                "upper punch starts at {:.4g} m): make the box higher, the powder "
                                "smaller or packing_fraction larger",
                                height, f.packing_fraction, top));
      return;
    }
    const double inner = d.radius - r;
    if (inner <= 0) {
      diag_.error(
          file_, model_.stages.front().line, "die.radius",
          fmt::format("the largest particle (diameter {:g} m) does not fit in the die", 2 * r));
      return;
    }
    if (f.method != FillStage::Method::random) {
      // Ballistic and poured beds pack at about 0.55-0.6 and at least 0.5; a pour also needs
      // its layer above the bed.
      const double bed = f.height ? *f.height + 2 * r : solid / (0.5 * kPi * inner * inner) + 2 * r;
      const double need = bed + (f.method == FillStage::Method::pour ? f.layer_thickness : 0.0);
      if (d.lower_punch_z + need > top)
        diag_.error(file_, model_.stages.front().line, "die.height",
                    fmt::format("the {} fill needs {:.4g} m above the lower punch (the bed {}{}), "
                                "and the upper punch starts {:.4g} m above it: make the die higher "
                                "or the powder smaller",
                                f.method == FillStage::Method::pour ? "poured" : "ballistic", need,
                                f.height ? "to the fill height" : "at a solid fraction of 0.5",
                                f.method == FillStage::Method::pour ? ", plus the pour layer" : "",
                                top - d.lower_punch_z));
      return;
    }
    const double height = fill_volume(model_) / (f.packing_fraction * kPi * inner * inner) + 2 * r;
    if (height > top)
      diag_.error(file_, model_.stages.front().line, "die.height",
                  fmt::format("the fill needs a die {:.4g} m high at packing_fraction {:g} (the "
                              "upper punch starts at {:.4g} m): make the die higher, the powder "
                              "smaller or packing_fraction larger",
                              height, f.packing_fraction, top));
  }

  // [analysis] heckel_range / kawakita_range = [from, to]: fractions of the loading's peak
  // pressure.
  void parse_analysis(const toml::table& t) {
    TableReader r(t, "analysis", file_, diag_);
    auto range = [&](const char* key, double& from, double& to) {
      const toml::array* a = r.array(key, Need::optional);
      if (!a) return;
      double v[2] = {from, to};
      bool ok = a->size() == 2;
      for (std::size_t k = 0; ok && k < 2; ++k) {
        std::string err;
        const auto q = node_quantity((*a)[k], Dimension::dimensionless, err);
        if (q)
          v[k] = *q;
        else
          ok = false;
      }
      if (!ok || !(0.0 <= v[0] && v[0] < v[1] && v[1] <= 1.0)) {
        r.error(key,
                "expected [from, to]: fractions of the peak pressure with 0 <= from < to <= 1");
        return;
      }
      from = v[0], to = v[1];
    };
    range("heckel_range", model_.analysis.heckel_from, model_.analysis.heckel_to);
    range("kawakita_range", model_.analysis.kawakita_from, model_.analysis.kawakita_to);
    const Bounds bins{1.0, 1000.0, false, false};
    model_.analysis.profile_slices =
        static_cast<std::size_t>(r.integer("profile_slices", Need::optional, bins).value_or(10));
    model_.analysis.profile_rings =
        static_cast<std::size_t>(r.integer("profile_rings", Need::optional, bins).value_or(5));
    r.finish();
  }

  // [sweep] parameter = "process[N].KEY", values = [...] in KEY's unit.
  void parse_sweep(const toml::table& t) {
    TableReader r(t, "sweep", file_, diag_);
    Sweep sw;
    sw.line = r.line();
    const auto parameter = r.string("parameter", Need::required);
    const toml::array* values = r.array("values", Need::required);
    r.finish();
    if (!parameter || !values) return;
    std::size_t stage = 0;
    char key[64] = {};
    int used = 0;
    if (std::sscanf(parameter->c_str(), "process[%zu].%63[a-z_]%n", &stage, key, &used) != 2 ||
        used != static_cast<int>(parameter->size())) {
      r.error("parameter", fmt::format("expected \"process[N].KEY\" (N counted from 0, as in "
                                       "the messages of tamp check), got '{}'",
                                       *parameter));
      return;
    }
    sw.stage = stage;
    sw.key = key;
    if (stage >= model_.stages.size()) {
      r.error("parameter", fmt::format("the process has {} stages (process[0] to process[{}])",
                                       model_.stages.size(), model_.stages.size() - 1));
      return;
    }
    const Stage& st = model_.stages[stage];
    const bool press = st.name == "press", hold = st.name == "hold";
    Dimension dim = Dimension::pressure;
    if (press && (sw.key == "target_pressure" || sw.key == "target_force")) {
      const auto& p = std::get<PressStage>(st.spec);
      const bool has =
          sw.key == "target_pressure" ? p.target_pressure.has_value() : p.target_force.has_value();
      if (!has)
        r.error("parameter",
                fmt::format("process[{}] has no '{}' to sweep: give the press one", stage, sw.key));
      if (sw.key == "target_force") dim = Dimension::force;
    } else if (hold && sw.key == "pressure") {
      if (!std::get<HoldStage>(st.spec).pressure_control)
        r.error("parameter", fmt::format("process[{}] is a position-controlled hold: only a "
                                         "pressure-controlled hold has a 'pressure' to sweep",
                                         stage));
    } else {
      r.error("parameter", fmt::format("'{}' of a '{}' stage cannot be swept: the sweepable "
                                       "parameters are a press's target_pressure or "
                                       "target_force and a pressure hold's pressure",
                                       sw.key, st.name));
      return;
    }
    std::size_t k = 0;
    for (const auto& v : *values) {
      std::string err;
      const auto q = node_quantity(v, dim, err);
      if (!q || !(*q > 0))
        diag_.error(file_, static_cast<int>(v.source().begin.line),
                    fmt::format("sweep.values[{}]", k), err.empty() ? "must be > 0" : err);
      else
        sw.values.push_back(*q);
      ++k;
    }
    if (values->empty()) r.error("values", "the sweep needs at least one value");
    model_.sweep = std::move(sw);
  }

  void parse_contact_test(const toml::table& t) {
    TableReader r(t, "contact_test", file_, diag_);
    ContactTest c;
    c.line = r.line();
    if (const toml::array* pair = r.array("pair", Need::required)) {
      if (pair->size() != 2 || !(*pair)[0].is_string() || !(*pair)[1].is_string()) {
        r.error("pair", "expected two material names");
      } else {
        c.a = material_index(r, "pair", *(*pair)[0].value<std::string>()).value_or(0);
        c.b = material_index(r, "pair", *(*pair)[1].value<std::string>()).value_or(0);
        if (diag_.ok() && model_.model_of_pair[c.a * model_.materials.size() + c.b] < 0)
          r.error("pair", "no [[contacts]] entry for this pair");
      }
    }
    const std::string geometry = r.string("geometry", Need::optional).value_or("sphere-sphere");
    if (geometry == "sphere-wall")
      c.wall = true;
    else if (geometry != "sphere-sphere")
      r.error("geometry",
              fmt::format("expected 'sphere-sphere' or 'sphere-wall', got '{}'", geometry));
    c.diameter = r.quantity("diameter", Dimension::length, Need::optional, Bounds::positive())
                     .value_or(powder_diameter() > 0 ? powder_diameter() : 1e-3);
    c.dt = r.quantity("time_step", Dimension::time, Need::optional, Bounds::positive())
               .value_or(model_.simulation.dt);
    c.tangential_rate =
        r.quantity("tangential_rate", Dimension::velocity, Need::optional, Bounds::any())
            .value_or(0.0);
    const toml::array* path = r.array("path", Need::optional);
    if (const toml::table* col = r.table("collision", Need::optional)) {
      TableReader cr(*col, "contact_test.collision", file_, diag_);
      c.collision = cr.quantity("speed", Dimension::velocity, Need::required, Bounds::positive());
      cr.finish();
    }
    if (path)
      each_table(*path, "contact_test.path", "expected { overlap = ..., rate = ... }",
                 [&](TableReader& sr) {
                   ContactTest::Segment s;
                   s.overlap =
                       sr.quantity("overlap", Dimension::length, Need::required, Bounds::any())
                           .value_or(0);
                   s.rate =
                       sr.quantity("rate", Dimension::velocity, Need::required, Bounds::positive())
                           .value_or(1);
                   c.path.push_back(s);
                 });
    if (c.path.empty() == !c.collision)
      r.error("path",
              "give either a 'path' of { overlap, rate } targets or a 'collision' = { speed }");
    r.finish();
    model_.contact_test = c;
  }

  void parse_output(const toml::table* t) {
    Output& o = model_.output;
    const std::string stem = std::filesystem::path(file_).stem().string();
    o.dir = "out/" + stem;
    o.every = 1e-4;
    if (t) {
      TableReader r(*t, "output", file_, diag_);
      o.dir = r.string("dir", Need::optional).value_or(o.dir);
      o.every = r.quantity("every", Dimension::time, Need::optional, Bounds::positive())
                    .value_or(o.every);
      o.snapshot_every =
          r.quantity("snapshot_every", Dimension::time, Need::optional, Bounds::non_negative())
              .value_or(0.0);
      o.contact_network = r.boolean("contact_network", Need::optional).value_or(true);
      o.packing = r.boolean("packing", Need::optional).value_or(false);
      // The packing file holds spheres of one material: the reader gives each the powder's.
      if (o.packing && (model_.powder.components > 0 || !model_.powder.clump.empty()))
        r.error("packing", "a packing file holds spheres of one material; this powder is a "
                           "mixture or of clumps");
      o.checkpoint_every =
          r.quantity("checkpoint_every", Dimension::time, Need::optional, Bounds::non_negative())
              .value_or(o.checkpoint_every);
      o.checkpoint_wall_interval = r.quantity("checkpoint_wall_interval", Dimension::time,
                                              Need::optional, Bounds::non_negative())
                                       .value_or(o.checkpoint_wall_interval);
      r.finish();
    }
  }

  void parse_simulation(const toml::table* t) {
    Simulation& s = model_.simulation;
    std::optional<double> dt;
    int dt_line = 0;
    if (t) {
      TableReader r(*t, "simulation", file_, diag_);
      s.seed = static_cast<std::uint64_t>(
          r.integer("seed", Need::optional, Bounds::non_negative()).value_or(1));
      if (r.has("time_step")) {
        dt_line = r.line_of("time_step");
        const toml::node* n = t->get("time_step");
        if (n->is_string() && n->value<std::string>() == "auto") {
          r.allow("time_step");
        } else {
          dt = r.quantity("time_step", Dimension::time, Need::optional, Bounds::positive());
          if (!dt) s.dt_auto = false; // the error is reported; keep going
        }
      }
      s.rayleigh_fraction = r.quantity("rayleigh_fraction", Dimension::dimensionless,
                                       Need::optional, Bounds{0.0, 1.0, true, false})
                                .value_or(s.rayleigh_fraction);
      s.threads =
          static_cast<int>(r.integer("threads", Need::optional, Bounds{0, 1024}).value_or(0));
      s.adapt_threads = r.boolean("adapt_threads", Need::optional).value_or(true);
      if (const toml::array* g = r.array("gravity", Need::optional)) {
        if (g->size() != 3) {
          r.error("gravity", "expected three accelerations [gx, gy, gz] in m/s^2");
        } else {
          double c[3];
          bool ok = true;
          for (std::size_t k = 0; k < 3; ++k) {
            std::string err;
            const auto v = node_quantity((*g)[k], Dimension::acceleration, err);
            if (!v)
              r.error("gravity", err), ok = false;
            else
              c[k] = *v;
          }
          if (ok) s.gravity = {c[0], c[1], c[2]};
        }
      }
      s.skin =
          r.quantity("skin", Dimension::length, Need::optional, Bounds::positive()).value_or(0.0);
      s.unsafe_time_step = r.boolean("unsafe_time_step", Need::optional).value_or(false);
      s.allow_lost_particles = r.boolean("allow_lost_particles", Need::optional).value_or(false);
      s.max_overlap = r.quantity("max_overlap", Dimension::dimensionless, Need::optional,
                                 Bounds{0.0, 2.0, true, false})
                          .value_or(s.max_overlap);
      s.max_speed = r.quantity("max_speed", Dimension::velocity, Need::optional, Bounds::positive())
                        .value_or(s.max_speed);
      s.mass_scaling = r.quantity("mass_scaling", Dimension::dimensionless, Need::optional,
                                  Bounds{1.0, 1e15, false, false})
                           .value_or(1.0);
      s.velocity_cap =
          r.quantity("velocity_cap", Dimension::velocity, Need::optional, Bounds::positive())
              .value_or(0.0);
      if (s.velocity_cap > 0 && s.velocity_cap >= s.max_speed)
        r.error("velocity_cap", fmt::format("{:g} m/s is not below max_speed = {:g} m/s, the speed "
                                            "that stops the run as an instability",
                                            s.velocity_cap, s.max_speed));
      r.finish();
      if (s.mass_scaling > 1.0)
        for (const auto& st : model_.stages)
          if (st.name == "settle" || st.name == "eject") {
            model_.warnings.push_back(fmt::format(
                "mass_scaling = {:g} slows every motion under gravity by that factor (gravity "
                "pulls on the real mass): the '{}' stage will take that much longer",
                s.mass_scaling, st.name));
            break;
          }
      if (s.velocity_cap > 0)
        model_.warnings.push_back(fmt::format(
            "velocity_cap = {:g} m/s removes momentum from faster particles: check the "
            "velocity_capped column of timeseries.csv stays near 0 where results are read",
            s.velocity_cap));
    }
    if (!diag_.ok()) return;
    const double r = 0.5 * powder_diameter();
    const bool skin_given = s.skin > 0.0;
    if (!skin_given) s.skin = 0.2 * r;
    // A cohesive contact must stay in the neighbour list while it is stretched: skin > 2 x range.
    double range = 0.0;
    for (const auto& cm : model_.models) range = std::max({range, cm.range(0.5 * r), cm.range(r)});
    if (s.skin < 2.0 * range) {
      if (skin_given)
        diag_.error(
            file_, 0, "simulation.skin",
            fmt::format("the skin {:g} m is shorter than twice the reach of a cohesive contact "
                        "(JKR separation, Storakers bond cutoff) "
                        "{:g} m: cohesive contacts would be lost",
                        s.skin, range));
      else
        s.skin = 2.0 * range;
    }
    // The time step: a fraction of the Rayleigh time, and below every law's critical step at a
    // strongly compacted overlap.
    // Every powder material at the smallest size: the lightest, stiffest contact sets it.
    const std::size_t nm = model_.materials.size();
    auto law = [&](std::uint16_t a, std::uint16_t b) -> const contact::ContactModel& {
      return model_.models[static_cast<std::size_t>(model_.model_of_pair[a * nm + b])];
    };
    double t_r = std::numeric_limits<double>::infinity();
    double dt_crit = t_r;
    const auto materials = powder_materials();
    const double scale = s.mass_scaling; // the dynamics see the scaled masses
    for (const std::uint16_t a : materials) {
      contact::ElasticMaterial scaled = model_.materials[a].elastic;
      scaled.density *= scale;
      t_r = std::min(t_r, contact::rayleigh_time(r, scaled));
      const double m = scaled.density * (4.0 / 3.0) * kPi * r * r * r;
      for (const std::uint16_t b : materials) {
        const double mb =
            scale * model_.materials[b].elastic.density * (4.0 / 3.0) * kPi * r * r * r;
        dt_crit = std::min(dt_crit, law(a, b).critical_dt(m * mb / (m + mb), 0.5 * r,
                                                          kReferenceOverlap * 0.5 * r));
      }
      for (const std::uint16_t wall : {model_.die.wall_material, model_.die.punch_material})
        dt_crit = std::min(dt_crit, law(a, wall).critical_dt(m, r, kReferenceOverlap * r));
    }
    if (dt) {
      s.dt = *dt;
      s.dt_auto = false;
      if (s.dt > t_r || s.dt > 0.5 * dt_crit) {
        const std::string why = fmt::format(
            "time step {:g} s is above the stability limit {:g} s (Rayleigh time {:g} s; half the "
            "critical step 2 sqrt(m*/k) {:g} s at overlap {:g} R*)",
            s.dt, std::min(t_r, 0.5 * dt_crit), t_r, 0.5 * dt_crit, kReferenceOverlap);
        if (s.unsafe_time_step)
          model_.warnings.push_back(why + ": accepted because simulation.unsafe_time_step = true");
        else
          diag_.error(file_, dt_line, "simulation.time_step",
                      why + " (set simulation.unsafe_time_step = true to run anyway)");
      }
    } else {
      s.dt = std::min(s.rayleigh_fraction * t_r, 0.2 * dt_crit);
    }
  }

  // The smallest particle sets the time step and the skin.
  double powder_diameter() const {
    const Powder& p = model_.powder;
    if (p.packing.empty()) {
      double d = p.diameter;
      if (!p.classes.empty()) {
        d = p.classes.front().diameter; // a mixture's classes are not sorted
        for (const auto& c : p.classes) d = std::min(d, c.diameter);
      }
      // A clump's smallest sphere (its member's mass stands in for the body's, which is larger:
      // the step is on the safe side).
      const auto& members = p.clump_shape.diameters;
      if (!members.empty()) d *= *std::min_element(members.begin(), members.end());
      return d;
    }
    double d = p.packing.front().diameter;
    for (const auto& q : p.packing) d = std::min(d, q.diameter);
    return d;
  }

  const toml::table& root_;
  std::string file_, base_dir_;
  Diagnostics diag_;
  Model model_;
  int powder_line_ = 0; // of [powder], for errors found once the process is known
};

} // namespace

Model parse_case(std::string_view text, const std::string& name, const std::string& base_dir,
                 const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    Diagnostics d;
    d.error(name, static_cast<int>(e.source().begin.line), "",
            fmt::format("TOML syntax error: {}", e.description()));
    throw InputError(d);
  }
  std::vector<std::pair<std::string, std::string>> origins;
  if (!overrides.empty()) {
    Diagnostics d;
    origins = apply_overrides(root, overrides, name, d);
    if (!d.ok()) throw InputError(d);
  }
  Model m = CaseParser(root, name, base_dir, origins).parse();
  m.overrides = overrides;
  return m;
}

Model load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostics d;
    d.error(path, 0, "", "cannot open the case file (does it exist?)");
    throw InputError(d);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    Diagnostics d;
    d.error(path, 0, "", "the case file is empty");
    throw InputError(d);
  }
  Model m = parse_case(text, path, std::filesystem::path(path).parent_path().string(), overrides);
  // A checkpoint belongs to one case: the file's text and the overrides given with it.
  std::string identity = text;
  for (const auto& o : overrides) identity += "\n--set " + o;
  m.source_hash = fnv1a(identity.data(), identity.size());
  return m;
}

double particle_mass(const Model& model) {
  const auto& c = model.powder.classes;
  const double r = 0.5 * (c.empty() ? model.powder.diameter : c.front().diameter);
  const double rho =
      c.empty() ? model.materials[model.powder.material].elastic.density : c.front().density;
  const double factor = c.empty() ? 1.0 : c.front().volume_factor; // a clump's volume
  return rho * (4.0 / 3.0) * kPi * r * r * r * factor;
}

double powder_mass(const Model& model) {
  return powder::total_mass(model.powder.classes);
}

double fill_volume(const Model& model) {
  const double solid = powder::total_volume(model.powder.classes);
  const auto& p = model.powder;
  if (p.clump.empty()) return solid;
  const double bounding = 2.0 * p.clump_shape.bounding_radius;
  return solid * bounding * bounding * bounding / p.clump_shape.volume_factor();
}

std::int64_t particle_count(const Model& model) {
  if (!model.powder.packing.empty()) return static_cast<std::int64_t>(model.powder.packing.size());
  return powder::total_count(model.powder.classes);
}

double largest_diameter(const Model& model) {
  const auto& c = model.powder.classes;
  double d = c.empty() ? model.powder.diameter : 0.0;
  for (const auto& k : c) d = std::max(d, k.diameter); // a mixture's classes are not sorted
  // A clump's extent: the diameter of its bounding sphere about the centroid.
  if (!model.powder.clump.empty()) d *= 2.0 * model.powder.clump_shape.bounding_radius;
  return d;
}

std::string describe_law(const contact::Law& law) {
  struct Printer {
    std::string operator()(const contact::HertzMindlin::Params& p) const {
      return fmt::format(
          "tangential = \"mindlin\"\nclip_tensile = {}\n# derived: E* = {:.6g} Pa, G* = "
          "{:.6g} Pa, |beta| = {:.6g}\n\n",
          p.clip_tensile, p.e_eff, p.g_eff, p.beta);
    }
    std::string operator()(const contact::Luding::Params& p) const {
      return fmt::format(
          "tangential = \"linear\"\nluding = {{ k1 = {:g}, k2_max = {:g}, kc = {:g}, "
          "phi_f = {:g}, f0 = {:g}, kt_ratio = {:g}, damping = \"{}\" }}\n"
          "# derived: |beta| = {:.6g}\n\n",
          p.k1, p.k2_max, p.kc, p.phi_f, p.f0, p.kt_ratio,
          p.damping == contact::DampingStiffness::k1 ? "k1" : "branch", p.beta);
    }
    std::string operator()(const contact::Jkr::Params& p) const {
      return fmt::format(
          "tangential = \"mindlin\"\njkr = {{ surface_energy = {:g}, friction_limit = "
          "\"{}\" }}\n# derived: E* = {:.6g} Pa, G* = {:.6g} Pa, |beta| = {:.6g}\n\n",
          p.gamma, p.friction_limit == contact::JkrFrictionLimit::edem ? "edem" : "lammps", p.e_eff,
          p.g_eff, p.beta);
    }
    std::string operator()(const contact::Eepa::Params& p) const {
      return fmt::format(
          "tangential = \"linear\"\neepa = {{ slope_exponent = {:g}, tensile_exponent = {:g}, "
          "plasticity_ratio = {:g}, pull_off_force = {:g}, loading_stiffness = {}, surface_energy "
          "= "
          "{:g}, adhesive_stiffness = {:g}, tangential_stiffness_multiplier = {:g}, damping = "
          "\"{}\" }}\n# derived: E* = {:.6g} Pa, k2 = k1/(1 - plasticity_ratio), |beta| = "
          "{:.6g}\n\n",
          p.n, p.chi, p.lambda_p, p.f0,
          p.k1 > 0 ? fmt::format("{:g}", p.k1) : std::string("\"(4/3) E* R*^(2-n)\""),
          p.surface_energy, p.k_adh, p.mt,
          p.damping == contact::EepaDamping::tangent ? "tangent" : "virgin", p.e_eff, p.beta);
    }
    std::string operator()(const contact::SoEquilibrium::Params& p) const {
      return fmt::format(
          "tangential = \"mindlin\"\nso_equilibrium = {{ mode = \"{}\", update = \"{}\", "
          "relaxation_time = {:g}, area_factor = {:g}, spring_factor = {:g}, consolidation_limit "
          "= {:g}, roughness_factor = {:g}, tension_friction = \"{}\" }}\n# derived: E* = {:.6g} "
          "Pa, G* = {:.6g} Pa, hardness min(H_i, H_j) = {:.6g} Pa, fusion bonds: {}, |beta| = "
          "{:.6g}\n\n",
          p.mode == contact::SoMode::plastic ? "plastic" : "viscoelastic",
          p.update == contact::SoUpdate::exponential ? "exponential" : "explicit", p.t_rel,
          p.c_area, p.c_spring, p.h_lim, p.roughness,
          p.tension_friction == contact::SoTensionFriction::literal ? "literal" : "none", p.e_eff,
          p.g_eff, p.hardness, p.fusion ? "yes" : "no", p.beta);
    }
    std::string operator()(const contact::Storakers::Params& p) const {
      return fmt::format(
          "tangential = \"mindlin\"\nstorakers = {{ hardening_exponent = {:g}, "
          "bond_strength_ratio = {:g}, bond_length = {:g}, bond_cutoff = {:g}, bond_function = "
          "\"{}\", bond_pressure = \"{}\", bond_area = \"{}\" }}\n# derived: E* = {:.6g} Pa, "
          "reference stress = {:.6g} Pa, c^2 = {:.6g}, delta_e/R* = {:.6g}, |beta| = {:.6g}\n\n",
          p.alpha, p.bond_ratio, p.bond_length, p.bond_cutoff,
          p.bond_function == contact::BondFunction::universal ? "universal" : "exponential",
          p.bond_pressure == contact::BondPressure::branch ? "branch" : "history_max",
          p.bond_area == contact::BondArea::effective_radius ? "effective_radius" : "contact",
          p.e_eff, p.sigma_ref, p.c2, p.delta_e_ratio, p.beta);
    }
    std::string operator()(const contact::Tabulated::Params& p) const {
      return fmt::format(
          "tangential = \"stick_slip\"\ntabulated = {{ table = \"{}\", table_radius = {:g}, "
          "tangential_stiffness = {:g}, pressure_factor = {:g} }}\n# derived: {} table rows up "
          "to overlap {:g} m, E* = {:.6g} Pa, p0 = {:.6g} Pa; the table's mean contact pressure "
          "F/(pi a^2) at its last row is {:.4g} p0 (Mesarovic-Johnson assumes 1)\n\n",
          p.table->source, p.table->table_radius, p.kt, p.pressure_factor, p.table->overlap.size(),
          p.table->overlap.empty() ? 0.0 : p.table->overlap.back(), p.e_eff, p.contact_pressure,
          p.table->radius.empty() || p.table->radius.back() <= 0.0
              ? 0.0
              : p.table->force.back() /
                    (M_PI * p.table->radius.back() * p.table->radius.back() * p.contact_pressure));
    }
  };
  return std::visit(Printer{}, law);
}

std::string describe(const Model& m) {
  std::string o;
  o += fmt::format("# resolved case: {} (SI units, defaults filled in)\n", m.source);
  const auto& s = m.simulation;
  o +=
      fmt::format("[simulation]\nseed = {}\ntime_step = {:.6g}  # {}\nthreads = {}\n", s.seed, s.dt,
                  s.dt_auto ? fmt::format("auto: min({} x Rayleigh time, 0.2 x critical step)",
                                          s.rayleigh_fraction)
                            : "given",
                  s.threads == 0 ? std::string("0  # all available") : std::to_string(s.threads));
  o += fmt::format("adapt_threads = {}  # {}\n", s.adapt_threads,
                   s.adapt_threads ? "the fastest count up to threads, measured"
                                   : "threads exactly");
  o += fmt::format("gravity = [{:g}, {:g}, {:g}]\nskin = {:.6g}\n", s.gravity.x, s.gravity.y,
                   s.gravity.z, s.skin);
  o += fmt::format("unsafe_time_step = {}\nmax_overlap = {:g}  # of R*\nmax_speed = {:g}\n"
                   "allow_lost_particles = {}\nmass_scaling = {:g}\n",
                   s.unsafe_time_step, s.max_overlap, s.max_speed, s.allow_lost_particles,
                   s.mass_scaling);
  o += s.velocity_cap > 0 ? fmt::format("velocity_cap = {:g}\n\n", s.velocity_cap)
                          : "# velocity_cap: none\n\n";
  for (const auto& mat : m.materials) {
    o += fmt::format(
        "[materials.{}]\ndensity = {:g}\nyoungs_modulus = {:g}\npoisson_ratio = {:g}\n", mat.name,
        mat.elastic.density, mat.elastic.youngs_modulus, mat.elastic.poisson_ratio);
    if (mat.hardness) o += fmt::format("hardness = {:g}\n", *mat.hardness);
    if (mat.yield_stress) o += fmt::format("yield_stress = {:g}\n", *mat.yield_stress);
    if (mat.fuses) o += "fuses = true\n";
    o += "\n";
  }
  for (std::size_t k = 0; k < m.pairs.size(); ++k) {
    const auto& cp = m.pairs[k];
    // The tabulated law has no restitution (the key is refused).
    const std::string restitution =
        cp.normal == "tabulated" ? "" : fmt::format("restitution = {:g}\n", cp.restitution);
    o += fmt::format("[[contacts]]\npair = [\"{}\", \"{}\"]\nnormal = \"{}\"\n{}"
                     "friction = {:g}\nrolling_friction = {:g}\ncoulomb_limit = \"{}\"\n",
                     m.materials[cp.a].name, m.materials[cp.b].name, cp.normal, restitution,
                     cp.friction, cp.rolling_friction,
                     cp.coulomb_limit == contact::CoulombLimit::total ? "total" : "spring");
    o += describe_law(m.models[k].law);
  }
  const auto& p = m.powder;
  if (p.components > 0) {
    // Per component: its mass share and number fractions of the resolved counts.
    o += fmt::format("[powder]\ncount = {}  # total {:.6g} kg\n\n", particle_count(m),
                     powder_mass(m));
    const double total = powder::total_mass(p.classes);
    std::vector<std::uint16_t> order;
    for (const auto& c : p.classes)
      if (std::find(order.begin(), order.end(), c.material) == order.end())
        order.push_back(c.material);
    for (const std::uint16_t mat : order) {
      std::vector<powder::SizeClass> own;
      for (const auto& c : p.classes)
        if (c.material == mat) own.push_back(c);
      const double n = static_cast<double>(powder::total_count(own));
      o += fmt::format("[[powder.components]]\nmaterial = \"{}\"\nmass_fraction = {:.17g}  # asked "
                       "{:.4g}\nfraction_basis = \"number\"\nsize_classes = [\n",
                       m.materials[mat].name, powder::total_mass(own) / total, [&] {
                         double w = 0.0;
                         for (const auto& c : own) w += c.mass_fraction;
                         return w;
                       }());
      for (const auto& c : own)
        o += fmt::format("  {{ diameter = {:.17g}, fraction = {:.17g} }},  # {} particles\n",
                         c.diameter, static_cast<double>(c.count) / n, c.count);
      o += "]\n\n";
    }
  } else {
    o += fmt::format("[powder]\nmaterial = \"{}\"\n", m.materials[p.material].name);
  }
  if (p.components > 0) {
  } else if (!p.packing_file.empty())
    o += fmt::format("packing_file = \"{}\"\n\n", p.packing_file);
  else if (p.classes.size() == 1)
    o += fmt::format("diameter = {:g}\ncount = {}  # particle mass {:.6g} kg, total {:.6g} kg\n\n",
                     p.classes.front().diameter, particle_count(m), particle_mass(m),
                     powder_mass(m));
  else {
    // Number fractions of the resolved counts: re-reading this gives the same particles.
    const double n = static_cast<double>(particle_count(m));
    o += "fraction_basis = \"number\"\nsize_classes = [\n";
    const double volume = powder::total_volume(p.classes);
    for (const auto& c : p.classes)
      o += fmt::format("  {{ diameter = {:.17g}, fraction = {:.17g} }},  # {} particles, mass "
                       "fraction {:.4g} (asked {:.4g})\n",
                       c.diameter, static_cast<double>(c.count) / n, c.count,
                       static_cast<double>(c.count) * M_PI / 6.0 * c.diameter * c.diameter *
                           c.diameter * c.volume_factor / volume,
                       c.mass_fraction);
    o += fmt::format("]\ncount = {}  # total {:.6g} kg\n\n", particle_count(m), powder_mass(m));
  }
  if (!p.clump.empty()) {
    o.pop_back(); // the clump's spheres belong to [powder]
    o += fmt::format("# clump: volume {:.6g} d^3, principal moments {:.6g} {:.6g} {:.6g} rho d^5\n"
                     "clump = [\n",
                     p.clump_shape.volume, p.clump_shape.inertia.x, p.clump_shape.inertia.y,
                     p.clump_shape.inertia.z);
    for (const auto& q : p.clump)
      o += fmt::format("  {{ x = {:.17g}, y = {:.17g}, z = {:.17g}, diameter = {:.17g} }},\n",
                       q.centre.x, q.centre.y, q.centre.z, q.diameter);
    o += "]\n\n";
  }
  const auto& d = m.die;
  o += d.periodic_box
           ? fmt::format("[die]\nshape = \"periodic_box\"\nwidth_x = {:g}\nwidth_y = {:g}\n",
                         d.width_x, d.width_y)
           : fmt::format("[die]\nradius = {:g}\n", d.radius);
  o += fmt::format("height = {:g}\nmaterial = \"{}\"\npunch_material = "
                   "\"{}\"\nupper_punch_start = {:g}\n\n",
                   d.height, m.materials[d.wall_material].name, m.materials[d.punch_material].name,
                   d.upper_punch_z.value_or(d.height));
  for (const auto& st : m.stages) {
    o += fmt::format("[[process]]\nstage = \"{}\"\n", st.name);
    std::visit(
        [&](const auto& spec) {
          using T = std::decay_t<decltype(spec)>;
          if constexpr (std::is_same_v<T, FillStage>) {
            using M = FillStage::Method;
            o += fmt::format("method = \"{}\"\n", spec.method == M::random      ? "random"
                                                  : spec.method == M::ballistic ? "ballistic"
                                                                                : "pour");
            if (spec.method != M::ballistic)
              o += fmt::format("packing_fraction = {:g}\n", spec.packing_fraction);
            if (spec.height) o += fmt::format("height = {:g}\n", *spec.height);
            if (spec.method == M::pour)
              o += fmt::format("velocity = {:g}\nlayer_thickness = {:g}\nuntil = {{ "
                               "kinetic_to_potential = {:g} }}\nmax_duration = {:g}\n",
                               spec.velocity, spec.layer_thickness, spec.kinetic_to_potential,
                               spec.max_duration);
          }
          if constexpr (std::is_same_v<T, SettleStage>)
            o += fmt::format("until = {{ kinetic_to_potential = {:g} }}\nmax_duration = "
                             "{:g}\ncheck_interval = {:g}\n",
                             spec.kinetic_to_potential, spec.max_duration, spec.check_interval);
          if constexpr (std::is_same_v<T, PressStage>) {
            o += fmt::format("punch = \"{}\"\n", spec.punch);
            if (spec.velocity) o += fmt::format("velocity = {:g}\n", *spec.velocity);
            if (!spec.profile.empty())
              o += fmt::format("profile = \"{}\"  # {} points\n", spec.profile,
                               spec.profile_table.x().size());
            if (spec.target_position)
              o += fmt::format("target_position = {:g}\n", *spec.target_position);
            if (spec.target_force) o += fmt::format("target_force = {:g}\n", *spec.target_force);
            if (spec.target_pressure)
              o += fmt::format("target_pressure = {:g}\n", *spec.target_pressure);
            o += fmt::format("start_gap = {:g}\nmax_duration = {:g}\n", spec.start_gap,
                             spec.max_duration);
            if (spec.servo_response_time)
              o += fmt::format("servo_response_time = {:g}\n", *spec.servo_response_time);
          }
          if constexpr (std::is_same_v<T, HoldStage>) {
            o += fmt::format("duration = {:g}\n", spec.duration);
            if (spec.pressure_control) {
              o += fmt::format("control = \"pressure\"\nmax_speed = {:g}\nresponse_time = {:g}\n",
                               spec.max_speed, spec.response_time);
              o += spec.pressure ? fmt::format("pressure = {:g}\n", *spec.pressure)
                                 : "# pressure: the punch pressure at the start of the hold\n";
            }
          }
          if constexpr (std::is_same_v<T, ReleaseStage>)
            o += fmt::format("velocity = {:g}\nunloaded_time = {:g}\nmax_duration = {:g}\n",
                             spec.velocity, spec.unloaded_time, spec.max_duration);
          if constexpr (std::is_same_v<T, EjectStage>)
            o += fmt::format("velocity = {:g}\nupper_velocity = {:g}\nstop_deceleration = {:g}\n",
                             spec.velocity, spec.upper_velocity, spec.stop_deceleration);
          if constexpr (std::is_same_v<T, RelaxStage>)
            o += fmt::format("duration = {:g}\n", spec.duration);
          if constexpr (std::is_same_v<T, TensileStage>)
            o += fmt::format("velocity = {:g}\nend_fraction = {:g}\nmax_strain = {:g}\n",
                             spec.velocity, spec.end_fraction, spec.max_strain);
          if constexpr (std::is_same_v<T, UnconfinedStage>)
            o += fmt::format("velocity = {:g}\nend_fraction = {:g}\nmax_strain = {:g}\n",
                             spec.velocity, spec.end_fraction, spec.max_strain);
          if constexpr (std::is_same_v<T, DiametralStage>)
            o += fmt::format("velocity = {:g}\nend_fraction = {:g}\nmax_strain = {:g}\n"
                             "platen_material = \"{}\"\n",
                             spec.velocity, spec.end_fraction, spec.max_strain,
                             m.materials[spec.platen_material].name);
        },
        st.spec);
    o += "\n";
  }
  if (m.sweep) {
    o += fmt::format("[sweep]\nparameter = \"process[{}].{}\"\nvalues = [", m.sweep->stage,
                     m.sweep->key);
    for (std::size_t k = 0; k < m.sweep->values.size(); ++k)
      o += fmt::format("{}{:g}", k ? ", " : "", m.sweep->values[k]);
    o += "]\n\n";
  }
  o += fmt::format("[analysis]  # fractions of the loading's peak pressure\nheckel_range = [{:g}, "
                   "{:g}]\nkawakita_range = [{:g}, {:g}]\nprofile_slices = {}\nprofile_rings = "
                   "{}\n\n",
                   m.analysis.heckel_from, m.analysis.heckel_to, m.analysis.kawakita_from,
                   m.analysis.kawakita_to, m.analysis.profile_slices, m.analysis.profile_rings);
  o += fmt::format("[output]\ndir = \"{}\"\nevery = {:g}\nsnapshot_every = {:g}\n"
                   "contact_network = {}\npacking = {}\ncheckpoint_every = "
                   "{:g}\ncheckpoint_wall_interval = {:g}\n",
                   m.output.dir, m.output.every, m.output.snapshot_every, m.output.contact_network,
                   m.output.packing, m.output.checkpoint_every, m.output.checkpoint_wall_interval);
  return o;
}

Model sweep_point(const Model& model, std::size_t k) {
  Model m = model;
  const Sweep& sw = *model.sweep;
  const double v = sw.values.at(k);
  std::visit(
      [&](auto& spec) {
        using T = std::decay_t<decltype(spec)>;
        if constexpr (std::is_same_v<T, PressStage>) {
          if (sw.key == "target_pressure") spec.target_pressure = v;
          if (sw.key == "target_force") spec.target_force = v;
        }
        if constexpr (std::is_same_v<T, HoldStage>) spec.pressure = v;
      },
      m.stages.at(sw.stage).spec);
  m.sweep.reset();
  return m;
}

} // namespace tamp::io
