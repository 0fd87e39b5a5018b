// The study program (soaring/study/cli.hpp): its keys on the command line
// and in the config file (CLI11), the StudyConfig they give, and what the
// program then does: --status, --dry-run, or the run of the tasks still to
// run and the summary.
//
// Compiled into each program rather than into soaring_study: the processes
// are MPI ranks when the target defines SOARING_HAVE_MPI (study_mpi;
// soaring/study/ranks.hpp), and CLI11 is needed here alone.

#include "soaring/study/cli.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "soaring/study/ranks.hpp"
#include "soaring/study/study.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace soaring::study {
namespace {

using cli_detail::Counters;
using cli_detail::Ranks;

constexpr int exit_failure = 1;
constexpr int exit_config = 2;
constexpr int exit_stopped = 3;

// ---------------------------------------------------------------------------
// Text helpers.
// ---------------------------------------------------------------------------

// The median of a non-empty list (the mean of the middle two for an even
// count).
double median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::sort(v.begin(), v.end());
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0)
    return "?";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

// The program's messages: on rank 0, appended to `messages` when given (one
// line each), else to stderr.
struct Say {
  bool root;  // rank 0 (the one that speaks)
  std::string* messages;

  void operator()(const std::string& text) const {
    if (!root)
      return;
    // One line each, whatever the arguments held (a newline in a value
    // is shown as \x0a).
    const std::string line = detail::study::printable(text);
    if (messages != nullptr)
      messages->append(line).push_back('\n');
    else
      std::fprintf(stderr, "study: %s\n", line.c_str());
  }
};

// ---------------------------------------------------------------------------
// The keys.
// ---------------------------------------------------------------------------

const char* const program_description =
    "study: the experiment of the soaring study (docs/model.md#the-experiment), one configuration or a sweep.\n"
    "Tasks (configuration, field) are written to <out>/tasks/ as they finish; the summary\n"
    "(<out>/summary.csv, <out>/gliders.csv) and the climb-rate and efficiency tables\n"
    "(stdout and <out>/tables.md) are built at the end. Every key is also a config-file key\n"
    "(--config run.toml, TOML style: 'tau-c = [16, 32, \"inf\"]'); flags override the file,\n"
    "and explicit keys override the preset. <out>/config.toml records the effective\n"
    "configuration. Exit codes: 0 done, 1 a task failed, 2 bad configuration (nothing run),\n"
    "3 stopped by --stop-after.";

std::string footer_text() {
  return "Files (SI units, CSV with a header naming units):\n"
         "  <out>/summary.csv   per configuration: tau_c_s (inf: frozen), kind, t_m_s, memory (M),\n"
         "                      gliders, climb_mps, climb_se_mps, efficiency, efficiency_se,\n"
         "                      energy_gain_mps, drag_mps, updraft_mps, gust_mps,\n"
         "                      efficiency_glide, efficiency_glide_se (c_min: the steady glide)\n"
         "  <out>/gliders.csv   every glider: configuration, field, glider and its rates\n"
         "  <out>/tasks/<id>.csv         per glider: climb, energy gain, components [m/s]\n"
         "  <out>/tasks/<id>.series.csv  glider, t_s, x_m, y_m, z_m, energy_m, bank_deg, drag_m,\n"
         "                               updraft_m, gust_m every record-interval\n"
         "  <out>/tasks/runs.log         task, rank, wall_s of every task run\n"
         "Task ids: tau64_partial_tm10_f0, frozen_random_f3, ... A task is finished when its\n"
         "<id>.csv exists; --resume reruns only unfinished tasks.\n" +
         catalogue_text();
}

// The values of the keys as CLI11 reads them; a key counts only if it was
// given (flag or config file). Integer keys are read as text and converted
// by parse_integer, which rejects "1e3", "10.0" and values beyond the
// integer's range by name.
struct Keys {
  std::string preset = "paper";
  std::string dynamics, kernel;
  double sailplane_cd0 = 0, sailplane_k = 0, wing_loading = 0, sailplane_cl_min = 0,
         sailplane_cl_max = 0, decision_interval = 0, box = 0;
  std::vector<std::string> tau_c, memory_s, kinds;
  std::string fields, gliders, n, playouts, depth, threads, batch, seed, planner_seed, stop_after;
  double duration = 0, t0 = 0, t1 = 0, sigma = 0, record_interval = 0, wind_grid = 0;
  std::string segment_map, reuse_subtree, series;  // booleans, read by parse_bool
  std::string choice, tree_policy, field_update, out;
  bool resume = false, dry_run = false, status = false;
};

