// tamp: DEM for powder die compaction. Commands: run, check, bench.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "cli/case_benchmark.hpp"
#include "cli/export_lammps.hpp"
#include "cli/peer_benchmark.hpp"
#include "core/diagnostics.hpp"
#include "io/case_file.hpp"
#include "process/contact_lab.hpp"
#include "process/simulation.hpp"
#include "process/sweep.hpp"
#include "tamp/version.hpp"

namespace {

constexpr int kInputError = 2;
constexpr int kRunError = 3;

int sweep_command(const tamp::io::Model& model, const tamp::process::RunOptions& opts) {
  const auto points = tamp::process::run_sweep(model, opts);
  const auto& sw = *model.sweep;
  const std::string dir = opts.out_dir.empty() ? model.output.dir : opts.out_dir;
  fmt::print("tamp {}: sweep of process[{}].{} over {} points\n", tamp::kVersion, sw.stage, sw.key,
             points.size());
  std::size_t failed = 0;
  for (const auto& p : points) {
    if (!p.failure.empty()) {
      fmt::print("  {:.4g}: FAILED: {}\n", p.value, p.failure);
      ++failed;
      continue;
    }
    fmt::print("  {:.4g}: peak punch pressure {:.4g} Pa, max relative density {:.4f}", p.value,
               p.peak_pressure, p.max_relative_density);
    for (const auto& [name, v] : p.results)
      if (name.ends_with("unconfined_yield_strength_Pa") || name.ends_with("tensile_strength_Pa"))
        fmt::print(", {} {:.4g}", name.substr(name.rfind('.') + 1), v);
    fmt::print("\n");
  }
  fmt::print("  results in {}/ (sweep.csv{}, point_NN/)\n", dir,
             std::filesystem::exists(std::filesystem::path(dir) / "flow_function.csv")
                 ? ", flow_function.csv"
                 : "");
  if (failed == 0) return 0;
  std::fflush(stdout); // the table first, then the error under it
  fmt::print(stderr,
             "error: {} of {} sweep points failed (their messages are in point_NN/"
             "point_failed.txt; sweep.csv marks them \"failed\"); the others finished\n",
             failed, points.size());
  return kRunError;
}

// ", mostly on 1 of 2 threads (measured fastest)" where the run chose its count by timing.
std::string threads_used(const tamp::process::RunSummary& s) {
  if (!s.threads_adapted || s.steps_on_threads.empty()) return "";
  auto most = s.steps_on_threads.front();
  for (const auto& c : s.steps_on_threads)
    if (c.second > most.second) most = c;
  return fmt::format(", mostly on {} of {} threads (measured fastest)", most.first, s.threads_most);
}

int run_command(const std::string& case_path, const std::vector<std::string>& overrides,
                const tamp::process::RunOptions& opts) {
  const tamp::io::Model model = tamp::io::load_case(case_path, overrides);
  for (const auto& w : model.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (model.sweep) return sweep_command(model, opts);
  const auto s = tamp::process::run_case(model, opts);
  fmt::print("tamp {}: {} particles, {} steps in {:.1f} s ({:.3g} particle-steps/s){}\n",
             tamp::kVersion, s.particles, s.steps, s.wall_clock, s.particle_steps_per_second,
             threads_used(s));
  fmt::print(
      "  peak punch pressure {:.4g} Pa ({:.4g} N), max relative density {:.4f}, final {:.4f}, "
      "axial elastic recovery {:.4f}\n",
      s.peak_pressure, s.peak_force, s.max_relative_density, s.final_relative_density,
      s.axial_elastic_recovery);
  for (const auto& w : s.warnings) fmt::print(stderr, "warning: {}\n", w);
  fmt::print("  results in {}/ (timeseries.csv, summary.json, particles.pvd)\n", s.out_dir);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"tamp: discrete element simulation of powder die compaction"};
  app.set_version_flag("--version", std::string(tamp::kVersion));
  app.require_subcommand(1);

  std::string case_path;
  std::vector<std::string> run_sets, check_sets;
  constexpr const char* kSetHelp =
      "replace a key of the case file, as its messages name it: --set powder.count=500 --set "
      "'process[2].target_pressure=\"300 MPa\"' (repeatable)";
  tamp::process::RunOptions run_opts;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "run a case file");
  run->add_option("case", case_path, "case file (TOML)")->required();
  run->add_flag("--force", run_opts.force, "overwrite an existing output directory");
  run->add_option("--threads", run_opts.threads,
                  "the most OpenMP threads (default: the case's, else all cores); the run steps "
                  "on the count it measures fastest, unless --fixed-threads")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--fixed-threads", run_opts.fixed_threads,
                "step on exactly --threads threads (simulation.adapt_threads = false)");
  run->add_option("--output", run_opts.out_dir,
                  "output directory (default: the case's [output] dir)");
  run->add_flag("--quiet", quiet, "no progress line");
  run->add_option("--set", run_sets, kSetHelp)->expected(1)->take_all();
  run->add_flag("--resume", run_opts.resume,
                "continue from the checkpoint in the output directory (after a crash, a kill or a "
                "Ctrl-C)");

  std::string check_path;
  auto* check = app.add_subcommand("check", "validate a case file and print the resolved case");
  check->add_option("case", check_path, "case file (TOML)")->required();
  check->add_option("--set", check_sets, kSetHelp)->expected(1)->take_all();

  std::string lab_case, lab_out, lab_plot;
  std::vector<std::string> lab_sets;
  auto* lab =
      app.add_subcommand("contact", "the single-contact lab: drive one contact of the case's "
                                    "[contact_test] and write its force curve");
  lab->add_option("case", lab_case, "case file with a [contact_test] section")->required();
  lab->add_option("--set", lab_sets, kSetHelp)->expected(1)->take_all();
  lab->add_option("--out", lab_out, "CSV file (one row per step)")->required();
  lab->add_option("--plot", lab_plot, "also draw the force-overlap curve to this PNG");

  std::string export_case, export_out, export_table = "lammps_table.csv";
  std::vector<std::string> export_sets;
  auto* export_lammps = app.add_subcommand(
      "export-lammps", "write a LAMMPS input deck (pair_style tamp, fix tamp/wall: "
                       "docs/lammps.md) of the die case or of its [contact_test]");
  export_lammps->add_option("case", export_case, "case file (TOML)")->required();
  export_lammps->add_option("--out", export_out, "the LAMMPS input deck to write")->required();
  export_lammps->add_option("--table", export_table,
                            "the CSV the deck writes when LAMMPS runs it (overlap and forces, or "
                            "the punches' positions and forces)");
  export_lammps->add_option("--set", export_sets, kSetHelp)->expected(1)->take_all();
  int export_threads = 0;
  export_lammps->add_option("--threads", export_threads,
                            "threads for the fill and settle that tamp runs first, for a die case "
                            "that fills its die");
  bool export_contact_test = false;
  export_lammps->add_flag("--contact-test", export_contact_test,
                          "the [contact_test] (two atoms) instead of the die case");

  std::string plot_dir;
  auto* plot = app.add_subcommand(
      "plot", "draw a run's figures (compaction curve, Heckel plot, pressures and bed height "
              "versus time, flow function) as PNG files into its output directory");
  plot->add_option("outdir", plot_dir, "the run's output directory")->required();

  tamp::cli::BenchOptions bench_opts;
  std::string bench_case;
  std::vector<std::string> bench_sets;
  auto* bench = app.add_subcommand(
      "bench", "the reference die-compaction benchmark of shared/peers (--pack), or a case's "
               "stages timed one by one (--case)");
  auto* bench_pack = bench->add_option("--pack", bench_opts.pack,
                                       "PREFIX of dump2pack.py output (PREFIX.data, PREFIX.vars)");
  auto* bench_case_opt =
      bench->add_option("--case", bench_case, "a case file: time its stages, without outputs")
          ->check(CLI::ExistingFile);
  bench_pack->excludes(bench_case_opt);
  bench->add_option("--set", bench_sets, "with --case: KEY=VALUE, as for tamp run");
  bench->add_option("--threads", bench_opts.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  bench->add_option("--steps", bench_opts.timed_steps, "timed compaction steps")
      ->check(CLI::PositiveNumber);
  bench->add_option("--warmup", bench_opts.warmup_steps, "untimed steps with the punch at rest")
      ->check(CLI::NonNegativeNumber);
  bench
      ->add_option("--coulomb-limit", bench_opts.coulomb_limit, "spring (LIGGGHTS parity) or total")
      ->check(CLI::IsMember({"spring", "total"}));
  bench->add_option("--law", bench_opts.law, "contact law of the particles and walls")
      ->check(CLI::IsMember(
          {"hertz_mindlin", "luding", "eepa", "so_equilibrium", "storakers", "tabulated"}));

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) {
      run_opts.progress = !quiet;
      // Ctrl-C or a scheduler's SIGTERM: finish the step, write a checkpoint, stop.
      std::signal(SIGINT, tamp::process::request_stop);
      std::signal(SIGTERM, tamp::process::request_stop);
      return run_command(case_path, run_sets, run_opts);
    }
    if (*check) {
      const auto model = tamp::io::load_case(check_path, check_sets);
      fmt::print("{}", tamp::io::describe(model));
      return 0;
    }
    if (*lab) {
      const auto model = tamp::io::load_case(lab_case, lab_sets);
      std::ofstream csv(lab_out);
      if (!csv) throw tamp::RunError(fmt::format("cannot write '{}'", lab_out));
      const auto r = tamp::process::run_contact_lab(model, csv);
      csv.close();
      fmt::print("tamp contact: {} rows to {}; normal force from {:.6g} to {:.6g} N; work absorbed "
                 "{:.6g} J{}\n",
                 r.rows, lab_out, r.min_force, r.max_force, r.dissipated,
                 model.contact_test->collision ? fmt::format("; restitution {:.6f}", r.restitution)
                                               : "");
      if (!lab_plot.empty()) {
        const std::string cmd =
            fmt::format("/usr/bin/python3 '{}/scripts/plot_contact.py' '{}' '{}'", TAMP_SOURCE_DIR,
                        lab_out, lab_plot);
        if (std::system(cmd.c_str()) != 0) throw tamp::RunError("the plot script failed: " + cmd);
      }
      return 0;
    }
    if (*export_lammps) {
      tamp::cli::export_lammps({export_case, export_out, export_table, export_sets,
                                export_contact_test, export_threads});
      return 0;
    }
    if (*plot) {
      if (!std::filesystem::exists(std::filesystem::path(plot_dir) / "timeseries.csv") &&
          !std::filesystem::exists(std::filesystem::path(plot_dir) / "sweep.csv"))
        throw tamp::RunError(fmt::format("'{}' holds no timeseries.csv or sweep.csv: give the "
                                         "output directory of a run",
                                         plot_dir));
      const std::string cmd = fmt::format("/usr/bin/python3 '{}/scripts/plot_compaction.py' '{}'",
                                          TAMP_SOURCE_DIR, plot_dir);
      if (std::system(cmd.c_str()) != 0) throw tamp::RunError("the plot script failed: " + cmd);
      return 0;
    }
    if (*bench && !bench_case.empty()) {
      const auto r = tamp::cli::run_case_benchmark(bench_case, bench_sets, bench_opts.threads);
      fmt::print("tamp bench: {} with {} particles on {} thread(s)\n", bench_case, r.particles,
                 bench_opts.threads);
      fmt::print("  {:<10} {:>9} {:>9} {:>17} {:>14} {:>20} {:>22}\n", "stage", "steps", "seconds",
                 "particle-steps/s", "mean contacts", "ns per contact-step",
                 "pair stage per contact");
      for (const auto& t : r.stages)
        fmt::print("  {:<10} {:>9} {:>9.3f} {:>17.4g} {:>14.1f} {:>20.2f} {:>22.2f}\n", t.name,
                   t.steps, t.seconds, t.particle_steps_per_second, t.mean_contacts,
                   t.ns_per_contact_step, t.pair_ns_per_contact_step);
      fmt::print("  {:<10} {:>12} {:>9} {:>9} {:>9} {:>9}   (seconds; scan: the pairs' scan of "
                 "their candidates)\n",
                 "stage", "neighbours", "pairs", "scan", "walls", "the rest");
      for (const auto& t : r.stages) {
        const auto& st = t.stage_seconds;
        fmt::print("  {:<10} {:>12.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}\n", t.name,
                   st.neighbours, st.pairs, st.candidate_scan, st.walls,
                   t.seconds - st.neighbours - st.pairs - st.walls);
      }
      fmt::print("  peak memory {:.1f} MiB, {:.0f} bytes per particle\n",
                 static_cast<double>(r.peak_bytes) / 1048576.0,
                 static_cast<double>(r.peak_bytes) / static_cast<double>(r.particles));
      for (const auto& t : r.stages)
        fmt::print("RESULT code=tamp case={} stage={} N={} threads={} steps={} rebuilds={} "
                   "cell_searches={} seconds={:.6g} psps={:.6g} contacts={:.6g} "
                   "ns_per_contact_step={:.6g} "
                   "peak_bytes={} pair_ns_per_contact_step={:.6g} "
                   "touching_ns_per_contact_step={:.6g}\n",
                   bench_case, t.name, r.particles, bench_opts.threads, t.steps, t.rebuilds,
                   t.cell_searches, t.seconds, t.particle_steps_per_second, t.mean_contacts,
                   t.ns_per_contact_step, r.peak_bytes, t.pair_ns_per_contact_step,
                   t.touching_ns_per_contact_step);
      return 0;
    }
    if (*bench) {
      if (bench_opts.pack.empty())
        throw tamp::RunError(
            "tamp bench needs --pack PREFIX (the peers' benchmark) or --case FILE");
      const auto r = tamp::cli::run_peer_benchmark(bench_opts);
      fmt::print("tamp bench: N = {}, threads = {}, law = {}, {} timed steps in {:.3f} s\n",
                 r.particles, bench_opts.threads, bench_opts.law, bench_opts.timed_steps,
                 r.seconds);
      fmt::print("  particle-steps/s = {:.4g}, punch force = {:.4g} N, particle contacts = {}\n",
                 r.particle_steps_per_second, r.punch_force, r.contacts);
      fmt::print(
          "  {:.2f} ns per contact-step; peak memory {:.1f} MiB, {:.0f} bytes per particle\n",
          r.ns_per_contact_step, static_cast<double>(r.peak_bytes) / 1048576.0,
          static_cast<double>(r.peak_bytes) / static_cast<double>(r.particles));
      const double rest = r.seconds - r.neighbour_seconds - r.pair_seconds - r.wall_seconds;
      fmt::print("  stages: neighbours {:.3f} s, pairs {:.3f} s ({:.2f} ns per pair contact-step), "
                 "walls {:.3f} s, integration and the rest {:.3f} s\n",
                 r.neighbour_seconds, r.pair_seconds, r.pair_ns_per_contact_step, r.wall_seconds,
                 rest);
      fmt::print("  of the pairs: the candidates' scan {:.3f} s, the touching pairs {:.3f} s "
                 "({:.2f} ns per pair contact-step)\n",
                 r.candidate_scan_seconds, r.pair_seconds - r.candidate_scan_seconds,
                 r.touching_ns_per_contact_step);
      fmt::print(
          "RESULT code=tamp N={} threads={} steps={} seconds={:.6g} psps={:.6g} Fpunch_N={:.8g} "
          "contacts={} zpunch={:.8g} ns_per_contact_step={:.6g} peak_bytes={} pairs={} "
          "rebuilds={} cell_searches={} pair_ns_per_contact_step={:.6g} neighbour_s={:.6g} "
          "pair_s={:.6g} "
          "wall_s={:.6g} scan_s={:.6g} touching_ns_per_contact_step={:.6g}\n",
          r.particles, bench_opts.threads, bench_opts.timed_steps, r.seconds,
          r.particle_steps_per_second, r.punch_force, r.contacts, r.punch_z, r.ns_per_contact_step,
          r.peak_bytes, r.candidate_pairs, r.rebuilds, r.cell_searches, r.pair_ns_per_contact_step,
          r.neighbour_seconds, r.pair_seconds, r.wall_seconds, r.candidate_scan_seconds,
          r.touching_ns_per_contact_step);
      return 0;
    }
  } catch (const tamp::process::Stopped& e) {
    fmt::print(stderr, "\n{}\n", e.what());
    return 128 + e.signal();
  } catch (const tamp::InputError& e) {
    fmt::print(stderr, "{}", e.what());
    return kInputError;
  } catch (const tamp::RunError& e) {
    fmt::print(stderr, "\nerror: {}\n", e.what());
    return kRunError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "\nerror: {}\n", e.what());
    return kRunError;
  }
  return 0;
}
