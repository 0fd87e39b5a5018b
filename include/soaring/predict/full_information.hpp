#pragma once
// Full-information predictor (docs/full_information.md): the glider knows the whole
// current field w(., t0) and predicts w(x, t0 + s) for leads 0 <= s <= H.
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
//            (LatticePlanes), stored in float, tricubic (Catmull-Rom) or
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
//            and d/ds lattices, as in the authors' code, is 10x more
//            accurate at equal spacing but needs twice the FFTs and memory;
//            Lagrange's error is already 25x below the spatial one.)
//   direct   exact values: the direct mode sum of a copy of the field
//            (FourierWind::velocity), its modes scaled by e^(-s / tau_n)
//            with scale_modes (ModeDecay) or the result by K(0, s)
//            (ScalarDecay). Slow (a full mode sum per point, plus a copy of the
//            modes per time for ModeDecay): for reference and tests.
//
// Measured (docs/full_information.md): tricubic on 128^3 (N = 64,
// oversample 2) 0.9% RMS error relative to the field's RMS; Lagrange in s
// with h = 3.5 s adds <= 3.6e-4 at tau_c = 16 s (2.5 s: 1.1e-4); float
// storage adds ~1e-7.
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
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/math/special_functions/expint.hpp>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/predict/concepts.hpp"
#include "soaring/predict/planning.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace soaring {

// The paper's decay: w(x, t0 + s) = K(0, s) w(x, t0).
struct ScalarDecay {};
// The exact conditional mean: each mode times e^(-s / tau_n).
struct ModeDecay {};

enum class SpatialLookup { lattice, direct };

// How the lattice path computes its lattices (both deterministic; they differ
// by float rounding, tests/test_full_information.cpp).
enum class LatticeFft {
  // LatticePairs: float transforms, two real fields per complex transform.
  paired_float,
  // LatticePlanes: one double c2r per real field (the earlier path, kept as
  // a reference for tests and benchmarks).
  planes_double,
};

// Runtime parameters of FullInformation (SI; docs/full_information.md).
struct FullInformationParams {
  // Most time nodes of the lattice path (bounds memory: J x 3 floats per point).
  static constexpr int max_nodes = 64;

  // Lattice (fast, interpolated) or direct mode sum (exact, slow).
  SpatialLookup lookup = SpatialLookup::lattice;
  // Transforms of the lattice path.
  LatticeFft lattice_fft = LatticeFft::paired_float;
  // Lattice points per mode and axis: the grid is (oversample N)^3. 1..4.
  // 2 is needed for ~1% error (1: 8% tricubic, docs/full_information.md).
  int oversample = 2;
  // Spatial interpolation of the lattice (tricubic: 0.9% at oversample 2,
  // trilinear: 3.7%).
  Interpolation interpolation = Interpolation::tricubic;
  // H [s]: the longest lead answered (longer ones are clamped to it). The
  // planner's 20 decisions of 0.5 s reach 10 s (winds held at segment
  // midpoints: 9.75 s). > 0.
  double horizon = 10.5;
  // h [s]: spacing of the ModeDecay time nodes (lattice path). 3.5 s gives
  // 4 nodes for H = 10.5 s and a Lagrange error <= 3.6e-4 of the field RMS at
  // tau_c = 16 s, 25x below the spatial error (2.5 s: 6 nodes, 1.1e-4).
  // > 0, and H / h <= max_nodes - 1.
  double node_spacing = 3.5;

