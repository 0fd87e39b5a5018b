#pragma once
// The Predictor concept (docs/model.md#the-predictors, docs/concepts.md): what a glider
// believes about the wind it has not measured.
//
// Required expressions, for `P p`, `const P cp`, double t and Vec3 x, w (all
// non-dimensional: t in t_c, x in l_c, w in v_c):
//
//   | expression          | type                   | meaning                                   |
//   | ------------------- | ---------------------- | ----------------------------------------- |
//   | p.observe(t, x, w)  | —                      | the glider measured wind w at (t, x)      |
//   | cp.predict(t, x)    | Vec3                   | expected wind at (t, x), all 3 components |
//   | cp.variance(t, x)   | convertible to double  | predictive variance of one component      |
//   |                     |                        | (v_c^2); 0 where the wind is known        |
//
// const members must be safe to call from many threads at once without locks
// (the planner queries one predictor from all its playouts) and should not
// allocate. Models: GaussianProcess<Kernel> (partial information); the
// full-information and no-information predictors model it too.

#include <concepts>

#include "soaring/core/vec.hpp"

namespace soaring {

template <class P>
concept Predictor = requires(P p, const P cp, double t, const Vec3& x, const Vec3& w) {
  p.observe(t, x, w);
  { cp.predict(t, x) } -> std::same_as<Vec3>;
  { cp.variance(t, x) } -> std::convertible_to<double>;
};

}  // namespace soaring
