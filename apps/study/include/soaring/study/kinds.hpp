#pragma once
// Glider kinds: the values of the study's `kinds` key. A kind is one
// registration (docs/reproducing.md#adding-a-glider-kind): a name, its table
// column, whether it is flown once per memory t_m, and a function that adds
// a task's G gliders to the task's flight. Built in:
//
//   random           uniformly random moves (the tables' lower bound);
//   partial          MCTS on a Gaussian process over the glider's last M
//                    samples, the paper's Kolmogorov kernel (one per t_m);
//   full             MCTS on the exact conditional mean of the current field
//                    (per-mode decay; the tables' upper bound);
//   partial-lattice  as partial, with the lattice's own covariance as prior;
//   full-scalar      as full, with the paper's scalar decay K(0, s).
//
// A new kind is a struct with `name`, `column`, `description`,
// `uses_memory` and a static `template <Dynamics D> void build(TaskGliders<D>&)`
// that adds the task's gliders (TaskGliders::add with any Pilot, or
// add_mcts / add_shared_mcts with a predictor, planned with the study's keys),
// registered with register_glider_kind<K>() before the study runs (the
// registry is not synchronised: register from one thread, at start-up).

#include <concepts>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/study/config.hpp"
#include "soaring/study/tasks.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/params.hpp"

namespace soaring::study {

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

// What a kind's build function gets: the task (its configuration, field,
// wind and dynamics) and the means to add its gliders.
template <Dynamics D>
class TaskGliders {
 public:
  TaskGliders(const StudyConfig& config, const Task& task, const WindParams& wind_params,
              FourierWind& wind, const D& dynamics, TaskFlight<D>& flight,
              std::vector<std::shared_ptr<void>>& held)
      : config_(config),
        task_(task),
        wind_params_(wind_params),
        wind_(wind),
        dynamics_(dynamics),
        flight_(flight),
        held_(held),
        field_seed_(soaring::study::field_seed(config.seed, static_cast<std::uint64_t>(task.field))),
        planner_seed_(config.planner_seed
                          ? soaring::study::field_seed(*config.planner_seed,
                                                       static_cast<std::uint64_t>(task.field))
                          : field_seed_) {}
  TaskGliders(const TaskGliders&) = delete;
  TaskGliders& operator=(const TaskGliders&) = delete;

  [[nodiscard]] const StudyConfig& config() const noexcept { return config_; }
  [[nodiscard]] const StudyConfiguration& configuration() const noexcept {
    return task_.configuration;
  }
  [[nodiscard]] const Task& task() const noexcept { return task_; }
  // The field's parameters (tau_c of the configuration, the field's seed).
  [[nodiscard]] const WindParams& wind_params() const noexcept { return wind_params_; }
  // The field the gliders fly (at the start of the flight).
  [[nodiscard]] const FourierWind& wind() const noexcept { return wind_; }
  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }
  // The seed of this field's wind and starts.
  [[nodiscard]] std::uint64_t field_seed() const noexcept { return field_seed_; }
  // The seed of this field's planners and policies: glider g's planner is
  // keyed by (planner_seed(), g), as every built-in kind does. It is
  // field_seed() unless the key planner-seed is set.
  [[nodiscard]] std::uint64_t planner_seed() const noexcept { return planner_seed_; }
  // Gliders to add (the key `gliders`) and gliders added so far.
  [[nodiscard]] int count() const noexcept { return config_.gliders; }
  [[nodiscard]] int added() const noexcept { return static_cast<int>(flight_.size()); }
  // The index the next add() gives its glider.
  [[nodiscard]] std::uint64_t next() const noexcept {
    return static_cast<std::uint64_t>(flight_.size());
  }

