#pragma once
// The continuum Kolmogorov covariance kernel of the paper (docs/kernels.md).
//
//   K(r, t) = (2 / (3 C)) int_{k_min}^{k_max} k^(-5/3) sinc(k r) exp(-|t| / tau(k)) dk
//   C = k_min^(-2/3) - k_max^(-2/3),  k_min = sqrt(3) pi / B,  k_max = sqrt(3) pi N / B
//   tau(k) = tau_c (l_c k)^(-2/3),    sinc(x) = sin(x) / x
//
// Everything is non-dimensional: r in l_c, t in t_c, k in 1/l_c (B and tau_c
// come from WindParams in SI and are converted with its Scales).
//
// Three evaluators, all of the same integral:
//   quadrature(r, t)  the reference: adaptive Gauss-Kronrod (Boost.Math) in
//                     u = ln k, split at every zero of sinc(k r), ~1e-14 absolute;
//   time_decay(t)     K(0, t) in closed form (the mean of exp(-t/s) over
//                     s = tau(k) uniform on [tau(k_max), tau(k_min)]);
//   spectral_rule(r)  a fixed composite Gauss-Legendre rule in u, turning K
//                     into a finite spectral sum sum_j w_j sinc(k_j r) e^(-a_j t)
//                     that is accurate to ~1e-14 for separations up to r; used
//                     by evaluate_grid() to fill tables fast (a matrix product).
// operator() uses the closed form at r = 0 and the quadrature otherwise.

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/expint.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/kernel/concepts.hpp"
#include "soaring/wind/params.hpp"

namespace soaring {

// A kernel written as a finite spectral sum (also the form of LatticeKernel):
//   K(r, t) = sum_j w_j sinc(k_j r) exp(-a_j |t|).
// The direction average of exp(i k.r) is sinc(|k| r), and an
// Ornstein-Uhlenbeck mode with time scale 1/a decorrelates as exp(-a t).
class SpectralSum {
 public:
  SpectralSum() = default;
  SpectralSum(std::vector<double> wavenumber, std::vector<double> weight, std::vector<double> rate)
      : k_(std::move(wavenumber)), w_(std::move(weight)), a_(std::move(rate)) {
    detail::require(w_.size() == k_.size() && a_.size() == k_.size(), "SpectralSum sizes",
                    k_.size(), "equal lengths of wavenumber, weight and rate");
    static_ = std::all_of(a_.begin(), a_.end(), [](double a) { return a == 0.0; });
    total_ = 0.0;
    for (double w : w_)
      total_ += w;
  }

  [[nodiscard]] std::size_t size() const noexcept { return k_.size(); }
  [[nodiscard]] std::span<const double> wavenumbers() const noexcept { return k_; }
  [[nodiscard]] std::span<const double> weights() const noexcept { return w_; }
  [[nodiscard]] std::span<const double> rates() const noexcept { return a_; }
  // sum_j w_j = K(0, 0).
  [[nodiscard]] double total_weight() const noexcept { return total_; }

  [[nodiscard]] double operator()(double r, double t) const noexcept {
    r = std::abs(r);
    t = std::abs(t);
    const std::size_t n = k_.size();
    const double* k = k_.data();
    const double* w = w_.data();
    const double* a = a_.data();
    double s = 0.0;
    if (static_ || t == 0.0) {
      if (r == 0.0)
        return total_;
      for (std::size_t j = 0; j < n; ++j)
        s += w[j] * (std::sin(k[j] * r) / (k[j] * r));
    } else if (r == 0.0) {
      for (std::size_t j = 0; j < n; ++j)
        s += w[j] * std::exp(-a[j] * t);
    } else {
      for (std::size_t j = 0; j < n; ++j)
        s += w[j] * (std::sin(k[j] * r) / (k[j] * r)) * std::exp(-a[j] * t);
    }
    return s;
  }

