#pragma once
// FullInformation, the full-information predictor (docs/full_information.md):
// the glider knows the whole current field w(., t0) and predicts
// w(x, t0 + s) for leads 0 <= s <= H.
//
// Two decays (tags):
//   ModeDecay    the exact conditional mean of the Ornstein-Uhlenbeck modes,
//                  E[w(x, t0 + s) | w(., t0)] = sum_n c_n(t0) e^(-s / tau_n) e^(i k_n . x),
//                with the exact conditional variance per component
//                  sum_n P_n (1 - e^(-2 s / tau_n))   (sum over the full lattice);
//   ScalarDecay  the paper's w(x, t0 + s) = K(0, s) w(x, t0), K(0, s) the
//                closed form KolmogorovKernel::time_decay(s) (docs/kernels.md), with
//                variance sigma^2 (1 - K(0, s)^2).
// Both variances are 0 at s = 0 and tend to sigma^2 for s >> tau; v_c^2.
//
// Two spatial lookups (SpatialLookup):
//   lattice  the field's values on the (oversample N)^3 FFT lattice
//            (node_lattice.hpp), stored in float, tricubic (Catmull-Rom) or
//            trilinear interpolation. ModeDecay keeps J time nodes
//            s_j = j h (h = node_spacing, J = max(4, ceil(H / h) + 1)) and
//            interpolates in s by 4-point Lagrange on the values (nodes
//            j0 .. j0 + 3 around s, one-sided in the first and last
//            interval). Frozen fields and ScalarDecay keep one lattice.
//            Storage: every grid point holds its J nodes x 3 components
//            contiguously (floats [point][node][component]), on a grid with
//            three ghost planes per axis (periodic copies, (M + 3)^3
//            points), so a prediction is one cell location, one 64-point
//            stencil pass over the slice's window of contiguous floats per
//            point (4 nodes x 3 components: 12 floats in a 16-lane float
//            vector; one lattice: 3 in a 4-lane vector) and the s-weights of
//            the slice folded in at the end. (Cubic Hermite in s from value
//            and d/ds lattices, as in the authors' code, is more accurate
//            at equal spacing but needs twice the FFTs and memory, while
//            Lagrange's error in s is already far below the spatial one:
//            docs/full_information.md.)
//   direct   exact values: the direct mode sum of a copy of the field
//            (FourierWind::velocity), its modes scaled by e^(-s / tau_n)
//            with scale_modes (ModeDecay) or the result by K(0, s)
//            (ScalarDecay). Slow (a full mode sum per point, plus a copy of the
//            modes per time for ModeDecay): for reference and tests.
//
// The errors of the lattice path against the direct sum (in space, in s
// and from float storage) are measured in docs/full_information.md and
// asserted in tests/test_full_information.cpp.
//
// Leads: a query at time t uses s = t - t0 clamped to [0, H]: times before
// t0 are answered as t0 (the field there is known, the predictor does not
// remember the past) and times beyond t0 + H as t0 + H (the planner never
// asks beyond its horizon; size H to cover it). A NaN t is taken as t0.
// Tables: the lattice path reads K(0, s) (ScalarDecay) and the variance from
// cubic Hermite tables in s (>= 512 intervals over [0, H], steps <= tau_min /
// 256: error ~2e-11 of sigma^2, resp. of K); the direct path computes them
// exactly.
//
// Units: FullInformationParams is SI and converted with the field's Scales;
// times, positions and winds of the methods are non-dimensional (t_c, l_c,
// v_c), as the field's.
//
// Threads: update() rebuilds the state (the lattice path runs its FFTs and
// copies in parallel with OpenMP unless already inside a parallel region;
// every value is computed by the same operations whatever the thread count,
// so the results are bit-identical for any number of threads). Between
// updates every const member may be called from any number of threads at
// once; the lattice path's predict()/variance()/at_time() and Slice members
// allocate nothing (the direct path allocates).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <boost/math/special_functions/expint.hpp>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/predict/concepts.hpp"
#include "soaring/predict/full_information/node_lattice.hpp"
#include "soaring/predict/full_information/params.hpp"
#include "soaring/predict/planning.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring {

