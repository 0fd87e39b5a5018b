#pragma once
// The no-information predictor (docs/flight.md): believes the wind is zero
// everywhere, with the prior variance. Paired with RandomPlanner it is the
// random glider, the lower bound of the study.

#include <cmath>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/predict/planning.hpp"

#include <span>

namespace soaring {

class NoInformation {
 public:
  NoInformation() = default;
  // sigma2: the prior per-component variance (non-dimensional v_c^2).
  explicit NoInformation(double sigma2) : sigma2_(sigma2) {
    detail::require(std::isfinite(sigma2) && sigma2 >= 0.0, "NoInformation sigma2", sigma2,
                    "a finite number >= 0");
  }
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  [[nodiscard]] Vec3 predict(double /*t*/, const Vec3& /*x*/) const noexcept { return {}; }
  [[nodiscard]] double variance(double /*t*/, const Vec3& /*x*/) const noexcept { return sigma2_; }

  // Planning interface (predict/planning.hpp): zero wind at every time.
  struct Slice {
    [[nodiscard]] Vec3 predict(const Vec3& /*x*/) const noexcept { return {}; }
  };
  using Plan = SlicePlan<Slice>;
  void plan(std::span<const double> times, Plan& out) const { out.resize(times.size()); }

 private:
  double sigma2_ = 0.0;
};

}  // namespace soaring
