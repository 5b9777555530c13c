#pragma once
// Particle size distributions as discrete size classes: given classes (seed 002's ten sieve
// classes), a lognormal, or a cumulative curve as a particle sizer exports it, all reduce to
// classes with number and mass fractions, and then to an integer count per class.
//
// Number and mass (= volume, one density) bases: a class of diameter d_k holding a number fraction
// q0_k holds the mass fraction q3_k = q0_k d_k^3 / sum_j q0_j d_j^3, and back
// q0_k = (q3_k/d_k^3) / sum_j (q3_j/d_j^3).
#include <cstdint>
#include <string>
#include <vector>

namespace tamp::powder {

enum class Basis { number, mass };

struct SizeClass {
  double diameter = 0.0;        // [m]
  double number_fraction = 0.0; // q0 [-], of the whole powder
  double mass_fraction = 0.0;   // q3 [-], of the whole powder
  std::int64_t count = 0;       // particles in the class
  std::uint16_t material = 0;   // of a mixture's component (index into the case's materials)
  double density = 0.0;         // of the material [kg/m^3]
  // A particle's volume over pi/6 d^3: 1 for a sphere, a clump's template's (ClumpShape).
  double volume_factor = 1.0;
};

// A mixture's component: its size classes (fractions within the component) and its share of the
// powder's mass.
struct Component {
  std::vector<SizeClass> classes;
  double mass_fraction = 1.0;
  std::uint16_t material = 0;
  double density = 0.0; // [kg/m^3]
};

// The classes of a mixture, with fractions of the whole powder: q3 = w_c q3_within, and
// q0 proportional to q3 / (rho d^3) (the number of particles a mass share makes).
std::vector<SizeClass> mix(const std::vector<Component>& components);

// Classes from diameters and fractions in one basis (fractions normalised by the caller's check:
// they must sum to 1). Fills both fraction columns; counts stay 0.
std::vector<SizeClass> classes_from_fractions(const std::vector<double>& diameters,
                                              const std::vector<double>& fractions, Basis basis);

// A lognormal of median d50 (in the given basis) and geometric standard deviation sigma_g > 1,
// truncated at d50 sigma_g^(+-truncation), in `n` classes equally wide in ln d; each class sits at
// its geometric midpoint and holds the distribution's probability between its bounds.
std::vector<SizeClass> lognormal_classes(double median, double sigma_g, Basis basis, int n,
                                         double truncation);

// A cumulative curve Q(d) (rows of increasing size, Q from 0 to 1): one class per interval, at the
// geometric midpoint of its bounds, holding Q(d_k+1) - Q(d_k); intervals with no weight are
// dropped.
std::vector<SizeClass> classes_from_cumulative(const std::vector<double>& sizes,
                                               const std::vector<double>& cumulative, Basis basis);

// Integer counts for a total number of particles: largest-remainder rounding of N q0_k, so the
// counts sum to N exactly.
void assign_counts(std::vector<SizeClass>& classes, std::int64_t total);

// Integer counts for a total mass: each class gets round(q3_k M / m_k) particles of mass m_k (its
// own density), so its mass is within half a particle's mass of q3_k M (every class with weight
// keeps at least one particle).
void assign_counts_by_mass(std::vector<SizeClass>& classes, double total_mass);

// Sum of counts, of the particles' volumes [m^3] and of their masses [kg].
std::int64_t total_count(const std::vector<SizeClass>& classes);
double total_volume(const std::vector<SizeClass>& classes);
double total_mass(const std::vector<SizeClass>& classes);

// One entry per particle, largest first (random sequential insertion places big spheres before
// small ones: a denser fill with fewer rejected draws); equal diameters keep the classes' order.
struct ParticleSpec {
  double diameter = 0.0;
  std::uint16_t material = 0;
  double density = 0.0;
};
std::vector<ParticleSpec> particle_list(const std::vector<SizeClass>& classes);

} // namespace tamp::powder
