#pragma once
// The study's experiment (docs/reproducing.md): a sweep over the flow's correlation time
// tau_c, the glider kind (random, full information, partial information)
// and the partial-information glider's memory t_m, in F independent fields
// with G gliders each.
//
//   StudyConfig      every setting (SI), presets `paper` and `reference`,
//                    validate() naming the offending key;
//   tasks(config)    the independent units of work, one (tau_c, kind, t_m,
//                    field) each, in a fixed order, with stable ids;
//   run_task         one Flight of one field with the task's G gliders;
//   files            <out>/tasks/<id>.series.csv (time series) and
//                    <out>/tasks/<id>.csv (one row per glider), both written
//                    to ".partial" and renamed; the per-glider file is
//                    written last, so a task is finished iff it exists (and
//                    parses with G rows);
//   prepare_output   all checks of the output directory before any work,
//                    the resume logic, <out>/config.toml;
//   summarize        per-configuration climb rate, its standard error,
//                    efficiency and energy components, from the task files
//                    in task order (identical however the tasks were run:
//                    one process, several MPI ranks, interrupted and
//                    resumed), written as <out>/summary.csv, <out>/gliders.csv
//                    and the study's two Markdown tables (<out>/tables.md).
//
// Seeds: field k's wind seed is field_seed(seed, k), the same for every
// tau_c, kind and memory, so every glider kind flies the same flows (and the
// initial modes are the same for every tau_c). Glider g of field k starts from
// initial_state(glider, box, field_seed, g, initial) whatever its kind; its
// policy or planner is keyed by (field_seed, g).
//
// Nothing here prints; errors are soaring::invalid_argument naming the key
// (the name of the command-line flag without "--" and of the config-file key).

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#if __has_include(<unistd.h>)
#include <unistd.h>
#endif

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/sim/config_text.hpp"
#include "soaring/sim/csv.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/gliders.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/params.hpp"

namespace soaring {

enum class GliderKind { random, full, partial };

// The aircraft model every glider of a study flies (key "dynamics").
enum class DynamicsKind { glider, sailplane };

[[nodiscard]] inline std::string_view dynamics_name(DynamicsKind d) noexcept {
  return d == DynamicsKind::sailplane ? "sailplane" : "glider";
}

[[nodiscard]] inline std::string_view kind_name(GliderKind k) noexcept {
  switch (k) {
    case GliderKind::random:
      return "random";
    case GliderKind::full:
      return "full";
    case GliderKind::partial:
      return "partial";
  }
  return "?";
}

// Text and file helpers of this header (own namespace: generic names).
namespace detail::study {

// Shortest text that reads back to the same double ("16", "2.5", "inf"):
// used in ids, file names and config.toml, so they never depend on a
// printf precision.
inline std::string shortest(double v) {
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  if (std::isnan(v))
    return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Full precision for result files ("%.17g" round-trips); missing (NaN) is an
// empty field.
inline std::string csv_number(double v) {
  if (std::isnan(v))
    return "";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Ten significant digits: the time series (sub-micrometre at 1 km, and
// files 40% smaller than at full precision).
inline std::string series_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The memory a run may plan to hold: half of this machine's physical memory
// (POSIX sysconf), or 8 GiB where it cannot be asked.
inline double memory_budget_bytes() noexcept {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
#endif
  return 8.0 * 1024.0 * 1024.0 * 1024.0;
}

inline std::string bytes_text(double b) {
  char buf[48];
  if (b >= 1e9)
    std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.3g kB", b / 1e3);
  return buf;
}

inline std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i)
      s += sep;
    s += v[i];
  }
  return s;
}

}  // namespace detail::study

// Parses one glider kind ("random", "full", "partial"); throws naming "kinds".
// Parses the dynamics ("glider", "sailplane"); throws naming "dynamics".
inline DynamicsKind parse_dynamics(std::string_view s) {
  const std::string t = detail::study::trim(s);
  if (t == "glider")
    return DynamicsKind::glider;
  if (t == "sailplane")
    return DynamicsKind::sailplane;
  detail::throw_invalid("dynamics", t.empty() ? std::string("\"\"") : t, "glider or sailplane");
}

inline GliderKind parse_kind(std::string_view s) {
  const std::string t = detail::study::trim(s);
  if (t == "random")
    return GliderKind::random;
  if (t == "full")
    return GliderKind::full;
  if (t == "partial")
    return GliderKind::partial;
  detail::throw_invalid("kinds", t.empty() ? std::string("\"\"") : t,
                        "a non-empty list of random, full, partial");
}

// Parses list items of `key`: numbers, and for tau-c also "inf" / "frozen"
// (a frozen field). An empty list, or an empty item ("--memory ''",
// "2,,5"), is rejected naming the key.
inline std::vector<double> parse_number_list(std::span<const std::string> items,
                                             std::string_view key, bool allow_frozen) {
  std::vector<std::string> parts;
  for (const std::string& item : items)
    for (const std::string& p : detail::study::split(item, ','))
      parts.push_back(detail::study::trim(p));
  const std::string allowed = allow_frozen
                                  ? "a non-empty comma-separated list of seconds > 0, or "
                                    "inf / frozen, e.g. 16,32,64,128,inf"
                                  : "a non-empty comma-separated list of seconds > 0, e.g. 2,5,10";
  if (parts.empty() || (parts.size() == 1 && parts[0].empty()))
    detail::throw_invalid(key, "an empty list", allowed);
  std::vector<double> out;
  for (const std::string& p : parts) {
    if (allow_frozen && (p == "inf" || p == "frozen" || p == "infinity")) {
      out.push_back(WindParams::frozen);
      continue;
    }
    const auto v = detail::study::parse_double(p);
    if (!v || std::isnan(*v))
      detail::throw_invalid(key, p.empty() ? "\"\"" : p, allowed);
    out.push_back(*v);
  }
  return out;
}

inline std::vector<GliderKind> parse_kind_list(std::span<const std::string> items) {
  std::vector<GliderKind> out;
  for (const std::string& item : items)
    for (const std::string& p : detail::study::split(item, ','))
      out.push_back(parse_kind(p));
  return out;
}

// Per-glider result of one task (m/s).
struct GliderResult {
  int glider = 0;
  double climb = 0.0;        // least-squares slope of z over [t0, t1]
  double energy_gain = 0.0;  // the same for the energy height V^2 / 2g + z
  double drag = 0.0;         // (component(t1) - component(t0)) / (t1 - t0)
  double updraft = 0.0;
  double gust = 0.0;
  friend bool operator==(const GliderResult&, const GliderResult&) = default;
};

// Every setting of a study, SI units. Start from a preset (StudyConfig::preset)
// and override keys; validate() before use.
struct StudyConfig {
  // Keys (command-line flag --<key>, config-file key <key>).
  std::string preset = "paper";
  std::vector<double> tau_c{16.0, 32.0, 64.0, 128.0, WindParams::frozen};  // tau-c [s]
  std::vector<double> memory{2.0, 5.0, 10.0, 15.0, 20.0, 25.0};            // t_m [s]
  std::vector<GliderKind> kinds{GliderKind::random, GliderKind::partial, GliderKind::full};
  int fields = 10;          // independent wind fields per configuration
  int gliders = 20;         // gliders per field
  double duration = 500.0;  // s of flight
  double t0 = 200.0;        // s, start of the climb-rate fit window
  double t1 = 500.0;        // s, its end (<= duration)
  int n = 64;               // Fourier modes per axis
  double sigma = 1.0;       // per-component RMS wind [m/s]
  std::uint64_t seed = 1;
  int threads = 0;  // OpenMP threads, 0: OpenMP's default (results do not depend on it)
  std::filesystem::path out = "study_out";
  // Key series: write each task's time series (<id>.series.csv, ~1 MB per
  // task of 10 gliders x 500 s). false: only the per-glider results, for
  // large sweeps whose files are kept (the rates and the fit are the same).
  bool series = true;
  DynamicsKind dynamics = DynamicsKind::glider;  // key dynamics
  // The sailplane's polar and wing loading (keys sailplane-cd0, sailplane-k,
  // wing-loading); its bank control and timing are the preset's, those of
  // `glider` (sailplane_params()).
  SailplaneParams sailplane{};
  // From the preset (no keys of their own).
  GliderParams glider{};  // decision interval, dt, coefficients, scales; the timing of both models
  MctsParams planner{};   // keys depth, playouts, segment-map, batch, wind-grid
  FlightParams flight{};  // key record-interval (record_interval); sampling 0.5 s
  InitialCondition initial = InitialCondition::paper;