  // out[i * ts.size() + l] = K(rs[i], ts[l]): one sine per (r, mode), one
  // exponential per (t, mode), then the product S E, accumulated mode by mode
  // into each output row (a loop over t that vectorises).
  void evaluate_grid(std::span<const double> rs, std::span<const double> ts,
                     std::span<double> out) const {
    detail::require(out.size() == rs.size() * ts.size(), "SpectralSum::evaluate_grid out.size()",
                    out.size(), "rs.size() * ts.size()");
    const std::size_t nr = rs.size(), nt = ts.size(), nk = k_.size();
    if (nr == 0 || nt == 0)
      return;
    std::vector<double> e(nk * nt);  // e[j * nt + l] = exp(-a_j |t_l|)
    for (std::size_t j = 0; j < nk; ++j)
      for (std::size_t l = 0; l < nt; ++l)
        e[j * nt + l] = static_ ? 1.0 : std::exp(-a_[j] * std::abs(ts[l]));
    for (std::size_t i = 0; i < nr; ++i) {
      const double r = std::abs(rs[i]);
      double* o = out.data() + i * nt;
      std::fill(o, o + nt, 0.0);
      for (std::size_t j = 0; j < nk; ++j) {
        const double x = k_[j] * r;
        const double s = w_[j] * (x == 0.0 ? 1.0 : std::sin(x) / x);
        const double* ej = e.data() + j * nt;
        for (std::size_t l = 0; l < nt; ++l)
          o[l] += s * ej[l];
      }
    }
  }

 private:
  std::vector<double> k_, w_, a_;
  double total_ = 0.0;
  bool static_ = true;
};

namespace detail {

// Upper incomplete gamma Gamma(-1, x), x > 0 (Boost's tgamma(a, x) needs
// a > 0). For x <= 1: e^(-x)/x - E1(x), the two terms differ by a factor
// >= 1.6, so nothing cancels. For x > 1 the difference would cancel (both
// terms ~ e^(-x)/x, the result ~ e^(-x)/x^2): use the continued fraction
// Gamma(a, x) = e^(-x) x^a / (x+1-a - 1(1-a)/(x+3-a - 2(2-a)/(x+5-a - ...)))
// by the modified Lentz method, accurate to a few ulp.
inline double gamma_minus_one(double x) {
  if (x <= 1.0)
    return std::exp(-x) / x - boost::math::expint(1, x);
  constexpr double a = -1.0;
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 300; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny)
      d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny)
      c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16)
      break;
  }
  return std::exp(-x) / x * h;  // x^a = 1/x
}

}  // namespace detail

class KolmogorovKernel {
 public:
  // Largest step in u = ln k of one quadrature piece or rule panel: keeps the
  // factor k^(-2/3) exp(-t k^(2/3) / tau_c) smooth within a piece.
  static constexpr double max_log_step = 0.25;
  // Gauss-Legendre points per panel of spectral_rule(): a panel spans at most
  // half a period of sin(k r) (phase pi) and 0.25 in ln k, where 10 points
  // integrate to ~1e-19 relative (error ~ (pi/2)^20 (10!)^4 2^21 / (21 (20!)^3)).
  static constexpr int rule_points = 10;
  // The exact evaluators (quadrature, spectral_rule) take separations up to
  // max_separation(): sin(k r) has at most this many half periods below
  // k_max (the planner's tables reach a few thousand). Beyond, the
  // quadrature's pieces and the rule's panels would not fit in time or memory
  // (near 1e16 l_c a zero step is lost in rounding and neither ends).
  static constexpr double max_half_periods = 1e5;

  explicit KolmogorovKernel(const WindParams& params) : params_((params.validate(), params)) {
    const Scales& s = params_.scales;
    box_ = s.length_to_nd(params_.box_size);
    kmin_ = std::numbers::sqrt3 * std::numbers::pi / box_;
    kmax_ = kmin_ * params_.n;
    frozen_ = params_.is_frozen();
    tau_c_ = frozen_ ? std::numeric_limits<double>::infinity() : s.time_to_nd(params_.tau_c);
    const double sigma = s.velocity_to_nd(params_.sigma);
    variance_ = sigma * sigma;
    const double c = std::pow(kmin_, -2.0 / 3.0) - std::pow(kmax_, -2.0 / 3.0);
    norm_ = 2.0 / (3.0 * c);
    s1_ = time_scale(kmin_);
    s2_ = time_scale(kmax_);
  }

  // ---- Kernel interface ----

  [[nodiscard]] double operator()(double r, double t) const {
    return r == 0.0 ? time_decay(t) : quadrature(r, t);
  }
  // sigma^2 per component (v_c^2).
  [[nodiscard]] double variance() const noexcept { return variance_; }