// An integer key (read as text, shown as INT in --help).
CLI::Option* add_integer(CLI::App& app, const std::string& flag, std::string& text,
                         const std::string& help) {
  return app.add_option(flag, text, help)->type_name("INT");
}

// The preset and the aircraft model.
void add_dynamics_keys(CLI::App& app, Keys& k) {
  app.add_option("--preset", k.preset,
                 "paper (default; the published text: 0.5 s decisions, depth 20, 10^4 playouts, bank 0 and "
                 "10 m/s level start, g = 10 m/s^2) or reference (the authors' code: 1 s "
                 "decisions, depth 12, 1000 playouts, random bank and steady-glide start, "
                 "l_c = 10 m, g = 9.80665 m/s^2); both sigma = 1 m/s");
  app.add_option("--dynamics", k.dynamics,
                 "the aircraft model: glider (default; the paper's, c_L = 1, c_D = 1/15, "
                 "~10 m/s), sailplane (parabolic polar, bank and c_L control, ~20-30 m/s; "
                 "docs/dynamics.md) or another registered model (listed below)");
  app.add_option("--sailplane-cd0", k.sailplane_cd0,
                 "sailplane zero-lift drag coefficient c_D0 (default 0.00947 = "
                 "1/(6400 x 0.0165): best glide 40 with the default k; it does "
                 "not follow --sailplane-k)");
  app.add_option("--sailplane-k", k.sailplane_k,
                 "sailplane induced-drag factor k of c_D = c_D0 + k c_L^2 (default "
                 "0.0165)");
  app.add_option("--wing-loading", k.wing_loading,
                 "sailplane wing loading m/S [kg/m^2] (default 35)");
  app.add_option("--sailplane-cl-min", k.sailplane_cl_min,
                 "sailplane's smallest lift coefficient (default 0.3; levels 0.1 apart)");
  app.add_option("--sailplane-cl-max", k.sailplane_cl_max,
                 "sailplane's largest lift coefficient (default 1.4); equal to "
                 "--sailplane-cl-min: bank moves only, at that c_L");
  app.add_option("--decision-interval", k.decision_interval,
                 "seconds between decisions, a multiple of the 0.05 s step (preset: 0.5 / 1); "
                 "the planner's horizon is depth + 1 intervals");
}

// The sweep's lists, its size, the flight and fit window, the wind.
void add_sweep_keys(CLI::App& app, Keys& k) {
  app.add_option("--tau-c", k.tau_c,
                 "correlation times tau_c [s], comma-separated; inf or frozen: a "
                 "frozen field (default 16,32,64,128,inf)")
      ;
  app.add_option("--memory", k.memory_s,
                 "partial-information memories t_m [s] (M = t_m / 0.5 s samples, "
                 "an integer; default 2,5,10,15,20,25)")
      ;
  app.add_option("--kernel", k.kernel,
                 "the partial kind's prior: kolmogorov (default; the paper's), lattice, "
                 "squared-exponential or another registered kernel (listed below)");
  app.add_option("--kinds", k.kinds,
                 "glider kinds, comma-separated, in table order (default random,partial,full;"
                 " the kinds are listed below)")
      ;
  add_integer(app, "--fields", k.fields, "independent wind fields per configuration (default 10)");
  add_integer(app, "--gliders", k.gliders, "gliders per field (default 20)");
  app.add_option("--duration", k.duration, "flight time [s] (default 500)");
  app.add_option("--t0", k.t0, "start of the climb-rate fit window [s] (default 200)");
  app.add_option("--t1", k.t1, "end of the fit window [s], <= duration (default 500)");
  add_integer(app, "--n", k.n, "Fourier modes per axis, even, 4..512 (default 64)");
  app.add_option("--sigma", k.sigma,
                 "per-component RMS wind [m/s] (default 1, as the reference code; "
                 "the published text's \"0.5 m/s\" is --sigma 0.5)");
  app.add_option("--box", k.box,
                 "side of the periodic box [m] (default 500); the same resolution in a "
                 "larger box needs n scaled with it");
}

