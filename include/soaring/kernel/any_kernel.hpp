#pragma once
// AnyKernel: any Kernel behind one type (docs/kernels.md#anykernel), so that
// one table type, Tabulated<AnyKernel>, and one predictor type,
// GaussianProcess<Tabulated<AnyKernel>>, serve every kernel chosen at run
// time (the study's key `kernel`, Python's `kernel=`). A table calls its
// kernel only while it is built and on the rare lookups outside its range,
// so the virtual call costs nothing where it matters; the variance is kept
// by value. A kernel with a grid evaluator (GridKernel) keeps it: a table of
// AnyKernel(k) holds the same numbers as a table of k.
//
// Copies share the wrapped kernel (immutable; safe from any thread).

#include <concepts>
#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <typeinfo>
#include <utility>

#include "soaring/core/errors.hpp"
#include "soaring/kernel/concepts.hpp"

namespace soaring {

class AnyKernel {
 public:
  template <Kernel K>
    requires(!std::same_as<std::remove_cvref_t<K>, AnyKernel>)
  explicit AnyKernel(K kernel)
      : self_(std::make_shared<const Model<K>>(std::move(kernel))),
        variance_(static_cast<double>(self_->variance())) {}

  [[nodiscard]] double operator()(double r, double t) const { return self_->eval(r, t); }
  [[nodiscard]] double variance() const noexcept { return variance_; }
  // out[i * ts.size() + j] = k(rs[i], ts[j]), by the wrapped kernel's own
  // grid evaluator when it has one.
  void evaluate_grid(std::span<const double> rs, std::span<const double> ts,
                     std::span<double> out) const {
    detail::require(out.size() == rs.size() * ts.size(), "AnyKernel::evaluate_grid out.size()",
                    out.size(), "rs.size() * ts.size()");
    self_->grid(rs, ts, out);
  }

  // The wrapped kernel if it is a K, else nullptr.
  template <class K>
  [[nodiscard]] const K* target() const noexcept {
    if (self_->type() != typeid(K))
      return nullptr;
    return &static_cast<const Model<K>&>(*self_).kernel;
  }

 private:
  struct Base {
    virtual ~Base() = default;
    [[nodiscard]] virtual double eval(double r, double t) const = 0;
    [[nodiscard]] virtual double variance() const = 0;
    virtual void grid(std::span<const double> rs, std::span<const double> ts,
                      std::span<double> out) const = 0;
    [[nodiscard]] virtual const std::type_info& type() const noexcept = 0;
  };
  template <class K>
  struct Model final : Base {
    explicit Model(K k) : kernel(std::move(k)) {}
    double eval(double r, double t) const override { return static_cast<double>(kernel(r, t)); }
    double variance() const override { return static_cast<double>(kernel.variance()); }
    void grid(std::span<const double> rs, std::span<const double> ts,
              std::span<double> out) const override {
      evaluate_on_grid(kernel, rs, ts, out);
    }
    const std::type_info& type() const noexcept override { return typeid(K); }
    K kernel;
  };

  std::shared_ptr<const Base> self_;
  double variance_ = 1.0;
};

static_assert(GridKernel<AnyKernel>, "AnyKernel must model GridKernel");

}  // namespace soaring