  // paper: the published text (0.5 s decisions, depth 20, 10^4 playouts, the
  // paper's initial state, g = 10 m/s^2), sigma 1 m/s per component (the
  // printed "0.5 m/s" is sigma = 0.5). reference: the authors' code (1 s
  // decisions, depth 12, 1000 playouts, bank uniform over the levels and
  // steady glide, l_c = 10 m with g = 9.80665 m/s^2), sigma 1.
  static StudyConfig paper() { return {}; }
  static StudyConfig reference() {
    StudyConfig c;
    c.preset = "reference";
    c.glider = GliderParams::reference();
    c.glider.scales = Scales::reference();
    c.planner = MctsParams::reference();
    c.initial = InitialCondition::reference;
    c.sigma = 1.0;
    return c;
  }
  static StudyConfig from_preset(std::string_view name) {
    if (name == "paper")
      return paper();
    if (name == "reference")
      return reference();
    detail::throw_invalid("preset", std::string(name), "paper or reference");
  }

  // The sailplane flown: `sailplane` with the preset's bank control and timing.
  [[nodiscard]] SailplaneParams sailplane_params() const {
    SailplaneParams p = sailplane;
    static_cast<BankControlParams&>(p) = static_cast<const BankControlParams&>(glider);
    return p;
  }

  static constexpr double max_duration = 1e6;  // s of flight (2 x 10^6 decisions at 0.5 s)
  static constexpr int max_fields = 1000000;

  // Configurations of the sweep: per tau_c, one per kind (partial: one per memory).
  [[nodiscard]] std::size_t configuration_count() const noexcept {
    const std::size_t per_tau = kinds.size() + (has(GliderKind::partial) && !memory.empty()
                                                    ? memory.size() - 1
                                                    : 0);
    return tau_c.size() * per_tau;
  }
  // Bytes of track rows a task holds while it runs (the flight's rows and
  // the result's copy of them).
  [[nodiscard]] double task_track_bytes() const noexcept {
    const double rows = std::floor(duration / flight.record_interval + 1e-9) + 1.0;
    return 2.0 * static_cast<double>(gliders) * rows * static_cast<double>(sizeof(FlightRow));
  }
  // Bytes of every glider's results, read back to build the summary.
  [[nodiscard]] double result_bytes() const noexcept {
    return static_cast<double>(configuration_count()) * fields * gliders *
           static_cast<double>(sizeof(GliderResult));
  }

  // Partial-information memory M (samples) for t_m seconds.
  [[nodiscard]] int memory_samples(double t_m) const noexcept {
    return static_cast<int>(std::llround(t_m / flight.sample_interval));
  }
  [[nodiscard]] bool has(GliderKind k) const noexcept {
    return std::find(kinds.begin(), kinds.end(), k) != kinds.end();
  }
  [[nodiscard]] WindParams wind(double tau, std::uint64_t field_seed) const {
    WindParams p;
    p.n = n;
    p.sigma = sigma;
    p.tau_c = tau;
    p.seed = field_seed;
    p.scales = glider.scales;
    return p;
  }