// The planner: its size, its speed-ups, its move and tree policy.
void add_planner_keys(CLI::App& app, Keys& k) {
  add_integer(app, "--playouts", k.playouts, "MCTS playouts per decision (preset: 10000 / 1000)");
  add_integer(app, "--depth", k.depth, "MCTS depth in decisions (preset: 20 / 12)");
  app.add_option("--segment-map", k.segment_map,
                 "true: planned segments from the tabulated segment flow map "
                 "instead of an RK4 step (default false; "
                 "docs/planning.md#segment-flow-map)");
  add_integer(app, "--batch", k.batch,
              "MCTS playouts in flight, 1..64 (default 1: sequential UCT; "
              "docs/planning.md#batched-playouts)");
  app.add_option("--wind-grid", k.wind_grid,
                 "spacing [m] of the planner's local wind grid, 0: off (default; "
                 "docs/planning.md#wind-grid)");
  app.add_option("--choice", k.choice,
                 "the move taken: best-mean (default; the root child with the "
                 "highest mean value) or most-visited");
  app.add_option(
      "--tree-policy", k.tree_policy,
      "the planner's selection among visited children: uct (default), proportional (a draw "
      "weighted by range-normalised mean + 1/sqrt(visits)), proportional-flt-min (the "
      "reference code's normalisation) or reference (the reference code's roulette, unvisited "
      "children included; docs/planning.md#tree-policies)");
  app.add_option("--reuse-subtree", k.reuse_subtree,
                 "true: the chosen child's subtree seeds the next decision's "
                 "tree (default false: a new tree per decision)");
}

// The field update, the outputs, the seeds and the threads.
void add_run_keys(CLI::App& app, Keys& k) {
  app.add_option("--field-update", k.field_update,
                 "the wind's mode update: exact (default; the exact "
                 "Ornstein-Uhlenbeck transition) or euler-maruyama (the "
                 "reference code's step; docs/wind.md#field-updates)");
  app.add_option("--series", k.series,
                 "true (default): write each task's time series "
                 "(<id>.series.csv); false: only the per-glider results, for "
                 "large sweeps (the same rates and tables)");
  add_integer(app, "--seed", k.seed, "seed of fields, starts and planners (default 1)");
  add_integer(app, "--planner-seed", k.planner_seed,
              "seed of the planners' and random pilots' noise only (default: --seed); the fields and "
              "starts stay those of --seed: a replay with other planner noise");
  app.add_option("--record-interval", k.record_interval,
                 "seconds between recorded rows (time series and fit; default 0.5)");
  add_integer(app, "--threads", k.threads,
              "OpenMP threads per process, 0: OpenMP's default (results do "
              "not depend on it)");
  app.add_option("--out", k.out, "output directory (default study_out)");
}

// What the program does: run, resume, only project or report; stop early.
void add_mode_keys(CLI::App& app, Keys& k) {
  app.add_flag("--resume", k.resume,
               "continue the run in --out: skip finished tasks, rerun missing or incomplete ones");
  app.add_flag("--dry-run", k.dry_run,
               "print the tasks, the CPU time projected from a short calibration flight of "
               "each configuration on this machine, and the disk the outputs will take; then "
               "exit without writing to --out");
  app.add_flag("--status", k.status,
               "print how many tasks of this configuration are finished in --out and which "
               "remain, after checking that --out records this configuration (as --resume "
               "would); write nothing. Exit code 2 if --out holds another configuration")
      ->excludes("--dry-run");
  add_integer(app, "--stop-after", k.stop_after,
              "exit with code 3 after finishing this many tasks (per process) "
              "while others remain: simulates an interruption (tests)");
}

// Every key, in the order of --help.
void add_keys(CLI::App& app, Keys& k) {
  app.footer(footer_text());
  app.set_config("--config", "", "read keys from this TOML-style file (unknown keys are errors)");
  app.allow_config_extras(false);
  add_dynamics_keys(app, k);
  add_sweep_keys(app, k);
  add_planner_keys(app, k);
  add_run_keys(app, k);
  add_mode_keys(app, k);
}

