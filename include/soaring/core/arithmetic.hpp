#pragma once
// Floating-point sums of products whose rounding does not depend on the
// compiler's choices (docs/reproducing.md#the-same-bits-on-every-machine).

namespace soaring::detail {

// GCC fuses a * b + c into one FMA by default (-ffp-contract=fast) on targets
// that have it, and whether it does so in a given loop depends on the
// optimisation level and the CPU tuning: GCC 12 with -march=native on an
// Intel Xeon (Skylake) fused the study's sum of squared deviations at -O2
// and not at -O3, which moved a standard error by one unit in the last place.
// Clang fuses within one expression only. A sum whose bits are compared
// across builds and machines therefore says which it means: std::fma(a, b, c)
// (one rounding, on every target; software where there is no FMA) or
//   c + rounded_product(a, b)
// (two roundings: the product is never fused).
inline double rounded_product(double a, double b) noexcept {
  volatile double p = a * b;  // the store rounds; the load cannot be fused back
  return p;
}

}  // namespace soaring::detail
