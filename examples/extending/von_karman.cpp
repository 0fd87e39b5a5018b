// A new kernel: the von Karman (Matern, nu = 1/3) correlation as the prior
// of the kind partial, `--kernel von-karman` (docs/concepts.md#extending-the-catalogue).
#include <cmath>

#include <boost/math/special_functions/bessel.hpp>
#include <soaring/study/catalogue.hpp>

namespace {

// K(r, t) = 2 (x / 2)^(1/3) K_(1/3)(x) / Gamma(1/3) exp(-|t| / T), x = r / L,
// in l_c and t_c. L = 120.8 m puts K = 1/2 at 53.3 m, as for the Kolmogorov kernel.
struct VonKarmanKernel {
  double length, time, sigma2;
  double operator()(double r, double t) const {
    const double x = std::abs(r) / length, decay = std::exp(-std::abs(t) / time);
    if (x < 1e-12) return decay;
    return 2.0 * std::cbrt(0.5 * x) * boost::math::cyl_bessel_k(1.0 / 3.0, x) /
           std::tgamma(1.0 / 3.0) * decay;
  }
  double variance() const { return sigma2; }
};

const bool registered = soaring::study::register_kernel(
    "von-karman", "the von Karman (Matern 1/3) correlation, K = 1/2 at 53.3 m, decay tau_c",
    [](const soaring::WindParams& w) {
      const soaring::Scales& sc = w.scales;
      return VonKarmanKernel{sc.length_to_nd(120.8),
                             std::isinf(w.tau_c) ? w.tau_c : sc.time_to_nd(w.tau_c),
                             std::pow(sc.velocity_to_nd(w.sigma), 2)};
    });

}  // namespace
