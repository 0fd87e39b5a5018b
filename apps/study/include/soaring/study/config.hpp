#pragma once
// The study's configuration (docs/reproducing.md#the-driver): every setting
// in SI units, the presets `paper` and `reference`, and validate(), which
// names the offending key (the name of the command-line flag without "--"
// and of the config-file key) in a soaring::invalid_argument.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/wind/params.hpp"

namespace soaring::study {

// Parses "best-mean" or "most-visited" (key choice).
[[nodiscard]] MctsChoice parse_choice(std::string_view s);
[[nodiscard]] std::string_view choice_name(MctsChoice c) noexcept;
// The planner's tree policy (key tree-policy): the value names one of the
// tree policy types of plan/mcts/selection.hpp (with_tree_policy).
enum class TreePolicyKind { uct, proportional, proportional_flt_min, reference };
// Parses "uct", "proportional", "proportional-flt-min" or "reference"
// (ReferenceRoulette, the authors' code's rule); throws naming tree-policy.
[[nodiscard]] TreePolicyKind parse_tree_policy(std::string_view s);
[[nodiscard]] std::string_view tree_policy_name(TreePolicyKind p) noexcept;

// Calls f.template operator()<T>() with the tree policy type T that `kind`
// names (Uct, Proportional, ProportionalFltMin, ReferenceRoulette<>) and
// returns its result.
template <class F>
decltype(auto) with_tree_policy(TreePolicyKind kind, F&& f) {
  switch (kind) {
    case TreePolicyKind::proportional:
      return f.template operator()<Proportional>();
    case TreePolicyKind::proportional_flt_min:
      return f.template operator()<ProportionalFltMin>();
    case TreePolicyKind::reference:
      return f.template operator()<ReferenceRoulette<>>();
    default:
      return f.template operator()<Uct>();
  }
}

// Calls f.template operator()<S>() with the segment integrator S of the
// keys segment-map and wind-grid (HeldWind<IntegratedFlow or MappedFlow,
// PlanLookup or GridLookup>, plan/mcts/segments.hpp) for the dynamics D;
// a segment map for a model that is not AirRelativeDynamics is refused
// naming segment-map.
template <class D, class F>
decltype(auto) with_segment_policy(bool segment_map, double wind_grid, F&& f) {
  const auto with_flow = [&]<class Flow>() -> decltype(auto) {
    if (wind_grid > 0.0) return f.template operator()<HeldWind<Flow, GridLookup>>();
    return f.template operator()<HeldWind<Flow, PlanLookup>>();
  };
  if constexpr (AirRelativeDynamics<D>) {
    if (segment_map) return with_flow.template operator()<MappedFlow>();
  } else {
    detail::require(!segment_map, "segment-map", "true",
                    "false for a dynamics model without a segment map (not AirRelativeDynamics)");
  }
  return with_flow.template operator()<IntegratedFlow>();
}

// Calls f.template operator()<S>() with the playout schedule of the key
// batch (plan/mcts/playouts.hpp): Sequential for 1, Batched for more.
template <class F>
decltype(auto) with_playout_schedule(int batch, F&& f) {
  if (batch > 1) return f.template operator()<Batched>();
  return f.template operator()<Sequential>();
}

// Parses "exact" or "euler-maruyama" (key field-update); throws naming it.
[[nodiscard]] FieldUpdate parse_field_update(std::string_view s);
[[nodiscard]] std::string_view field_update_name(FieldUpdate u) noexcept;

// Parses list items of `key`: numbers, and for tau-c also "inf" / "frozen"
// (a frozen field). An empty list, or an empty item ("--memory ''",
// "2,,5"), is rejected naming the key.
[[nodiscard]] std::vector<double> parse_number_list(std::span<const std::string> items,
                                                    std::string_view key, bool allow_frozen);
// Glider kinds, comma-separated in any item; each must be registered
// (soaring/study/catalogue.hpp), else throws naming "kinds".
[[nodiscard]] std::vector<std::string> parse_kind_list(std::span<const std::string> items);

// Every setting of a study, SI units. Start from a preset
// (StudyConfig::from_preset) and override keys; validate() before use.
struct StudyConfig {
  // Keys (command-line flag --<key>, config-file key <key>).
  std::string preset = "paper";
  std::vector<double> tau_c{16.0, 32.0, 64.0, 128.0, WindParams::frozen};  // tau-c [s]
  std::vector<double> memory_s{2.0, 5.0, 10.0, 15.0, 20.0, 25.0};          // memory: t_m [s]
  // Registered glider kinds (soaring/study/catalogue.hpp), in table order.
  std::vector<std::string> kinds{"random", "partial", "full"};
  int fields = 10;          // independent wind fields per configuration
  int gliders = 20;         // gliders per field
  double duration = 500.0;  // s of flight
  double t0 = 200.0;        // s, start of the climb-rate fit window
  double t1 = 500.0;        // s, its end (<= duration)
  int n = 64;               // Fourier modes per axis
  double sigma = 1.0;       // per-component RMS wind [m/s]
  // Key box: the periodic box's side [m]; n modes per axis resolve
  // wavelengths down to 2 box / n (the same resolution in a 4x box needs
  // 4x n), and the largest eddy, k_min, scales with 1 / box.
  double box = 500.0;
  std::uint64_t seed = 1;
  // Key planner-seed: when set, the seed of the planners' and random
  // pilots' noise (playout moves, tree-policy draws, random moves) instead of
  // `seed`; the fields and the starts stay those of `seed`. A replay of a
  // sweep with other planner noise (its paired differences measure what that
  // noise alone moves). Unset: `seed`, as before the key.
  std::optional<std::uint64_t> planner_seed;
  int threads = 0;  // OpenMP threads, 0: OpenMP's default (results do not depend on it)
  std::filesystem::path out = "study_out";
  // Key series: write each task's time series (<id>.series.csv, ~1 MB per
  // task of 10 gliders x 500 s). false: only the per-glider results, for
  // large sweeps whose files are kept (the rates and the fit are the same).
  bool series = true;
  // Key dynamics: the registered dynamics model every glider flies
  // (soaring/study/catalogue.hpp).
  std::string dynamics = "glider";
  // Key kernel: the registered kernel of the partial kind's Gaussian process.
  std::string kernel = "kolmogorov";
  // Key field-update: the wind's mode update over each field step (exact
  // Ornstein-Uhlenbeck, or the reference code's Euler-Maruyama step;
  // docs/wind.md#field-updates).
  FieldUpdate field_update = FieldUpdate::exact;
  // The sailplane's polar, wing loading and lift-coefficient range (keys
  // sailplane-cd0, sailplane-k, wing-loading, sailplane-cl-min,
  // sailplane-cl-max: equal, the moves are bank moves only, at that c_L);
  // its bank control and timing are the preset's, those of `glider`
  // (sailplane_params()).
  SailplaneParams sailplane{};
  // From the preset; the decision interval also the key decision-interval
  // [s], a multiple of dt (the timing of both models: the planner's
  // horizon is depth + 1 intervals).
  GliderParams glider{};  // decision interval, dt, coefficients, scales
  MctsParams planner{};   // keys depth, playouts, choice, reuse-subtree, batch,
                          // wind-grid (wind_grid.spacing)
  bool segment_map = false;  // key segment-map (MappedFlow segments)
  TreePolicyKind tree_policy = TreePolicyKind::uct;  // key tree-policy
  FlightParams flight{};  // key record-interval (record_interval); sampling 0.5 s
  InitialCondition initial = InitialCondition::paper;

