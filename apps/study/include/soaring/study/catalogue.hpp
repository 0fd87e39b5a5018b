#pragma once
// The catalogue (docs/concepts.md#the-catalogue): the glider kinds, the
// dynamics models and the kernels, each registered once and used by the
// study (keys kinds, dynamics, kernel), the Python module (soaring.fly,
// soaring.Flight, the environments and their baselines) and the examples.
//
//   kernel         a Kernel made from the field's WindParams; the
//                  partial-information kinds tabulate it (KernelTable);
//   glider kind    how one glider is flown: a struct whose
//                  `template <Dynamics D> static void add(NewGlider<D>&)`
//                  adds one glider (a Pilot, or MCTS on a predictor);
//   dynamics model a Dynamics type D and how the study makes it from its
//                  configuration; its registration builds the flight (and
//                  the environment) of D with every built-in kind.
//
// Adding one is one class and one registration call, made before the first
// use (at start-up, from one thread: the registries are not synchronised):
//
//   register_kernel("von-karman", "...", [](const WindParams& w) { return VonKarman(w); });
//   register_glider_kind<MyKind>();      // flies Glider, Sailplane (and Extra... models)
//   register_dynamics<MyModel>();        // flies every built-in kind (and Extra... kinds)
//
// A kind is compiled for the dynamics models its registration names, a
// model for the kinds its registration names: a kind and a model that are
// both new meet when one registration names the other
// (register_dynamics<MyModel, MyKind>()).

#include <algorithm>
#include <any>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <typeindex>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/kernel/any_kernel.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/study/config.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/params.hpp"

namespace soaring::study {

// ---------------------------------------------------------------------------
// Kernels
// ---------------------------------------------------------------------------

// A kernel table of any registered kernel, and the Gaussian process on it.
using KernelTable = Tabulated<AnyKernel>;
using CatalogueGp = GaussianProcess<KernelTable>;

struct KernelModel {
  std::string name;         // the value of `kernel`: lower-case letters, digits and inner '-'
  std::string description;  // one line, for --help
  std::function<AnyKernel(const WindParams&)> make;  // the kernel of a field
};

// Adds a kernel; throws soaring::invalid_argument naming "kernel" if the
// name is malformed or taken. Returns true (for a namespace-scope
// `const bool registered = register_kernel(...)`).
bool register_kernel(KernelModel model);
// make(const WindParams&) returns any Kernel.
template <class F>
  requires Kernel<std::invoke_result_t<const F&, const WindParams&>>
bool register_kernel(std::string name, std::string description, F make) {
  return register_kernel(KernelModel{
      std::move(name), std::move(description),
      [make = std::move(make)](const WindParams& w) { return AnyKernel(make(w)); }});
}
// The kernel `name`; throws naming "kernel" with the registered names.
[[nodiscard]] const KernelModel& find_kernel(std::string_view name);
[[nodiscard]] std::vector<std::string> kernel_names();

// The kernel `name` of the field `wind`, tabulated over the distances and
// lags a planner meets (planning_kernel_table, soaring/presets/gliders.hpp;
// reach_m: the distance [m] the glider covers over its memory and horizon).
[[nodiscard]] KernelTable kernel_table(std::string_view name, const WindParams& wind,
                                       double horizon_s, int memory_samples,
                                       double sample_interval, double reach_m = 0.0);

// ---------------------------------------------------------------------------
// One glider: its settings, its pilot, what its kind's add() gets
// ---------------------------------------------------------------------------

// The settings of one glider, whatever its kind. The study fills them from
// its keys (StudyConfig::glider_spec), Python from its arguments.
struct GliderSpec {
  std::uint64_t glider = 0;        // its index g: its start and its planner's stream
  std::uint64_t field_seed = 1;    // the seed of the field and of the starts
  std::uint64_t planner_seed = 1;  // the seed of its planner's or policy's noise
  MctsParams planner{};
  TreePolicyKind tree_policy = TreePolicyKind::uct;
  bool segment_map = false;
  int memory_samples = 40;             // GP window M (kinds with a memory)
  std::string kernel = "kolmogorov";   // the registered kernel of the partial kind
  std::shared_ptr<const KernelTable> table;  // if set, the table to use instead of `kernel`'s
  double sample_interval = 0.5;        // s between samples (FlightParams::sample_interval)
};

// Any Pilot flying D, behind one interface, so that the gliders of every
// kind fly in one Flight type (one virtual call per sample and decision).
template <Dynamics D>
class TaskPilot {
 public:
  using dynamics_type = D;
  template <Pilot P>
    requires(!std::same_as<std::remove_cvref_t<P>, TaskPilot> &&
             std::same_as<typename P::dynamics_type, D>)
  explicit TaskPilot(P pilot) : self_(std::make_unique<Model<P>>(std::move(pilot))) {}

