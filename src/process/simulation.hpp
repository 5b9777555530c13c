#pragma once
// Runs a resolved case: builds the world (die, punches, laws), runs the stages in order, and
// writes the outputs (time series, snapshots, summary).
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/compaction_fits.hpp"
#include "analysis/density_profile.hpp"
#include "analysis/measurements.hpp"
#include "engine/world.hpp"
#include "io/model.hpp"
#include "process/stage.hpp"

namespace tamp::process {

struct RunOptions {
  std::string out_dir;        // empty: the case's [output] dir
  bool force = false;         // overwrite an existing output directory
  bool progress = true;       // progress line on stderr
  int threads = 0;            // 0: the case's setting
  bool fixed_threads = false; // on `threads` exactly, whatever the case's adapt_threads
  bool resume = false;        // continue from the checkpoint in the output directory
};

struct StageRecord {
  std::string name, ended_by;
  double start = 0.0, end = 0.0;
  std::int64_t steps = 0;
  std::vector<StageResult> results; // what the stage measured (ejection force, strength, ...)
  std::vector<analysis::ClassStatistics> classes;   // contacts by size class at the stage's end
  std::vector<analysis::PairStatistics> pairs = {}; // contacts by material pair at the stage's end
  std::vector<analysis::ProfileBin> axial = {}, radial = {}; // density profiles at the stage's end
};

struct RunSummary {
  std::string out_dir;
  std::size_t particles = 0; // spheres, a clump's members each
  std::size_t clumps = 0;
  std::size_t lost_particles = 0; // removed because they left the die (allow_lost_particles)
  double total_mass = 0.0;
  std::vector<std::int64_t> class_counts; // per size class of the case, in the die at the end
  std::int64_t steps = 0;
  double wall_clock = 0.0;
  // The threads the steps ran on (this session's steps, a resumed run's since it resumed): the
  // most allowed, whether the count was chosen by timing (simulation.adapt_threads), and the
  // steps on each count tried.
  int threads_most = 1;
  bool threads_adapted = false;
  std::vector<std::pair<int, std::int64_t>> steps_on_threads;
  double particle_steps_per_second = 0.0;
  double peak_pressure = 0.0, peak_force = 0.0;
  double max_relative_density = 0.0, final_relative_density = 0.0;
  double min_bed_height = 0.0, final_bed_height = 0.0;
  // In the die: the bed height at the end of the last release stage (else the final height)
  // relative to the smallest punch gap under load.
  double axial_elastic_recovery = 0.0;
  std::optional<double> released_bed_height;
  std::vector<StageRecord> stages;
  std::vector<std::string> warnings;
  // The compaction equations fitted to the loading (when the run pressed); an error says why a
  // fit could not be made.
  bool pressed = false;
  analysis::HeckelFit heckel;
  analysis::KawakitaFit kawakita;
  std::string heckel_error, kawakita_error;
};

// The die and punches as walls, and the laws, from the case. Particles come from the fill stage or
// the case's packing file.
engine::World build_world(const io::Model& model, analysis::DieWalls& die);

RunSummary run_case(const io::Model& model, const RunOptions& options);

// Asks a running case to stop after the current step, writing a checkpoint first (for SIGINT and
// SIGTERM handlers: async-signal-safe).
void request_stop(int signal) noexcept;

// Thrown by run_case after a requested stop, once the checkpoint is written.
class Stopped : public std::runtime_error {
public:
  Stopped(const std::string& what, int signal) : std::runtime_error(what), signal_(signal) {}
  int signal() const noexcept { return signal_; }

private:
  int signal_;
};

} // namespace tamp::process
