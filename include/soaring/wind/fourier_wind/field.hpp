#pragma once
// FourierWind: kinematic turbulence from Fourier modes (docs/wind.md).
//
// Each velocity component is an independent real scalar field
//   w_i(x, t) = sum_n c_{i,n}(t) exp(i k_n . x),  k_n = 2 pi n / B,
// on the periodic box [0, B)^3, with E|c_{i,n}|^2 = P_n proportional to
// |k_n|^(-11/3) (normalised so each component's variance is sigma^2) and each
// mode an Ornstein-Uhlenbeck process with time scale tau_n, advanced by its
// exact transition or, with WindParams::update, by Euler-Maruyama steps
// (wind/fourier_wind/transition.hpp).
//
// Units: the parameters are SI (WindParams); the methods work in the
// non-dimensional units of WindParams::scales (positions in l_c, velocities
// in v_c, times in t_c). Use Scales to convert.
//
// Spatial Jacobian (jet() / jets()): d/dx_a of exp(i k_n . x) is i k_{n,a}
// times it, one weight per axis phase row, so each point is summed as four
// pseudo-points by the same kernel (ordinary phases; then the x, y or z phase
// row times i 2 pi n_a / L). jet(x).wind is bit-identical to velocity(x).
//
// Threading: const member functions may be called from many threads at once.
// With OpenMP, velocity() / velocities() / jets() / advance() split the modes into
// fixed slices of planes and reduce the slices in a fixed order, so results
// are bit-identical for any thread count (inside an enclosing parallel region
// they run serially).

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/fourier_wind/phases.hpp"
#include "soaring/wind/fourier_wind/transition.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace soaring {

namespace detail {

// Eight doubles in one vector register (GCC/Clang vector extension; split
// into narrower registers on machines without AVX-512).
using simd8 = double __attribute__((vector_size(64)));
// Out-parameter rather than return value: returning a 64-byte vector by value
// changes the ABI on machines without AVX-512 (GCC -Wpsabi).
inline void load8(simd8& v, const double* p) noexcept { std::memcpy(&v, p, sizeof v); }
// Fixed-order horizontal sum.
inline double sum8(const simd8& v) noexcept {
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}

}  // namespace detail

class FourierWind {
 public:
  // Modes per plane-slice: the unit of parallel work and of the fixed-order
  // reduction. Independent of the thread count by construction.
  static constexpr int planes_per_slice = 2;