  void observe(double t, const Vec3& x, const Vec3& w) { self_->observe(t, x, w); }
  int decide(const typename D::State& s, double t, std::uint64_t k) {
    return self_->decide(s, t, k);
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual void observe(double t, const Vec3& x, const Vec3& w) = 0;
    virtual int decide(const typename D::State& s, double t, std::uint64_t k) = 0;
  };
  template <class P>
  struct Model final : Base {
    explicit Model(P p) : pilot(std::move(p)) {}
    void observe(double t, const Vec3& x, const Vec3& w) override { pilot.observe(t, x, w); }
    int decide(const typename D::State& s, double t, std::uint64_t k) override {
      return static_cast<int>(pilot.decide(s, t, k));
    }
    P pilot;
  };
  std::unique_ptr<Base> self_;
};

template <Dynamics D>
using TaskFlight = Flight<FourierWind, D, TaskPilot<D>>;

// Objects the gliders of one flight share (kernel tables, full-information
// predictors), by key. They outlive the pilots that point to them.
class SharedObjects {
 public:
  template <class T>
  [[nodiscard]] T* find(const std::string& key) const {
    const auto it = objects_.find(key);
    if (it == objects_.end())
      return nullptr;
    detail::require(it->second.type == std::type_index(typeid(T)), "SharedObjects key", key,
                    "a key used with one type only");
    return static_cast<T*>(it->second.object.get());
  }
  template <class T>
  T& insert(const std::string& key, std::shared_ptr<T> object) {
    T& ref = *object;
    objects_[key] = Entry{std::move(object), std::type_index(typeid(T))};
    return ref;
  }

 private:
  struct Entry {
    std::shared_ptr<void> object;
    std::type_index type{typeid(void)};
  };
  std::map<std::string, Entry> objects_;
};

// What a kind's add() gets: the glider's settings, the field it will fly
// (at the start), its dynamics, and the means to add exactly one pilot.
template <Dynamics D>
class NewGlider {
 public:
  using Hook = std::function<void(const FourierWind&)>;
  NewGlider(const GliderSpec& spec, const FourierWind& wind, const D& dynamics,
            SharedObjects& shared, std::function<void(TaskPilot<D>)> add_pilot,
            std::function<void(Hook)> add_hook)
      : spec_(spec),
        wind_(wind),
        dynamics_(dynamics),
        shared_(shared),
        add_pilot_(std::move(add_pilot)),
        add_hook_(std::move(add_hook)) {}
  NewGlider(const NewGlider&) = delete;
  NewGlider& operator=(const NewGlider&) = delete;

  [[nodiscard]] const GliderSpec& spec() const noexcept { return spec_; }
  [[nodiscard]] const FourierWind& wind() const noexcept { return wind_; }
  // The field's parameters (its tau_c, its seed).
  [[nodiscard]] const WindParams& wind_params() const noexcept { return wind_.params(); }
  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }
  // The glider's index g and the seed of its planner (keyed by (seed(), index())).
  [[nodiscard]] std::uint64_t index() const noexcept { return spec_.glider; }
  [[nodiscard]] std::uint64_t seed() const noexcept { return spec_.planner_seed; }
  [[nodiscard]] int memory_samples() const noexcept { return spec_.memory_samples; }
  // The planning horizon [s] (planning_horizon of the planner and the model).
  [[nodiscard]] double horizon() const noexcept {
    return planning_horizon(spec_.planner, dynamics_.decision_interval());
  }
  [[nodiscard]] bool added() const noexcept { return added_; }

