#pragma once
// A process stage drives the walls and decides when it is done; the engine steps in between.
// Each stage has an explicit exit criterion and reports how far it is (for the progress bar).
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "analysis/measurements.hpp"
#include "core/binary_stream.hpp"
#include "core/rng.hpp"
#include "engine/world.hpp"
#include "io/model.hpp"

namespace tamp::process {

struct StageContext {
  engine::World& world;
  const io::Model& model;
  analysis::DieWalls die;
  Rng& rng;
  double stage_start = 0.0;           // simulated time at which the stage began [s]
  std::vector<std::string>& warnings; // things the user must read in the summary
  // The smallest punch gap so far with the upper punch on the bed [m] (for elastic recovery).
  double min_bed_height = std::numeric_limits<double>::infinity();
  // analysis::compact_radius at the end of the last press or hold, under load in the die [m]
  // (0: none yet), the reference of the radial recovery after ejection.
  double loaded_compact_radius = 0.0;
  double peak_pressure = 0.0; // the highest upper punch pressure so far [Pa]
};

// A stage's result for the summary: a name with its unit ("peak_ejection_force_N") and a value.
struct StageResult {
  std::string name;
  double value = 0.0;
};

class Stage {
public:
  virtual ~Stage() = default;
  virtual void begin(StageContext& ctx) = 0;
  // Checked before every step; a stage that never steps (fill) is done right after begin().
  virtual bool done(StageContext& ctx) = 0;
  virtual double progress(const StageContext& ctx) const = 0;
  // What ended the stage, for the summary ("target pressure reached", "max_duration").
  virtual std::string ended_by() const = 0;
  // What the stage measured (ejection force, tensile strength, recovery), for the summary.
  virtual std::vector<StageResult> results(const StageContext&) const { return {}; }
  // The stage's own progress state, for checkpoints (the walls' motions are the world's).
  virtual void save(BinaryWriter&) const {}
  virtual void load(BinaryReader&) {}
};

std::unique_ptr<Stage> make_stage(const io::Stage& spec);

} // namespace tamp::process