  void validate() const {
    using detail::require;
    require(preset == "paper" || preset == "reference", "preset", preset, "paper or reference");
    const auto list_text = [](const std::vector<double>& v) {
      std::vector<std::string> s;
      for (double x : v)
        s.push_back(detail::study::shortest(x));
      return "[" + detail::study::join(s, ", ") + "]";
    };
    const auto unique = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return std::adjacent_find(v.begin(), v.end()) == v.end();
    };
    require(!tau_c.empty(), "tau-c", "an empty list",
            "a non-empty list of seconds > 0, or inf / frozen");
    for (double t : tau_c)
      require(!std::isnan(t) && t > 0.0, "tau-c", detail::study::shortest(t),
              "seconds > 0, or inf / frozen (a frozen field)");
    require(unique(tau_c), "tau-c", list_text(tau_c), "distinct values");
    require(!memory.empty(), "memory", "an empty list", "a non-empty list of t_m [s] > 0");
    for (double t : memory) {
      require(std::isfinite(t) && t > 0.0, "memory", detail::study::shortest(t),
              "t_m [s] > 0, finite");
      const double m = t / flight.sample_interval;
      require(std::abs(m - std::round(m)) < 1e-9 && std::round(m) >= 1.0 &&
                  std::round(m) <= GpParams::max_memory,
              "memory", detail::study::shortest(t),
              "t_m [s] with M = t_m / " + detail::study::shortest(flight.sample_interval) +
                  " s (the sample interval) an integer in [1, " +
                  std::to_string(GpParams::max_memory) + "]");
    }
    require(unique(memory), "memory", list_text(memory), "distinct values");
    require(!kinds.empty(), "kinds", "an empty list", "a non-empty list of random, full, partial");
    {
      std::vector<double> k;
      for (GliderKind g : kinds)
        k.push_back(static_cast<double>(g));
      std::vector<std::string> names;
      for (GliderKind g : kinds)
        names.emplace_back(kind_name(g));
      require(unique(k), "kinds", "[" + detail::study::join(names, ", ") + "]", "distinct kinds");
    }
    require(fields >= 1 && fields <= max_fields, "fields", fields,
            "an integer in [1, " + std::to_string(max_fields) + "]");
    require(gliders >= 1 && gliders <= 100000, "gliders", gliders, "an integer in [1, 100000]");
    require(n >= 4 && n <= 512 && n % 2 == 0, "n", n, "an even integer in [4, 512]");
    require(std::isfinite(sigma) && sigma >= 0.0, "sigma", sigma, "a finite number >= 0 [m/s]");
    require(planner.playouts >= 1, "playouts", planner.playouts, "an integer >= 1");
    require(planner.depth >= 1 && planner.depth <= 200, "depth", planner.depth,
            "an integer in [1, 200]");
    require(planner.batch >= 1 && planner.batch <= MctsParams::max_batch, "batch", planner.batch,
            "an integer in [1, 64]");
    require(std::isfinite(planner.wind_grid.spacing) && planner.wind_grid.spacing >= 0.0,
            "wind-grid", planner.wind_grid.spacing, "a finite number of metres >= 0 (0: off)");
    require(threads >= 0, "threads", threads, "an integer >= 0 (0: OpenMP's default)");
    require(!out.empty(), "out", "\"\"", "a directory path");
    const double dt = glider.dt;
    const auto multiple_of = [](double v, double step) {
      const double k = v / step;
      return std::abs(k - std::round(k)) < 1e-9 * std::max(1.0, std::abs(k));
    };
    require(std::isfinite(duration) && duration > 0.0 && duration <= max_duration &&
                multiple_of(duration, dt),
            "duration", duration,
            "seconds in (0, " + detail::study::shortest(max_duration) +
                "], a multiple of the integration step " + detail::study::shortest(dt) + " s");
    const double ri = flight.record_interval;
    require(std::isfinite(ri) && ri > 0.0 && multiple_of(ri, dt) && ri <= duration,
            "record-interval", ri,
            "seconds > 0, <= duration, a multiple of the integration step " +
                detail::study::shortest(dt) + " s");
    require(std::isfinite(t0) && t0 >= 0.0 && t0 < duration && multiple_of(t0, ri), "t0", t0,
            "seconds in [0, duration = " + detail::study::shortest(duration) +
                "), a multiple of record-interval = " + detail::study::shortest(ri));
    require(std::isfinite(t1) && t1 > t0 && t1 <= duration && multiple_of(t1, ri), "t1", t1,
            "seconds in (t0 = " + detail::study::shortest(t0) +
                ", duration = " + detail::study::shortest(duration) +
                "], a multiple of record-interval = " + detail::study::shortest(ri));
    // What a run holds in memory: a task's tracks while it runs, and every
    // glider's results when the summary is built.
    const double budget = detail::study::memory_budget_bytes();
    require(task_track_bytes() <= budget, "gliders",
            std::to_string(gliders) + " (x " +
                detail::study::shortest(std::floor(duration / ri + 1e-9) + 1.0) +
                " rows of duration / record-interval: " +
                detail::study::bytes_text(task_track_bytes()) + " of tracks per task)",
            "a task that fits in half this machine's memory (" +
                detail::study::bytes_text(budget) +
                "): fewer gliders, a shorter duration or a longer record-interval");
    require(result_bytes() <= budget, "fields",
            std::to_string(fields) + " (x " + std::to_string(gliders) + " gliders x " +
                std::to_string(configuration_count()) + " configurations: " +
                detail::study::bytes_text(result_bytes()) + " of per-glider results)",
            "a run whose results fit in half this machine's memory (" +
                detail::study::bytes_text(budget) + ")");
    require(dynamics == DynamicsKind::glider || dynamics == DynamicsKind::sailplane, "dynamics",
            static_cast<int>(dynamics), "glider or sailplane");
    require(std::isfinite(sailplane.zero_lift_drag) && sailplane.zero_lift_drag > 0.0,
            "sailplane-cd0", sailplane.zero_lift_drag, "a finite number > 0 (c_D0)");
    require(std::isfinite(sailplane.induced_drag_factor) && sailplane.induced_drag_factor >= 0.0,
            "sailplane-k", sailplane.induced_drag_factor,
            "a finite number >= 0 (k of c_D = c_D0 + k c_L^2)");
    require(std::isfinite(sailplane.wing_loading) && sailplane.wing_loading > 0.0,
            "wing-loading", sailplane.wing_loading, "a finite number > 0 [kg/m^2]");
    glider.validate();
    if (dynamics == DynamicsKind::sailplane)
      sailplane_params().validate();
    planner.validate();
    flight.validate(glider.dt);
    wind(tau_c.front(), 0).validate();
  }
};

// Field k's wind seed: a fixed mix of (seed, k) through Philox (distinct
// seeds give unrelated streams; the same for every kind, memory and tau_c).
[[nodiscard]] inline std::uint64_t field_seed(std::uint64_t seed, std::uint64_t field) noexcept {
  const CounterRng rng(seed, RngDomain::user);
  return rng.bits(field, 0x5354554459464c44ULL /* "STUDYFLD" */)[0];
}