  // Adds the glider, flown by `pilot`.
  template <Pilot P>
  void add(P pilot) {
    detail::require(!added_, "kinds", "a second pilot", "a kind whose add() adds one glider");
    added_ = true;
    add_pilot_(TaskPilot<D>(std::move(pilot)));
  }
  // Adds the glider, flown by MCTS with a predictor of its own (it observes
  // the glider's samples), with the spec's planner, tree policy, segments
  // and seed.
  template <Predictor P>
  void add_mcts(P predictor) {
    with_planner<P>([&]<class Planner>() {
      add(PlannerPilot<Planner>(std::move(predictor), dynamics_, spec_.planner, seed(), index()));
    });
  }
  // The same, reading a predictor shared by several gliders (made by
  // shared(), so that it outlives them).
  template <Predictor P>
  void add_shared_mcts(const P& predictor) {
    with_planner<P>([&]<class Planner>() {
      add(PlannerPilot<Planner, SharedPredictor>(predictor, dynamics_, spec_.planner, seed(),
                                                 index()));
    });
  }
  // The object the flight's gliders share under `key` (a T), or nullptr if
  // no glider has added one yet.
  template <class T>
  [[nodiscard]] T* find_shared(const std::string& key) const {
    return shared_.find<T>(key);
  }
  // Adds the object T(args...) under `key` (not yet taken), which the
  // flight keeps until after its pilots are gone.
  template <class T, class... Args>
  T& add_shared(const std::string& key, Args&&... args) {
    detail::require(shared_.find<T>(key) == nullptr, "SharedObjects key", key, "a key not taken");
    return shared_.insert(key, std::make_shared<T>(std::forward<Args>(args)...));
  }
  // Runs before the pilots decide, once per decision instant, with the
  // field at that instant (e.g. a shared full-information predictor's update).
  void on_decision(Hook hook) { add_hook_(std::move(hook)); }
  // The spec's kernel table: spec().table if set, else the registered
  // kernel spec().kernel tabulated for this glider's horizon and memory
  // (one table per flight and setting).
  [[nodiscard]] const KernelTable& kernel_table() {
    if (spec_.table)
      return *spec_.table;
    return kernel_table(spec_.kernel);
  }
  // Its distances reach as far as the glider flies over its memory and
  // horizon at 1.1 times its start speed (reach()), at least the half box
  // diagonal.
  [[nodiscard]] const KernelTable& kernel_table(std::string_view kernel) {
    const double h = horizon();
    const std::string key = "kernel-table " + std::string(kernel) + " " + std::to_string(h) + " " +
                            std::to_string(spec_.memory_samples) + " " +
                            std::to_string(spec_.sample_interval);
    if (const KernelTable* t = find_shared<KernelTable>(key))
      return *t;
    return add_shared<KernelTable>(
        key, soaring::study::kernel_table(kernel, wind_params(), h, spec_.memory_samples,
                                          spec_.sample_interval, reach()));
  }
  // 1.1 x the start speed [m/s] x (memory span + horizon) [s]: how far a
  // planned point lies from the oldest sample at the ground speeds the
  // glider mostly flies (the Glider: 11 m/s, within the half box diagonal
  // for every memory up to 25 s and both presets, so its tables are the
  // diagonal's; the Sailplane: ~29 m/s, beyond it: docs/dynamics.md#the-planners-kernel-table).
  [[nodiscard]] double reach() const {
    const auto s = start_state(dynamics_, Vec3{}, 0.0, InitialCondition::paper, 0.0);
    const double speed = norm(s.velocity) * dynamics_.scales().velocity;
    return 1.1 * speed * (spec_.memory_samples * spec_.sample_interval + horizon());
  }