  void validate() const {
    detail::require(lookup == SpatialLookup::lattice || lookup == SpatialLookup::direct,
                    "FullInformationParams.lookup", static_cast<int>(lookup),
                    "SpatialLookup::lattice or SpatialLookup::direct");
    detail::require(lattice_fft == LatticeFft::paired_float ||
                        lattice_fft == LatticeFft::planes_double,
                    "FullInformationParams.lattice_fft", static_cast<int>(lattice_fft),
                    "LatticeFft::paired_float or LatticeFft::planes_double");
    detail::require(oversample >= 1 && oversample <= 4, "FullInformationParams.oversample",
                    oversample, "1, 2, 3 or 4");
    detail::require(interpolation == Interpolation::tricubic ||
                        interpolation == Interpolation::trilinear,
                    "FullInformationParams.interpolation", static_cast<int>(interpolation),
                    "Interpolation::tricubic or Interpolation::trilinear");
    detail::require(std::isfinite(horizon) && horizon > 0.0, "FullInformationParams.horizon",
                    horizon, "a finite number > 0 [s]");
    detail::require(std::isfinite(node_spacing) && node_spacing > 0.0,
                    "FullInformationParams.node_spacing", node_spacing,
                    "a finite number > 0 [s]");
    detail::require(horizon / node_spacing <= max_nodes - 1, "FullInformationParams.node_spacing",
                    node_spacing,
                    ">= horizon / " + detail::to_text(max_nodes - 1) + " [s] (at most " +
                        detail::to_text(max_nodes) + " time nodes)");
  }
};

// What FullInformation needs of a field: a WindField with FourierWind's
// mode accessors and scale_modes(), copyable.
template <class F>
concept ModalWindField =
    WindField<F> && std::copy_constructible<F> &&
    requires(F f, const F cf, std::span<const double> factor) {
      f.scale_modes(factor);
      { cf.params() } -> std::convertible_to<const WindParams&>;
      { cf.spectrum() } -> std::convertible_to<const KolmogorovSpectrum&>;
      { cf.lattice() } -> std::convertible_to<const ModeLattice&>;
      { cf.n() } -> std::convertible_to<int>;
      { cf.box_length() } -> std::convertible_to<double>;
      cf.real_part(0);
      cf.imag_part(0);
      cf.squared_index();
    };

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

// Float vectors of the stencil (GCC/Clang vector extension; split into
// narrower registers on machines without AVX-512).
using fi_f16 = float __attribute__((vector_size(64)));
using fi_f4 = float __attribute__((vector_size(16)));
template <class V>
inline void fi_load(V& v, const float* p) noexcept {
  std::memcpy(&v, p, sizeof v);
}