// One configuration of the study: a column entry of its tables.
struct StudyConfiguration {
  double tau_c = 0.0;  // s (infinity: frozen)
  GliderKind kind = GliderKind::random;
  double t_m = 0.0;  // s, 0 for random and full
  int memory = 0;    // M samples, 0 for random and full
  [[nodiscard]] std::string id() const {
    std::string s = std::isinf(tau_c) ? "frozen" : "tau" + detail::study::shortest(tau_c);
    s += "_";
    s += kind_name(kind);
    if (kind == GliderKind::partial)
      s += "_tm" + detail::study::shortest(t_m);
    return s;
  }
  friend bool operator==(const StudyConfiguration&, const StudyConfiguration&) = default;
};

// One independent unit of work: one field of one configuration.
struct Task {
  std::size_t index = 0;  // position in tasks(config)
  StudyConfiguration configuration;
  int field = 0;
  // Stable, used in file names: "tau64_partial_tm10_f0", "frozen_random_f3".
  [[nodiscard]] std::string id() const { return configuration.id() + "_f" + std::to_string(field); }
};

// Configurations in a fixed order: tau_c as given; for each, the kinds as
// given, partial expanded over the memories as given.
[[nodiscard]] inline std::vector<StudyConfiguration> configurations(const StudyConfig& c) {
  std::vector<StudyConfiguration> out;
  for (double tau : c.tau_c)
    for (GliderKind k : c.kinds) {
      if (k == GliderKind::partial) {
        for (double tm : c.memory)
          out.push_back({tau, k, tm, c.memory_samples(tm)});
      } else {
        out.push_back({tau, k, 0.0, 0});
      }
    }
  return out;
}

// Tasks: each configuration's fields 0..F-1, configurations in order.
[[nodiscard]] inline std::vector<Task> tasks(const StudyConfig& c) {
  std::vector<Task> out;
  for (const StudyConfiguration& conf : configurations(c))
    for (int f = 0; f < c.fields; ++f)
      out.push_back({out.size(), conf, f});
  return out;
}

struct TaskResult {
  Task task;
  std::vector<GliderResult> gliders;
  std::vector<std::vector<FlightRow>> tracks;  // per glider, rows every record interval
  double seconds = 0.0;                        // wall time of the flight
};

// The statistics of one glider's rows: fits over the rows with nominal times
// in [t0, t1] (rows lie on a grid of `record_interval`; the window is widened
// by half an interval so rounding of the row times never drops an end row),
// component rates from the rows nearest t0 and t1.
[[nodiscard]] inline GliderResult glider_result(std::span<const FlightRow> rows, double t0,
                                                double t1, double record_interval, int glider) {
  const double h = 0.5 * record_interval;
  std::vector<double> t, z, e;
  t.reserve(rows.size());
  z.reserve(rows.size());
  e.reserve(rows.size());
  for (const FlightRow& r : rows) {
    t.push_back(r.t);
    z.push_back(r.z);
    e.push_back(r.energy);
  }
  const auto at = [&](double time, const char* name) -> const FlightRow& {
    for (const FlightRow& r : rows)
      if (std::abs(r.t - time) < h)
        return r;
    detail::throw_invalid(name, time, "the time of a recorded row");
  };
  const FlightRow& a = at(t0, "t0");
  const FlightRow& b = at(t1, "t1");
  const double span = t1 - t0;
  GliderResult g;
  g.glider = glider;
  g.climb = climb_rate(t, z, t0 - h, t1 + h);
  g.energy_gain = climb_rate(t, e, t0 - h, t1 + h);
  g.drag = (b.drag - a.drag) / span;
  g.updraft = (b.updraft - a.updraft) / span;
  g.gust = (b.gust - a.gust) / span;
  return g;
}