// ---------------------------------------------------------------------------
// The config file and the command line.
// ---------------------------------------------------------------------------

// Checks each --config file as text first: CLI11 would take a key given
// twice (the last wins) and read a malformed line as a strange value.
// False (the error said) if one is bad; a missing file is CLI11's to report.
bool config_files_ok(int argc, char** argv, const Say& say) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string path;
    if (a == "--config" && i + 1 < argc)
      path = argv[i + 1];
    else if (a.rfind("--config=", 0) == 0)
      path = a.substr(9);
    if (path.empty())
      continue;
    try {
      detail::study::check_config_text(detail::study::read_config_file(path), path);
    } catch (const soaring::invalid_argument& e) {
      say(e.what());
      return false;
    }
  }
  return true;
}

// A flag given twice on the command line (CLI11 would say "At Most 1
// required but received 2"): said by name. False if one is.
bool flags_once(int argc, char** argv, const Say& say) {
  std::map<std::string, int> seen;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--")
      continue;
    a = a.substr(0, a.find('='));
    if (const auto it = seen.find(a); it != seen.end()) {
      say("soaring: invalid " + a.substr(2) + " = given twice (arguments " +
          std::to_string(it->second) + " and " + std::to_string(i) +
          ") (allowed: each flag at most once; a list is one comma-separated value)");
      return false;
    }
    seen.emplace(a, i);
  }
  return true;
}

