#include "process/sweep.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <fstream>
#include <sstream>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"

namespace tamp::process {

namespace fs = std::filesystem;

namespace {

std::string unit_of(const std::string& key) {
  return key == "target_force" ? "N" : "Pa";
}

SweepPoint point_of(double value, const RunSummary& s) {
  SweepPoint p;
  p.value = value;
  p.peak_pressure = s.peak_pressure;
  p.max_relative_density = s.max_relative_density;
  for (std::size_t k = 0; k < s.stages.size(); ++k)
    for (const auto& r : s.stages[k].results)
      p.results.emplace_back(fmt::format("process[{}].{}.{}", k, s.stages[k].name, r.name),
                             r.value);
  return p;
}

// point.csv: what the sweep table needs of a finished point, so that a resumed sweep need not run
// it again.
void write_point(const fs::path& file, const SweepPoint& p) {
  auto out = fmt::output_file(file.string());
  out.print("value,{:.17g}\npeak_punch_pressure_Pa,{:.17g}\nmax_relative_density,{:.17g}\n",
            p.value, p.peak_pressure, p.max_relative_density);
  for (const auto& [name, v] : p.results) out.print("{},{:.17g}\n", name, v);
}

SweepPoint read_point(const fs::path& file) {
  std::ifstream in(file);
  SweepPoint p;
  std::string line;
  while (std::getline(in, line)) {
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) continue;
    const std::string name = line.substr(0, comma);
    const double v = std::stod(line.substr(comma + 1));
    if (name == "value")
      p.value = v;
    else if (name == "peak_punch_pressure_Pa")
      p.peak_pressure = v;
    else if (name == "max_relative_density")
      p.max_relative_density = v;
    else
      p.results.emplace_back(name, v);
  }
  return p;
}

double result(const SweepPoint& p, const std::string& suffix, bool& found) {
  for (const auto& [name, v] : p.results)
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      found = true;
      return v;
    }
  found = false;
  return 0.0;
}

// The columns come from the first finished point (every finished point has the same stages); a
// failed point's row has its value, empty cells and status "failed".
void write_tables(const fs::path& dir, const io::Model& model,
                  const std::vector<SweepPoint>& points) {
  const io::Sweep& sw = *model.sweep;
  const auto finished = std::find_if(points.begin(), points.end(),
                                     [](const SweepPoint& p) { return p.failure.empty(); });
  const std::size_t columns = finished == points.end() ? 0 : finished->results.size();
  {
    auto out = fmt::output_file((dir / "sweep.csv").string());
    out.print("process[{}].{}_{},status,peak_punch_pressure_Pa,max_relative_density", sw.stage,
              sw.key, unit_of(sw.key));
    if (finished != points.end())
      for (const auto& [name, v] : finished->results) out.print(",{}", name);
    out.print("\n");
    for (const auto& p : points) {
      if (!p.failure.empty()) {
        out.print("{:.9g},failed,,{}\n", p.value, std::string(columns, ','));
        continue;
      }
      out.print("{:.9g},ok,{:.9g},{:.9g}", p.value, p.peak_pressure, p.max_relative_density);
      for (const auto& [name, v] : p.results) out.print(",{:.9g}", v);
      out.print("\n");
    }
  }
  bool has = false;
  if (finished != points.end()) result(*finished, ".unconfined_yield_strength_Pa", has);
  if (!has) return;
  auto out = fmt::output_file((dir / "flow_function.csv").string());
  out.print("consolidation_stress_Pa,unconfined_yield_strength_Pa,flowability_ffc,"
            "column_relative_density\n");
  for (const auto& p : points) {
    if (!p.failure.empty()) continue;
    bool f = false;
    out.print("{:.9g},{:.9g},{:.9g},{:.9g}\n", result(p, ".consolidation_stress_Pa", f),
              result(p, ".unconfined_yield_strength_Pa", f), result(p, ".flowability_ffc", f),
              result(p, ".column_relative_density", f));
  }
}

} // namespace

std::vector<SweepPoint> run_sweep(const io::Model& model, const RunOptions& options) {
  const io::Sweep& sw = *model.sweep;
  const fs::path dir = options.out_dir.empty() ? model.output.dir : options.out_dir;
  if (!options.resume && fs::exists(dir) && !fs::is_empty(dir)) {
    if (!options.force)
      throw RunError(fmt::format("output directory '{}' already exists and is not empty: use "
                                 "--force to overwrite it, --resume to continue the sweep, or "
                                 "choose another with --output",
                                 dir.string()));
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir);
  std::vector<SweepPoint> points;
  for (std::size_t k = 0; k < sw.values.size(); ++k) {
    const fs::path point_dir = dir / fmt::format("point_{:02}", k);
    const fs::path done = point_dir / "point.csv";
    if (options.resume && fs::exists(done)) {
      points.push_back(read_point(done));
      continue;
    }
    RunOptions o = options;
    o.out_dir = point_dir.string();
    o.resume = options.resume && fs::exists(point_dir / "checkpoint.bin");
    o.force = !o.resume; // an unfinished point without a checkpoint starts again
    if (options.progress)
      fmt::print(stderr, "sweep point {}/{}: process[{}].{} = {:g} {}\n", k + 1, sw.values.size(),
                 sw.stage, sw.key, sw.values[k], unit_of(sw.key));
    const fs::path failed = point_dir / "point_failed.txt";
    fs::remove(failed);
    try {
      const RunSummary s = run_case(io::sweep_point(model, k), o);
      points.push_back(point_of(sw.values[k], s));
      write_point(done, points.back());
    } catch (const RunError& e) {
      // The other points may still be what the user needs (a press beyond the law's range at the
      // highest value should not cost the lower ones): record it and go on.
      SweepPoint p;
      p.value = sw.values[k];
      p.failure = e.what();
      fs::create_directories(point_dir); // the error may come before the run made it
      fmt::output_file(failed.string()).print("{}\n", p.failure);
      if (options.progress)
        fmt::print(stderr, "sweep point {}/{} failed: {}\n", k + 1, sw.values.size(), p.failure);
      points.push_back(std::move(p));
    }
  }
  write_tables(dir, model, points);
  return points;
}

} // namespace tamp::process