namespace detail::study {

// run_task with the dynamics model D (every glider of the task flies it).
template <Dynamics D>
[[nodiscard]] TaskResult run_task_with(const StudyConfig& config, const Task& task,
                                       const D& dynamics) {
  const auto started = std::chrono::steady_clock::now();
  const StudyConfiguration& conf = task.configuration;
  const std::uint64_t fs = field_seed(config.seed, static_cast<std::uint64_t>(task.field));
  const WindParams wp = config.wind(conf.tau_c, fs);
  FourierWind wind(wp);
  StudyFlightOf<D> flight(wind, dynamics, config.flight);
  std::optional<FullPredictor> full;
  std::optional<PartialKernel> table;
  GpParams gp;
  if (conf.kind == GliderKind::full) {
    full.emplace(wind, full_information_params(dynamics, config.planner));
    flight.on_decision([&full](const FourierWind& f) { full->update(f); });
  } else if (conf.kind == GliderKind::partial) {
    gp.memory = conf.memory;
    table.emplace(partial_kernel_table(wp, dynamics, config.planner, conf.memory,
                                       config.flight.sample_interval));
  }
  for (int g = 0; g < config.gliders; ++g) {
    const auto gi = static_cast<std::uint64_t>(g);
    const typename D::State start =
        initial_state(dynamics, wind.box_length(), fs, gi, config.initial);
    switch (conf.kind) {
      case GliderKind::random:
        flight.add(RandomPilot<D>(dynamics, fs, gi), start);
        break;
      case GliderKind::full:
        flight.add(FullPilotOf<D>(*full, dynamics, config.planner, fs, gi), start);
        break;
      case GliderKind::partial:
        flight.add(
            PartialPilotOf<D>(PartialPredictor(*table, gp), dynamics, config.planner, fs, gi),
            start);
        break;
    }
  }
  flight.run(config.duration);
  TaskResult r;
  r.task = task;
  for (std::size_t i = 0; i < flight.size(); ++i) {
    const auto rows = flight.track(i);
    r.tracks.emplace_back(rows.begin(), rows.end());
    r.gliders.push_back(glider_result(rows, config.t0, config.t1, config.flight.record_interval,
                                      static_cast<int>(i)));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

}  // namespace detail::study

// Flies one task: one field (seed field_seed(config.seed, task.field)) with
// the task's G gliders of one kind, all of the configured dynamics (Glider
// or Sailplane). Full-information gliders share one FullPredictor refreshed
// at every decision.
[[nodiscard]] inline TaskResult run_task(const StudyConfig& config, const Task& task) {
  if (config.dynamics == DynamicsKind::sailplane)
    return detail::study::run_task_with(config, task, Sailplane(config.sailplane_params()));
  return detail::study::run_task_with(config, task, Glider(config.glider));
}

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

inline constexpr std::string_view glider_header =
    "glider,climb_mps,energy_gain_mps,drag_mps,updraft_mps,gust_mps";
inline constexpr std::string_view series_header =
    "glider,t_s,x_m,y_m,z_m,energy_m,bank_deg,drag_m,updraft_m,gust_m";
inline constexpr std::string_view runs_header = "task,rank,wall_s";

[[nodiscard]] inline std::filesystem::path task_dir(const StudyConfig& c) {
  return c.out / "tasks";
}
[[nodiscard]] inline std::filesystem::path task_file(const StudyConfig& c, const Task& t) {
  return task_dir(c) / (t.id() + ".csv");
}
[[nodiscard]] inline std::filesystem::path series_file(const StudyConfig& c, const Task& t) {
  return task_dir(c) / (t.id() + ".series.csv");
}

inline void write_series(const StudyConfig& c, const Task& t,
                         const std::vector<std::vector<FlightRow>>& tracks) {
  CsvWriter w(series_file(c, t), std::string(series_header));
  using detail::study::series_number;
  for (std::size_t g = 0; g < tracks.size(); ++g)
    for (const FlightRow& r : tracks[g])
      w.row(g, series_number(r.t), series_number(r.x), series_number(r.y), series_number(r.z),
            series_number(r.energy), series_number(r.bank), series_number(r.drag),
            series_number(r.updraft), series_number(r.gust));
  w.commit();
}

inline void write_glider_results(const StudyConfig& c, const Task& t,
                                 const std::vector<GliderResult>& gliders) {
  CsvWriter w(task_file(c, t), std::string(glider_header));
  using detail::study::csv_number;
  for (const GliderResult& g : gliders)
    w.row(g.glider, csv_number(g.climb), csv_number(g.energy_gain), csv_number(g.drag),
          csv_number(g.updraft), csv_number(g.gust));
  w.commit();
}

// The series first (unless series = false), the per-glider file last: it
// marks the task finished.
inline void write_task(const StudyConfig& c, const TaskResult& r) {
  if (c.series)
    write_series(c, r.task, r.tracks);
  write_glider_results(c, r.task, r.gliders);
}

// The task's per-glider results, or nullopt if the file is absent or not a
// complete result (wrong header, not G rows in glider order, a field that is
// not a finite number).
[[nodiscard]] inline std::optional<std::vector<GliderResult>> read_task(const StudyConfig& c,
                                                                        const Task& t) {
  std::ifstream f(task_file(c, t));
  if (!f)
    return std::nullopt;
  std::string line;
  if (!std::getline(f, line) || detail::study::trim(line) != glider_header)
    return std::nullopt;
  std::vector<GliderResult> out;
  while (std::getline(f, line)) {
    if (detail::study::trim(line).empty())
      continue;
    const auto cells = detail::study::split(line, ',');
    if (cells.size() != 6)
      return std::nullopt;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      const auto x = detail::study::parse_double(cells[static_cast<std::size_t>(i)]);
      if (!x || !std::isfinite(*x))
        return std::nullopt;
      v[i] = *x;
    }
    if (v[0] != static_cast<double>(out.size()))
      return std::nullopt;
    out.push_back({static_cast<int>(out.size()), v[1], v[2], v[3], v[4], v[5]});
  }
  if (out.size() != static_cast<std::size_t>(c.gliders))
    return std::nullopt;
  return out;
}

// Finished: the per-glider file parses with G rows and the series exists
// (when series are written).
[[nodiscard]] inline bool task_finished(const StudyConfig& c, const Task& t) {
  std::error_code ec;
  return (!c.series || std::filesystem::is_regular_file(series_file(c, t), ec)) &&
         read_task(c, t).has_value();
}

// One line "task,rank,wall_s" per task actually run (one write of a short
// line to a file opened for appending: lines of concurrent ranks do not mix).
inline void append_run_log(const StudyConfig& c, const Task& t, int rank, double seconds) {
  const std::string line =
      t.id() + "," + std::to_string(rank) + "," + detail::study::series_number(seconds) + "\n";
  std::FILE* f = std::fopen((task_dir(c) / "runs.log").string().c_str(), "a");
  if (!f)
    throw std::runtime_error("soaring: cannot append to " + (task_dir(c) / "runs.log").string());
  std::fputs(line.c_str(), f);
  if (std::fclose(f) != 0)
    throw std::runtime_error("soaring: error while writing " + (task_dir(c) / "runs.log").string());
}

// The effective configuration as TOML-style keys (readable by --config).
// Lines that are not comments determine the results; run settings that do
// not (threads, out) are comments.
[[nodiscard]] inline std::string to_toml(const StudyConfig& c) {
  std::ostringstream s;
  const auto list = [](const std::vector<double>& v, bool quote_inf) {
    std::vector<std::string> items;
    for (double x : v)
      items.push_back(quote_inf && std::isinf(x) ? "\"inf\"" : detail::study::shortest(x));
    return "[" + detail::study::join(items, ", ") + "]";
  };
  std::vector<std::string> kinds;
  for (GliderKind k : c.kinds)
    kinds.push_back("\"" + std::string(kind_name(k)) + "\"");
  // The dynamics keys only for the sailplane: a glider run's file is the
  // same as before the key existed, so earlier runs still --resume.
  // The planner's approximations only when one is on (the same reason).
  std::string planner_keys;
  if (c.planner.segment_map)
    planner_keys += "segment-map = true\n";
  if (c.planner.batch != 1)
    planner_keys += "batch = " + std::to_string(c.planner.batch) + "\n";
  if (c.planner.wind_grid.spacing != 0.0)
    planner_keys += "wind-grid = " + detail::study::shortest(c.planner.wind_grid.spacing) + "\n";
  if (!c.series)
    planner_keys += "series = false\n";
  std::string sailplane_keys;
  if (c.dynamics == DynamicsKind::sailplane)
    sailplane_keys = "dynamics = \"sailplane\"\nsailplane-cd0 = " +
                     detail::study::shortest(c.sailplane.zero_lift_drag) + "\nsailplane-k = " +
                     detail::study::shortest(c.sailplane.induced_drag_factor) +
                     "\nwing-loading = " + detail::study::shortest(c.sailplane.wing_loading) +
                     "\n";
  s << "# soaring study: the effective configuration of this run (SI units).\n"
    << "# Rerun or extend it with: study --config config.toml --out <dir>\n"
    << "preset = \"" << c.preset << "\"\n"
    << "tau-c = " << list(c.tau_c, true) << "\n"
    << "memory = " << list(c.memory, false) << "\n"
    << "kinds = [" << detail::study::join(kinds, ", ") << "]\n"
    << "fields = " << c.fields << "\n"
    << "gliders = " << c.gliders << "\n"
    << "duration = " << detail::study::shortest(c.duration) << "\n"
    << "t0 = " << detail::study::shortest(c.t0) << "\n"
    << "t1 = " << detail::study::shortest(c.t1) << "\n"
    << "n = " << c.n << "\n"
    << "sigma = " << detail::study::shortest(c.sigma) << "\n"
    << "playouts = " << c.planner.playouts << "\n"
    << "depth = " << c.planner.depth << "\n"
    << "seed = " << c.seed << "\n"
    << "record-interval = " << detail::study::shortest(c.flight.record_interval) << "\n"
    << planner_keys << sailplane_keys
    << "# from the preset: decision interval "
    << detail::study::shortest(c.glider.decision_interval) << " s, dt "
    << detail::study::shortest(c.glider.dt) << " s, sample interval "
    << detail::study::shortest(c.flight.sample_interval) << " s, initial state "
    << (c.initial == InitialCondition::paper ? "paper" : "reference") << ", v_c "
    << detail::study::shortest(c.glider.scales.velocity) << " m/s, t_c "
    << detail::study::shortest(c.glider.scales.time) << " s\n"
    << "# run settings (they do not change the results): threads = " << c.threads << ", out = \""
    << c.out.string() << "\"\n";
  return s.str();
}

namespace detail::study {
inline std::vector<std::string> key_lines(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& l : split(text, '\n')) {
    const std::string t = trim(l);
    if (!t.empty() && t[0] != '#')
      out.push_back(t);
  }
  return out;
}
}  // namespace detail::study