 private:
  // f.template operator()<Mcts<P, D, Tree, Seg, Play>>() with the spec's
  // tree policy, segment integrator and playout schedule.
  template <class P, class F>
  void with_planner(F&& f) const {
    with_tree_policy(spec_.tree_policy, [&]<class Tree>() {
      with_segment_policy<D>(
          spec_.segment_map, spec_.planner.wind_grid.spacing, [&]<class Seg>() {
            with_playout_schedule(spec_.planner.batch, [&]<class Play>() {
              f.template operator()<Mcts<P, D, Tree, Seg, Play>>();
            });
          });
    });
  }

  const GliderSpec& spec_;
  const FourierWind& wind_;
  const D& dynamics_;
  SharedObjects& shared_;
  std::function<void(TaskPilot<D>)> add_pilot_;
  std::function<void(Hook)> add_hook_;
  bool added_ = false;
};

// ---------------------------------------------------------------------------
// Glider kinds
// ---------------------------------------------------------------------------

struct GliderKind {
  std::string name;         // the value in `kinds`: lower-case letters, digits and '-'
  std::string column;       // its table column; for a kind with memory the prefix
                            // of "t_m = 10 s" ("" for partial: "t_m = 10 s")
  std::string description;  // one line, for --help
  bool uses_memory = false;  // one configuration per t_m of `memory`, else one per tau_c
  // Its add() for each dynamics model it was compiled for, by type: a
  // std::function<void(NewGlider<D>&)>.
  std::map<std::type_index, std::shared_ptr<const void>> adders;

  template <Dynamics D>
  [[nodiscard]] const std::function<void(NewGlider<D>&)>* adder() const {
    const auto it = adders.find(std::type_index(typeid(D)));
    if (it == adders.end())
      return nullptr;
    return static_cast<const std::function<void(NewGlider<D>&)>*>(it->second.get());
  }
  template <Dynamics D>
  [[nodiscard]] bool flies() const {
    return adder<D>() != nullptr;
  }
  [[nodiscard]] bool flies(std::type_index dynamics) const { return adders.contains(dynamics); }
};

// The kind K compiled for the dynamics model D.
template <class K, Dynamics D>
void add_kind_adder(GliderKind& kind) {
  kind.adders[std::type_index(typeid(D))] =
      std::make_shared<const std::function<void(NewGlider<D>&)>>(
          [](NewGlider<D>& g) { K::template add<D>(g); });
}

// The built-in dynamics models' types: a kind is compiled for each.
using BuiltinDynamics = std::tuple<Glider, Sailplane>;

// The kind K (static name, column, description, uses_memory and
// template <Dynamics D> static void add(NewGlider<D>&)) compiled for the
// built-in models and Extra...
template <class K, Dynamics... Extra>
[[nodiscard]] GliderKind glider_kind() {
  GliderKind kind{std::string(K::name), std::string(K::column), std::string(K::description),
                  K::uses_memory, {}};
  [&]<class... Ds>(std::tuple<Ds...>*) {
    (add_kind_adder<K, Ds>(kind), ...);
  }(static_cast<BuiltinDynamics*>(nullptr));
  (add_kind_adder<K, Extra>(kind), ...);
  return kind;
}

// Adds a kind; throws soaring::invalid_argument naming "kinds" if the name
// is malformed or taken. Returns true.
bool register_glider_kind(GliderKind kind);
template <class K, Dynamics... Extra>
bool register_glider_kind() {
  return register_glider_kind(glider_kind<K, Extra...>());
}

// The registered kind `name`; throws naming "kinds" with the registered
// names if there is none.
[[nodiscard]] const GliderKind& find_glider_kind(std::string_view name);
// Every registered name, built-in kinds first, then in registration order.
[[nodiscard]] std::vector<std::string> glider_kind_names();

// ---------------------------------------------------------------------------
// Flights of any registered model
// ---------------------------------------------------------------------------