  explicit FourierWind(const WindParams& params) : params_((params.validate(), params)) {
    lattice_ = ModeLattice(params_.n);
    spectrum_ = KolmogorovSpectrum(lattice_, params_);
    box_ = params_.scales.length_to_nd(params_.box_size);
    const std::size_t size = lattice_.size();
    n2_.assign(size, 0);
    for (int c = 0; c < 3; ++c) {
      re_[c].assign(size, 0.0);
      im_[c].assign(size, 0.0);
    }
    const int k = lattice_.kmax();
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx)
          if (lattice_.live(nx, ny, nz))
            n2_[lattice_.index(nx, ny, nz)] =
                static_cast<std::uint32_t>(nx * nx + ny * ny + nz * nz);
    draw_stationary();
  }

  // ---- WindField interface (non-dimensional) ----

  // Wind at x (any point; the field is periodic), at the current time.
  [[nodiscard]] Vec3 velocity(const Vec3& x) const {
    Vec3 out;
    evaluate(std::span<const Vec3>(&x, 1), std::span<Vec3>(&out, 1));
    return out;
  }

  // Winds at many points; reads the modes once per tile of points.
  void velocities(std::span<const Vec3> points, std::span<Vec3> out) const {
    if (out.size() != points.size())
      detail::throw_invalid("FourierWind::velocities out.size()", out.size(),
                            "equal to points.size() = " + detail::to_text(points.size()));
    evaluate(points, out);
  }

  // Wind and spatial Jacobian at x (jet.dx = d w / d x, ...); jet(x).wind is
  // bit-identical to velocity(x). Costs about as much as velocities() of four
  // points.
  [[nodiscard]] WindJet jet(const Vec3& x) const {
    WindJet out;
    evaluate_jets(std::span<const Vec3>(&x, 1), std::span<WindJet>(&out, 1));
    return out;
  }

  // Jets at many points; out[i] equals jet(points[i]) bit for bit.
  void jets(std::span<const Vec3> points, std::span<WindJet> out) const {
    if (out.size() != points.size())
      detail::throw_invalid("FourierWind::jets out.size()", out.size(),
                            "equal to points.size() = " + detail::to_text(points.size()));
    evaluate_jets(points, out);
  }

  // Advances every mode over dt by params().update (wind/fourier_wind/
  // transition.hpp): the exact Ornstein-Uhlenbeck transition (the default,
  // valid for any dt > 0) or the Euler-Maruyama step (dt below the shortest
  // mode time scale, else this throws and changes nothing). Noise for step s
  // is keyed by (seed, s, mode), the same for both updates.
  void advance(double dt) {
    detail::require_positive(dt, "FourierWind::advance dt");
    if (!params_.is_frozen() && dt != transition_.dt())
      transition_.build(spectrum_, dt, params_.update);
    ++steps_;
    time_ += dt;
    if (params_.is_frozen()) return;
    const CounterRng rng(params_.seed, RngDomain::wind_update);
    const int slices = slice_count();
    const std::uint64_t step = steps_;
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (parallel_ok() && lattice_.size() >= parallel_min_modes)
#endif
    for (int s = 0; s < slices; ++s) {
      const auto [begin, end] = slice_range(s);
      transition_.apply(rng, step, n2_, re_, im_, begin * plane_size(), end * plane_size());
    }
  }

  // Multiplies every mode with |n|^2 = q by factor[q] (one real factor per
  // shell, e.g. exp(-s / tau_q) for the conditional mean s ahead). The time
  // and step count are unchanged. factor.size() must exceed the largest |n|^2.
  void scale_modes(std::span<const double> factor) {
    const auto need = static_cast<std::size_t>(spectrum_.max_n2()) + 1;
    if (factor.size() < need)
      detail::throw_invalid("FourierWind::scale_modes factor.size()", factor.size(),
                            ">= max |n|^2 + 1 = " + detail::to_text(need));
    const std::size_t size = n2_.size();
    for (int c = 0; c < 3; ++c)
      for (std::size_t m = 0; m < size; ++m) {
        const double f = factor[n2_[m]];
        re_[c][m] *= f;
        im_[c][m] *= f;
      }
  }

  // Current time (non-dimensional) and number of advance() calls so far.
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }

  // ---- the modes ----

  [[nodiscard]] const WindParams& params() const noexcept { return params_; }
  [[nodiscard]] const Scales& scales() const noexcept { return params_.scales; }
  [[nodiscard]] const ModeLattice& lattice() const noexcept { return lattice_; }
  [[nodiscard]] const KolmogorovSpectrum& spectrum() const noexcept { return spectrum_; }
  // Box edge L = B / l_c (non-dimensional).
  [[nodiscard]] double box_length() const noexcept { return box_; }
  [[nodiscard]] int n() const noexcept { return params_.n; }

  // Coefficient c_{i,n} for any lattice vector (uses c_{-n} = conj(c_n));
  // zero outside the kept lattice, at n = 0, and on the Nyquist planes.
  [[nodiscard]] std::complex<double> coefficient(int component, int nx, int ny, int nz) const {
    detail::require(component >= 0 && component < 3, "FourierWind::coefficient component",
                    component, "0, 1 or 2");
    // Outside the lattice (and no negation of INT_MIN below).
    const int n = params_.n;
    if (nx < -n || nx > n || ny < -n || ny > n || nz < -n || nz > n) return {0.0, 0.0};
    bool conjugate = false;
    if (nz < 0 || (nz == 0 && (ny < 0 || (ny == 0 && nx < 0)))) {
      nx = -nx;
      ny = -ny;
      nz = -nz;
      conjugate = true;
    }
    if (!lattice_.live(nx, ny, nz)) return {0.0, 0.0};
    const std::size_t i = lattice_.index(nx, ny, nz);
    return {re_[component][i], conjugate ? -im_[component][i] : im_[component][i]};
  }
  // P_n = E|c_n|^2 and tau_n of lattice vector n (non-dimensional); |n|^2
  // in 64 bits, so any ints are a vector outside the lattice.
  [[nodiscard]] double mode_variance(int nx, int ny, int nz) const noexcept {
    const std::uint64_t q = squared_norm(nx, ny, nz);
    return q <= static_cast<std::uint64_t>(spectrum_.max_n2())
               ? spectrum_.variance(static_cast<int>(q))
               : 0.0;
  }
  [[nodiscard]] double mode_time_scale(int nx, int ny, int nz) const noexcept {
    const auto top = static_cast<std::uint64_t>(spectrum_.max_n2());
    return spectrum_.time_scale(static_cast<int>(std::min(squared_norm(nx, ny, nz), top)));
  }

  // Raw half-spectrum storage (layout of ModeLattice) for transforms.
  [[nodiscard]] std::span<const double> real_part(int component) const noexcept {
    return re_[component];
  }
  [[nodiscard]] std::span<const double> imag_part(int component) const noexcept {
    return im_[component];
  }
  // |n|^2 of each stored entry (0 for dead entries).
  [[nodiscard]] std::span<const std::uint32_t> squared_index() const noexcept { return n2_; }

 private:
  // nx^2 + ny^2 + nz^2 without overflow (at most 3 * 2^62).
  static std::uint64_t squared_norm(int nx, int ny, int nz) noexcept {
    const auto sq = [](int v) {
      const auto a = static_cast<std::uint64_t>(v < 0 ? -static_cast<std::int64_t>(v) : v);
      return a * a;
    };
    return sq(nx) + sq(ny) + sq(nz);
  }

  static constexpr int tile = 8;         // points per tile of phases
  static constexpr int super_tile = 32;  // points per pass: phases + a mode slice stay in L2
  // A jet is four pseudo-points (wind, d/dx, d/dy, d/dz) of one point.
  static constexpr int jet_slots = detail::TilePhases::jet_slots;
  static constexpr int jet_points_per_pass = super_tile / jet_slots;
  // Mode-point products below which evaluation runs on the calling thread.
  static constexpr std::size_t parallel_min_work = std::size_t{1} << 20;
  // Stored modes below which the OU update and the initial draw run on the
  // calling thread (N = 32 and below: forking costs more than the work).
  static constexpr std::size_t parallel_min_modes = std::size_t{1} << 15;

  [[nodiscard]] static bool parallel_ok() noexcept {
#if defined(_OPENMP)
    return omp_get_max_threads() > 1 && !omp_in_parallel();
#else
    return false;
#endif
  }
  [[nodiscard]] int slice_count() const noexcept {
    return (lattice_.planes() + planes_per_slice - 1) / planes_per_slice;
  }
  [[nodiscard]] std::pair<int, int> slice_range(int s) const noexcept {
    return {s * planes_per_slice, std::min(lattice_.planes(), (s + 1) * planes_per_slice)};
  }
  [[nodiscard]] std::size_t plane_size() const noexcept {
    return static_cast<std::size_t>(lattice_.row()) * lattice_.rows();
  }

  // Stationary draw: c = a + i b with a, b ~ N(0, P_n / 2).
  void draw_stationary() {
    const CounterRng rng(params_.seed, RngDomain::wind_initial);
    const int slices = slice_count();
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (parallel_ok() && lattice_.size() >= parallel_min_modes)
#endif
    for (int s = 0; s < slices; ++s) {
      const auto [begin, end] = slice_range(s);
      const std::size_t first = begin * plane_size();
      const std::size_t last = end * plane_size();
      std::array<double, 6 * 64> xi;
      for (std::size_t m0 = first; m0 < last; m0 += 64) {
        const std::size_t m1 = std::min(last, m0 + 64);
        rng.normals(6 * m0, std::span<double>(xi.data(), 6 * (m1 - m0)), 0);
        for (std::size_t m = m0; m < m1; ++m) {
          const double amp = std::sqrt(0.5 * spectrum_.variance(static_cast<int>(n2_[m])));
          const double* z = &xi[6 * (m - m0)];
          for (int c = 0; c < 3; ++c) {
            re_[c][m] = amp * z[2 * c];
            im_[c][m] = amp * z[2 * c + 1];
          }
        }
      }
    }
  }

  // Phases of the points of one pass (wind/fourier_wind/phases.hpp).
  using TilePhases = detail::TilePhases;
  struct Scratch {
    TilePhases phases;
    std::vector<double> partial;
  };
  // Per-thread scratch shared by evaluate() and evaluate_jets(), reused across
  // calls: no allocation once warm.
  [[nodiscard]] static Scratch& thread_scratch() noexcept {
    static thread_local Scratch scratch;
    return scratch;
  }

  void evaluate(std::span<const Vec3> points, std::span<Vec3> out) const {
    const std::size_t count = points.size();
    if (count == 0) return;
    const int slices = slice_count();
    Scratch& scratch = thread_scratch();
    std::vector<double>& partial = scratch.partial;  // [slice][point][3]
    TilePhases& ph = scratch.phases;
    for (std::size_t p0 = 0; p0 < count; p0 += super_tile) {
      const std::size_t pn = std::min<std::size_t>(super_tile, count - p0);
      const std::size_t tiles = (pn + tile - 1) / tile;
      partial.assign(static_cast<std::size_t>(slices) * pn * 3, 0.0);
      ph.points(lattice_, box_, points.subspan(p0, pn), tiles * tile);
      // Fork only when the work (mode-point products) dwarfs the
      // fork-join cost: a single N = 64 point (129k modes) stays serial.
      const bool fork = parallel_ok() && pn * lattice_.size() >= parallel_min_work;
      (void)fork;  // unused without OpenMP
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (fork)
#endif
      for (int s = 0; s < slices; ++s) {
        const auto [zb, ze] = slice_range(s);
        for (std::size_t t = 0; t < tiles; ++t) {
          double acc[tile][3];
          const std::size_t valid = std::min<std::size_t>(tile, pn - t * tile);
          sum_tile(ph, t, valid, zb, ze, acc);
          for (int g = 0; g < tile; ++g) {
            const std::size_t p = t * tile + g;
            if (p >= pn) break;
            for (int c = 0; c < 3; ++c) partial[(s * pn + p) * 3 + c] = acc[g][c];
          }
        }
      }
      for (std::size_t p = 0; p < pn; ++p) {
        double w[3] = {0.0, 0.0, 0.0};
        for (int s = 0; s < slices; ++s)
          for (int c = 0; c < 3; ++c) w[c] += partial[(s * pn + p) * 3 + c];
        out[p0 + p] = Vec3{2.0 * w[0], 2.0 * w[1], 2.0 * w[2]};
      }
    }
  }

  // Jets: every point is four pseudo-points summed by sum_points<4>, with the
  // slice partials reduced in slice order exactly as evaluate() does, so the
  // wind slot reproduces velocity() bit for bit, for any thread count.
  void evaluate_jets(std::span<const Vec3> points, std::span<WindJet> out) const {
    const std::size_t count = points.size();
    if (count == 0) return;
    const int slices = slice_count();
    Scratch& scratch = thread_scratch();
    std::vector<double>& partial = scratch.partial;  // [slice][slot][3]
    TilePhases& ph = scratch.phases;
    for (std::size_t p0 = 0; p0 < count; p0 += jet_points_per_pass) {
      const std::size_t pn = std::min<std::size_t>(jet_points_per_pass, count - p0);
      const std::size_t slots = pn * jet_slots;
      partial.assign(static_cast<std::size_t>(slices) * slots * 3, 0.0);
      ph.jets(lattice_, box_, points.subspan(p0, pn));
      const bool fork = parallel_ok() && slots * lattice_.size() >= parallel_min_work;
      (void)fork;  // unused without OpenMP
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (fork)
#endif
      for (int s = 0; s < slices; ++s) {
        const auto [zb, ze] = slice_range(s);
        for (std::size_t p = 0; p < pn; ++p) {
          double acc[jet_slots][3];
          sum_points<jet_slots>(ph, p * jet_slots, zb, ze, acc);
          for (int j = 0; j < jet_slots; ++j)
            for (int c = 0; c < 3; ++c) partial[(s * slots + p * jet_slots + j) * 3 + c] = acc[j][c];
        }
      }
      for (std::size_t p = 0; p < pn; ++p) {
        Vec3 v[jet_slots];
        for (int j = 0; j < jet_slots; ++j) {
          const std::size_t slot = p * jet_slots + j;
          double w[3] = {0.0, 0.0, 0.0};
          for (int s = 0; s < slices; ++s)
            for (int c = 0; c < 3; ++c) w[c] += partial[(s * slots + slot) * 3 + c];
          v[j] = Vec3{2.0 * w[0], 2.0 * w[1], 2.0 * w[2]};
        }
        out[p0 + p] = WindJet{v[0], v[1], v[2], v[3]};
      }
    }
  }

  // Sum over planes [zb, ze) of Re(c_n e^{i k.x}) for G points (slots
  // first..first+G-1). Along a row the modes are processed eight at a time;
  // each point and component keeps eight partial sums (one per lane) in
  // registers for the whole slice, added in a fixed order at the end, so the
  // result does not depend on the compiler's freedom to reassociate.
  template <int G>
  void sum_points(const TilePhases& ph, std::size_t first, int zb, int ze,
                  double (*acc)[3]) const {
    using detail::simd8;
    const int row = lattice_.row(), rows = lattice_.rows();
    const int zstride = 2 * lattice_.kmax() + 1;
    const int k = lattice_.kmax();
    simd8 s[G][3];
    for (int g = 0; g < G; ++g)
      for (int c = 0; c < 3; ++c) s[g][c] = simd8{} ;
    const double* xr[G];
    const double* xi[G];
    for (int g = 0; g < G; ++g) {
      xr[g] = &ph.xr[(first + g) * row];
      xi[g] = &ph.xi[(first + g) * row];
    }
    for (int z = zb; z < ze; ++z) {
      for (int y = lattice_.first_live_row(z); y < rows; ++y) {
        const std::size_t off = (static_cast<std::size_t>(z) * rows + y) * row;
        const double* c0r = re_[0].data() + off;
        const double* c0i = im_[0].data() + off;
        const double* c1r = re_[1].data() + off;
        const double* c1i = im_[1].data() + off;
        const double* c2r = re_[2].data() + off;
        const double* c2i = im_[2].data() + off;
        double yzr[G], yzi[G];
        for (int g = 0; g < G; ++g) {
          const std::size_t slot = first + g;
          const double zr = ph.zr[slot * zstride + k + z], zi = ph.zi[slot * zstride + k + z];
          const double yr0 = ph.yr[slot * rows + y], yi0 = ph.yi[slot * rows + y];
          yzr[g] = yr0 * zr - yi0 * zi;
          yzi[g] = yr0 * zi + yi0 * zr;
        }
        for (int x = 0; x < row; x += 8) {
          simd8 a0, b0, a1, b1, a2, b2;
          detail::load8(a0, c0r + x);
          detail::load8(b0, c0i + x);
          detail::load8(a1, c1r + x);
          detail::load8(b1, c1i + x);
          detail::load8(a2, c2r + x);
          detail::load8(b2, c2i + x);
          for (int g = 0; g < G; ++g) {
            simd8 pxr, pxi;
            detail::load8(pxr, xr[g] + x);
            detail::load8(pxi, xi[g] + x);
            const simd8 pr = pxr * yzr[g] - pxi * yzi[g];
            const simd8 pi = pxr * yzi[g] + pxi * yzr[g];
            s[g][0] += a0 * pr - b0 * pi;
            s[g][1] += a1 * pr - b1 * pi;
            s[g][2] += a2 * pr - b2 * pi;
          }
        }
      }
    }
    for (int g = 0; g < G; ++g)
      for (int c = 0; c < 3; ++c) acc[g][c] = detail::sum8(s[g][c]);
  }

  // Dispatch a tile of up to `tile` points to register-blocked kernels.
  void sum_tile(const TilePhases& ph, std::size_t t, std::size_t valid, int zb, int ze,
                double (&acc)[tile][3]) const {
    std::size_t g = 0;
    for (; g + 4 <= valid; g += 4) sum_points<4>(ph, t * tile + g, zb, ze, acc + g);
    for (; g + 2 <= valid; g += 2) sum_points<2>(ph, t * tile + g, zb, ze, acc + g);
    for (; g < valid; ++g) sum_points<1>(ph, t * tile + g, zb, ze, acc + g);
  }

  WindParams params_;
  ModeLattice lattice_;
  KolmogorovSpectrum spectrum_;
  double box_ = 1.0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  std::vector<std::uint32_t> n2_;
  std::array<std::vector<double>, 3> re_, im_;
  detail::ModeTransition transition_;
};

static_assert(WindFieldWithJets<FourierWind>, "FourierWind must model WindFieldWithJets");

}  // namespace soaring
