#pragma once
// How the Mcts planner flies its planned segments (docs/planning.md): the
// segment integrator, the fourth template argument of Mcts<P, D, Tree, Seg>.
//
// A segment integrator policy S offers, for a predictor P and dynamics D,
// `typename S::template Segments<P, D>`, the object a planner keeps:
//
//   | expression                                  | meaning                              |
//   | ------------------------------------------- | ------------------------------------ |
//   | Segments<P, D> seg(d, params, interval)     | interval: the decision interval, t_c |
//   | seg.prepare(predictor, t, s)                | once per decision, from state s at t |
//   | seg.fly(d, k, s) -> double                  | segment k (from t + k interval) with |
//   |                                             | the controls of s: s in, end state   |
//   |                                             | out; returns the end energy eps      |
//
// d is the planner's dynamics (the one the object was made with: it is not
// kept, so that a planner can be moved). fly must not allocate. Policies:
//
//   HeldWind<Flow, Lookup> (the default HeldWind<>): one predicted wind per
//     segment, at its midpoint time t + (k + 1/2) interval and the
//     straight-line midpoint x + u interval / 2, held over the segment; the
//     predictor is read through its plan for the d midpoint times
//     (predict/planning.hpp), built once per decision. Lookup:
//       PlanLookup  the plan at every query (the default);
//       GridLookup  a lazily filled local grid of the plan's winds
//                   (plan/wind_grid.hpp, MctsParams::wind_grid; its spacing
//                   must be > 0).
//     Flow, how the held-wind segment is integrated:
//       IntegratedFlow  MctsParams::segment_steps steps of the dynamics' own
//                       integrator (integrator_t<D>; one RK4 step by default);
//       MappedFlow      the tabulated segment flow map (plan/segment_map.hpp,
//                       MctsParams::map) for AirRelativeDynamics; starts off
//                       its grid are integrated as IntegratedFlow.
//   PerStage: the predictor's predict(t, x) at every stage of
//     MctsParams::segment_steps integrator steps, the end energy with the
//     predicted wind at the segment's end (the reference the held-wind
//     approximation is measured against, docs/planning.md).

#include <cstddef>
#include <optional>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/plan/mcts/params.hpp"
#include "soaring/plan/segment_map.hpp"
#include "soaring/plan/wind_grid.hpp"
#include "soaring/predict/planning.hpp"

namespace soaring {

// ---- held-wind lookups ----

struct PlanLookup {
  template <class P>
  class Lookup {
   public:
    Lookup(const MctsParams&, const Scales&) {}
    void reset(const plan_t<P>& plan, std::size_t /*slices*/, const Vec3& /*x0*/,
               double /*speed*/, double /*interval*/) {
      plan_ = &plan;
    }
    [[nodiscard]] Vec3 operator()(std::size_t k, const Vec3& x) const { return (*plan_)[k].predict(x); }

   private:
    const plan_t<P>* plan_ = nullptr;
  };
};

struct GridLookup {
  template <class P>
  class Lookup {
   public:
    Lookup(const MctsParams& p, const Scales& sc)
        : spacing_(sc.length_to_nd(p.wind_grid.spacing)), reach_(p.wind_grid.reach_factor) {
      detail::require(p.wind_grid.spacing > 0.0, "MctsParams.wind_grid.spacing",
                      p.wind_grid.spacing, "a number of metres > 0 for GridLookup");
    }
    void reset(const plan_t<P>& plan, std::size_t slices, const Vec3& x0, double speed,
               double interval) {
      grid_.reset(plan, slices, x0, speed, interval, spacing_, reach_);
    }
    [[nodiscard]] Vec3 operator()(std::size_t k, const Vec3& x) { return grid_.predict(k, x); }

   private:
    double spacing_, reach_;  // non-dimensional spacing; reach factor
    WindGrid<plan_t<P>> grid_;
  };
};

// ---- held-wind flows ----

struct IntegratedFlow {
  template <class D>
  class Flow {
   public:
    Flow(const D&, const MctsParams& p, double interval)
        : steps_(p.segment_steps), h_(interval / p.segment_steps) {}
    // The segment with the wind w held; s in, end state out.
    void operator()(const D& d, typename D::State& s, const Vec3& w) const {
      const auto held = [&w](const Vec3&, double) { return w; };
      for (int i = 0; i < steps_; ++i) s = integrate_step(d, s, 0.0, h_, held);
    }

   private:
    int steps_;
    double h_;
  };
};

struct MappedFlow {
  template <class D>
  class Flow {
    static_assert(AirRelativeDynamics<D>,
                  "MappedFlow needs AirRelativeDynamics (plan/segment_map.hpp)");

   public:
    Flow(const D& d, const MctsParams& p, double interval)
        : map_(d, interval, p.map), fallback_(d, p, interval) {}
    void operator()(const D& d, typename D::State& s, const Vec3& w) {
      if (!map_.fly(s, w)) fallback_(d, s, w);
    }

   private:
    SegmentMap<D> map_;
    IntegratedFlow::Flow<D> fallback_;
  };
};

// ---- the segment integrators ----

template <class FlowPolicy = IntegratedFlow, class LookupPolicy = PlanLookup>
struct HeldWind {
  template <class P, class D>
  class Segments {
   public:
    Segments(const D& d, const MctsParams& p, double interval)
        : depth_(static_cast<std::size_t>(p.depth)), interval_(interval),
          flow_(d, p, interval), lookup_(p, d.scales()) {}

    void prepare(const P& predictor, double t, const typename D::State& s) {
      times_.resize(depth_);
      for (std::size_t k = 0; k < depth_; ++k)
        times_[k] = t + (static_cast<double>(k) + 0.5) * interval_;
      plan_into(predictor, times_, plan_);
      lookup_.reset(plan_, depth_, s.position, norm(s.velocity), interval_);
    }

    double fly(const D& d, int k, typename D::State& s) {
      const Vec3 w =
          lookup_(static_cast<std::size_t>(k), s.position + s.velocity * (0.5 * interval_));
      flow_(d, s, w);
      return d.energy(s, w);
    }

   private:
    std::size_t depth_;
    double interval_;
    std::vector<double> times_;
    plan_t<P> plan_;
    typename FlowPolicy::template Flow<D> flow_;
    typename LookupPolicy::template Lookup<P> lookup_;
  };
};

struct PerStage {
  template <class P, class D>
  class Segments {
   public:
    Segments(const D&, const MctsParams& p, double interval)
        : steps_(p.segment_steps), interval_(interval) {}

    void prepare(const P& predictor, double t, const typename D::State&) {
      predictor_ = &predictor;
      t0_ = t;
    }

    double fly(const D& d, int k, typename D::State& s) const {
      const double h = interval_ / steps_;
      double t = t0_ + k * interval_;
      const auto wind = [this](const Vec3& x, double tt) { return predictor_->predict(tt, x); };
      for (int i = 0; i < steps_; ++i, t += h) s = integrate_step(d, s, t, h, wind);
      return d.energy(s, predictor_->predict(t0_ + (k + 1) * interval_, s.position));
    }

   private:
    int steps_;
    double interval_;
    const P* predictor_ = nullptr;
    double t0_ = 0.0;
  };
};

}  // namespace soaring