  // paper: the published text (0.5 s decisions, depth 20, 10^4 playouts, the
  // paper's initial state, g = 10 m/s^2), sigma 1 m/s per component (the
  // printed "0.5 m/s" is sigma = 0.5). reference: the authors' code (1 s
  // decisions, depth 12, 1000 playouts, bank uniform over the levels and
  // steady glide, l_c = 10 m with g = 9.80665 m/s^2), sigma 1.
  static StudyConfig paper();
  static StudyConfig reference();
  // "paper" or "reference"; throws naming "preset".
  static StudyConfig from_preset(std::string_view name);

  // The sailplane flown: `sailplane` with the preset's bank control and timing.
  [[nodiscard]] SailplaneParams sailplane_params() const;

  static constexpr double max_duration = 1e6;  // s of flight (2 x 10^6 decisions at 0.5 s)
  static constexpr int max_fields = 1000000;
  static constexpr int max_gliders = 100000;
  // OpenMP threads per process: libgomp fails (aborts, crashes) at tens of
  // thousands; far more than any machine's cores.
  static constexpr int max_threads = 1024;
  // Per-component RMS wind [m/s], five times the study's: at 7 m/s and above
  // some random gliders' states diverge within 300 s, the fixed 0.05 s steps
  // no longer resolving the accelerations in the gusts
  // (docs/reproducing.md#limits).
  static constexpr double max_sigma = 5.0;
  // Key box [m]: from two lattice spacings of the default field to 200x it.
  static constexpr double min_box = 10.0, max_box = 100000.0;
  // Key decision-interval [s]: a minute (the study's is 0.5 s).
  static constexpr double max_decision_interval = 60.0;
  // Keys sailplane-cl-min, sailplane-cl-max: beyond any wing's c_L_max.
  static constexpr double max_lift_coefficient = 3.0;

  // Configurations of the sweep: per tau_c, one per kind (one per memory for
  // a kind that uses it).
  [[nodiscard]] std::size_t configuration_count() const;
  // Bytes of track rows a task holds while it runs (the flight's rows and
  // the result's copy of them).
  [[nodiscard]] double task_track_bytes() const noexcept;
  // Bytes of every glider's results, read back to build the summary.
  [[nodiscard]] double result_bytes() const;
  // Bytes of a task's planners: each glider's search tree (at most
  // Moves::max_moves nodes of <= 128 bytes per playout) and its wind grid
  // (WindGridParams::nodes at 50 m/s, an upper bound of the models' ground
  // speeds).
  [[nodiscard]] double planner_bytes() const;

  // Partial-information memory M (samples) for t_m seconds.
  [[nodiscard]] int memory_samples(double t_m) const noexcept;
  [[nodiscard]] bool has(std::string_view kind) const noexcept;
  // The wind of one field: n, sigma, the preset's scales, field-update, tau,
  // field_seed.
  [[nodiscard]] WindParams wind(double tau, std::uint64_t field_seed) const;

  // Throws soaring::invalid_argument naming the first bad key.
  void validate() const;
};

}  // namespace soaring::study
