// StudyConfig: presets, sizes and validate() (soaring/study/config.hpp).

#include "soaring/study/config.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#if __has_include(<unistd.h>)
#include <unistd.h>
#endif

#include "soaring/core/errors.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/presets/gliders.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/run.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

namespace {

// The memory a run may plan to hold: half of this machine's physical memory
// (POSIX sysconf), or 8 GiB where it cannot be asked.
double memory_budget_bytes() noexcept {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
#endif
  return 8.0 * 1024.0 * 1024.0 * 1024.0;
}

std::string kinds_allowed() {
  return "a non-empty list of " + detail::study::join(glider_kind_names(), ", ");
}

}  // namespace

MctsChoice parse_choice(std::string_view s) {
  const std::string t = detail::study::trim(s);
  if (t == "best-mean")
    return MctsChoice::best_mean;
  if (t == "most-visited")
    return MctsChoice::most_visited;
  detail::throw_invalid("choice", t.empty() ? std::string("\"\"") : t,
                        "best-mean or most-visited");
}

std::string_view choice_name(MctsChoice c) noexcept {
  return c == MctsChoice::most_visited ? "most-visited" : "best-mean";
}

TreePolicyKind parse_tree_policy(std::string_view s) {
  const std::string t = detail::study::trim(s);
  if (t == "uct")
    return TreePolicyKind::uct;
  if (t == "proportional")
    return TreePolicyKind::proportional;
  if (t == "proportional-flt-min")
    return TreePolicyKind::proportional_flt_min;
  if (t == "reference")
    return TreePolicyKind::reference;
  detail::throw_invalid("tree-policy", t.empty() ? std::string("\"\"") : t,
                        "uct, proportional, proportional-flt-min or reference");
}

std::string_view tree_policy_name(TreePolicyKind p) noexcept {
  switch (p) {
    case TreePolicyKind::proportional:
      return "proportional";
    case TreePolicyKind::proportional_flt_min:
      return "proportional-flt-min";
    case TreePolicyKind::reference:
      return "reference";
    default:
      return "uct";
  }
}

FieldUpdate parse_field_update(std::string_view s) {
  const std::string t = detail::study::trim(s);
  if (t == "exact")
    return FieldUpdate::exact;
  if (t == "euler-maruyama")
    return FieldUpdate::euler_maruyama;
  detail::throw_invalid("field-update", t.empty() ? std::string("\"\"") : t,
                        "exact or euler-maruyama");
}

std::string_view field_update_name(FieldUpdate u) noexcept {
  return u == FieldUpdate::euler_maruyama ? "euler-maruyama" : "exact";
}

