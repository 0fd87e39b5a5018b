#pragma once
// The Kernel concept (docs/kernels.md, docs/concepts.md): the glider's prior
// covariance of one wind component between two space-time points.
//
// Required expressions, for `const K k` and doubles r, t (non-dimensional):
//
//   | expression      | type                   | meaning                                    |
//   | --------------- | ---------------------- | ------------------------------------------ |
//   | k(r, t)         | convertible to double  | normalised correlation, k(0, 0) = 1;       |
//   |                 |                        | r >= 0 the spatial separation in l_c, t    |
//   |                 |                        | the time separation in t_c (|t| is used)   |
//   | k.variance()    | convertible to double  | sigma^2 per component in v_c^2             |
//
// The kernel stays normalised; the covariance is k.variance() * k(r, t). The
// predictor's mean does not depend on the variance, its predictive variance
// does (docs/model.md#the-covariance-kernel).
//
// Optional (GridKernel): kernels that can fill a whole (r, t) grid much
// faster than point by point (the spectral kernels: one sine per (r, mode),
// one exponential per (t, mode), then a matrix product). Tabulated<K> uses it
// when present.
//
//   | expression                     | meaning                                       |
//   | ------------------------------ | --------------------------------------------- |
//   | k.evaluate_grid(rs, ts, out)   | out[i * ts.size() + j] = k(rs[i], ts[j]);     |
//   |                                | rs, ts: std::span<const double>, out:         |
//   |                                | std::span<double> of rs.size() * ts.size()    |

#include <concepts>
#include <cstddef>
#include <span>

namespace soaring {

template <class K>
concept Kernel = requires(const K k, double r, double t) {
  { k(r, t) } -> std::convertible_to<double>;
  { k.variance() } -> std::convertible_to<double>;
};

template <class K>
concept GridKernel = Kernel<K> && requires(const K k, std::span<const double> rs,
                                           std::span<const double> ts, std::span<double> out) {
  k.evaluate_grid(rs, ts, out);
};

// out[i * ts.size() + j] = k(rs[i], ts[j]), by the kernel's grid evaluator
// when it has one (GridKernel), else point by point.
template <Kernel K>
void evaluate_on_grid(const K& k, std::span<const double> rs, std::span<const double> ts,
                      std::span<double> out) {
  if constexpr (GridKernel<K>) {
    k.evaluate_grid(rs, ts, out);
  } else {
    for (std::size_t i = 0; i < rs.size(); ++i)
      for (std::size_t j = 0; j < ts.size(); ++j)
        out[i * ts.size() + j] = static_cast<double>(k(rs[i], ts[j]));
  }
}

}  // namespace soaring