namespace detail {

// f(s) on [0, s_max] from values and derivatives at uniform nodes: cubic
// Hermite (error <= h^4 max|f''''| / 384).
class HermiteTable {
 public:
  HermiteTable() = default;
  template <class F>
  HermiteTable(double s_max, int intervals, F&& value_and_derivative)
      : n_(intervals), step_(s_max / intervals), inv_step_(intervals / s_max) {
    v_.resize(static_cast<std::size_t>(n_) + 1);
    d_.resize(static_cast<std::size_t>(n_) + 1);
    for (int i = 0; i <= n_; ++i) {
      const auto [v, d] = value_and_derivative(i == n_ ? s_max : i * step_);
      v_[i] = v;
      d_[i] = d * step_;
    }
  }
  // s clamped to [0, s_max].
  [[nodiscard]] double operator()(double s) const noexcept {
    double u = s * inv_step_;
    u = u > 0.0 ? std::min(u, static_cast<double>(n_)) : 0.0;
    int i = static_cast<int>(u);
    if (i >= n_) i = n_ - 1;
    const double t = u - i, t2 = t * t, t3 = t2 * t;
    return (2.0 * t3 - 3.0 * t2 + 1.0) * v_[i] + (t3 - 2.0 * t2 + t) * d_[i] +
           (3.0 * t2 - 2.0 * t3) * v_[i + 1] + (t3 - t2) * d_[i + 1];
  }

 private:
  int n_ = 1;
  double step_ = 1.0, inv_step_ = 1.0;
  std::vector<double> v_, d_;
};

}  // namespace detail

template <class Field = FourierWind, class Decay = ModeDecay>
class FullInformation {
  static_assert(std::same_as<Decay, ModeDecay> || std::same_as<Decay, ScalarDecay>,
                "FullInformation<Field, Decay>: Decay must be soaring::ModeDecay or "
                "soaring::ScalarDecay");
  static_assert(ModalWindField<Field>,
                "FullInformation<Field, Decay>: Field must be a WindField with FourierWind's "
                "mode accessors (params, spectrum, lattice, real_part, imag_part, "
                "squared_index) and scale_modes(span<const double>)");

  static constexpr bool mode_decay = std::same_as<Decay, ModeDecay>;
  // Hermite tables in s: at least 512 intervals over [0, H] and steps of at
  // most tau_min / 256 (error <= (h / tau_min)^4 2^4 / 384 sigma^2 ~ 2e-11
  // sigma^2), at most 2^16 intervals.
  static constexpr int min_table_intervals = 512;
  static constexpr int max_table_intervals = 1 << 16;

  // Weights in s: nodes first .. first + 3 with weights w (one node: w[0]).
  using TimeWeights = detail::FiTimeWeights;

 public:
  using field_type = Field;
  using decay_type = Decay;

  // The predictor at one fixed time t* (one of the planner's ~20 per
  // decision): the lead, its s-weights and the variance are computed once.
  // Lattice path: reads the parent's storage, so the parent must outlive the
  // slice, and update() makes it stale (valid() turns false; predict() then
  // reads the new field with the old weights). Direct path: owns (ModeDecay)
  // or shares (ScalarDecay, frozen) a copy of the field, stays usable.
  class Slice {
   public:
    Slice() = default;

    // Predicted wind at (t*, x), all three components.
    [[nodiscard]] Vec3 predict(const Vec3& x) const {
      if (field_) return scale_ * field_->velocity(x);
      if (fi_ == nullptr) return {};
      return fi_->lattice_.lookup(x, tw_);
    }
    // Conditional variance of one component at t* (v_c^2; the same at every x).
    [[nodiscard]] double variance(const Vec3& /*x*/) const noexcept { return var_; }
    // t* and its lead s = t* - t0 after clamping to [0, H].
    [[nodiscard]] double time() const noexcept { return t_; }
    [[nodiscard]] double lead() const noexcept { return s_; }
    // False for a default-constructed slice and, on the lattice path, after
    // the parent's update().
    [[nodiscard]] bool valid() const noexcept {
      return fi_ != nullptr && (field_ != nullptr || fi_->generation_ == generation_);
    }

