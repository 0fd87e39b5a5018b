#pragma once
// The planning interface of predictors, PlanningPredictor
// (docs/concepts.md#predictor-soaringpredictconceptshpp).
//
// A planner asks for the wind at a handful of fixed times per decision (the
// midpoint times of its planned segments) at very many points. It builds a
// plan for those times once per decision and then queries it:
//
//   plan_t<P> plan;                         // reusable storage
//   plan_into(predictor, times, plan);      // refill for this decision
//   Vec3 w = plan[k].predict(x);            // the mean at (times[k], x)
//
// or `auto plan = make_plan(predictor, times)`. Predictors that can do
// better than one predict(t, x) per query provide their own plan
// (PlanningPredictor: a nested type Plan and p.plan(times, plan)); every
// other Predictor gets GenericPlan, whose slices call p.predict(times[k], x).
// A plan reads its predictor, which must outlive it and not change while it
// is used (observe() or update() make it stale; rebuild it). Planning code
// names no predictor type and nothing beyond these expressions.
//
//   | expression                      | type        | meaning                                 |
//   | ------------------------------- | ----------- | --------------------------------------- |
//   | typename P::Plan                |             | default-constructible, reusable storage |
//   | cp.plan(times, plan)            | -           | refills plan for span<const double>     |
//   | cplan[k].predict(x)             | Vec3        | mean at (times[k], x)                   |
//   | cplan.size()                    | std::size_t | times.size()                            |
//
// Models with their own plans: GaussianProcess (per-sample kernel slices,
// shared per lag inside the plan), FullInformation (time weights computed
// once per time), NoInformation, KnownWind.

#include <concepts>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

#include "soaring/core/vec.hpp"
#include "soaring/predict/concepts.hpp"

namespace soaring {

template <class P>
concept PlanningPredictor =
    Predictor<P> && std::default_initializable<typename P::Plan> &&
    requires(const P& p, std::span<const double> times, typename P::Plan& plan,
             const typename P::Plan& cplan, const Vec3& x, std::size_t k) {
      p.plan(times, plan);
      { cplan[k].predict(x) } -> std::same_as<Vec3>;
      { cplan.size() } -> std::convertible_to<std::size_t>;
    };

// A plan as a vector of per-time slices (and optional shared state, e.g. a
// cache the slices point into). The storage of the plans of the models.
template <class Slice, class Shared = std::nullptr_t>
class SlicePlan {
 public:
  [[nodiscard]] const Slice& operator[](std::size_t k) const noexcept { return slices_[k]; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  // For the predictor that fills it: n slots (storage never shrinks, so a
  // refill of the same size reuses every slice's own storage), the slot k,
  // the shared state.
  void resize(std::size_t n) {
    if (slices_.size() < n) slices_.resize(n);
    size_ = n;
  }
  [[nodiscard]] Slice& slot(std::size_t k) noexcept { return slices_[k]; }
  [[nodiscard]] Shared& shared() noexcept { return shared_; }

 private:
  std::vector<Slice> slices_;
  std::size_t size_ = 0;
  Shared shared_{};
};

// The plan of any Predictor: slice k calls p.predict(times[k], x).
template <Predictor P>
class GenericPlan {
 public:
  class Slice {
   public:
    [[nodiscard]] Vec3 predict(const Vec3& x) const { return p_->predict(t_, x); }
    [[nodiscard]] double time() const noexcept { return t_; }

   private:
    friend class GenericPlan;
    const P* p_ = nullptr;
    double t_ = 0.0;
  };

  void assign(const P& p, std::span<const double> times) {
    plan_.resize(times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
      plan_.slot(k).p_ = &p;
      plan_.slot(k).t_ = times[k];
    }
  }
  [[nodiscard]] const Slice& operator[](std::size_t k) const noexcept { return plan_[k]; }
  [[nodiscard]] std::size_t size() const noexcept { return plan_.size(); }

 private:
  SlicePlan<Slice> plan_;
};

namespace detail {
template <class P>
struct plan_of {
  using type = GenericPlan<P>;
};
template <PlanningPredictor P>
struct plan_of<P> {
  using type = typename P::Plan;
};
}  // namespace detail

// The plan type a planner keeps for predictor type P.
template <Predictor P>
using plan_t = typename detail::plan_of<P>::type;

// Refills `out` for the given times: P's own plan if it has one, else the
// generic adaptor.
template <Predictor P>
void plan_into(const P& p, std::span<const double> times, plan_t<P>& out) {
  if constexpr (PlanningPredictor<P>)
    p.plan(times, out);
  else
    out.assign(p, times);
}

template <Predictor P>
[[nodiscard]] plan_t<P> make_plan(const P& p, std::span<const double> times) {
  plan_t<P> out;
  plan_into(p, times, out);
  return out;
}

// The generic adaptor even for a predictor with its own plan (tests compare
// the two).
template <Predictor P>
[[nodiscard]] GenericPlan<P> make_generic_plan(const P& p, std::span<const double> times) {
  GenericPlan<P> out;
  out.assign(p, times);
  return out;
}

}  // namespace soaring