// Parses the command line and the config file. The exit code if the program
// ends here (help printed, or CLI11's error said in the study's words), else
// nothing.
std::optional<int> parse_arguments(CLI::App& app, int argc, char** argv, const Say& say) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return say.root ? app.exit(e) : 0;
  } catch (const CLI::CallForAllHelp& e) {
    return say.root ? app.exit(e) : 0;
  } catch (const CLI::ConfigError& e) {
    // CLI11 says "INI was not able to parse <key>" for a key no option has.
    const std::string what = e.what(), prefix = "INI was not able to parse ";
    if (what.rfind(prefix, 0) == 0)
      say("unknown key '" + what.substr(prefix.size()) +
          "' in the --config file (the keys are the long flags without --, see --help)");
    else
      say(what + " (in the --config file)");
    return exit_config;
  } catch (const CLI::ExtrasError&) {
    // Arguments no flag takes: named in the study's words.
    std::string extras;
    for (const std::string& a : app.remaining())
      extras += (extras.empty() ? "'" : " '") + a + "'";
    say("soaring: invalid argument " + extras +
        " (allowed: the flags of --help, each followed by its value; lists comma-separated)");
    return exit_config;
  } catch (const CLI::ArgumentMismatch& e) {
    say(std::string(e.what()) + " (an empty list or a missing value; see --help)");
    return exit_config;
  } catch (const CLI::ParseError& e) {
    say(std::string(e.what()) + " (see --help)");
    return exit_config;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// The keys given, applied to the preset's StudyConfig.
// ---------------------------------------------------------------------------

// An integer key in [lo, hi], the key's own range (the one validate()
// checks), so that "1e3" or a value beyond it is refused naming that range.
int integer_key(const std::string& key, const std::string& text, long long lo, long long hi) {
  return static_cast<int>(detail::study::parse_integer(key, text, lo, hi));
}

long long count_key(const std::string& key, const std::string& text, long long lo) {
  return detail::study::parse_integer(key, text, lo, std::numeric_limits<long long>::max());
}

// The aircraft, the sweep and the wind (throws naming a bad key).
void apply_experiment_keys(const CLI::App& app, const Keys& k, StudyConfig& config) {
  const auto given = [&](const char* flag) { return app.count(flag) > 0; };
  if (given("--dynamics"))
    config.dynamics = find_dynamics(detail::study::trim(k.dynamics)).name;
  if (given("--kernel"))
    config.kernel = find_kernel(detail::study::trim(k.kernel)).name;
  if (given("--sailplane-cd0"))
    config.sailplane.zero_lift_drag = k.sailplane_cd0;
  if (given("--sailplane-k"))
    config.sailplane.induced_drag_factor = k.sailplane_k;
  if (given("--wing-loading"))
    config.sailplane.wing_loading = k.wing_loading;
  if (given("--sailplane-cl-min"))
    config.sailplane.lift_coefficient_min = k.sailplane_cl_min;
  if (given("--sailplane-cl-max"))
    config.sailplane.lift_coefficient_max = k.sailplane_cl_max;
  if (given("--decision-interval"))
    config.glider.decision_interval = k.decision_interval;
  if (given("--box"))
    config.box = k.box;
  if (given("--tau-c"))
    config.tau_c = parse_number_list(k.tau_c, "tau-c", true);
  if (given("--memory"))
    config.memory_s = parse_number_list(k.memory_s, "memory", false);
  if (given("--kinds"))
    config.kinds = parse_kind_list(k.kinds);
  if (given("--fields"))
    config.fields = integer_key("fields", k.fields, 1, StudyConfig::max_fields);
  if (given("--gliders"))
    config.gliders = integer_key("gliders", k.gliders, 1, StudyConfig::max_gliders);
  if (given("--duration"))
    config.duration = k.duration;
  if (given("--t0"))
    config.t0 = k.t0;
  if (given("--t1"))
    config.t1 = k.t1;
  if (given("--n"))
    config.n = integer_key("n", k.n, 4, 512);
  if (given("--sigma"))
    config.sigma = k.sigma;
}

// The planner, the seeds and the run (throws naming a bad key; of two bad
// keys, the first in this order).
void apply_planner_and_run_keys(const CLI::App& app, const Keys& k, StudyConfig& config) {
  const auto given = [&](const char* flag) { return app.count(flag) > 0; };
  if (given("--playouts"))
    config.planner.playouts = integer_key("playouts", k.playouts, 1, MctsParams::max_playouts);
  if (given("--depth"))
    config.planner.depth = integer_key("depth", k.depth, 1, MctsParams::max_depth);
  if (given("--segment-map"))
    config.segment_map = detail::study::parse_bool("segment-map", k.segment_map);
  if (given("--batch"))
    config.planner.batch = integer_key("batch", k.batch, 1, MctsParams::max_batch);
  if (given("--wind-grid"))
    config.planner.wind_grid.spacing = k.wind_grid;
  if (given("--seed"))
    config.seed = static_cast<std::uint64_t>(count_key("seed", k.seed, 0));
  if (given("--planner-seed"))
    config.planner_seed = static_cast<std::uint64_t>(count_key("planner-seed", k.planner_seed, 0));
  if (given("--choice"))
    config.planner.choice = parse_choice(k.choice);
  if (given("--tree-policy"))
    config.tree_policy = parse_tree_policy(k.tree_policy);
  if (given("--reuse-subtree"))
    config.planner.reuse_subtree = detail::study::parse_bool("reuse-subtree", k.reuse_subtree);
  if (given("--field-update"))
    config.field_update = parse_field_update(k.field_update);
  if (given("--series"))
    config.series = detail::study::parse_bool("series", k.series);
  if (given("--record-interval"))
    config.flight.record_interval = k.record_interval;
  if (given("--threads"))
    config.threads = integer_key("threads", k.threads, 0, StudyConfig::max_threads);
  if (given("--out"))
    config.out = k.out;
}

// The preset, then every key that was given (flag or config file),
// validated; and --stop-after (0: not given). False (the error said) for a
// bad key.
bool configure(const CLI::App& app, const Keys& k, const Say& say, StudyConfig& config,
               long long& stop_after) {
  try {
    config = StudyConfig::from_preset(k.preset);
    apply_experiment_keys(app, k, config);
    apply_planner_and_run_keys(app, k, config);
    if (app.count("--stop-after") > 0)
      stop_after = count_key("stop-after", k.stop_after, 1);
    config.validate();
  } catch (const soaring::invalid_argument& e) {
    say(e.what());
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// --status (nothing is written to --out).
// ---------------------------------------------------------------------------

// The tasks of a configuration: finished or not, by kind.
struct TaskCount {
  std::size_t all = 0, finished = 0;
  std::map<std::string, std::string> kind_of;  // task id -> kind
  std::map<std::string, int> to_run;           // kind -> unfinished tasks
};

// Counts the finished tasks and prints them, with the unfinished
// configurations.
TaskCount print_finished(const StudyConfig& config) {
  const std::vector<StudyConfiguration> confs = configurations(config);
  const std::vector<Task> all = tasks(config);
  std::vector<int> done(confs.size(), 0);
  TaskCount count;
  count.all = all.size();
  for (const Task& t : all) {
    count.kind_of[t.id()] = t.configuration.kind;
    if (task_finished(config, t)) {
      ++done[t.index / static_cast<std::size_t>(config.fields)];  // fields per configuration
      ++count.finished;
    } else {
      ++count.to_run[t.configuration.kind];
    }
  }
  std::printf("study --status: out = %s: %zu of %zu tasks finished, %zu to run\n",
              config.out.string().c_str(), count.finished, count.all,
              count.all - count.finished);
  for (std::size_t k = 0; k < confs.size(); ++k)
    if (done[k] < config.fields)
      std::printf("  %-22s %d of %d fields finished\n", confs[k].id().c_str(), done[k],
                  config.fields);
  return count;
}

// Wall time by kind from runs.log (runs of this configuration's tasks
// only), and the time to go at each kind's median: a run that shared the
// machine with other work takes several times its quiet time, and the
// median is not pulled up by a few such runs as the mean is.
void print_wall_times(const StudyConfig& config, const TaskCount& count) {
  std::map<std::string, std::vector<double>> wall;  // kind -> seconds of each run
  double total = 0.0;
  int runs = 0;
  for (const RunRecord& r : read_run_log(config)) {
    const auto it = count.kind_of.find(r.task);
    if (it == count.kind_of.end())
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
    const auto left_it = count.to_run.find(kind);
    const int left = left_it == count.to_run.end() ? 0 : left_it->second;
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
  if (count.finished < count.all)
    std::printf("to go at those medians: %s%s\n", clock_text(to_go).c_str(),
                unknown.empty() ? ""
                                : (" and the tasks of kinds without a run yet:" + unknown).c_str());
}

int print_status(const StudyConfig& config, const Say& say) {
  try {
    check_recorded_config(config);
  } catch (const soaring::invalid_argument& e) {
    say(e.what());
    return exit_config;
  }
  print_wall_times(config, print_finished(config));
  return 0;
}

// ---------------------------------------------------------------------------
// --dry-run (nothing is written to --out).
// ---------------------------------------------------------------------------

int print_dry_run(const StudyConfig& config, const Say& say) {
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

// ---------------------------------------------------------------------------
// The run.
// ---------------------------------------------------------------------------

// The output directory (rank 0 alone touches it before the work starts):
// the indices into tasks(config) of the tasks to run, on every rank; nothing
// (the error said) for a bad --out or --resume.
std::optional<std::vector<std::int64_t>> pending_tasks(const StudyConfig& config, bool resume,
                                                       const Ranks& ranks, const Say& say,
                                                       OutLock& lock) {
  std::vector<std::int64_t> pending;  // [0] = -1: configuration error
  if (ranks.root()) {
    try {
      lock = lock_output(config);  // before anything is written to --out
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
    return std::nullopt;
  return pending;
}

// The OpenMP threads of each process (after --threads).
int thread_count(const StudyConfig& config) {
#if defined(_OPENMP)
  if (config.threads > 0)
    omp_set_num_threads(config.threads);
  return omp_get_max_threads();
#else
  (void)config;
  return 1;
#endif
}

// Runs one task and writes its files. A failure with `messages` on one
// process is appended to them (false); otherwise it ends every rank.
bool run_one_task(const StudyConfig& config, const Task& task, const Ranks& ranks,
                  std::string* messages) {
  try {
    const TaskResult r = run_task(config, task);
    write_task(config, r);
    append_run_log(config, task, ranks.rank(), r.seconds);
  } catch (const std::exception& e) {
    const std::string what = "task " + task.id() + " failed on rank " +
                             std::to_string(ranks.rank()) + ": " + e.what();
    if (messages != nullptr && ranks.size() == 1) {
      messages->append(what).push_back('\n');
      return false;
    }
    std::fprintf(stderr, "study: %s\n", what.c_str());
    ranks.abort(exit_failure);
  }
  return true;
}

void print_progress(std::int64_t done, std::int64_t total,
                    std::chrono::steady_clock::time_point started, const Task& task) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double rate = static_cast<double>(done) / elapsed;  // tasks per second
  std::fprintf(stderr, "[%lld/%lld] %.2f tasks/min, ETA %s  (%s)\n", static_cast<long long>(done),
               static_cast<long long>(total), 60.0 * rate,
               clock_text(static_cast<double>(total - done) / rate).c_str(), task.id().c_str());
}

// How the run of the pending tasks ended.
enum class Ran { all, stopped, failed };

// Every rank takes the next unclaimed task when it is free, until none is
// left or it has run --stop-after tasks while work remains.
Ran run_pending(const StudyConfig& config, const std::vector<Task>& all,
                const std::vector<std::int64_t>& pending, long long stop_after,
                const Ranks& ranks, std::string* messages) {
  const auto total = static_cast<std::int64_t>(pending.size());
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
      if (!run_one_task(config, task, ranks, messages))
        return Ran::failed;
      ++ran;
      const std::int64_t done = counters.fetch_increment(1) + 1;
      if (ranks.root())
        print_progress(done, total, started, task);
    }
    ranks.barrier();  // every rank's files are written
  }
  return ranks.any(stopped) ? Ran::stopped : Ran::all;
}

// The summary, the gliders and the tables from the task files (rank 0).
int write_summary(const StudyConfig& config, const Say& say, std::string* messages) {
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

int run_study(const StudyConfig& config, bool resume, long long stop_after, const Ranks& ranks,
              const Say& say, std::string* messages) {
  const std::vector<Task> all = tasks(config);
  OutLock lock;  // --out is this run's until it returns
  const std::optional<std::vector<std::int64_t>> pending =
      pending_tasks(config, resume, ranks, say, lock);
  if (!pending)
    return exit_config;
  const int omp_threads = thread_count(config);
  say(std::to_string(all.size()) + " tasks (" + std::to_string(all.size() - pending->size()) +
      " already finished), " + std::to_string(ranks.size()) + " process(es) x " +
      std::to_string(omp_threads) + " thread(s), out = " + config.out.string());
  switch (run_pending(config, all, *pending, stop_after, ranks, messages)) {
    case Ran::failed:
      return exit_failure;
    case Ran::stopped:
      say("stopped by --stop-after " + std::to_string(stop_after) +
          "; continue with --resume --out " + config.out.string());
      return exit_stopped;
    case Ran::all:
      break;
  }
  return ranks.root() ? write_summary(config, say, messages) : 0;
}

// The command line and its --config files read and checked: the exit code
// if the program ends here (help printed, or a key refused and said), else
// nothing, with `keys`, `config` and `stop_after` set.
std::optional<int> read_keys(int argc, char** argv, const Say& say, Keys& keys,
                             StudyConfig& config, long long& stop_after) {
  CLI::App app{program_description};
  add_keys(app, keys);
  if (!flags_once(argc, argv, say) || !config_files_ok(argc, argv, say))
    return exit_config;
  if (const std::optional<int> code = parse_arguments(app, argc, argv, say))
    return code;
  if (!configure(app, keys, say, config, stop_after))
    return exit_config;
  return std::nullopt;
}

}  // namespace

CommandLine read_command_line(int argc, char** argv, std::string* messages) {
  CommandLine out;
  Keys keys;
  long long stop_after = 0;
  out.exit_code = read_keys(argc, argv, Say{true, messages}, keys, out.config, stop_after);
  return out;
}

int cli(int argc, char** argv, std::string* messages) {
  Ranks ranks(argc, argv);
  const Say say{ranks.root(), messages};
  Keys keys;
  StudyConfig config;
  long long stop_after = 0;
  if (const std::optional<int> code = read_keys(argc, argv, say, keys, config, stop_after))
    return *code;
  if (keys.status)
    return ranks.root() ? print_status(config, say) : 0;
  if (keys.dry_run)
    return ranks.root() ? print_dry_run(config, say) : 0;
  return run_study(config, keys.resume, stop_after, ranks, say, messages);
}

}  // namespace soaring::study