   private:
    friend class FullInformation;
    const FullInformation* fi_ = nullptr;
    std::uint64_t generation_ = 0;
    double t_ = 0.0, s_ = 0.0, var_ = 0.0, scale_ = 1.0;
    TimeWeights tw_{};
    std::shared_ptr<const Field> field_;  // direct path only
  };

  // Builds the state at the field's current time (validates params: a bad
  // value throws soaring::invalid_argument naming it).
  explicit FullInformation(const Field& field, const FullInformationParams& params = {})
      : params_((params.validate(), params)), wind_(field.params()), kernel_(field.params()) {
    const Scales& sc = wind_.scales;
    horizon_ = sc.time_to_nd(params_.horizon);
    const KolmogorovSpectrum& spec = field.spectrum();
    const int qmax = spec.max_n2();
    frozen_ = wind_.is_frozen();
    sigma2_ = kernel_.variance();
    // Time nodes (lattice path): one lattice unless ModeDecay of a live field.
    if (mode_decay && !frozen_) {
      spacing_ = sc.time_to_nd(params_.node_spacing);
      nodes_ = std::max(4, static_cast<int>(std::ceil(horizon_ / spacing_ - 1e-9)) + 1);
      factors_.assign(static_cast<std::size_t>(nodes_), std::vector<double>(qmax + 1, 1.0));
      for (int j = 0; j < nodes_; ++j)
        for (int q = 1; q <= qmax; ++q)
          factors_[j][q] = std::exp(-j * spacing_ / spec.time_scale(q));
    } else {
      spacing_ = horizon_;
      nodes_ = 1;
    }
    // Shells: 2 m_q P_q (the full lattice's variance in shell q) and 1 / tau_q.
    for (int q = 1; q <= qmax; ++q) {
      if (spec.multiplicity(q) == 0) continue;
      shell_weight_.push_back(2.0 * spec.multiplicity(q) * spec.variance(q));
      shell_rate_.push_back(frozen_ ? 0.0 : 1.0 / spec.time_scale(q));
    }
    int intervals = min_table_intervals;
    if (!frozen_) {
      // Fastest of the lattice modes and of the kernel's tau(k_max).
      const double tau_min = std::min(spec.time_scale(qmax), kernel_.time_scale(kernel_.kmax()));
      const double want = std::ceil(256.0 * horizon_ / tau_min);
      intervals = static_cast<int>(std::clamp(want, static_cast<double>(min_table_intervals),
                                              static_cast<double>(max_table_intervals)));
    }
    variance_table_ = detail::HermiteTable(horizon_, intervals, [this](double s) {
      return exact_variance_and_derivative(s);
    });
    if constexpr (!mode_decay)
      decay_table_ = detail::HermiteTable(horizon_, intervals, [this](double s) {
        return time_decay_and_derivative(s);
      });
    if (params_.lookup == SpatialLookup::lattice)
      lattice_ = detail::FiNodeLattice(field.n(), field.box_length(), params_.oversample, nodes_,
                                       params_.lattice_fft, params_.interpolation);
    update(field);
  }

  // Rebuilds the state at the field's current time (once per decision). The
  // field must have the parameters of the one given at construction.
  void update(const Field& field) {
    const WindParams& p = field.params();
    const bool same = p.n == wind_.n && p.box_size == wind_.box_size && p.sigma == wind_.sigma &&
                      (p.tau_c == wind_.tau_c) && p.scales.velocity == wind_.scales.velocity &&
                      p.scales.time == wind_.scales.time;
    if (!same)
      detail::throw_invalid("FullInformation::update field.params()", "a different field",
                            "the n, box_size, sigma, tau_c and scales given at construction");
    t0_ = field.time();
    ++generation_;
    if (params_.lookup == SpatialLookup::direct) {
      field_ = std::make_shared<const Field>(field);
      return;
    }
    lattice_.build(field, factors_);
  }

  // ---- Predictor interface (non-dimensional) ----

