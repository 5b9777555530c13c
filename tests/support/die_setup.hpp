#pragma once
// A world built from a case and filled by its first (fill) stage, for the system tests.
#include <fstream>
#include <gtest/gtest.h>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "io/model.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"

namespace tamp::test {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file of tests/data.
inline std::string test_data(const std::string& name) {
  return read_text(std::string(TAMP_TEST_DATA) + "/" + name);
}

// `text` with the first `from` replaced by `to` (a test fails if `from` is not there).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

inline engine::World filled_world(const io::Model& model, analysis::DieWalls& die) {
  engine::World world = process::build_world(model, die);
  Rng rng(model.simulation.seed);
  std::vector<std::string> warnings;
  process::StageContext ctx{world, model, die, rng, 0.0, warnings};
  auto fill = process::make_stage(model.stages[0]);
  fill->begin(ctx);
  return world;
}

// A case's stages run one at a time as run_case runs them, without its outputs, for tests that
// look at the world between or during stages.
class StageRunner {
public:
  explicit StageRunner(const io::Model& m)
      : model(m), world(process::build_world(m, die)),
        rng(m.simulation.seed), ctx{world, model, die, rng, 0.0, warnings} {}
  StageRunner(const StageRunner&) = delete;
  StageRunner& operator=(const StageRunner&) = delete;

  // Runs stage s to its end, calling each_step() after every step; returns the finished stage.
  template <class EachStep>
  std::unique_ptr<process::Stage> run(std::size_t s, EachStep&& each_step) {
    auto stage = process::make_stage(model.stages[s]);
    ctx.stage_start = world.time();
    stage->begin(ctx);
    world.ensure_forces();
    while (!stage->done(ctx)) {
      world.step();
      each_step();
    }
    return stage;
  }
  std::unique_ptr<process::Stage> run(std::size_t s) {
    return run(s, [] {});
  }

  const io::Model& model;
  analysis::DieWalls die;
  engine::World world;
  Rng rng;
  std::vector<std::string> warnings;
  process::StageContext ctx;
};

} // namespace tamp::test