  // Adds glider next(), flown by `pilot` from the study's initial state of
  // that glider (the same whatever the kind).
  template <Pilot P>
  void add(P pilot) {
    detail::require(added() < count(), "TaskGliders::add", added() + 1,
                    "at most the task's " + std::to_string(count()) + " gliders");
    const typename D::State start = initial_state(dynamics_, wind_.box_length(), field_seed_,
                                                  next(), config_.initial);
    flight_.add(TaskPilot<D>(std::move(pilot)), start);
  }
  // Adds glider next(), flown by MCTS with a predictor of its own (it
  // observes the glider's samples), with the study's planner keys (MctsParams,
  // the tree policy and the segment integrator) and seed.
  template <Predictor P>
  void add_mcts(P predictor) {
    with_planner<P>([&]<class Planner>() {
      add(PlannerPilot<Planner>(std::move(predictor), dynamics_, config_.planner, planner_seed_,
                                next()));
    });
  }
  // The same reading a predictor shared by the task's gliders (held by
  // hold(), so that it outlives the flight).
  template <Predictor P>
  void add_shared_mcts(const P& predictor) {
    with_planner<P>([&]<class Planner>() {
      add(PlannerPilot<Planner, SharedPredictor>(predictor, dynamics_, config_.planner,
                                                 planner_seed_, next()));
    });
  }
  // Runs before the pilots decide, once per decision, with the field at that
  // instant (e.g. a shared full-information predictor's update).
  void on_decision(std::function<void(const FourierWind&)> hook) {
    flight_.on_decision(std::move(hook));
  }
  // An object that lives longer than the task's flight (a kernel table, a
  // predictor shared by the task's gliders), constructed from `args`.
  template <class T, class... Args>
  T& hold(Args&&... args) {
    auto p = std::make_shared<T>(std::forward<Args>(args)...);
    T& ref = *p;
    held_.push_back(std::move(p));
    return ref;
  }

 private:
  // f.template operator()<Mcts<P, D, Tree, Seg>>() with the study's tree
  // policy and segment integrator.
  template <class P, class F>
  void with_planner(F&& f) const {
    with_tree_policy(config_.tree_policy, [&]<class Tree>() {
      with_segment_policy<D>(config_.segment_map, config_.planner.wind_grid.spacing,
                             [&]<class Seg>() { f.template operator()<Mcts<P, D, Tree, Seg>>(); });
    });
  }

  const StudyConfig& config_;
  const Task& task_;
  const WindParams& wind_params_;
  FourierWind& wind_;
  const D& dynamics_;
  TaskFlight<D>& flight_;
  std::vector<std::shared_ptr<void>>& held_;  // outlives flight_
  std::uint64_t field_seed_;
  std::uint64_t planner_seed_;
};

// A registered kind.
struct GliderKind {
  std::string name;         // the value in `kinds`: lower-case letters, digits and '-'
  std::string column;       // its table column; for a kind with memory the prefix
                            // of "t_m = 10 s" ("" for partial: "t_m = 10 s")
  std::string description;  // one line, for --help
  bool uses_memory = false;  // one configuration per t_m of `memory`, else one per tau_c
  std::function<void(TaskGliders<Glider>&)> build_glider;
  std::function<void(TaskGliders<Sailplane>&)> build_sailplane;
};

// The kind K (a struct with static name, column, description, uses_memory
// and template <Dynamics D> static void build(TaskGliders<D>&)).
template <class K>
[[nodiscard]] GliderKind glider_kind() {
  return GliderKind{std::string(K::name), std::string(K::column), std::string(K::description),
                    K::uses_memory, [](TaskGliders<Glider>& t) { K::build(t); },
                    [](TaskGliders<Sailplane>& t) { K::build(t); }};
}

// Adds a kind; throws soaring::invalid_argument naming "kinds" if the name
// is malformed or taken, or a build function is missing.
void register_glider_kind(GliderKind kind);
template <class K>
void register_glider_kind() {
  register_glider_kind(glider_kind<K>());
}

// The registered kind `name`; throws naming "kinds" with the registered
// names if there is none.
[[nodiscard]] const GliderKind& find_glider_kind(std::string_view name);
// Every registered name, built-in kinds first, then in registration order.
[[nodiscard]] std::vector<std::string> glider_kind_names();

}  // namespace soaring::study