std::vector<double> parse_number_list(std::span<const std::string> items, std::string_view key,
                                      bool allow_frozen) {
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

std::vector<std::string> parse_kind_list(std::span<const std::string> items) {
  std::vector<std::string> out;
  for (const std::string& item : items)
    for (const std::string& p : detail::study::split(item, ',')) {
      const std::string t = detail::study::trim(p);
      if (t.empty())
        detail::throw_invalid("kinds", "\"\"", kinds_allowed());
      out.push_back(find_glider_kind(t).name);
    }
  return out;
}

StudyConfig StudyConfig::paper() { return {}; }

StudyConfig StudyConfig::reference() {
  StudyConfig c;
  c.preset = "reference";
  c.glider = reference_glider_params();
  c.glider.scales = Scales::reference();
  c.planner = reference_mcts_params();
  c.initial = InitialCondition::reference;
  c.sigma = 1.0;
  return c;
}

StudyConfig StudyConfig::from_preset(std::string_view name) {
  if (name == "paper")
    return paper();
  if (name == "reference")
    return reference();
  detail::throw_invalid("preset", std::string(name), "paper or reference");
}

SailplaneParams StudyConfig::sailplane_params() const {
  SailplaneParams p = sailplane;
  static_cast<BankControlParams&>(p) = static_cast<const BankControlParams&>(glider);
  return p;
}

std::size_t StudyConfig::configuration_count() const {
  std::size_t per_tau = 0;
  for (const std::string& k : kinds)
    per_tau += find_glider_kind(k).uses_memory ? memory_s.size() : 1;
  return tau_c.size() * per_tau;
}

double StudyConfig::task_track_bytes() const noexcept {
  const double rows = std::floor(duration / flight.record_interval + 1e-9) + 1.0;
  return 2.0 * static_cast<double>(gliders) * rows * static_cast<double>(sizeof(FlightRow));
}

double StudyConfig::result_bytes() const {
  return static_cast<double>(configuration_count()) * fields * gliders *
         static_cast<double>(sizeof(GliderResult));
}

double StudyConfig::planner_bytes() const {
  const double tree = static_cast<double>(planner.playouts) * Moves::max_moves * 128.0;
  const double grid = planner.wind_grid.nodes(static_cast<std::size_t>(planner.depth),
                                              glider.decision_interval, 50.0) *
                      static_cast<double>(WindGridParams::node_bytes);
  return static_cast<double>(gliders) * (tree + grid);
}

int StudyConfig::memory_samples(double t_m) const noexcept {
  return static_cast<int>(std::llround(t_m / flight.sample_interval));
}

bool StudyConfig::has(std::string_view kind) const noexcept {
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

WindParams StudyConfig::wind(double tau, std::uint64_t field_seed) const {
  WindParams p;
  p.n = n;
  p.sigma = sigma;
  p.box_size = box;
  p.tau_c = tau;
  p.seed = field_seed;
  p.scales = glider.scales;
  p.update = field_update;
  return p;
}

void StudyConfig::validate() const {
  using detail::require;
  using detail::study::shortest;
  require(preset == "paper" || preset == "reference", "preset", preset, "paper or reference");
  const auto list_text = [](const std::vector<double>& v) {
    std::vector<std::string> s;
    for (double x : v)
      s.push_back(shortest(x));
    return "[" + detail::study::join(s, ", ") + "]";
  };
  const auto unique = [](auto v) {
    std::sort(v.begin(), v.end());
    return std::adjacent_find(v.begin(), v.end()) == v.end();
  };
  require(!tau_c.empty(), "tau-c", "an empty list",
          "a non-empty list of seconds > 0, or inf / frozen");
  for (double t : tau_c)
    require(!std::isnan(t) && t > 0.0, "tau-c", shortest(t),
            "seconds > 0, or inf / frozen (a frozen field)");
  require(unique(tau_c), "tau-c", list_text(tau_c), "distinct values");
  require(!memory_s.empty(), "memory", "an empty list", "a non-empty list of t_m [s] > 0");
  for (double t : memory_s) {
    require(std::isfinite(t) && t > 0.0, "memory", shortest(t), "t_m [s] > 0, finite");
    const double m = t / flight.sample_interval;
    require(std::abs(m - std::round(m)) < 1e-9 && std::round(m) >= 1.0 &&
                std::round(m) <= GpParams::max_memory_samples,
            "memory", shortest(t),
            "t_m [s] with M = t_m / " + shortest(flight.sample_interval) +
                " s (the sample interval) an integer in [1, " +
                std::to_string(GpParams::max_memory_samples) + "]");
  }
  require(unique(memory_s), "memory", list_text(memory_s), "distinct values");
  require(!kinds.empty(), "kinds", "an empty list", kinds_allowed());
  for (const std::string& k : kinds)
    (void)find_glider_kind(k);
  require(unique(kinds), "kinds", "[" + detail::study::join(kinds, ", ") + "]", "distinct kinds");
  require(fields >= 1 && fields <= max_fields, "fields", fields,
          "an integer in [1, " + std::to_string(max_fields) + "]");
  require(gliders >= 1 && gliders <= max_gliders, "gliders", gliders,
          "an integer in [1, " + std::to_string(max_gliders) + "]");
  require(n >= 4 && n <= 512 && n % 2 == 0, "n", n, "an even integer in [4, 512]");
  require(std::isfinite(sigma) && sigma >= 0.0 && sigma <= max_sigma, "sigma", sigma,
          "m/s in [0, " + shortest(max_sigma) + "]");
  require(std::isfinite(box) && box >= min_box && box <= max_box, "box", box,
          "metres in [" + shortest(min_box) + ", " + shortest(max_box) + "]");
  {
    const double di = glider.decision_interval, steps = di / glider.dt;
    require(std::isfinite(di) && di > 0.0 && di <= max_decision_interval &&
                std::abs(steps - std::round(steps)) < 1e-9 * std::max(1.0, steps),
            "decision-interval", di,
            "seconds in (0, " + shortest(max_decision_interval) +
                "], a multiple of the integration step " + shortest(glider.dt) + " s");
  }
  require(planner.playouts >= 1 && planner.playouts <= MctsParams::max_playouts, "playouts",
          planner.playouts, "an integer in [1, " + std::to_string(MctsParams::max_playouts) + "]");
  require(planner.depth >= 1 && planner.depth <= 200, "depth", planner.depth,
          "an integer in [1, 200]");
  require(planner.batch >= 1 && planner.batch <= MctsParams::max_batch, "batch", planner.batch,
          "an integer in [1, 64]");
  require(tree_policy == TreePolicyKind::uct || tree_policy == TreePolicyKind::proportional ||
              tree_policy == TreePolicyKind::proportional_flt_min ||
              tree_policy == TreePolicyKind::reference,
          "tree-policy", static_cast<int>(tree_policy),
          "uct, proportional, proportional-flt-min or reference");
  require(std::isfinite(planner.wind_grid.spacing) && planner.wind_grid.spacing >= 0.0,
          "wind-grid", planner.wind_grid.spacing, "a finite number of metres >= 0 (0: off)");
  require(threads >= 0 && threads <= max_threads, "threads", threads,
          "an integer in [0, " + std::to_string(max_threads) + "] (0: OpenMP's default)");
  require(!out.empty(), "out", "\"\"", "a directory path");
  const double dt = glider.dt;
  const auto multiple_of = [](double v, double step) {
    const double k = v / step;
    return std::abs(k - std::round(k)) < 1e-9 * std::max(1.0, std::abs(k));
  };
  require(std::isfinite(duration) && duration > 0.0 && duration <= max_duration &&
              multiple_of(duration, dt),
          "duration", duration,
          "seconds in (0, " + shortest(max_duration) +
              "], a multiple of the integration step " + shortest(dt) + " s");
  const double ri = flight.record_interval;
  require(std::isfinite(ri) && ri > 0.0 && multiple_of(ri, dt) && ri <= duration,
          "record-interval", ri,
          "seconds > 0, <= duration, a multiple of the integration step " + shortest(dt) + " s");
  require(std::isfinite(t0) && t0 >= 0.0 && t0 < duration && multiple_of(t0, ri), "t0", t0,
          "seconds in [0, duration = " + shortest(duration) +
              "), a multiple of record-interval = " + shortest(ri));
  require(std::isfinite(t1) && t1 > t0 && t1 <= duration && multiple_of(t1, ri), "t1", t1,
          "seconds in (t0 = " + shortest(t0) + ", duration = " + shortest(duration) +
              "], a multiple of record-interval = " + shortest(ri));
  // What a run holds in memory: a task's tracks while it runs, and every
  // glider's results when the summary is built.
  const double budget = memory_budget_bytes();
  require(task_track_bytes() <= budget, "gliders",
          std::to_string(gliders) + " (x " + shortest(std::floor(duration / ri + 1e-9) + 1.0) +
              " rows of duration / record-interval: " +
              detail::study::bytes_text(task_track_bytes()) + " of tracks per task)",
          "a task that fits in half this machine's memory (" +
              detail::study::bytes_text(budget) +
              "): fewer gliders, a shorter duration or a longer record-interval");
  if (planner.wind_grid.spacing > 0.0 &&
      planner.wind_grid.nodes(static_cast<std::size_t>(planner.depth), glider.decision_interval,
                              50.0) * WindGridParams::node_bytes * gliders >
          0.5 * budget)
    detail::throw_invalid("wind-grid",
                          shortest(planner.wind_grid.spacing) + " m (" +
                              detail::study::bytes_text(planner_bytes()) + " of planners per task)",
                          "a spacing whose grids fit in a quarter of this machine's memory (" +
                              detail::study::bytes_text(0.5 * budget) + "), e.g. 10 m");
  require(planner_bytes() <= budget, "playouts",
          std::to_string(planner.playouts) + " (x " + std::to_string(gliders) + " gliders: " +
              detail::study::bytes_text(planner_bytes()) + " of planners per task)",
          "a task whose planners fit in half this machine's memory (" +
              detail::study::bytes_text(budget) + "): fewer playouts or fewer gliders");
  require(result_bytes() <= budget, "fields",
          std::to_string(fields) + " (x " + std::to_string(gliders) + " gliders x " +
              std::to_string(configuration_count()) + " configurations: " +
              detail::study::bytes_text(result_bytes()) + " of per-glider results)",
          "a run whose results fit in half this machine's memory (" +
              detail::study::bytes_text(budget) + ")");
  const DynamicsModel& model = find_dynamics(dynamics);
  for (const std::string& k : kinds)
    require(find_glider_kind(k).flies(model.type), "kinds", k,
            "kinds compiled for the dynamics model " + dynamics +
                " (register_dynamics<M, K>() or register_glider_kind<K, D>())");
  (void)find_kernel(kernel);
  require(std::isfinite(sailplane.zero_lift_drag) && sailplane.zero_lift_drag > 0.0,
          "sailplane-cd0", sailplane.zero_lift_drag, "a finite number > 0 (c_D0)");
  require(std::isfinite(sailplane.induced_drag_factor) && sailplane.induced_drag_factor >= 0.0,
          "sailplane-k", sailplane.induced_drag_factor,
          "a finite number >= 0 (k of c_D = c_D0 + k c_L^2)");
  require(std::isfinite(sailplane.wing_loading) && sailplane.wing_loading > 0.0, "wing-loading",
          sailplane.wing_loading, "a finite number > 0 [kg/m^2]");
  const double cl_lo = sailplane.lift_coefficient_min, cl_hi = sailplane.lift_coefficient_max;
  require(std::isfinite(cl_lo) && cl_lo > 0.0 && cl_lo <= max_lift_coefficient,
          "sailplane-cl-min", cl_lo, "c_L in (0, " + shortest(max_lift_coefficient) + "]");
  const double cl_steps = (cl_hi - cl_lo) / sailplane.lift_coefficient_step;
  require(std::isfinite(cl_hi) && cl_hi >= cl_lo && cl_hi <= max_lift_coefficient &&
              std::abs(cl_steps - std::round(cl_steps)) < 1e-9,
          "sailplane-cl-max", cl_hi,
          "c_L in [sailplane-cl-min = " + shortest(cl_lo) + ", " +
              shortest(max_lift_coefficient) + "], sailplane-cl-min + a whole number of " +
              shortest(sailplane.lift_coefficient_step) + " steps");
  require(field_update == FieldUpdate::exact || field_update == FieldUpdate::euler_maruyama,
          "field-update", static_cast<int>(field_update), "exact or euler-maruyama");
  // Euler-Maruyama steps must be shorter than every mode's time scale
  // (FourierWind::advance refuses them otherwise): check before any task runs.
  if (field_update == FieldUpdate::euler_maruyama)
    for (double t : tau_c) {
      const double tau_min = wind(t, 0).shortest_time_scale();
      require(flight.field_step < tau_min, "field-update", "euler-maruyama",
              "exact, or euler-maruyama with the field step " + shortest(flight.field_step) +
                  " s below the shortest mode time scale (" + shortest(tau_min) +
                  " s at tau-c = " + shortest(t) + ", n = " + std::to_string(n) +
                  "): a longer tau-c or a smaller n");
    }
  glider.validate();
  (void)model.make(*this);  // the model's own checks (the Sailplane's polar, ...)
  planner.validate();
  flight.validate(glider.dt);
  wind(tau_c.front(), 0).validate();
}

}  // namespace soaring::study
