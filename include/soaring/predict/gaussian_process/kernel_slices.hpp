#pragma once
// What GaussianProcess and its fixed-time slices share
// (docs/gaussian_process.md): the distance formula, the traits of kernels
// with fixed-lag 1-D slices (Tabulated<K>), and the vectorised cell lookup
// of the slices' cubics.

#include <cmath>
#include <concepts>
#include <cstring>
#include <type_traits>
#include <utility>

namespace soaring::detail {

// dx^2 + dy^2 + dz^2 with one rounding pattern wherever it is inlined and
// however the loop around it is vectorised (explicit FMAs where the target
// has them, plain operations otherwise), so that the predictor and its
// fixed-time slices compute bit-identical distances.
inline double gp_norm2(double dx, double dy, double dz) noexcept {
#if defined(__FMA__)
  return std::fma(dz, dz, std::fma(dy, dy, dx * dx));
#else
  return dx * dx + dy * dy + dz * dz;
#endif
}

// For i < n (a multiple of 8): c = int(u_i < last ? u_i : last) (NaN takes
// `last`), off_i = 4 c, u_i -= c; eight lanes at a time (GCC/Clang vector
// extensions: one AVX-512 register, or narrower ones on other targets).
inline void gp_cells(double* u, int* off, int n, double last) noexcept {
  using d8 = double __attribute__((vector_size(64)));
  using l8 = long long __attribute__((vector_size(64)));
  using i8 = int __attribute__((vector_size(32)));
  const d8 lv = {last, last, last, last, last, last, last, last};
  for (int i = 0; i < n; i += 8) {
    d8 ui;
    std::memcpy(&ui, u + i, sizeof ui);
    const l8 below = ui < lv;  // all ones where u < last (false for NaN)
    const d8 uc = reinterpret_cast<d8>((reinterpret_cast<l8>(ui) & below) |
                                       (reinterpret_cast<l8>(lv) & ~below));
    const i8 cell = __builtin_convertvector(uc, i8);
    const i8 o = cell * 4;
    const d8 frac = ui - __builtin_convertvector(cell, d8);
    std::memcpy(off + i, &o, sizeof o);
    std::memcpy(u + i, &frac, sizeof frac);
  }
}

// Kernels with fixed-lag 1-D slices (Tabulated<K>): k.time_slice(t) returns a
// callable s with s(r) == K(r, t) to rounding, and k.t_max() bounds the lags
// the table covers (beyond it the kernel itself is exact, the slice is not).
template <class K>
concept gp_sliceable_kernel = requires(const K k, double t) {
  { k.time_slice(t)(t) } -> std::convertible_to<double>;
  { k.t_max() } -> std::convertible_to<double>;
};

// Slices that expose their cubics (Tabulated<K>::Slice): evaluated with SIMD
// over the samples instead of one operator() call per sample.
template <class S>
concept gp_raw_slice = requires(const S s) {
  { s.coefficients().data() } -> std::convertible_to<const double*>;
  { s.r_max() } -> std::convertible_to<double>;
  { s.r_scale() } -> std::convertible_to<double>;
  { s.cells() } -> std::convertible_to<int>;
};

template <class K>
struct gp_slice_type {
  struct type {};  // generic kernels: no slices
};
template <gp_sliceable_kernel K>
struct gp_slice_type<K> {
  using type = std::remove_cvref_t<decltype(std::declval<const K&>().time_slice(0.0))>;
};

}  // namespace soaring::detail
