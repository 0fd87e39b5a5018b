#pragma once
// Full information about a steady field (SPEC 5, for analytic fields): the
// predictor's mean is the field itself, at any time, with zero variance.
// For the Fourier wind, whose future is uncertain, use FullInformation.
//
// KnownWind keeps a pointer: the field must outlive it and must not change
// while it is queried (steady fields, e.g. tests' thermals).

#include "soaring/core/vec.hpp"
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

 private:
  const Field* field_;
};

}  // namespace soaring
