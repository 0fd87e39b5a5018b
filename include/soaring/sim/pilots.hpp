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
// Models: RandomPilot<D> (the random glider), MctsPilot<P, D> (a planner with
// its own predictor, e.g. a GaussianProcess: the partial-information glider)
// and SharedMctsPilot<P, D> (a planner reading a predictor shared by every
// glider in the field, e.g. FullInformation, which the Flight refreshes once
// per decision through Flight::on_decision).

#include <concepts>
#include <cstdint>
#include <utility>

#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/random_policy.hpp"

namespace soaring {

template <class P>
concept Pilot = Dynamics<typename P::dynamics_type> &&
                requires(P p, double t, const Vec3& x, const Vec3& w,
                         const typename P::dynamics_type::State& s, std::uint64_t k) {
                  p.observe(t, x, w);
                  { p.decide(s, t, k) } -> std::convertible_to<int>;
                };

// Uniformly random moves (RandomPolicy): the lower bound of the study.
template <Dynamics D = Glider>
class RandomPilot {
 public:
  using dynamics_type = D;
  RandomPilot(const D& dynamics, std::uint64_t seed, std::uint64_t glider)
      : policy_(dynamics, seed, glider) {}
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  [[nodiscard]] int decide(const typename D::State& s, double /*t*/,
                           std::uint64_t k) const noexcept {
    return policy_.decide(s, k);
  }

 private:
  RandomPolicy<D> policy_;
};

// MCTS with a predictor of its own (it observes every sample).
template <class P, Dynamics D = Glider>
class MctsPilot {
 public:
  using dynamics_type = D;
  MctsPilot(P predictor, const D& dynamics, const MctsParams& params, std::uint64_t seed,
            std::uint64_t glider)
      : predictor_(std::move(predictor)), planner_(dynamics, params, seed, glider) {}

  void observe(double t, const Vec3& x, const Vec3& w) { predictor_.observe(t, x, w); }
  int decide(const typename D::State& s, double t, std::uint64_t k) {
    last_ = planner_.decide(s, predictor_, t, k);
    return last_.move;
  }

  [[nodiscard]] const P& predictor() const noexcept { return predictor_; }
  [[nodiscard]] const Mcts<P, D>& planner() const noexcept { return planner_; }
  [[nodiscard]] const MctsDecision& last_decision() const noexcept { return last_; }

 private:
  P predictor_;
  Mcts<P, D> planner_;
  MctsDecision last_{};
};

// MCTS reading a predictor owned elsewhere (shared by the gliders of a
// field); it ignores the glider's own samples. The predictor must outlive
// the pilot.
template <class P, Dynamics D = Glider>
class SharedMctsPilot {
 public:
  using dynamics_type = D;
  SharedMctsPilot(const P& predictor, const D& dynamics, const MctsParams& params,
                  std::uint64_t seed, std::uint64_t glider)
      : predictor_(&predictor), planner_(dynamics, params, seed, glider) {}

  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  int decide(const typename D::State& s, double t, std::uint64_t k) {
    last_ = planner_.decide(s, *predictor_, t, k);
    return last_.move;
  }

  [[nodiscard]] const P& predictor() const noexcept { return *predictor_; }
  [[nodiscard]] const Mcts<P, D>& planner() const noexcept { return planner_; }
  [[nodiscard]] const MctsDecision& last_decision() const noexcept { return last_; }

 private:
  const P* predictor_;
  Mcts<P, D> planner_;
  MctsDecision last_{};
};

}  // namespace soaring