// Everything about the output directory, before any task runs:
//   - creates <out>/tasks and writes (and removes) a probe file in both
//     directories (an unwritable --out is a configuration error);
//   - without `resume`, refuses a directory that already holds finished task
//     files; with it, refuses one whose config.toml records a different
//     configuration (results of two configurations would be mixed);
//   - writes <out>/config.toml and starts <out>/tasks/runs.log;
// and returns the tasks still to run, in task order (with `resume`, a task
// whose per-glider file is missing, partial or corrupt is run again).
// Throws soaring::invalid_argument naming "out" (or "resume").
[[nodiscard]] inline std::vector<Task> prepare_output(const StudyConfig& c, bool resume) {
  namespace fs = std::filesystem;
  const std::string out = c.out.string();
  std::error_code ec;
  fs::create_directories(task_dir(c), ec);
  if (ec)
    detail::throw_invalid("out", out,
                          "a directory that can be created and written (" + ec.message() + ")");
  for (const fs::path& dir : {c.out, task_dir(c)}) {
    const fs::path probe = dir / ".soaring_write_probe";
    std::ofstream f(probe, std::ios::out | std::ios::trunc);
    f << "probe\n";
    f.close();
    const bool ok = static_cast<bool>(f);
    fs::remove(probe, ec);
    if (!ok)
      detail::throw_invalid("out", out,
                            "a writable directory (cannot write " + probe.string() + ")");
  }
  bool any_finished = false;
  for (const auto& entry : fs::directory_iterator(task_dir(c), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.ends_with(".csv"))
      any_finished = true;
  }
  if (any_finished && !resume)
    detail::throw_invalid("out", out,
                          "a directory without finished tasks: it holds results already; use "
                          "--resume to continue that run, or another --out");
  const fs::path recorded = c.out / "config.toml";
  const std::string now = to_toml(c);
  if (resume && fs::exists(recorded)) {
    std::ifstream f(recorded);
    std::stringstream text;
    text << f.rdbuf();
    const auto was = detail::study::key_lines(text.str()), is = detail::study::key_lines(now);
    if (was != is) {
      std::string what = "a different number of keys";
      for (std::size_t i = 0; i < std::min(was.size(), is.size()); ++i)
        if (was[i] != is[i]) {
          what = "recorded '" + was[i] + "', now '" + is[i] + "'";
          break;
        }
      detail::throw_invalid("resume", out,
                            "an output directory of the same configuration (" + what +
                                "): use the recorded configuration (--config " + recorded.string() +
                                ") or another --out");
    }
  }
  write_file_atomically(recorded, now);
  const fs::path log = task_dir(c) / "runs.log";
  if (!fs::exists(log))
    write_file_atomically(log, std::string(runs_header) + "\n");
  std::vector<Task> pending;
  for (const Task& t : tasks(c))
    if (!resume || !task_finished(c, t))
      pending.push_back(t);
  return pending;
}

// ---------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------

// eta = (c - c_min) / (c_max - c_min): c_min the random glider's and c_max
// the full-information glider's climb rate at the same tau_c. NaN if either
// is missing (NaN) or they are equal.
[[nodiscard]] inline double efficiency(double c, double c_min, double c_max) noexcept {
  if (std::isnan(c) || std::isnan(c_min) || std::isnan(c_max) || c_max == c_min)
    return std::numeric_limits<double>::quiet_NaN();
  return (c - c_min) / (c_max - c_min);
}
// Its standard error from c's alone (c_min and c_max taken as exact).
[[nodiscard]] inline double efficiency_se(double c_se, double c_min, double c_max) noexcept {
  if (std::isnan(c_se) || std::isnan(c_min) || std::isnan(c_max) || c_max == c_min)
    return std::numeric_limits<double>::quiet_NaN();
  return c_se / std::abs(c_max - c_min);
}

struct ConfigurationSummary {
  StudyConfiguration configuration;
  int gliders = 0;          // over all fields
  double climb = 0.0;       // mean climb rate, m/s
  double climb_se = 0.0;    // SD over the gliders / sqrt(count) (NaN for one glider)
  double efficiency = 0.0;  // fraction; NaN if random or full is missing
  double efficiency_se =
      0.0;                   // from climb_se only; NaN for random and full (0 and 1 by definition)
  double energy_gain = 0.0;  // mean energy-height gain rate, m/s
  double drag = 0.0, updraft = 0.0, gust = 0.0;  // mean component rates, m/s
};

