#pragma once
// Climb-rate statistics (docs/model.md#the-experiment).

#include <cmath>
#include <span>

#include "soaring/core/errors.hpp"

namespace soaring {

// Least-squares slope of altitude against time over samples with
// t0 <= t <= t1 (same units in, units of z per unit of t out). Needs at
// least two distinct times in the window.
inline double climb_rate(std::span<const double> t, std::span<const double> z, double t0,
                         double t1) {
  if (t.size() != z.size())
    detail::throw_invalid("climb_rate z.size()", z.size(), "equal to t.size()");
  double n = 0.0, mt = 0.0, mz = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      n += 1.0;
      mt += t[i];
      mz += z[i];
    }
  detail::require(n >= 2.0, "climb_rate window samples", n, "at least 2 samples in [t0, t1]");
  mt /= n;
  mz /= n;
  // Each product added with one rounding (an explicit FMA, as the compiler
  // fused them in the release builds that computed the committed results),
  // whatever the build and the target: the same bits everywhere
  // (core/arithmetic.hpp).
  double stz = 0.0, stt = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      const double dt = t[i] - mt;
      stz = std::fma(dt, z[i] - mz, stz);
      stt = std::fma(dt, dt, stt);
    }
  detail::require(stt > 0.0, "climb_rate window times", stt, "at least two distinct times");
  return stz / stt;
}

}  // namespace soaring
