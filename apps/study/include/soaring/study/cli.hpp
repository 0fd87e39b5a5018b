#pragma once
// The study program's command line (docs/reproducing.md#the-driver): the
// experiment of the study (docs/model.md#the-experiment), one configuration or a sweep.
//
// A sweep is tau_c list x (random, partial information x memory list, full
// information), each configuration flown in F independent fields with G
// gliders each. The work is split into independent (configuration, field)
// tasks (soaring/study/tasks.hpp); each finished task is two files under
// <out>/tasks/, written atomically, so an interrupted sweep continues with
// --resume and never loses, corrupts or repeats a finished task. At the end
// the summary (<out>/summary.csv, gliders.csv) and the study's two tables
// (<out>/tables.md, also printed on stdout) are built from the task files in
// task order: the same bytes however the tasks were run.
//
//   study --preset reference --fields 2 --gliders 4 --out run1
//   study --config run.toml --resume
//   mpirun -n 4 study_mpi --config run.toml            (built when MPI is found)
//
// Exit codes: 0 done, 1 a task failed, 2 bad configuration (nothing was
// run), 3 stopped by --stop-after (continue with --resume).
//
// soaring::study::cli(argc, argv) is the whole program: apps/study/main.cpp
// calls it, and so can a program that registers glider kinds of its own
// first (soaring/study/kinds.hpp; docs/reproducing.md#adding-a-glider-kind).
// MPI is used when the including translation unit defines SOARING_HAVE_MPI
// (the study_mpi target). With `messages` given, the program's messages
// (configuration errors, a failed task; not the progress lines and tables)
// are appended to it, one line each, instead of going to stderr: the Python
// binding (soaring.study.run) raises them as its exceptions; the tables are
// then not printed (they are in <out>/tables.md), and a failed task returns
// exit code 1 instead of ending the process.

#include <CLI/CLI.hpp>
#include <soaring/study/ranks.hpp>
#include <soaring/study/study.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace soaring::study {

namespace cli_detail {

constexpr int exit_failure = 1;
constexpr int exit_config = 2;
constexpr int exit_stopped = 3;

// The registered glider kinds, one line each, for --help.
inline std::string kinds_text() {
  std::string s = "Glider kinds (--kinds; a kind with memory is flown once per --memory):\n";
  for (const std::string& name : glider_kind_names()) {
    const GliderKind& k = find_glider_kind(name);
    s += "  " + name + std::string(name.size() < 16 ? 16 - name.size() : 1, ' ') +
         k.description + "\n";
  }
  return s;
}

// The median of a non-empty list (the mean of the middle two for an even
// count).
inline double median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::sort(v.begin(), v.end());
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0)
    return "?";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace cli_detail