// Per configuration, from the per-task results aligned with tasks(c); sums
// run in task order (fields, then gliders), so the numbers do not depend on
// how the tasks were run.
[[nodiscard]] inline std::vector<ConfigurationSummary> summarize(
    const StudyConfig& c, const std::vector<std::vector<GliderResult>>& per_task) {
  const std::vector<Task> all = tasks(c);
  detail::require(per_task.size() == all.size(), "summarize per_task.size()", per_task.size(),
                  "the number of tasks " + std::to_string(all.size()));
  std::vector<ConfigurationSummary> out;
  for (const StudyConfiguration& conf : configurations(c)) {
    ConfigurationSummary s;
    s.configuration = conf;
    std::vector<const GliderResult*> g;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i].configuration == conf)
        for (const GliderResult& r : per_task[i])
          g.push_back(&r);
    const double count = static_cast<double>(g.size());
    s.gliders = static_cast<int>(g.size());
    double climb = 0, gain = 0, drag = 0, up = 0, gust = 0;
    for (const GliderResult* r : g) {
      climb += r->climb;
      gain += r->energy_gain;
      drag += r->drag;
      up += r->updraft;
      gust += r->gust;
    }
    s.climb = climb / count;
    s.energy_gain = gain / count;
    s.drag = drag / count;
    s.updraft = up / count;
    s.gust = gust / count;
    double ss = 0;
    for (const GliderResult* r : g)
      ss += (r->climb - s.climb) * (r->climb - s.climb);
    s.climb_se = g.size() >= 2 ? std::sqrt(ss / (count - 1.0)) / std::sqrt(count)
                               : std::numeric_limits<double>::quiet_NaN();
    out.push_back(s);
  }
  const auto climb_of = [&](double tau, GliderKind k) {
    for (const ConfigurationSummary& s : out)
      if (s.configuration.tau_c == tau && s.configuration.kind == k)
        return s.climb;
    return std::numeric_limits<double>::quiet_NaN();
  };
  for (ConfigurationSummary& s : out) {
    const double lo = climb_of(s.configuration.tau_c, GliderKind::random);
    const double hi = climb_of(s.configuration.tau_c, GliderKind::full);
    s.efficiency = efficiency(s.climb, lo, hi);
    s.efficiency_se = s.configuration.kind == GliderKind::partial
                          ? efficiency_se(s.climb_se, lo, hi)
                          : std::numeric_limits<double>::quiet_NaN();
    // By definition (the formula gives them up to rounding).
    if (!std::isnan(s.efficiency) && s.configuration.kind == GliderKind::random)
      s.efficiency = 0.0;
    if (!std::isnan(s.efficiency) && s.configuration.kind == GliderKind::full)
      s.efficiency = 1.0;
  }
  return out;
}

// Reads every task file (throws naming "out" if a task is not finished).
[[nodiscard]] inline std::vector<std::vector<GliderResult>> read_all_tasks(const StudyConfig& c) {
  std::vector<std::vector<GliderResult>> per_task;
  for (const Task& t : tasks(c)) {
    auto r = read_task(c, t);
    if (!r)
      detail::throw_invalid("out", c.out.string(),
                            "a directory with every task finished (" + task_file(c, t).string() +
                                " is missing or incomplete: run with --resume)");
    per_task.push_back(std::move(*r));
  }
  return per_task;
}

inline constexpr std::string_view summary_header =
    "tau_c_s,kind,t_m_s,memory,gliders,climb_mps,climb_se_mps,efficiency,efficiency_se,"
    "energy_gain_mps,drag_mps,updraft_mps,gust_mps";
inline constexpr std::string_view all_gliders_header =
    "tau_c_s,kind,t_m_s,memory,field,glider,climb_mps,energy_gain_mps,drag_mps,updraft_mps,"
    "gust_mps";

// <out>/summary.csv (one row per configuration; tau_c_s "inf" for frozen;
// empty fields are missing values) and <out>/gliders.csv (every glider of
// every task, with its configuration: one file to plot distributions from).
inline void write_summary(const StudyConfig& c, const std::vector<ConfigurationSummary>& summary,
                          const std::vector<std::vector<GliderResult>>& per_task) {
  using detail::study::csv_number;
  {
    CsvWriter w(c.out / "summary.csv", std::string(summary_header));
    for (const ConfigurationSummary& s : summary) {
      const StudyConfiguration& k = s.configuration;
      w.row(csv_number(k.tau_c), kind_name(k.kind), csv_number(k.t_m), k.memory, s.gliders,
            csv_number(s.climb), csv_number(s.climb_se), csv_number(s.efficiency),
            csv_number(s.efficiency_se), csv_number(s.energy_gain), csv_number(s.drag),
            csv_number(s.updraft), csv_number(s.gust));
    }
    w.commit();
  }
  const std::vector<Task> all = tasks(c);
  CsvWriter w(c.out / "gliders.csv", std::string(all_gliders_header));
  for (std::size_t i = 0; i < all.size() && i < per_task.size(); ++i) {
    const StudyConfiguration& k = all[i].configuration;
    for (const GliderResult& g : per_task[i])
      w.row(csv_number(k.tau_c), kind_name(k.kind), csv_number(k.t_m), k.memory, all[i].field,
            g.glider, csv_number(g.climb), csv_number(g.energy_gain), csv_number(g.drag),
            csv_number(g.updraft), csv_number(g.gust));
  }
  w.commit();
}

