#pragma once
// Full information about a steady field (for analytic fields): the
// predictor's mean is the field itself, at any time, with zero variance.
// For the Fourier wind, whose future is uncertain, use FullInformation.
//
// KnownWind keeps a pointer: the field must outlive it and must not change
// while it is queried (steady fields, e.g. tests' thermals).

#include <cstddef>
#include <span>

#include "soaring/core/vec.hpp"
#include "soaring/predict/planning.hpp"
#include "soaring/wind/concepts.hpp"

namespace soaring {

template <class Field>
class KnownWind {
 public:
  explicit KnownWind(const Field& field) noexcept : field_(&field) {}
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}
  [[nodiscard]] Vec3 predict(double /*t*/, const Vec3& x) const { return field_->velocity(x); }
  [[nodiscard]] double variance(double /*t*/, const Vec3& /*x*/) const noexcept { return 0.0; }
  [[nodiscard]] const Field& field() const noexcept { return *field_; }

  // Planning interface (predict/planning.hpp): the steady field at every time.
  class Slice {
   public:
    [[nodiscard]] Vec3 predict(const Vec3& x) const { return field_->velocity(x); }

   private:
    friend class KnownWind;
    const Field* field_ = nullptr;
  };
  using Plan = SlicePlan<Slice>;
  void plan(std::span<const double> times, Plan& out) const {
    out.resize(times.size());
    for (std::size_t k = 0; k < times.size(); ++k) out.slot(k).field_ = field_;
  }

 private:
  const Field* field_;
};

}  // namespace soaring