[[nodiscard]] inline bool fi_parallel_ok() noexcept {
#if defined(_OPENMP)
  return omp_get_max_threads() > 1 && !omp_in_parallel();
#else
  return false;
#endif
}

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
  struct TimeWeights {
    int first = 0;
    double w[4] = {1.0, 0.0, 0.0, 0.0};
  };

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
      return fi_->lookup(x, tw_);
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
    if (params_.lookup == SpatialLookup::lattice) {
      m_ = field.n() * params_.oversample;
      g_ = m_ + 3;
      stride_ = 3 * nodes_;
      inv_h_ = m_ / field.box_length();
      inv_m_ = 1.0 / m_;
      if (params_.lattice_fft == LatticeFft::planes_double)
        planes_ = LatticePlanes(field.n(), params_.oversample, nodes_);
      else
        pairs_ = LatticePairs(field.n(), params_.oversample, (stride_ + 1) / 2);
      // +16: the stencil reads 16 floats from a 12-float window.
      store_.assign(static_cast<std::size_t>(g_) * g_ * g_ * stride_ + 16, 0.0f);
    }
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
    build_lattice(field);
  }

  // ---- Predictor interface (non-dimensional) ----

  // The glider's own measurements add nothing to full information.
  void observe(double /*t*/, const Vec3& /*x*/, const Vec3& /*w*/) noexcept {}

  // Predicted wind at (t, x) (lead clamped to [0, H]).
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const {
    if (params_.lookup == SpatialLookup::direct) return direct_slice(lead(t)).predict(x);
    return lookup(x, time_weights(lead(t)));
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
  [[nodiscard]] int grid_size() const noexcept { return m_; }
  // Bytes held by the lattice path: the float storage and the FFT spectra.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return store_.size() * sizeof(float) + planes_.bytes() + pairs_.bytes();
  }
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

  // ---- lattice path ----

  // Storage index of grid point (i, j, l) in stored coordinates (grid index + 1).
  [[nodiscard]] std::size_t point(int gx, int gy, int gz) const noexcept {
    return ((static_cast<std::size_t>(gx) * g_ + gy) * g_ + gz) * stride_;
  }

  void build_lattice(const Field& field) {
    if (params_.lattice_fft == LatticeFft::paired_float) {
      build_lattice_pairs(field);
      return;
    }
    const bool par = detail::fi_parallel_ok();
    int threads = 1;
#if defined(_OPENMP)
    if (par) threads = omp_get_max_threads();
#endif
    if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(static_cast<std::size_t>(threads));
    for (auto& s : scratch_)
      if (s.values.empty()) {
        s.plane = planes_.make_scratch();
        s.values.assign(static_cast<std::size_t>(stride_) * m_ * m_, 0.0);
      }
    const int items = 3 * nodes_;
    (void)par;
#if defined(_OPENMP)
#pragma omp parallel if (par)
#endif
    {
#if defined(_OPENMP)
      const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
#else
      const int tid = 0;
#endif
      for (int it = 0; it < items; ++it) {
        const int j = it / 3;
        planes_.load(j, it % 3, field,
                     factors_.empty() ? std::span<const double>{}
                                      : std::span<const double>(factors_[j]));
      }
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
      for (int i = 0; i < m_; ++i) fill_plane(i, scratch_[tid]);
    }
  }

  struct ThreadScratch {
    LatticePlanes::PlaneScratch plane;
    std::vector<double> values;  // [node][component][y][z] of one plane
  };

  // The paired-float path: item k = 3 j + c (node j, component c) is the
  // real part of pair k / 2 if k is even, else its imaginary part, so a
  // pair's two values land side by side in the stored [node][component]
  // floats.
  void build_lattice_pairs(const Field& field) {
    const bool par = detail::fi_parallel_ok();
    int threads = 1;
#if defined(_OPENMP)
    if (par) threads = omp_get_max_threads();
#endif
    const int pairs = pairs_.pairs();
    const std::size_t plane = 2 * static_cast<std::size_t>(m_) * m_;
    if (static_cast<int>(pair_scratch_.size()) < threads)
      pair_scratch_.resize(static_cast<std::size_t>(threads));
    for (auto& s : pair_scratch_)
      if (!s.values) {
        s.fft = pairs_.make_scratch();
        s.values = detail::fftw_floats(plane * pairs);
      }
    const auto part = [&](int item) {
      LatticePairs::Part p;
      if (item >= stride_) return p;
      p.component = item % 3;
      if (!factors_.empty()) p.factor = factors_[static_cast<std::size_t>(item / 3)];
      return p;
    };
    (void)par;
#if defined(_OPENMP)
#pragma omp parallel if (par)
#endif
    {
#if defined(_OPENMP)
      const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
#else
      const int tid = 0;
#endif
      for (int p = 0; p < pairs; ++p)
        pairs_.load(p, field, part(2 * p), part(2 * p + 1), pair_scratch_[tid].fft);
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
      for (int i = 0; i < m_; ++i) {
        PairScratch& s = pair_scratch_[tid];
        for (int p = 0; p < pairs; ++p) pairs_.plane(p, i, s.fft, s.values.get() + p * plane);
        store_plane(i, s.values.get());
      }
    }
  }

  struct PairScratch {
    LatticePairs::Scratch fft;
    detail::FftwFloatBuffer values;  // [pair][y][z][re, im] of one plane
  };

  // Plane x = i of every item (values: the pairs' planes) into the stored
  // planes (i + 1 and its periodic ghost copies); each stored point's
  // stride_ floats are written together.
  void store_plane(int i, const float* values) {
    int targets[4];
    int count = 0;
    targets[count++] = i + 1;
    if (i == m_ - 1) targets[count++] = 0;
    if (i == 0) targets[count++] = m_ + 1;
    if (i == 1) targets[count++] = m_ + 2;
    for (int t = 0; t < count; ++t)
      for (int gy = 0; gy < g_; ++gy) {
        const int y = gy == 0 ? m_ - 1 : (gy > m_ ? gy - m_ - 1 : gy - 1);
        const float* src = values + 2 * static_cast<std::size_t>(y) * m_;
        float* dst = store_.data() + point(targets[t], gy, 0);
        if (stride_ == 12)
          store_row<12>(src, dst);
        else if (stride_ == 3)
          store_row<3>(src, dst);
        else
          store_row<0>(src, dst);
      }
  }

  // One stored z-row: dst[gz * S + k] = item k at z(gz) = gz - 1 wrapped
  // (S = stride_; S_fixed > 0 unrolls it).
  template <int S_fixed>
  void store_row(const float* src, float* dst) const noexcept {
    const int s = S_fixed > 0 ? S_fixed : stride_;
    const std::size_t plane = 2 * static_cast<std::size_t>(m_) * m_;
    const auto put = [&](int gz, int z) {
      float* d = dst + static_cast<std::size_t>(gz) * s;
      const float* v = src + 2 * z;
      for (int k = 0; k < s; ++k) d[k] = v[(k >> 1) * plane + (k & 1)];
    };
    put(0, m_ - 1);
    for (int gz = 1; gz <= m_; ++gz) put(gz, gz - 1);
    put(m_ + 1, 0);
    put(m_ + 2, 1);
  }

  // Grid plane x = i of every node into the stored planes (i + 1 and its
  // periodic ghost copies): all 3 J values of the plane first, then each
  // stored point's 3 J floats written together (one pass over the stored
  // plane, contiguous stores).
  void fill_plane(int i, ThreadScratch& scratch) {
    const std::size_t mm = static_cast<std::size_t>(m_) * m_;
    for (int k = 0; k < 3 * nodes_; ++k)
      planes_.plane(k / 3, k % 3, i, scratch.plane,
                    std::span<double>(scratch.values.data() + k * mm, mm));
    int targets[4];
    int count = 0;
    targets[count++] = i + 1;
    if (i == m_ - 1) targets[count++] = 0;
    if (i == 0) targets[count++] = m_ + 1;
    if (i == 1) targets[count++] = m_ + 2;
    for (int t = 0; t < count; ++t)
      for (int gy = 0; gy < g_; ++gy) {
        const int y = gy == 0 ? m_ - 1 : (gy > m_ ? gy - m_ - 1 : gy - 1);
        const double* src = scratch.values.data() + static_cast<std::size_t>(y) * m_;
        float* dst = store_.data() + point(targets[t], gy, 0);
        if (stride_ == 12)
          write_row<12>(src, mm, dst);
        else if (stride_ == 3)
          write_row<3>(src, mm, dst);
        else
          write_row<0>(src, mm, dst);
      }
  }

  // One stored z-row: dst[gz * S + k] = src[k * mm + z(gz)], z(gz) = gz - 1
  // wrapped (S = stride_; S_fixed > 0 unrolls it).
  template <int S_fixed>
  void write_row(const double* src, std::size_t mm, float* dst) const noexcept {
    const int s = S_fixed > 0 ? S_fixed : stride_;
    const auto put = [&](int gz, int z) {
      float* d = dst + static_cast<std::size_t>(gz) * s;
      for (int k = 0; k < s; ++k) d[k] = static_cast<float>(src[k * mm + z]);
    };
    put(0, m_ - 1);
    for (int gz = 1; gz <= m_; ++gz) put(gz, gz - 1);
    put(m_ + 1, 0);
    put(m_ + 2, 1);
  }

  // Cell (grid index) and fraction per axis; false for a non-finite point.
  bool locate(const Vec3& x, int (&i)[3], double (&f)[3]) const noexcept {
    const double m = m_;
    for (int a = 0; a < 3; ++a) {
      const double u = x[a] * inv_h_;
      double r = u - m * std::floor(u * inv_m_);
      if (r < 0.0) r += m;  // rounding of u / M near a multiple of M
      if (r >= m) r -= m;
      if (!(r >= 0.0 && r < m)) return false;  // NaN or infinite input
      const int k = std::min(static_cast<int>(r), m_ - 1);
      f[a] = r - k;
      i[a] = k;
    }
    return true;
  }

  [[nodiscard]] Vec3 lookup(const Vec3& x, const TimeWeights& tw) const noexcept {
    if (nodes_ == 1) return lookup_window<detail::fi_f4, 4>(x, tw);
    return lookup_window<detail::fi_f16, 16>(x, tw);
  }

  // One stencil pass over the window of L floats (3 per node used) at each
  // stencil point, then the s-weights.
  template <class V, int L>
  [[nodiscard]] Vec3 lookup_window(const Vec3& x, const TimeWeights& tw) const noexcept {
    int i[3];
    double f[3];
    if (!locate(x, i, f)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, nan};
    }
    const std::ptrdiff_t sz = stride_;
    const std::ptrdiff_t sy = sz * g_;
    const std::ptrdiff_t sx = sy * g_;
    const float* base = store_.data() + 3 * tw.first;
    V acc{};
    if (params_.interpolation == Interpolation::tricubic) {
      float w[3][4];
      for (int a = 0; a < 3; ++a) {
        double wd[4];
        detail::catmull_rom(f[a], wd);
        for (int q = 0; q < 4; ++q) w[a][q] = static_cast<float>(wd[q]);
      }
      // Stored index g = grid index + 1: the stencil i - 1 .. i + 2 starts at
      // g = i. Separable sums (z, then y, then x) keep the dependency chains
      // 4 deep.
      const float* p0 = base + point(i[0], i[1], i[2]);
      V col[4];
      for (int a = 0; a < 4; ++a) {
        V row[4];
        for (int b = 0; b < 4; ++b) {
          const float* p = p0 + a * sx + b * sy;
          V v0, v1, v2, v3;
          detail::fi_load(v0, p);
          detail::fi_load(v1, p + sz);
          detail::fi_load(v2, p + 2 * sz);
          detail::fi_load(v3, p + 3 * sz);
          row[b] = (v0 * w[2][0] + v1 * w[2][1]) + (v2 * w[2][2] + v3 * w[2][3]);
        }
        col[a] = (row[0] * w[1][0] + row[1] * w[1][1]) + (row[2] * w[1][2] + row[3] * w[1][3]);
      }
      acc = (col[0] * w[0][0] + col[1] * w[0][1]) + (col[2] * w[0][2] + col[3] * w[0][3]);
    } else {
      const float fx = static_cast<float>(f[0]), fy = static_cast<float>(f[1]),
                  fz = static_cast<float>(f[2]);
      const float wx[2] = {1.0f - fx, fx}, wy[2] = {1.0f - fy, fy};
      const float* p0 = base + point(i[0] + 1, i[1] + 1, i[2] + 1);
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const float* p = p0 + a * sx + b * sy;
          V v0, v1;
          detail::fi_load(v0, p);
          detail::fi_load(v1, p + sz);
          acc += (v0 * (1.0f - fz) + v1 * fz) * (wx[a] * wy[b]);
        }
    }
    float r[L];
    std::memcpy(r, &acc, sizeof r);
    if constexpr (L == 4) {
      const double k = tw.w[0];
      return {k * r[0], k * r[1], k * r[2]};
    } else {
      Vec3 out;
      for (int c = 0; c < 3; ++c)
        out[c] = ((tw.w[0] * r[c] + tw.w[1] * r[3 + c]) + tw.w[2] * r[6 + c]) + tw.w[3] * r[9 + c];
      return out;
    }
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
  int m_ = 0, g_ = 0, stride_ = 0;
  double inv_h_ = 1.0, inv_m_ = 1.0;
  LatticePlanes planes_;
  LatticePairs pairs_;
  std::vector<float> store_;
  std::vector<ThreadScratch> scratch_;
  std::vector<PairScratch> pair_scratch_;
};

static_assert(Predictor<FullInformation<FourierWind, ModeDecay>>,
              "FullInformation<FourierWind, ModeDecay> must model Predictor");
static_assert(Predictor<FullInformation<FourierWind, ScalarDecay>>,
              "FullInformation<FourierWind, ScalarDecay> must model Predictor");

}  // namespace soaring