// The study program: parses the command line and the config file, runs the
// tasks still to run (under MPI: spread over the ranks), writes the summary.
// Returns the exit code.
inline int cli(int argc, char** argv, std::string* messages = nullptr) {
  using namespace cli_detail;
  Ranks ranks(argc, argv);

  CLI::App app{
      "study: the experiment of the soaring study (docs/model.md#the-experiment), one configuration or a sweep.\n"
      "Tasks (configuration, field) are written to <out>/tasks/ as they finish; the summary\n"
      "(<out>/summary.csv, <out>/gliders.csv) and the climb-rate and efficiency tables\n"
      "(stdout and <out>/tables.md) are built at the end. Every key is also a config-file key\n"
      "(--config run.toml, TOML style: 'tau-c = [16, 32, \"inf\"]'); flags override the file,\n"
      "and explicit keys override the preset. <out>/config.toml records the effective\n"
      "configuration. Exit codes: 0 done, 1 a task failed, 2 bad configuration (nothing run),\n"
      "3 stopped by --stop-after."};
  app.footer(
      "Files (SI units, CSV with a header naming units):\n"
      "  <out>/summary.csv   per configuration: tau_c_s (inf: frozen), kind, t_m_s, memory (M),\n"
      "                      gliders, climb_mps, climb_se_mps, efficiency, efficiency_se,\n"
      "                      energy_gain_mps, drag_mps, updraft_mps, gust_mps,\n"
      "                      efficiency_glide, efficiency_glide_se (c_min: the steady glide)\n"
      "  <out>/gliders.csv   every glider: configuration, field, glider and its rates\n"
      "  <out>/tasks/<id>.csv         per glider: climb, energy gain, components [m/s]\n"
      "  <out>/tasks/<id>.series.csv  glider, t_s, x_m, y_m, z_m, energy_m, bank_deg, drag_m,\n"
      "                               updraft_m, gust_m every record-interval\n"
      "  <out>/tasks/runs.log         task, rank, wall_s, machine (CPU model) of every task run\n"
      "Task ids: tau64_partial_tm10_f0, frozen_random_f3, ... A task is finished when its\n"
      "<id>.csv exists; --resume reruns only unfinished tasks.\n" +
      kinds_text());
  app.set_config("--config", "", "read keys from this TOML-style file (unknown keys are errors)");
  app.allow_config_extras(false);

  std::string preset = "paper";
  std::string dynamics;
  double sailplane_cd0 = 0, sailplane_k = 0, wing_loading = 0;
  std::vector<std::string> tau_list, memory_list, kind_list;
  // Integer keys are read as text and converted by parse_integer, which
  // rejects "1e3", "10.0" and values beyond the integer's range by name.
  std::string fields, gliders, n, playouts, depth, threads, batch, seed, planner_seed,
      stop_after_text;
  double duration = 0, t0 = 0, t1 = 0, sigma = 0, record_interval = 0;
  long long stop_after = 0;
  std::string out;
  bool resume = false, dry_run = false, status = false;
  app.add_option("--preset", preset,
                 "paper (default; the published text: 0.5 s decisions, depth 20, 10^4 playouts, bank 0 and "
                 "10 m/s level start, g = 10 m/s^2) or reference (the authors' code: 1 s "
                 "decisions, depth 12, 1000 playouts, random bank and steady-glide start, "
                 "l_c = 10 m, g = 9.80665 m/s^2); both sigma = 1 m/s");
  auto* o_dynamics = app.add_option(
      "--dynamics", dynamics,
      "the aircraft model: glider (default; the paper's, c_L = 1, c_D = 1/15, ~10 m/s) or "
      "sailplane (parabolic polar, bank and c_L control, ~20-30 m/s; docs/dynamics.md)");
  auto* o_cd0 = app.add_option("--sailplane-cd0", sailplane_cd0,
                               "sailplane zero-lift drag coefficient c_D0 (default 0.00947 = "
                               "1/(6400 x 0.0165): best glide 40 with the default k; it does "
                               "not follow --sailplane-k)");
  auto* o_k = app.add_option("--sailplane-k", sailplane_k,
                             "sailplane induced-drag factor k of c_D = c_D0 + k c_L^2 (default "
                             "0.0165)");
  auto* o_wing = app.add_option("--wing-loading", wing_loading,
                                "sailplane wing loading m/S [kg/m^2] (default 35)");
  auto* o_tau = app.add_option("--tau-c", tau_list,
                               "correlation times tau_c [s], comma-separated; inf or frozen: a "
                               "frozen field (default 16,32,64,128,inf)")
                    ->delimiter(',');
  auto* o_memory = app.add_option("--memory", memory_list,
                                  "partial-information memories t_m [s] (M = t_m / 0.5 s samples, "
                                  "an integer; default 2,5,10,15,20,25)")
                       ->delimiter(',');
  auto* o_kinds =
      app.add_option("--kinds", kind_list,
                     "glider kinds, comma-separated, in table order (default random,partial,full;"
                     " the kinds are listed below)")
          ->delimiter(',');
  auto* o_fields =
      app.add_option("--fields", fields, "independent wind fields per configuration (default 10)");
  auto* o_gliders = app.add_option("--gliders", gliders, "gliders per field (default 20)");
  auto* o_duration = app.add_option("--duration", duration, "flight time [s] (default 500)");
  auto* o_t0 = app.add_option("--t0", t0, "start of the climb-rate fit window [s] (default 200)");
  auto* o_t1 = app.add_option("--t1", t1, "end of the fit window [s], <= duration (default 500)");
  auto* o_n = app.add_option("--n", n, "Fourier modes per axis, even, 4..512 (default 64)");
  auto* o_sigma = app.add_option("--sigma", sigma,
                                 "per-component RMS wind [m/s] (default 1, as the reference code; "
                                 "the published text's \"0.5 m/s\" is --sigma 0.5)");
  auto* o_playouts =
      app.add_option("--playouts", playouts, "MCTS playouts per decision (preset: 10000 / 1000)");
  auto* o_depth = app.add_option("--depth", depth, "MCTS depth in decisions (preset: 20 / 12)");
  bool segment_map = false;
  double wind_grid = 0;
  auto* o_map = app.add_option("--segment-map", segment_map,
                               "true: planned segments from the tabulated segment flow map "
                               "instead of an RK4 step (default false; "
                               "docs/planning.md#segment-flow-map)");
  auto* o_batch = app.add_option("--batch", batch,
                                 "MCTS playouts in flight, 1..64 (default 1: sequential UCT; "
                                 "docs/planning.md#batched-playouts)");
  auto* o_grid = app.add_option("--wind-grid", wind_grid,
                                "spacing [m] of the planner's local wind grid, 0: off (default; "
                                "docs/planning.md#wind-grid)");
  std::string choice;
  bool reuse_subtree = false;
  auto* o_choice = app.add_option("--choice", choice,
                                  "the move taken: best-mean (default; the root child with the "
                                  "highest mean value) or most-visited");
  std::string tree_policy;
  auto* o_tree_policy = app.add_option(
      "--tree-policy", tree_policy,
      "the planner's selection among visited children: uct (default), proportional (a draw "
      "weighted by range-normalised mean + 1/sqrt(visits)), proportional-flt-min (the "
      "reference code's normalisation) or reference (the reference code's roulette, unvisited "
      "children included; docs/planning.md#tree-policies)");
  auto* o_reuse = app.add_option("--reuse-subtree", reuse_subtree,
                                 "true: the chosen child's subtree seeds the next decision's "
                                 "tree (default false: a new tree per decision)");
  std::string field_update;
  auto* o_update = app.add_option("--field-update", field_update,
                                  "the wind's mode update: exact (default; the exact "
                                  "Ornstein-Uhlenbeck transition) or euler-maruyama (the "
                                  "reference code's step; docs/wind.md#field-updates)");
  bool series = true;
  auto* o_series = app.add_option("--series", series,
                                  "true (default): write each task's time series "
                                  "(<id>.series.csv); false: only the per-glider results, for "
                                  "large sweeps (the same rates and tables)");
  auto* o_seed = app.add_option("--seed", seed, "seed of fields, starts and planners (default 1)");
  auto* o_planner_seed = app.add_option(
      "--planner-seed", planner_seed,
      "seed of the planners' and random pilots' noise only (default: --seed); the fields and "
      "starts stay those of --seed: a replay with other planner noise");
  auto* o_record =
      app.add_option("--record-interval", record_interval,
                     "seconds between recorded rows (time series and fit; default 0.5)");
  auto* o_threads = app.add_option("--threads", threads,
                                   "OpenMP threads per process, 0: OpenMP's default (results do "
                                   "not depend on it)");
  auto* o_out = app.add_option("--out", out, "output directory (default study_out)");
  app.add_flag("--resume", resume,
               "continue the run in --out: skip finished tasks, rerun missing or incomplete ones");
  app.add_flag("--dry-run", dry_run,
               "print the tasks, the CPU time projected from a short calibration flight of "
               "each configuration on this machine, and the disk the outputs will take; then "
               "exit without writing to --out");
  app.add_flag("--status", status,
               "print how many tasks of this configuration are finished in --out and which "
               "remain, after checking that --out records this configuration (as --resume "
               "would); write nothing. Exit code 2 if --out holds another configuration")
      ->excludes("--dry-run");
  auto* o_stop = app.add_option("--stop-after", stop_after_text,
                                "exit with code 3 after finishing this many tasks (per process) "
                                "while others remain: simulates an interruption (tests)");

  for (CLI::Option* o : {o_fields, o_gliders, o_n, o_playouts, o_depth, o_batch, o_seed,
                         o_planner_seed, o_threads,
                         o_stop})
    o->type_name("INT");

  const auto say = [&](const std::string& text) {
    if (!ranks.root())
      return;
    if (messages != nullptr)
      messages->append(text).push_back('\n');
    else
      std::fprintf(stderr, "study: %s\n", text.c_str());
  };
  // A config file is checked as text first: CLI11 would take a key given
  // twice (the last wins) and read a malformed line as a strange value.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string path;
    if (a == "--config" && i + 1 < argc)
      path = argv[i + 1];
    else if (a.rfind("--config=", 0) == 0)
      path = a.substr(9);
    if (path.empty())
      continue;
    std::ifstream f(path);
    if (!f)
      continue;  // CLI11 reports a missing file
    std::ostringstream text;
    text << f.rdbuf();
    try {
      detail::study::check_config_text(text.str(), path);
    } catch (const soaring::invalid_argument& e) {
      say(e.what());
      return exit_config;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    if (ranks.root())
      return app.exit(e);
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    if (ranks.root())
      return app.exit(e);
    return 0;
  } catch (const CLI::ConfigError& e) {
    // CLI11 says "INI was not able to parse <key>" for a key no option has.
    const std::string what = e.what(), prefix = "INI was not able to parse ";
    if (what.rfind(prefix, 0) == 0)
      say("unknown key '" + what.substr(prefix.size()) +
          "' in the --config file (the keys are the long flags without --, see --help)");
    else
      say(what + " (in the --config file)");
    return exit_config;
  } catch (const CLI::ArgumentMismatch& e) {
    say(std::string(e.what()) + " (an empty list or a missing value; see --help)");
    return exit_config;
  } catch (const CLI::ParseError& e) {
    say(std::string(e.what()) + " (see --help)");
    return exit_config;
  }

  // The preset first, then every key that was given (flag or config file).
  StudyConfig config;
  try {
    config = StudyConfig::from_preset(preset);
    if (o_dynamics->count())
      config.dynamics = parse_dynamics(dynamics);
    if (o_cd0->count())
      config.sailplane.zero_lift_drag = sailplane_cd0;
    if (o_k->count())
      config.sailplane.induced_drag_factor = sailplane_k;
    if (o_wing->count())
      config.sailplane.wing_loading = wing_loading;
    if (o_tau->count())
      config.tau_c = parse_number_list(tau_list, "tau-c", true);
    if (o_memory->count())
      config.memory = parse_number_list(memory_list, "memory", false);
    if (o_kinds->count())
      config.kinds = parse_kind_list(kind_list);
    using detail::study::parse_integer;
    constexpr long long int_min = std::numeric_limits<int>::min();
    constexpr long long int_max = std::numeric_limits<int>::max();
    const auto integer = [&](const std::string& key, const std::string& text) {
      return static_cast<int>(parse_integer(key, text, int_min, int_max));
    };
    if (o_fields->count())
      config.fields = integer("fields", fields);
    if (o_gliders->count())
      config.gliders = integer("gliders", gliders);
    if (o_duration->count())
      config.duration = duration;
    if (o_t0->count())
      config.t0 = t0;
    if (o_t1->count())
      config.t1 = t1;
    if (o_n->count())
      config.n = integer("n", n);
    if (o_sigma->count())
      config.sigma = sigma;
    if (o_playouts->count())
      config.planner.playouts = integer("playouts", playouts);
    if (o_depth->count())
      config.planner.depth = integer("depth", depth);
    if (o_map->count())
      config.segment_map = segment_map;
    if (o_batch->count())
      config.planner.batch = integer("batch", batch);
    if (o_grid->count())
      config.planner.wind_grid.spacing = wind_grid;
    if (o_seed->count())
      config.seed = static_cast<std::uint64_t>(
          parse_integer("seed", seed, 0, std::numeric_limits<long long>::max()));
    if (o_planner_seed->count())
      config.planner_seed = static_cast<std::uint64_t>(parse_integer(
          "planner-seed", planner_seed, 0, std::numeric_limits<long long>::max()));
    if (o_choice->count())
      config.planner.choice = parse_choice(choice);
    if (o_tree_policy->count())
      config.tree_policy = parse_tree_policy(tree_policy);
    if (o_reuse->count())
      config.planner.reuse_subtree = reuse_subtree;
    if (o_update->count())
      config.field_update = parse_field_update(field_update);
    if (o_series->count())
      config.series = series;
    if (o_record->count())
      config.flight.record_interval = record_interval;
    if (o_threads->count())
      config.threads = integer("threads", threads);
    if (o_out->count())
      config.out = out;
    if (o_stop->count())
      stop_after = parse_integer("stop-after", stop_after_text, 1,
                                 std::numeric_limits<long long>::max());
    config.validate();
  } catch (const soaring::invalid_argument& e) {
    say(e.what());
    return exit_config;
  }

  if (status) {  // nothing is written to --out
    if (!ranks.root())
      return 0;
    try {
      check_recorded_config(config);
    } catch (const soaring::invalid_argument& e) {
      say(e.what());
      return exit_config;
    }
    const std::vector<StudyConfiguration> confs = configurations(config);
    const std::vector<Task> all = tasks(config);
    std::vector<int> done(confs.size(), 0);
    std::size_t finished = 0;
    std::map<std::string, std::string> kind_of;  // task id -> kind
    std::map<std::string, int> to_run;           // kind -> unfinished tasks
    for (const Task& t : all) {
      kind_of[t.id()] = t.configuration.kind;
      if (task_finished(config, t)) {
        ++done[t.index / static_cast<std::size_t>(config.fields)];  // fields per configuration
        ++finished;
      } else {
        ++to_run[t.configuration.kind];
      }
    }
    std::printf("study --status: out = %s: %zu of %zu tasks finished, %zu to run\n",
                config.out.string().c_str(), finished, all.size(), all.size() - finished);
    for (std::size_t k = 0; k < confs.size(); ++k)
      if (done[k] < config.fields)
        std::printf("  %-22s %d of %d fields finished\n", confs[k].id().c_str(), done[k],
                    config.fields);
    // Wall time by kind from runs.log (runs of this configuration's tasks
    // only), and the time to go at each kind's median: a run that shared
    // the machine with other work takes several times its quiet time, and
    // the median is not pulled up by a few such runs as the mean is.
    std::map<std::string, std::vector<double>> wall;  // kind -> seconds of each run
    double total = 0.0;
    int runs = 0;
    for (const RunRecord& r : read_run_log(config)) {
      const auto it = kind_of.find(r.task);
      if (it == kind_of.end())
        continue;
      wall[it->second].push_back(r.wall_s);
      total += r.wall_s;
      ++runs;
    }
    std::printf("wall time of the task runs in tasks/runs.log: %s over %d runs\n",
                clock_text(total).c_str(), runs);
    double to_go = 0.0;
    std::string unknown;
    for (const std::string& kind : config.kinds) {
      const auto w = wall.find(kind);
      const int left = to_run[kind];
      if (w == wall.end()) {
        if (left > 0)
          unknown += " " + kind;
        continue;
      }
      const std::vector<double>& s = w->second;
      double sum = 0.0;
      for (const double x : s)
        sum += x;
      const double med = median(s);
      to_go += left * med;
      std::printf("  %-22s %zu runs, %s, median %.0f s, mean %.0f s per task; %d to run\n",
                  kind.c_str(), s.size(), clock_text(sum).c_str(), med,
                  sum / static_cast<double>(s.size()), left);
    }
    if (finished < all.size())
      std::printf("to go at those medians: %s%s\n", clock_text(to_go).c_str(),
                  unknown.empty() ? ""
                                  : (" and the tasks of kinds without a run yet:" + unknown).c_str());
    return 0;
  }

  if (dry_run) {  // nothing is written to --out
    if (!ranks.root())
      return 0;
    const std::vector<StudyConfiguration> confs = configurations(config);
    std::printf("study --dry-run: %zu tasks = %zu configurations x %d fields, %d gliders each, "
                "%s s of flight; out = %s\n",
                confs.size() * static_cast<std::size_t>(config.fields), confs.size(),
                config.fields, config.gliders, detail::study::shortest(config.duration).c_str(),
                config.out.string().c_str());
    for (const StudyConfiguration& c : confs)
      std::printf("  %s_f0 .. %s_f%d\n", c.id().c_str(), c.id().c_str(), config.fields - 1);
    try {
      const RunProjection p = project_run(config);
      std::printf("calibration on this machine (CPU s per glider and second of flight):\n");
      for (const auto& c : p.calibration)
        std::printf("  %-16s %.4g\n", c.configuration.c_str(), c.cpu_per_glider_second);
      std::printf("projected CPU time: %s (%.4g core-hours; an upper estimate: the field's cost "
                  "is shared by more gliders in the real tasks)\n",
                  clock_text(p.cpu_seconds).c_str(), p.cpu_seconds / 3600.0);
      std::printf("projected disk: %s in %s\n", detail::study::bytes_text(p.disk_bytes).c_str(),
                  task_dir(config).string().c_str());
    } catch (const std::exception& e) {
      say(std::string("the calibration failed: ") + e.what());
      return exit_failure;
    }
    return 0;
  }

  // The output directory (rank 0 alone touches it before the work starts).
  const std::vector<Task> all = tasks(config);
  std::vector<std::int64_t> pending;  // indices into `all`; [0] = -1: configuration error
  if (ranks.root()) {
    try {
      for (const Task& t : prepare_output(config, resume))
        pending.push_back(static_cast<std::int64_t>(t.index));
    } catch (const soaring::invalid_argument& e) {
      say(e.what());
      pending.assign(1, -1);
    } catch (const std::exception& e) {
      say(std::string("soaring: invalid out = ") + config.out.string() + " (" + e.what() + ")");
      pending.assign(1, -1);
    }
  }
  ranks.broadcast(pending);
  if (!pending.empty() && pending.front() < 0)
    return exit_config;

#if defined(_OPENMP)
  if (config.threads > 0)
    omp_set_num_threads(config.threads);
  const int omp_threads = omp_get_max_threads();
#else
  const int omp_threads = 1;
#endif
  const auto total = static_cast<std::int64_t>(pending.size());
  say(std::to_string(all.size()) + " tasks (" + std::to_string(all.size() - pending.size()) +
      " already finished), " + std::to_string(ranks.size()) + " process(es) x " +
      std::to_string(omp_threads) + " thread(s), out = " + config.out.string());

  const auto started = std::chrono::steady_clock::now();
  bool stopped = false;
  {
    Counters counters(ranks);
    long long ran = 0;
    while (true) {
      const std::int64_t claim = counters.fetch_increment(0);
      if (claim >= total)
        break;
      if (stop_after > 0 && ran >= stop_after) {  // work remains: stop here
        stopped = true;
        break;
      }
      const Task& task = all[static_cast<std::size_t>(pending[static_cast<std::size_t>(claim)])];
      try {
        const TaskResult r = run_task(config, task);
        write_task(config, r);
        append_run_log(config, task, ranks.rank(), r.seconds);
      } catch (const std::exception& e) {
        const std::string what = "task " + task.id() + " failed on rank " +
                                 std::to_string(ranks.rank()) + ": " + e.what();
        if (messages != nullptr && ranks.size() == 1) {
          messages->append(what).push_back('\n');
          return exit_failure;
        }
        std::fprintf(stderr, "study: %s\n", what.c_str());
        ranks.abort(exit_failure);
      }
      ++ran;
      const std::int64_t done = counters.fetch_increment(1) + 1;
      if (ranks.root()) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const double rate = static_cast<double>(done) / elapsed;  // tasks per second
        std::fprintf(stderr, "[%lld/%lld] %.2f tasks/min, ETA %s  (%s)\n",
                     static_cast<long long>(done), static_cast<long long>(total), 60.0 * rate,
                     clock_text(static_cast<double>(total - done) / rate).c_str(),
                     task.id().c_str());
      }
    }
    ranks.barrier();  // every rank's files are written
  }
  if (ranks.any(stopped)) {
    say("stopped by --stop-after " + std::to_string(stop_after) +
        "; continue with --resume --out " + config.out.string());
    return exit_stopped;
  }
  if (!ranks.root())
    return 0;
  try {
    const std::string tables = write_results(config);
    if (messages != nullptr)
      return 0;  // the caller reads tables.md
    std::fputs(tables.c_str(), stdout);
    std::fflush(stdout);
    say("wrote " + (config.out / "summary.csv").string() +
        ", gliders.csv, tables.md, config.toml; " +
        (config.series ? "time series in " + task_dir(config).string() + "/<task>.series.csv"
                       : "per-glider results in " + task_dir(config).string() +
                             "/<task>.csv (no time series: series = false)"));
  } catch (const std::exception& e) {
    say(std::string("building the summary failed: ") + e.what());
    return exit_failure;
  }
  return 0;
}

}  // namespace soaring::study
