#pragma once
// Counter-based random numbers (Random123 Philox4x64-10).
//
// Every stochastic component draws from a stream keyed by (seed, domain) and
// indexes its numbers by an explicit counter, e.g. (mode block, time step).
// A number therefore depends only on the seed and on what it is used for,
// never on the thread that computes it or on evaluation order: a run gives
// bit-identical results on 1 or 16 threads.
//
// Normal deviates use the Box-Muller transform with branch-free logarithm and
// sine/cosine kernels (below) that compilers vectorise; they are accurate to a
// few ulp, which is far below anything the statistics can see.

#include <Random123/philox.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>

namespace soaring {

// Separates the users of one seed so that their streams never overlap.
enum class RngDomain : std::uint64_t {
  wind_initial = 0x57494e44494e4954ULL,  // stationary initial draw of the Fourier modes
  wind_update = 0x57494e4455504454ULL,   // Ornstein-Uhlenbeck noise of the Fourier modes
  glider_initial = 0x474c4944494e4954ULL,
  policy = 0x504f4c4943590000ULL,
  planner = 0x504c414e4e455200ULL,
  tree_policy = 0x5452454550434c59ULL,  // the randomised tree policies' draws (plan/mcts/)
  user = 0x5553455200000000ULL,
};

namespace detail {

// Uniform in [0, 1) with 53 random bits.
constexpr double u01_closed_open(std::uint64_t bits) noexcept {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}
// Uniform in (0, 1] with 53 random bits (safe argument for log).
constexpr double u01_open_closed(std::uint64_t bits) noexcept {
  return (static_cast<double>(bits >> 11) + 1.0) * 0x1.0p-53;
}

// Natural logarithm for normal positive doubles, branch-free:
// x = 2^e m with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m-1)/(m+1),
// |s| <= 0.1716; the odd series to s^21 has truncation error < 1e-17.
inline double log_positive(double x) noexcept {
  const auto b = std::bit_cast<std::uint64_t>(x);
  const auto e = static_cast<std::int64_t>((b >> 52) & 0x7ffU) - 1023;
  double m = std::bit_cast<double>((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const bool big = m > std::numbers::sqrt2;
  m = big ? 0.5 * m : m;
  const double ed = static_cast<double>(e) + (big ? 1.0 : 0.0);
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  p = p * s2 + 1.0;
  return ed * std::numbers::ln2 + 2.0 * s * p;
}

// Square root of x >= 0 without a library call (so that loops using it
// vectorise without -fno-math-errno): bit-trick estimate of 1/sqrt(x), four
// Newton steps (relative error 3e-2 -> 1e-21 in exact arithmetic), then one
// Heron correction; accurate to ~1 ulp. Returns ~1e-150 for x = 0.
inline double sqrt_nonnegative(double x) noexcept {
  x = x < 1e-300 ? 1e-300 : x;
  double y = std::bit_cast<double>(0x5fe6eb50c7b537a9ULL - (std::bit_cast<std::uint64_t>(x) >> 1));
  const double h = 0.5 * x;
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  const double r = x * y;
  return r + 0.5 * y * (x - r * r);
}

// sin and cos of 2 pi v for v in [0, 1), branch-free: reduce to the nearest
// quarter turn, |theta| <= pi/4, Taylor series to theta^17 / theta^18
// (truncation < 1e-17), then rotate by the quadrant. Rounding uses an int
// conversion, not std::floor, which compilers vectorise only under
// -fno-trapping-math.
struct SinCos {
  double sin, cos;
};
inline SinCos sincos_turns(double v) noexcept {
  const double q = static_cast<double>(static_cast<int>(4.0 * v + 0.5));  // 0..4
  const double t = 2.0 * std::numbers::pi * (v - 0.25 * q);
  const double t2 = t * t;
  double ps = 1.0 / 355687428096000.0;  // 1/17!
  ps = ps * -t2 + 1.0 / 1307674368000.0;
  ps = ps * -t2 + 1.0 / 6227020800.0;
  ps = ps * -t2 + 1.0 / 39916800.0;
  ps = ps * -t2 + 1.0 / 362880.0;
  ps = ps * -t2 + 1.0 / 5040.0;
  ps = ps * -t2 + 1.0 / 120.0;
  ps = ps * -t2 + 1.0 / 6.0;
  ps = ps * -t2 + 1.0;
  const double sn = t * ps;
  double pc = 1.0 / 6402373705728000.0;  // 1/18!
  pc = pc * -t2 + 1.0 / 20922789888000.0;
  pc = pc * -t2 + 1.0 / 87178291200.0;
  pc = pc * -t2 + 1.0 / 479001600.0;
  pc = pc * -t2 + 1.0 / 3628800.0;
  pc = pc * -t2 + 1.0 / 40320.0;
  pc = pc * -t2 + 1.0 / 720.0;
  pc = pc * -t2 + 1.0 / 24.0;
  pc = pc * -t2 + 1.0 / 2.0;
  pc = pc * -t2 + 1.0;
  const double cs = pc;
  // Quadrant in {0, 1, 2, 3} kept in floating point so the selects vectorise.
  const double quadrant = q >= 4.0 ? q - 4.0 : q;
  const bool swap = quadrant == 1.0 || quadrant == 3.0;
  const double s0 = swap ? cs : sn;
  const double c0 = swap ? sn : cs;
  return {quadrant >= 2.0 ? -s0 : s0, (quadrant == 1.0 || quadrant == 2.0) ? -c0 : c0};
}

}  // namespace detail

// A stream of random numbers addressed by a counter. Cheap to copy; const
// member functions are safe to call from many threads at once.
class CounterRng {
 public:
  using Engine = r123::Philox4x64;

  constexpr CounterRng() noexcept = default;
  CounterRng(std::uint64_t seed, RngDomain domain) noexcept {
    key_ = {{seed, static_cast<std::uint64_t>(domain)}};
  }
  CounterRng(std::uint64_t seed, std::uint64_t domain) noexcept { key_ = {{seed, domain}}; }

  // Four independent 64-bit words for counter (c0, c1, c2, c3).
  [[nodiscard]] std::array<std::uint64_t, 4> bits(std::uint64_t c0, std::uint64_t c1 = 0,
                                                  std::uint64_t c2 = 0,
                                                  std::uint64_t c3 = 0) const noexcept {
    Engine engine;
    const Engine::ctr_type ctr = {{c0, c1, c2, c3}};
    const auto r = engine(ctr, key_);
    return {r.v[0], r.v[1], r.v[2], r.v[3]};
  }

  // Uniform in [0, 1) at counter (c0, c1, c2), first word.
  [[nodiscard]] double uniform(std::uint64_t c0, std::uint64_t c1 = 0,
                               std::uint64_t c2 = 0) const noexcept {
    return detail::u01_closed_open(bits(c0, c1, c2)[0]);
  }

  // Standard normal deviates number first, first+1, ..., first+out.size()-1 of
  // the line (c1, c2). Normal number j is determined by (key, j, c1, c2) alone,
  // so any split of a range into pieces gives the same numbers.
  void normals(std::uint64_t first, std::span<double> out, std::uint64_t c1 = 0,
               std::uint64_t c2 = 0) const noexcept {
    constexpr std::size_t chunk = 256;  // normals per vectorised pass
    alignas(64) double u1[chunk / 2];
    alignas(64) double u2[chunk / 2];
    alignas(64) double z1[chunk / 2];
    alignas(64) double z2[chunk / 2];
    std::uint64_t j = first;
    std::size_t done = 0;
    // Leading partial block of 4 (when first is not a multiple of 4).
    while (done < out.size() && (j & 3U) != 0) {
      out[done++] = single(j++, c1, c2);
    }
    while (out.size() - done >= 4) {
      const std::size_t quads = std::min<std::size_t>((out.size() - done) / 4, chunk / 4);
      for (std::size_t q = 0; q < quads; ++q) {
        const auto b = bits((j >> 2) + q, c1, c2, 0);
        u1[2 * q] = detail::u01_open_closed(b[0]);
        u2[2 * q] = detail::u01_closed_open(b[1]);
        u1[2 * q + 1] = detail::u01_open_closed(b[2]);
        u2[2 * q + 1] = detail::u01_closed_open(b[3]);
      }
      box_muller(u1, u2, z1, z2, 2 * quads);
      for (std::size_t p = 0; p < 2 * quads; ++p) {
        out[done + 2 * p] = z1[p];
        out[done + 2 * p + 1] = z2[p];
      }
      done += 4 * quads;
      j += 4 * quads;
    }
    while (done < out.size()) {
      out[done++] = single(j++, c1, c2);
    }
  }

  // Normal deviate number j of the line (c1, c2).
  [[nodiscard]] double normal(std::uint64_t j, std::uint64_t c1 = 0,
                              std::uint64_t c2 = 0) const noexcept {
    return single(j, c1, c2);
  }

 private:
  static void box_muller(const double* u1, const double* u2, double* z1, double* z2,
                         std::size_t n) noexcept {
    for (std::size_t p = 0; p < n; ++p) {
      const double r = detail::sqrt_nonnegative(-2.0 * detail::log_positive(u1[p]));
      const detail::SinCos sc = detail::sincos_turns(u2[p]);
      z1[p] = r * sc.cos;
      z2[p] = r * sc.sin;
    }
  }

  [[nodiscard]] double single(std::uint64_t j, std::uint64_t c1, std::uint64_t c2) const noexcept {
    const auto b = bits(j >> 2, c1, c2, 0);
    const std::size_t pair = (j & 2U) ? 1 : 0;
    const double u1 = detail::u01_open_closed(b[2 * pair]);
    const double u2 = detail::u01_closed_open(b[2 * pair + 1]);
    const double r = detail::sqrt_nonnegative(-2.0 * detail::log_positive(u1));
    const detail::SinCos sc = detail::sincos_turns(u2);
    return (j & 1U) ? r * sc.sin : r * sc.cos;
  }

  Engine::key_type key_ = {{0, 0}};
};

}  // namespace soaring