// The study's two tables as Markdown: rows tau_c in config order with frozen
// last; columns random, t_m = ... (config order), full information. Climb
// rates "c ± SE" in m/s with 3 decimals; efficiencies in % (random 0 and
// full 100 by definition), partial columns "eta ± SE" with 1 decimal; "n/a"
// where a configuration is missing.
[[nodiscard]] inline std::string markdown_tables(const StudyConfig& c,
                                                 const std::vector<ConfigurationSummary>& summary) {
  std::vector<double> rows;
  for (double t : c.tau_c)
    if (!std::isinf(t))
      rows.push_back(t);
  for (double t : c.tau_c)
    if (std::isinf(t))
      rows.push_back(t);
  struct Column {
    GliderKind kind;
    double t_m;
    std::string label;
  };
  std::vector<Column> cols;
  if (c.has(GliderKind::random))
    cols.push_back({GliderKind::random, 0.0, "random"});
  if (c.has(GliderKind::partial))
    for (double tm : c.memory)
      cols.push_back({GliderKind::partial, tm, "t_m = " + detail::study::shortest(tm) + " s"});
  if (c.has(GliderKind::full))
    cols.push_back({GliderKind::full, 0.0, "full information"});
  const auto find = [&](double tau, const Column& col) -> const ConfigurationSummary* {
    for (const ConfigurationSummary& s : summary)
      if (s.configuration.tau_c == tau && s.configuration.kind == col.kind &&
          (col.kind != GliderKind::partial || s.configuration.t_m == col.t_m))
        return &s;
    return nullptr;
  };
  const auto fmt = [](const char* f, double a, double b = 0.0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, f, a, b);
    return std::string(buf);
  };
  const auto header = [&](std::ostringstream& s) {
    s << "| tau_c |";
    for (const Column& col : cols)
      s << ' ' << col.label << " |";
    s << "\n| --- |";
    for (std::size_t i = 0; i < cols.size(); ++i)
      s << " ---: |";
    s << "\n";
  };
  const auto row_label = [](double tau) {
    return std::isinf(tau) ? std::string("frozen") : detail::study::shortest(tau) + " s";
  };
  std::ostringstream s;
  const long total = static_cast<long>(c.fields) * c.gliders;
  s << "Climb rate c [m/s]: least-squares slope of altitude over " << detail::study::shortest(c.t0)
    << "-" << detail::study::shortest(c.t1) << " s, mean ± standard error over " << total
    << " gliders (" << c.fields << (c.fields == 1 ? " field" : " fields") << " x " << c.gliders
    << ").\n\n";
  header(s);
  for (double tau : rows) {
    s << "| " << row_label(tau) << " |";
    for (const Column& col : cols) {
      const ConfigurationSummary* x = find(tau, col);
      std::string cell = "n/a";
      if (x)
        cell = std::isnan(x->climb_se) ? fmt("%.3f", x->climb)
                                       : fmt("%.3f ± %.3f", x->climb, x->climb_se);
      s << ' ' << cell << " |";
    }
    s << "\n";
  }
  s << "\nEfficiency eta = (c - c_random) / (c_full - c_random) [%] at the same tau_c "
       "(± from the standard error of c alone).\n\n";
  header(s);
  for (double tau : rows) {
    s << "| " << row_label(tau) << " |";
    for (const Column& col : cols) {
      const ConfigurationSummary* x = find(tau, col);
      std::string cell = "n/a";
      if (x && !std::isnan(x->efficiency)) {
        if (col.kind == GliderKind::random)
          cell = "0";
        else if (col.kind == GliderKind::full)
          cell = "100";
        else if (std::isnan(x->efficiency_se))
          cell = fmt("%.1f", 100.0 * x->efficiency);
        else
          cell = fmt("%.1f ± %.1f", 100.0 * x->efficiency, 100.0 * x->efficiency_se);
      }
      s << ' ' << cell << " |";
    }
    s << "\n";
  }
  return s.str();
}

// Builds the summary from the finished task files and writes summary.csv,
// gliders.csv and tables.md; returns the tables.
inline std::string write_results(const StudyConfig& c) {
  const auto per_task = read_all_tasks(c);
  const auto summary = summarize(c, per_task);
  write_summary(c, summary, per_task);
  const std::string tables = markdown_tables(c, summary);
  write_file_atomically(c.out / "tables.md", tables);
  return tables;
}

// What a run would take (the study program's --dry-run), from a short
// calibration flight of every configuration of the first tau_c on this
// machine: per configuration, min(gliders, 4) gliders fly
// calibration_seconds (whole record intervals, at most the duration), and
// their process CPU time (std::clock: all threads) per glider-second of
// flight, times the gliders and the duration of every task, is the
// projection. The field's own cost (its OU update, the full-information
// predictor's lattice, shared by a task's gliders) is spread over the
// calibration's few gliders, so the projection is an upper estimate for
// tasks with more gliders. The disk is that of the calibration's own files
// (written to a temporary directory, then removed), scaled by rows.
struct RunProjection {
  struct Calibration {
    std::string configuration;      // id without tau_c, e.g. "partial_tm10"
    double cpu_per_glider_second;   // CPU s per glider and second of flight
  };
  std::size_t tasks = 0;
  std::vector<Calibration> calibration;
  double cpu_seconds = 0.0;   // all tasks, on this machine
  double disk_bytes = 0.0;    // task files, series included
};

[[nodiscard]] inline RunProjection project_run(const StudyConfig& config,
                                               double calibration_seconds = 10.0) {
  config.validate();
  detail::require_positive(calibration_seconds, "project_run calibration_seconds");
  StudyConfig cal = config;
  const double ri = config.flight.record_interval;
  cal.duration = std::min(config.duration, ri * std::ceil(calibration_seconds / ri - 1e-9));
  cal.t0 = 0.0;
  cal.t1 = cal.duration;
  cal.gliders = std::min(config.gliders, 4);
  cal.fields = 1;
  cal.tau_c = {config.tau_c.front()};
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("soaring_dry_run_" + std::to_string(std::chrono::steady_clock::now()
                                                            .time_since_epoch()
                                                            .count()));
  cal.out = tmp;
  std::filesystem::create_directories(task_dir(cal));
  RunProjection p;
  const std::vector<Task> all = tasks(config);
  p.tasks = all.size();
  const double rows_full = std::floor(config.duration / ri + 1e-9) + 1.0;
  const double rows_cal = std::floor(cal.duration / ri + 1e-9) + 1.0;
  try {
    for (const Task& t : tasks(cal)) {
      const std::clock_t c0 = std::clock();
      const TaskResult r = run_task(cal, t);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      write_task(cal, r);
      const double series =
          config.series ? static_cast<double>(std::filesystem::file_size(series_file(cal, t)))
                        : 0.0;
      const double glider_file = static_cast<double>(std::filesystem::file_size(task_file(cal, t)));
      const double rate = cpu / (cal.gliders * cal.duration);
      std::string id = t.configuration.id();
      id = id.substr(id.find('_') + 1);
      p.calibration.push_back({id, rate});
      // Every task of this kind (and memory): its gliders, its duration.
      for (const Task& u : all) {
        if (u.configuration.kind != t.configuration.kind ||
            u.configuration.memory != t.configuration.memory)
          continue;
        p.cpu_seconds += rate * config.gliders * config.duration;
        p.disk_bytes += (series * rows_full / rows_cal + glider_file) *
                        (static_cast<double>(config.gliders) / cal.gliders);
      }
    }
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  return p;
}

}  // namespace soaring