  // The glider's own measurements add nothing to full information.
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}

  // Predicted wind at (t, x) (lead clamped to [0, H]).
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const {
    if (params_.lookup == SpatialLookup::direct) return direct_slice(lead(t)).predict(x);
    return lattice_.lookup(x, time_weights(lead(t)));
  }

  // Conditional variance of one component at time t (v_c^2, the same at
  // every x): 0 at t <= t0.
  [[nodiscard]] double variance(double t, const Vec3& /*x*/) const noexcept {
    return lead_variance(lead(t));
  }

  // ---- fixed-time fast path ----

  // The predictor at t_star (non-finite t_star throws). The second form
  // refills `out` (no allocation on the lattice path).
  [[nodiscard]] Slice at_time(double t_star) const {
    Slice s;
    at_time(t_star, s);
    return s;
  }
  void at_time(double t_star, Slice& out) const {
    if (!std::isfinite(t_star))
      detail::throw_invalid("FullInformation::at_time t_star", t_star, "a finite number");
    const double s = lead(t_star);
    if (params_.lookup == SpatialLookup::direct) {
      out = direct_slice(s);
    } else {
      out.field_.reset();
      out.tw_ = time_weights(s);
      out.scale_ = 1.0;
    }
    out.fi_ = this;
    out.generation_ = generation_;
    out.t_ = t_star;
    out.s_ = s;
    out.var_ = lead_variance(s);
  }

  // ---- planning interface (predict/planning.hpp) ----

  // One Slice per planned time (its lead, time weights and variance computed
  // once); no allocation on the lattice path once sized.
  using Plan = SlicePlan<Slice>;
  void plan(std::span<const double> times, Plan& out) const {
    out.resize(times.size());
    for (std::size_t k = 0; k < times.size(); ++k) at_time(times[k], out.slot(k));
  }

  // ---- state and diagnostics ----

  // t0: the field's time at the last update (non-dimensional).
  [[nodiscard]] double time() const noexcept { return t0_; }
  // s = t - t0 clamped to [0, H] (NaN: 0).
  [[nodiscard]] double lead(double t) const noexcept {
    const double s = t - t0_;
    return s > 0.0 ? std::min(s, horizon_) : 0.0;
  }
  // H (non-dimensional).
  [[nodiscard]] double horizon() const noexcept { return horizon_; }
  // Lattices held by the lattice path: J time nodes (1 for ScalarDecay and
  // frozen fields); node j is at lead j * node_spacing (non-dimensional).
  [[nodiscard]] int nodes() const noexcept { return nodes_; }
  [[nodiscard]] double node_spacing() const noexcept { return spacing_; }
  // Lattice points per axis M (0 for the direct path).
  [[nodiscard]] int grid_size() const noexcept { return lattice_.grid_size(); }
  // Bytes held by the lattice path: the float storage and the FFT spectra.
  [[nodiscard]] std::size_t bytes() const noexcept { return lattice_.bytes(); }
  // Changes with every update().
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  [[nodiscard]] const FullInformationParams& params() const noexcept { return params_; }
  // sigma^2 per component (v_c^2).
  [[nodiscard]] double prior_variance() const noexcept { return sigma2_; }

 private:
  // ---- time ----

  [[nodiscard]] TimeWeights time_weights(double s) const noexcept {
    TimeWeights tw;
    if constexpr (!mode_decay) {
      tw.w[0] = frozen_ ? 1.0 : decay_table_(s);
    } else if (nodes_ > 1) {
      // 4-point Lagrange on nodes j0 .. j0 + 3 at u = s / h - j0 in [0, 3].
      const double v = s / spacing_;
      const int j0 = std::clamp(static_cast<int>(std::floor(v)) - 1, 0, nodes_ - 4);
      const double u = v - j0;
      const double a = u, b = u - 1.0, c = u - 2.0, d = u - 3.0;
      tw.first = j0;
      tw.w[0] = -b * c * d / 6.0;
      tw.w[1] = a * c * d / 2.0;
      tw.w[2] = -a * b * d / 2.0;
      tw.w[3] = a * b * c / 6.0;
    }
    return tw;
  }

  [[nodiscard]] double lead_variance(double s) const noexcept {
    if (frozen_) return 0.0;
    if (params_.lookup == SpatialLookup::direct) {
      if constexpr (mode_decay) {
        return exact_variance_and_derivative(s).first;
      } else {
        const double k = kernel_.time_decay(s);
        return sigma2_ * (1.0 - k) * (1.0 + k);
      }
    }
    return variance_table_(s);
  }

  // ModeDecay: sum_q 2 m_q P_q (1 - e^(-2 s / tau_q)) and its s-derivative;
  // ScalarDecay: sigma^2 (1 - K^2), -2 sigma^2 K K'.
  [[nodiscard]] std::pair<double, double> exact_variance_and_derivative(double s) const {
    if constexpr (mode_decay) {
      double v = 0.0, d = 0.0;
      for (std::size_t i = 0; i < shell_weight_.size(); ++i) {
        const double r = 2.0 * shell_rate_[i];
        v += shell_weight_[i] * -std::expm1(-r * s);
        d += shell_weight_[i] * r * std::exp(-r * s);
      }
      return {v, d};
    } else {
      const auto [k, dk] = time_decay_and_derivative(s);
      return {sigma2_ * (1.0 - k) * (1.0 + k), -2.0 * sigma2_ * k * dk};
    }
  }

  // K(0, s) (closed form) and dK/ds = -(E1(s / s1) - E1(s / s2)) / (s1 - s2),
  // s1 = tau(k_min), s2 = tau(k_max) (d/ds of the mean of e^(-s / tau) over
  // tau uniform on [s2, s1]); -ln(s1 / s2) / (s1 - s2) at s = 0.
  [[nodiscard]] std::pair<double, double> time_decay_and_derivative(double s) const {
    if (frozen_) return {1.0, 0.0};
    const double s1 = kernel_.time_scale(kernel_.kmin());
    const double s2 = kernel_.time_scale(kernel_.kmax());
    const double k = kernel_.time_decay(s);
    if (s <= 0.0) return {k, -std::log(s1 / s2) / (s1 - s2)};
    return {k, -(boost::math::expint(1, s / s1) - boost::math::expint(1, s / s2)) / (s1 - s2)};
  }

  // ---- direct path ----

  [[nodiscard]] Slice direct_slice(double s) const {
    Slice out;
    out.fi_ = this;
    out.generation_ = generation_;
    out.s_ = s;
    out.t_ = t0_ + s;
    out.var_ = lead_variance(s);
    if constexpr (mode_decay) {
      if (frozen_ || s == 0.0) {
        out.field_ = field_;
      } else {
        auto copy = std::make_shared<Field>(*field_);
        std::vector<double> factor(static_cast<std::size_t>(field_->spectrum().max_n2()) + 1, 1.0);
        for (std::size_t q = 1; q < factor.size(); ++q)
          factor[q] = std::exp(-s / field_->spectrum().time_scale(static_cast<int>(q)));
        copy->scale_modes(factor);
        out.field_ = std::move(copy);
      }
    } else {
      out.field_ = field_;
      out.scale_ = kernel_.time_decay(s);
    }
    return out;
  }

  FullInformationParams params_;
  WindParams wind_;
  KolmogorovKernel kernel_;
  double horizon_ = 0.0, spacing_ = 0.0, t0_ = 0.0, sigma2_ = 0.0;
  bool frozen_ = false;
  int nodes_ = 1;
  std::uint64_t generation_ = 0;
  std::vector<std::vector<double>> factors_;  // [node][|n|^2] e^(-s_j / tau)
  std::vector<double> shell_weight_, shell_rate_;
  detail::HermiteTable variance_table_, decay_table_;
  // Direct path.
  std::shared_ptr<const Field> field_;
  // Lattice path.
  detail::FiNodeLattice lattice_;
};

static_assert(Predictor<FullInformation<FourierWind, ModeDecay>>,
              "FullInformation<FourierWind, ModeDecay> must model Predictor");
static_assert(Predictor<FullInformation<FourierWind, ScalarDecay>>,
              "FullInformation<FourierWind, ScalarDecay> must model Predictor");

}  // namespace soaring