  // ---- the three evaluators ----

  // Reference value by adaptive quadrature. In u = ln k the integrand is
  //   k^(-2/3) sinc(k r) exp(-|t| k^(2/3) / tau_c),
  // split at every zero k = m pi / r of the sinc (so no piece changes sign)
  // and at steps of max_log_step; each piece by adaptive Gauss-Kronrod (31
  // points), subdivided while |Kronrod - Gauss| > 1e-10 of the piece. That
  // test bounds the 15-point Gauss result; the 31-point Kronrod result is far
  // more accurate (~1e-16 of the piece on a half period). A tighter test would
  // chase rounding: sin(k r) has phase error ~ k r eps, 1e-13 of a piece at
  // r = 50. Measured: within 1e-15 of 30-digit values (tests/test_kernel.cpp).
  // Stops once the rest of the integral is provably < 1e-17.
  [[nodiscard]] double quadrature(double r, double t) const {
    r = std::abs(r);
    t = frozen_ ? 0.0 : std::abs(t);
    if (std::isnan(r) || std::isnan(t))
      return std::numeric_limits<double>::quiet_NaN();
    if (std::isinf(t))
      return 0.0;
    if (std::isinf(r))
      return 0.0;
    if (r > max_separation()) [[unlikely]]
      separation_error("KolmogorovKernel::quadrature r", r);
    const double rate = t / tau_c_;  // 0 when frozen
    const auto f = [r, rate](double u) {
      const double k = std::exp(u);
      const double k23 = std::exp(-2.0 / 3.0 * u);  // k^(-2/3)
      const double x = k * r;
      const double sinc = x == 0.0 ? 1.0 : std::sin(x) / x;
      return rate == 0.0 ? k23 * sinc : k23 * sinc * std::exp(-rate / k23);
    };
    using GK = boost::math::quadrature::gauss_kronrod<double, 31>;
    const double ua = std::log(kmin_), ub = std::log(kmax_);
    // Next zero of sin(k r) above k_min.
    double m = r > 0.0 ? std::floor(kmin_ * r / std::numbers::pi) + 1.0 : 0.0;
    double sum = 0.0;
    double a = ua;
    while (a < ub) {
      double b = std::min(ub, a + max_log_step);
      if (r > 0.0) {
        const double uz = std::log(m * std::numbers::pi / r);
        if (uz <= a) {  // rounding put the zero at (or below) the piece start
          m += 1.0;
          continue;
        }
        if (uz < b) {
          b = uz;
          m += 1.0;
        }
      }
      // |integrand| <= e^(-2u/3) e^(-rate e^(2u/3)), both decreasing in u, so
      // int_a^ub <= 1.5 e^(-2a/3) e^(-rate e^(2a/3)).
      const double ka = std::exp(-2.0 / 3.0 * a);
      if (norm_ * 1.5 * ka * std::exp(-rate / ka) < 1e-17)
        break;
      sum += GK::integrate(f, a, b, 6, 1e-10);
      a = b;
    }
    return norm_ * sum;
  }

  // K(0, t) in closed form (docs/model.md#the-covariance-kernel): with s = tau(k), k^(-5/3) dk is
  // proportional to ds, so K(0, t) is the mean of exp(-|t|/s) for s uniform on
  // [s2, s1] = [tau(k_max), tau(k_min)]:
  //   K(0, t) = |t| / (s1 - s2) (Gamma(-1, |t|/s1) - Gamma(-1, |t|/s2)).
  // Exactly 1 at t = 0; for |t| < 1e-12 s2 the first-order series
  // 1 - |t| ln(s1/s2) / (s1 - s2) (next term < 1e-24). Frozen: 1.
  [[nodiscard]] double time_decay(double t) const {
    t = std::abs(t);
    if (frozen_ || t == 0.0)
      return 1.0;
    if (std::isnan(t))
      return t;
    if (std::isinf(t))
      return 0.0;
    if (t < 1e-12 * s2_)
      return 1.0 - t * std::log(s1_ / s2_) / (s1_ - s2_);
    return t / (s1_ - s2_) * (detail::gamma_minus_one(t / s1_) - detail::gamma_minus_one(t / s2_));
  }