// A flight of one FourierWind whose gliders, of any registered kinds, fly
// one registered dynamics model (TaskFlight<D> behind one interface).
class AnyFlight {
 public:
  virtual ~AnyFlight() = default;
  // Adds a glider of `kind` with the settings `spec`, from `start` (a
  // D::State) or, when `start` is empty, from the study's initial state of
  // glider spec.glider of spec.field_seed (initial_state with `initial`).
  // Returns its index. Before the first run() only.
  virtual std::size_t add(const GliderKind& kind, const GliderSpec& spec, const std::any& start,
                          InitialCondition initial) = 0;
  // Flies every glider for `duration` seconds (a multiple of dt), calling
  // check() before every step if it is set (a Ctrl-C check that throws).
  virtual void run(double duration, const std::function<void()>& check) = 0;
  void run(double duration) { run(duration, {}); }
  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual std::span<const FlightRow> track(std::size_t i) const = 0;
  [[nodiscard]] virtual EnergyBudget budget(std::size_t i) const = 0;
  // Glider i's state (a D::State).
  [[nodiscard]] virtual std::any state(std::size_t i) const = 0;
  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual std::int64_t steps() const = 0;
  // The kind glider i was added with.
  [[nodiscard]] virtual const std::string& kind(std::size_t i) const = 0;
  // The dynamics model flown (a D).
  [[nodiscard]] virtual std::any dynamics() const = 0;
};

template <Dynamics D>
class CatalogueFlight final : public AnyFlight {
 public:
  CatalogueFlight(FourierWind& wind, const D& dynamics, const FlightParams& params)
      : wind_(wind), dynamics_(dynamics), flight_(wind, dynamics_, params) {}

  std::size_t add(const GliderKind& kind, const GliderSpec& spec, const std::any& start,
                  InitialCondition initial) override {
    const auto* adder = kind.adder<D>();
    detail::require(adder != nullptr, "kinds", kind.name,
                    "a kind compiled for this dynamics model (register_glider_kind<K, D>() or "
                    "register_dynamics<M, K>())");
    typename D::State s;
    if (start.has_value()) {
      const auto* given = std::any_cast<typename D::State>(&start);
      detail::require(given != nullptr, "start", "a state of another model",
                      "a state of the flight's dynamics model");
      s = *given;
    } else {
      s = initial_state(dynamics_, wind_.box_length(), spec.field_seed, spec.glider, initial);
    }
    validate_state(dynamics_, s);
    std::size_t index = flight_.size();
    NewGlider<D> glider(
        spec, wind_, dynamics_, shared_,
        [&](TaskPilot<D> pilot) { index = flight_.add(std::move(pilot), s); },
        [&](typename NewGlider<D>::Hook hook) { flight_.on_decision(std::move(hook)); });
    (*adder)(glider);
    detail::require(glider.added(), "kinds", kind.name, "a kind whose add() adds one glider");
    kinds_.push_back(kind.name);
    return index;
  }
  void run(double duration, const std::function<void()>& check) override {
    if (check)
      flight_.run(duration, check);
    else
      flight_.run(duration);
  }
  [[nodiscard]] std::size_t size() const override { return flight_.size(); }
  [[nodiscard]] std::span<const FlightRow> track(std::size_t i) const override {
    return flight_.track(i);
  }
  [[nodiscard]] EnergyBudget budget(std::size_t i) const override { return flight_.budget(i); }
  [[nodiscard]] std::any state(std::size_t i) const override { return flight_.state(i); }
  [[nodiscard]] double time() const override { return flight_.time(); }
  [[nodiscard]] std::int64_t steps() const override { return flight_.steps(); }
  [[nodiscard]] const std::string& kind(std::size_t i) const override { return kinds_.at(i); }
  [[nodiscard]] std::any dynamics() const override { return dynamics_; }

 private:
  FourierWind& wind_;
  D dynamics_;
  SharedObjects shared_;  // before flight_: the pilots point into it
  TaskFlight<D> flight_;
  std::vector<std::string> kinds_;
};

// ---------------------------------------------------------------------------
// Dynamics models
// ---------------------------------------------------------------------------

// The environment of learned policies (soaring/study/environment.hpp).
struct EnvironmentConfig;
class AnyEnvironment;
template <Dynamics D>
class Environment;

