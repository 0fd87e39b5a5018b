#pragma once
// Pilots: what flies a glider in a Flight (sim/flight.hpp). A pilot receives
// the glider's measurements and chooses its bank moves.
//
// Required expressions (the Pilot concept), non-dimensional units:
//   | expression           | type | meaning                                         |
//   | -------------------- | ---- | ----------------------------------------------- |
//   | p.observe(t, x, w)   | -    | the glider measured wind w at (t, x)            |
//   | p.decide(t, s, k)    | int  | bank move (-1, 0, +1 steps) of decision k at t  |
//
// Models: RandomPilot (the random glider), MctsPilot<P> (a planner with its
// own predictor, e.g. a GaussianProcess: the partial-information glider) and
// SharedMctsPilot<P> (a planner reading a predictor shared by every glider in
// the field, e.g. FullInformation, which the Flight refreshes once per
// decision through Flight::on_decision).

#include <concepts>
#include <cstdint>
#include <utility>

#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/random_policy.hpp"

namespace soaring {

template <class P>
concept Pilot = requires(P p, double t, const Vec3& x, const Vec3& w, const GliderState& s,
                         std::uint64_t k) {
  p.observe(t, x, w);
  { p.decide(t, s, k) } -> std::convertible_to<int>;
};

// Uniformly random moves (RandomPolicy): the lower bound of the study.
class RandomPilot {
 public:
  RandomPilot(const GliderParams& params, std::uint64_t seed, std::uint64_t glider)
      : policy_(params, seed, glider) {}
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  [[nodiscard]] int decide(double /*t*/, const GliderState& s, std::uint64_t k) const noexcept {
    return policy_.decide(s, k);
  }

 private:
  RandomPolicy policy_;
};

// MCTS with a predictor of its own (it observes every sample).
template <class P, class D = Glider>
class MctsPilot {
 public:
  MctsPilot(P predictor, const D& dynamics, const MctsParams& params, std::uint64_t seed,
            std::uint64_t glider)
      : predictor_(std::move(predictor)), planner_(dynamics, params, seed, glider) {}

  void observe(double t, const Vec3& x, const Vec3& w) { predictor_.observe(t, x, w); }
  int decide(double t, const GliderState& s, std::uint64_t k) {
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
template <class P, class D = Glider>
class SharedMctsPilot {
 public:
  SharedMctsPilot(const P& predictor, const D& dynamics, const MctsParams& params,
                  std::uint64_t seed, std::uint64_t glider)
      : predictor_(&predictor), planner_(dynamics, params, seed, glider) {}

  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  int decide(double t, const GliderState& s, std::uint64_t k) {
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
