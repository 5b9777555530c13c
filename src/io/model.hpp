#pragma once
// The resolved, validated case: what io/case_file makes of a case.toml, in SI units with every
// default filled in. Immutable once built; the engine and the stages read it, never the file.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "contact/contact_model.hpp"
#include "contact/effective.hpp"
#include "core/table1d.hpp"
#include "core/vec3.hpp"
#include "powder/clump.hpp"
#include "powder/size_distribution.hpp"

namespace tamp::io {

struct Material {
  std::string name;
  contact::ElasticMaterial elastic;
  // Plastic properties, needed only by the laws that use them (so_equilibrium: hardness, fuses;
  // storakers and tabulated: yield_stress). Absent unless given: never a silent default.
  std::optional<double> hardness;     // indentation hardness H [Pa]
  std::optional<double> yield_stress; // sigma_y [Pa]
  bool fuses = false;                 // may form fusion (sintering) bonds (so_equilibrium)
  int line = 0;
  std::set<std::string> given; // plastic keys present in the file (valid or not)
};

struct ContactPair {
  std::uint16_t a = 0, b = 0; // material indices
  std::string normal;         // law keyword
  double restitution = 0.0, friction = 0.0, rolling_friction = 0.0;
  bool clip_tensile = false;
  contact::CoulombLimit coulomb_limit = contact::CoulombLimit::total;
  int line = 0;
};

// One particle of an imported packing (the format of shared/peers/dump2pack.py).
struct PackedParticle {
  std::int64_t id = 0;
  int type = 0;
  double diameter = 0.0, density = 0.0;
  Vec3 x;
};

struct Powder {
  std::uint16_t material = 0;        // of every particle, or of a mixture's first component
  double diameter = 0.0;             // [m]
  std::optional<std::int64_t> count; // number of particles, or
  std::optional<double> mass;        // total mass [kg]
  // The size distribution, resolved to classes with integer counts (one class: monodisperse).
  std::vector<powder::SizeClass> classes;
  powder::Basis basis = powder::Basis::number; // of the fractions as given
  std::size_t components = 0; // a mixture's components (0: one material, `material`)
  // Non-spherical particles: every particle is a rigid clump of these spheres (in units of its
  // class's diameter); empty: spheres.
  std::vector<powder::ClumpMember> clump;
  powder::ClumpShape clump_shape;
  std::string packing_file; // initial particles from a file instead of a fill stage
  // Neither count nor mass given: the fill's `height` decides, and the supply is enough to fill
  // the die to it at any packing (its mass at solid fraction 0.8).
  bool supply_from_fill_height = false;
  std::vector<PackedParticle> packing;
};

struct Die {
  double radius = 0.0; // [m] (0 for a periodic box)
  // A box periodic in x and y, centred on the axis, between the punches, instead of the
  // cylindrical die (seed 000's periodic domain): no die wall.
  bool periodic_box = false;
  double width_x = 0.0, width_y = 0.0; // the box's periods [m]
  double height = 0.0;                 // [m]
  std::uint16_t wall_material = 0;
  std::uint16_t punch_material = 0;
  double lower_punch_z = 0.0;          // [m], also the floor of the die
  std::optional<double> upper_punch_z; // initial position [m]; default: the die top
  double area() const noexcept {       // of a punch face [m^2]
    return periodic_box ? width_x * width_y : 3.14159265358979323846 * radius * radius;
  }
};

// fill: how the powder gets into the die.
//   random: random sequential insertion into the region the powder fills at packing_fraction
//           (a dilute cloud that a settle stage lets fall);
//   ballistic: deposition one sphere at a time, each rolling down until stable (seed 001);
//   pour: gravity pouring, layer after layer dropped from the top of the die.
// With `height` (ballistic, pour) the die is filled to that level and the excess struck off.
struct FillStage {
  enum class Method { random, ballistic, pour };
  Method method = Method::random;
  double packing_fraction = 0.3; // solid fraction of the region (random) or of each layer (pour)
  std::optional<double> height;  // fill level above the lower punch [m]
  double velocity = 0.0;         // pour: downward speed of the particles as they enter [m/s]
  double layer_thickness = 0.0;  // pour: thickness of each layer [m]
  double kinetic_to_potential = 1e-4; // pour: at rest once E_kin / E_pot is below this [-]
  double max_duration = 2.0;          // pour: [s]
};
struct SettleStage {
  double kinetic_to_potential = 1e-5; // stop when E_kin / E_pot falls below this [-]
  double max_duration = 1.0;          // [s]
  double check_interval = 1e-3;       // [s]
};
struct PressStage {
  std::string punch = "upper";
  std::optional<double> velocity; // punch speed into the powder [m/s]
  std::string profile;            // CSV: time since stage start [s], displacement into the die [m]
  Table1D profile_table;
  std::optional<double> target_position; // upper punch position [m]
  std::optional<double> target_force;    // [N]
  std::optional<double> target_pressure; // mean punch pressure [Pa]
  double start_gap = 0.0;                // place the punch this far above the bed at start [m]
  // Pressure servo on the approach: the velocity becomes the maximum speed and the punch slows as
  // the force nears its target, closing the error in this time [s]; the stage ends within 0.5 %.
  std::optional<double> servo_response_time;
  double max_duration = 1.0; // [s]
};
struct HoldStage {
  double duration = 0.0; // [s]
  // Pressure control: a servo keeps the mean punch pressure at `pressure` (default: the pressure
  // at the start of the hold), moving the punch at most max_speed, with time constant
  // response_time. Position control (the default): the punch stays where it is.
  bool pressure_control = false;
  std::optional<double> pressure; // [Pa]
  double max_speed = 0.0;         // [m/s]
  double response_time = 0.0;     // [s]
};
struct ReleaseStage {
  double velocity = 0.0;       // withdrawal speed [m/s]
  double unloaded_time = 1e-3; // stop once the punch has carried no force this long [s]
  double max_duration = 1.0;   // [s]
};

// eject: the lower punch pushes the compact out of the die (until its face is level with the die
// top) while the upper punch withdraws ahead of it.
struct EjectStage {
  double velocity = 0.0;       // lower punch speed [m/s]
  double upper_velocity = 0.0; // upper punch withdrawal speed [m/s]
  // The lower punch's deceleration as it comes to rest at the rim [m/s^2]: below g, so that the
  // compact stays on it.
  double stop_deceleration = 0.0;
};
// relax: the ejected compact rests on the lower punch, free to spring back axially and radially.
struct RelaxStage {
  double duration = 0.0; // [s]
};
// diametral: the Brazilian test. Two flat platens close on the ejected compact across a diameter
// until it fails; tensile strength 2 F_peak / (pi D t).
struct DiametralStage {
  double velocity = 0.0;     // each platen's speed towards the other [m/s]
  double end_fraction = 0.5; // failure: the force has fallen to this fraction of its peak [-]
  double max_strain = 0.2;   // give up after the platens closed this fraction of D [-]
  std::uint16_t platen_material = 0;
};

// unconfined: the die wall is taken away and the upper punch compresses the consolidated column
// until it fails (the unconfined yield strength of a flow function).
struct UnconfinedStage {
  double velocity = 0.0;     // punch speed [m/s]
  double end_fraction = 0.5; // failure: the force has fallen to this fraction of its peak [-]
  double max_strain = 0.2;   // give up after the punch closed this fraction of the height [-]
};

// tensile: the axial tensile test in the die (seed 001): the particles touching each punch are
// glued to it, and the upper punch pulls the compact apart until it fails.
struct TensileStage {
  double velocity = 0.0;     // upper punch speed, away from the compact [m/s]
  double end_fraction = 0.5; // failure: the pull has fallen to this fraction of its peak [-]
  // Give up after the punches opened this fraction of the height [-]. A compact pulled straight
  // from the press first springs back: 5.5-13 % of its height in seed 001's case, more than 0.1
  // in two fills of eight of the system test's (which then reported no pull at all).
  double max_strain = 0.3;
  double glue_depth = 0.0; // glue the particles within this gap of a punch face too [m]
};

struct Stage {
  std::string name; // "fill", "settle", ...
  std::variant<FillStage, SettleStage, PressStage, HoldStage, ReleaseStage, EjectStage, RelaxStage,
               DiametralStage, UnconfinedStage, TensileStage>
      spec;
  int line = 0;
};

struct Output {
  std::string dir;
  double every = 0.0;          // time-series interval [s]
  double snapshot_every = 0.0; // particle snapshot interval [s]; 0: at the end of each stage only
  bool contact_network = true; // contacts_NNNN.vtp with every particle snapshot
  bool packing = false;        // packing.data (a LAMMPS data file, powder.packing_file) at the end
  double checkpoint_every = 0.0;           // simulated-time interval of checkpoints [s]; 0: off
  double checkpoint_wall_interval = 600.0; // wall-clock interval of checkpoints [s]; 0: off
};

// The single-contact lab (`tamp contact`): one contact driven along an overlap path, or a
// head-on collision.
struct ContactTest {
  std::uint16_t a = 0, b = 0; // materials: particle, and particle or wall
  bool wall = false;          // sphere-wall (R = infinity, m = infinity) instead of sphere-sphere
  double diameter = 0.0;      // [m]
  double dt = 0.0;            // [s]
  struct Segment {
    double overlap = 0.0; // target [m]
    double rate = 0.0;    // |d overlap/dt| [m/s]
  };
  std::vector<Segment> path;       // load / unload / reload targets, or
  std::optional<double> collision; // impact speed [m/s]
  double tangential_rate = 0.0;    // sliding speed during the path [m/s]
  int line = 0;
};

struct Simulation {
  std::uint64_t seed = 1;
  double dt = 0.0; // resolved time step [s]
  bool dt_auto = true;
  double rayleigh_fraction = 0.2;
  int threads = 0; // 0: all available
  // Step on as many of `threads` as the run's own timings find fastest (engine/
  // thread_count_choice.hpp); false: on `threads` exactly.
  bool adapt_threads = true;
  Vec3 gravity{0.0, 0.0, -9.81};
  double skin = 0.0;             // [m]
  bool unsafe_time_step = false; // accept a time step above the stability limit (with a warning)
  double max_overlap = 0.5;      // instability: an overlap above this fraction of R* [-]
  double max_speed = 50.0;       // instability: a particle faster than this [m/s]
  bool allow_lost_particles = false; // remove (and report) particles that leave the die
  // Quasi-static acceleration (seed 004): masses x mass_scaling (gravity on the real mass), and
  // an optional cap on particle speeds [m/s] (0: none).
  double mass_scaling = 1.0;
  double velocity_cap = 0.0;
};

// A parameter study: the case run once per value of one stage parameter, each into its own
// output directory (point_NN), with the stages' results side by side in sweep.csv.
struct Sweep {
  std::size_t stage = 0;      // index into the process
  std::string key;            // target_pressure, target_force (press) or pressure (hold)
  std::vector<double> values; // SI
  int line = 0;
};

// [analysis]: the pressure ranges (fractions of the peak pressure of the loading) over which the
// compaction equations are fitted.
struct Analysis {
  double heckel_from = 0.2, heckel_to = 1.0;
  double kawakita_from = 0.02, kawakita_to = 1.0;
  // The density profiles at every stage's end: slices of the bed's height, rings of the die.
  std::size_t profile_slices = 10, profile_rings = 5;
};

struct Model {
  std::string source;                 // the case file
  std::uint64_t source_hash = 0;      // of the case file's text: a checkpoint belongs to one case
  std::vector<std::string> overrides; // --set KEY=VALUE given on the command line
  std::vector<std::string> warnings;  // accepted but questionable settings
  Simulation simulation;
  std::vector<Material> materials;
  std::vector<ContactPair> pairs;
  std::vector<contact::ContactModel> models;
  std::vector<int> model_of_pair; // materials^2
  Powder powder;
  Die die;
  std::vector<Stage> stages;
  Output output;
  Analysis analysis;
  std::optional<ContactTest> contact_test;
  std::optional<Sweep> sweep;
};

// The model of one point of its sweep: the swept stage parameter set to the k-th value.
Model sweep_point(const Model& model, std::size_t k);

} // namespace tamp::io