struct DynamicsModel {
  std::string name;         // the value of `dynamics`
  std::string description;  // one line, for --help
  std::type_index type{typeid(void)};  // D
  // The model of a study configuration (a D).
  std::function<std::any(const StudyConfig&)> make;
  // A flight of `dynamics` (a D) in `wind`.
  std::function<std::unique_ptr<AnyFlight>(FourierWind& wind, const std::any& dynamics,
                                           const FlightParams&)>
      flight;
  // The environment of learned policies flying `dynamics` (a D).
  std::function<std::unique_ptr<AnyEnvironment>(const std::any& dynamics,
                                                const EnvironmentConfig&)>
      environment;
  // The climb rate of the steady straight glide in still air [m/s] (the
  // tables' glide reference), NaN if the model has none.
  std::function<double(const std::any& dynamics)> glide_climb;
  // The model's own keys for <out>/config.toml ("key = value\n" lines).
  std::function<std::string(const StudyConfig&)> config_keys;
};

// The dynamics model M (static name, description, `static D make(const
// StudyConfig&)`, optionally `static double glide_climb(const D&)` [m/s] and
// `static std::string config_keys(const StudyConfig&)`), with the built-in
// kinds and Kinds... compiled for its D.
template <class M>
using model_type_t = std::remove_cvref_t<decltype(M::make(std::declval<const StudyConfig&>()))>;

template <class M>
[[nodiscard]] DynamicsModel dynamics_model() {
  using D = model_type_t<M>;
  static_assert(Dynamics<D>, "a dynamics model's make() must return a Dynamics type");
  DynamicsModel m;
  m.name = M::name;
  m.description = M::description;
  m.type = std::type_index(typeid(D));
  m.make = [](const StudyConfig& c) -> std::any { return M::make(c); };
  m.flight = [](FourierWind& wind, const std::any& d,
                const FlightParams& p) -> std::unique_ptr<AnyFlight> {
    const auto* dynamics = std::any_cast<D>(&d);
    detail::require(dynamics != nullptr, "dynamics", "an object of another type",
                    std::string("a ") + M::name + " model");
    return std::make_unique<CatalogueFlight<D>>(wind, *dynamics, p);
  };
  m.environment = [](const std::any& d,
                     const EnvironmentConfig& c) -> std::unique_ptr<AnyEnvironment> {
    const auto* dynamics = std::any_cast<D>(&d);
    detail::require(dynamics != nullptr, "dynamics", "an object of another type",
                    std::string("a ") + M::name + " model");
    return std::make_unique<Environment<D>>(*dynamics, c);
  };
  m.glide_climb = [](const std::any& d) -> double {
    if constexpr (requires(const D& x) { M::glide_climb(x); })
      return M::glide_climb(std::any_cast<const D&>(d));
    else
      return std::numeric_limits<double>::quiet_NaN();
  };
  m.config_keys = [](const StudyConfig& c) -> std::string {
    if constexpr (requires { M::config_keys(c); })
      return M::config_keys(c);
    else
      return {};
  };
  return m;
}

// Adds a model; throws naming "dynamics" if the name is malformed or
// taken. Returns true.
bool register_dynamics(DynamicsModel model);
// Compiles the built-in kinds (and Kinds..., registered here if they are
// not yet) for M's type and registers M.
template <class M, class... Kinds>
bool register_dynamics();

// The model `name`; throws naming "dynamics" with the registered names.
[[nodiscard]] const DynamicsModel& find_dynamics(std::string_view name);
// The model of type `type`, or nullptr.
[[nodiscard]] const DynamicsModel* find_dynamics(std::type_index type);
[[nodiscard]] std::vector<std::string> dynamics_names();

// For register_dynamics: the kind registered as `name`, to compile for a
// new model (kinds are never removed).
GliderKind& mutable_glider_kind(std::string_view name);

// The catalogue for --help: every kind, model and kernel with its
// description.
[[nodiscard]] std::string catalogue_text();

}  // namespace soaring::study

// The built-in kinds and register_dynamics<M, Kinds...>(), which compiles
// them; the environment a model's registration compiles.
#include "soaring/study/builtin_kinds.hpp"
#include "soaring/study/environment.hpp"