  // A fixed rule equal to K to ~1e-14 for separations 0 <= r <= r_limit (and
  // any t): composite Gauss-Legendre in u = ln k, panels at most max_log_step
  // long and at most half a period of sin(k r_limit) wide in k.
  [[nodiscard]] SpectralSum spectral_rule(double r_limit) const {
    detail::require(std::isfinite(r_limit) && r_limit >= 0.0,
                    "KolmogorovKernel::spectral_rule r_limit", r_limit, "a finite number >= 0");
    if (r_limit > max_separation()) [[unlikely]]
      separation_error("KolmogorovKernel::spectral_rule r_limit", r_limit);
    const auto& x = boost::math::quadrature::gauss<double, rule_points>::abscissa();
    const auto& wx = boost::math::quadrature::gauss<double, rule_points>::weights();
    std::vector<double> k, w, a;
    const double dk =
        r_limit > 0.0 ? std::numbers::pi / r_limit : std::numeric_limits<double>::infinity();
    const double ub = std::log(kmax_);
    double u0 = std::log(kmin_);
    while (u0 < ub) {
      const double u1 = std::min({ub, u0 + max_log_step, std::log(std::exp(u0) + dk)});
      const double mid = 0.5 * (u0 + u1), half = 0.5 * (u1 - u0);
      const auto node = [&](double u, double weight) {
        const double k23 = std::exp(-2.0 / 3.0 * u);
        k.push_back(std::exp(u));
        w.push_back(norm_ * half * weight * k23);
        a.push_back(frozen_ ? 0.0 : 1.0 / (tau_c_ * k23));  // 1 / tau(k)
      };
      // Boost stores the non-negative half of the symmetric abscissae.
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (x[i] == 0.0) {
          node(mid, wx[i]);
        } else {
          node(mid - half * x[i], wx[i]);
          node(mid + half * x[i], wx[i]);
        }
      }
      u0 = u1;
    }
    return SpectralSum(std::move(k), std::move(w), std::move(a));
  }

  // GridKernel: out[i * ts.size() + l] = K(rs[i], ts[l]) through
  // spectral_rule(max |rs|).
  void evaluate_grid(std::span<const double> rs, std::span<const double> ts,
                     std::span<double> out) const {
    double r_limit = 0.0;
    for (double r : rs) {
      detail::require(std::isfinite(r), "KolmogorovKernel::evaluate_grid r", r, "finite");
      r_limit = std::max(r_limit, std::abs(r));
    }
    spectral_rule(r_limit).evaluate_grid(rs, ts, out);
  }

  // ---- parameters (non-dimensional) ----

  [[nodiscard]] double kmin() const noexcept { return kmin_; }
  [[nodiscard]] double kmax() const noexcept { return kmax_; }
  // max_half_periods half periods of sin(k_max r) (l_c).
  [[nodiscard]] double max_separation() const noexcept {
    return max_half_periods * std::numbers::pi / kmax_;
  }
  // tau_c in t_c (infinity when frozen) and tau(k) = tau_c k^(-2/3).
  [[nodiscard]] double tau_c() const noexcept { return tau_c_; }
  [[nodiscard]] double time_scale(double k) const noexcept {
    return tau_c_ * std::pow(k, -2.0 / 3.0);
  }
  [[nodiscard]] bool is_frozen() const noexcept { return frozen_; }
  // 2 / (3 C).
  [[nodiscard]] double normalisation() const noexcept { return norm_; }
  [[nodiscard]] double box_length() const noexcept { return box_; }
  [[nodiscard]] const WindParams& params() const noexcept { return params_; }
  [[nodiscard]] const Scales& scales() const noexcept { return params_.scales; }

 private:
  [[noreturn]] void separation_error(const char* parameter, double r) const {
    detail::throw_invalid(parameter, r,
                          "|r| <= max_separation() = " + detail::to_text(max_separation()) +
                              " (10^5 half periods of sin(k_max r))");
  }

  WindParams params_;
  double box_ = 1.0, kmin_ = 0.0, kmax_ = 0.0, tau_c_ = 0.0, variance_ = 0.0, norm_ = 0.0;
  double s1_ = 0.0, s2_ = 0.0;
  bool frozen_ = false;
};

}  // namespace soaring
