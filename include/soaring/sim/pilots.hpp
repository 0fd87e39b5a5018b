#pragma once
// Pilots: what flies a glider in a Flight (sim/flight.hpp). A pilot receives
// the glider's measurements and chooses its moves (Dynamics move codes).
//
// Required expressions (the Pilot concept), non-dimensional units:
//   | expression           | type | meaning                                         |
//   | -------------------- | ---- | ----------------------------------------------- |
//   | P::dynamics_type     |      | the Dynamics model the pilot flies              |
//   | p.observe(t, x, w)   | -    | the glider measured wind w at (t, x)            |
//   | p.decide(s, t, k)    | int  | the move of decision k from state s at time t   |
//
// PlannerPilot<Pl, Holding> flies any Planner (plan/concepts.hpp) with its
// predictor. OwnPredictor (the default): the pilot owns a predictor and
// feeds it the glider's samples, e.g. a GaussianProcess (the
// partial-information glider). SharedPredictor: the pilot reads a predictor
// owned elsewhere and shared by the gliders of a field, e.g. FullInformation,
// which the Flight refreshes once per decision through Flight::on_decision;
// it ignores the samples and must outlive the pilot. The study's gliders:
//
//   RandomPilot<D>          = PlannerPilot<RandomPlanner<D>>   (NoInformation)
//   MctsPilot<P, D, T>      = PlannerPilot<Mcts<P, D, T>>
//   SharedMctsPilot<P, D, T> = PlannerPilot<Mcts<P, D, T>, SharedPredictor>

#include <concepts>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/concepts.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/random_planner.hpp"

namespace soaring {

template <class P>
concept Pilot = Dynamics<typename P::dynamics_type> &&
                requires(P p, double t, const Vec3& x, const Vec3& w,
                         const typename P::dynamics_type::State& s, std::uint64_t k) {
                  p.observe(t, x, w);
                  { p.decide(s, t, k) } -> std::convertible_to<int>;
                };

// How a PlannerPilot holds its planner's predictor.
struct OwnPredictor {};
struct SharedPredictor {};

template <Planner Pl, class Holding = OwnPredictor>
  requires std::same_as<Holding, OwnPredictor> || std::same_as<Holding, SharedPredictor>
class PlannerPilot {
 public:
  using planner_type = Pl;
  using predictor_type = typename Pl::predictor_type;
  using dynamics_type = typename Pl::dynamics_type;
  static constexpr bool shared = std::same_as<Holding, SharedPredictor>;

  // The predictor (owned: moved in; shared: referred to), then the planner's
  // constructor arguments.
  template <class... A>
    requires std::constructible_from<Pl, A...>
  PlannerPilot(std::conditional_t<shared, const predictor_type&, predictor_type> predictor,
               A&&... planner_args)
      : predictor_(hold(predictor)), planner_(std::forward<A>(planner_args)...) {}
  // A default-constructed predictor of its own (NoInformation for the random
  // planner), then the planner's constructor arguments.
  template <class... A>
    requires(!shared && std::default_initializable<predictor_type> &&
             std::constructible_from<Pl, A...>)
  explicit PlannerPilot(A&&... planner_args) : planner_(std::forward<A>(planner_args)...) {}

  void observe(double t, const Vec3& x, const Vec3& w) {
    if constexpr (!shared) predictor_.observe(t, x, w);
  }
  int decide(const typename dynamics_type::State& s, double t, std::uint64_t k) {
    last_ = planner_.decide(s, predictor(), t, k);
    return last_.move;
  }

  [[nodiscard]] const predictor_type& predictor() const noexcept {
    if constexpr (shared)
      return *predictor_;
    else
      return predictor_;
  }
  [[nodiscard]] const Pl& planner() const noexcept { return planner_; }
  [[nodiscard]] const Decision& last_decision() const noexcept { return last_; }

 private:
  using Stored = std::conditional_t<shared, const predictor_type*, predictor_type>;
  static Stored hold(std::conditional_t<shared, const predictor_type&, predictor_type>& p) {
    if constexpr (shared)
      return &p;
    else
      return std::move(p);
  }

  Stored predictor_{};
  Pl planner_;
  Decision last_{};
};

template <Dynamics D = Glider>
using RandomPilot = PlannerPilot<RandomPlanner<D>>;
// RandomPilot(dynamics, seed, glider) deduces the dynamics.
template <Dynamics D>
PlannerPilot(const D&, std::uint64_t, std::uint64_t) -> PlannerPilot<RandomPlanner<D>>;
template <class P, Dynamics D = Glider, class Tree = Uct>
using MctsPilot = PlannerPilot<Mcts<P, D, Tree>>;
template <class P, Dynamics D = Glider, class Tree = Uct>
using SharedMctsPilot = PlannerPilot<Mcts<P, D, Tree>, SharedPredictor>;

}  // namespace soaring
