#pragma once
// The Fourier field on a lattice by FFTW complex-to-real transforms
// (SPEC section 3): one plan transforms all three components at once onto the
// N^3 grid or an oversampled (sN)^3 grid (zero padding). Lattice values equal
// the direct mode sum to rounding (tests/test_lattice.cpp).
//
// Plans are created once per grid size and cached process-wide; FFTW's
// planner is not thread-safe, so creation is serialised by a mutex, while
// execution (new-array interface) runs concurrently on separate buffers.

#include <fftw3.h>

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "soaring/core/errors.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/interpolation.hpp"

namespace soaring {

namespace detail {

inline std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

// RAII owner of an FFTW plan.
class FftwPlan {
 public:
  struct adopt_lock_tag {};
  // Takes ownership of a plan created while holding fftw_planner_mutex().
  FftwPlan(fftw_plan p, adopt_lock_tag) : plan_(p) {
    if (plan_ == nullptr) throw std::runtime_error("soaring: FFTW plan creation failed");
  }
  FftwPlan(const FftwPlan&) = delete;
  FftwPlan& operator=(const FftwPlan&) = delete;
  ~FftwPlan() {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan_);
  }
  [[nodiscard]] fftw_plan get() const noexcept { return plan_; }

 private:
  fftw_plan plan_;
};

// Three out-of-place c2r transforms of size m^3 (howmany = 3) on buffers
// from fftw_malloc (SIMD-aligned), so one plan serves every such buffer pair.
inline std::shared_ptr<const FftwPlan> c2r_plan(int m) {
  std::mutex& mutex = fftw_planner_mutex();  // constructed before (destroyed after) the cache
  static std::map<int, std::shared_ptr<const FftwPlan>> cache;
  const std::unique_lock<std::mutex> lock(mutex);
  auto it = cache.find(m);
  if (it != cache.end()) return it->second;
  const int dims[3] = {m, m, m};
  const int complex_dist = m * m * (m / 2 + 1);
  const int real_dist = m * m * m;
  // Planning buffers of the full size; FFTW_ESTIMATE does not touch them.
  auto in = fftw_doubles(2 * 3 * static_cast<std::size_t>(complex_dist));
  auto out = fftw_doubles(3 * static_cast<std::size_t>(real_dist));
  fftw_plan p = fftw_plan_many_dft_c2r(3, dims, 3, reinterpret_cast<fftw_complex*>(in.get()),
                                       nullptr, 1, complex_dist, out.get(), nullptr, 1,
                                       real_dist, FFTW_ESTIMATE);
  auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
  cache.emplace(m, plan);
  return plan;
}

}  // namespace detail

class LatticeTransform {
 public:
  // Grid of (oversample * N)^3 points for an N-mode field.
  explicit LatticeTransform(int n, int oversample = 1) : n_(n), oversample_(oversample) {
    detail::require(n >= 4 && n % 2 == 0, "LatticeTransform n", n, "an even integer >= 4");
    detail::require(oversample >= 1 && oversample <= 4, "LatticeTransform oversample",
                    oversample, "1, 2, 3 or 4");
    m_ = n * oversample;
    complex_count_ = static_cast<std::size_t>(m_) * m_ * (m_ / 2 + 1);
    in_ = detail::fftw_doubles(2 * 3 * complex_count_);
    plan_ = detail::c2r_plan(m_);
  }

  [[nodiscard]] int grid_size() const noexcept { return m_; }
  [[nodiscard]] int oversample() const noexcept { return oversample_; }

  // The field's current values on the grid.
  [[nodiscard]] GridField transform(const FourierWind& wind) {
    GridField out(m_, wind.box_length());
    transform(wind, out);
    return out;
  }

  // Overwrites `out` (which must be a grid of grid_size()^3 points).
  void transform(const FourierWind& wind, GridField& out) {
    if (wind.n() != n_)
      detail::throw_invalid("LatticeTransform: wind n", wind.n(),
                            "equal to the transform's n = " + detail::to_text(n_));
    if (out.m() != m_)
      detail::throw_invalid("LatticeTransform: output grid m", out.m(),
                            "equal to the transform's grid size " + detail::to_text(m_));
    fill_input(wind);
    fftw_execute_dft_c2r(plan_->get(), complex_in(), out.data());
  }

 private:
  fftw_complex* complex_in() noexcept { return reinterpret_cast<fftw_complex*>(in_.get()); }

  void fill_input(const FourierWind& wind) {
    double* in = in_.get();
    std::fill(in, in + 2 * 3 * complex_count_, 0.0);
    const ModeLattice& lat = wind.lattice();
    const int k = lat.kmax();
    const int half = m_ / 2 + 1;
    const auto slot = [&](int c, int nx, int ny, int nz) {
      const int ix = (nx + m_) % m_, iy = (ny + m_) % m_;
      return 2 * (c * complex_count_ + (static_cast<std::size_t>(ix) * m_ + iy) * half + nz);
    };
    for (int c = 0; c < 3; ++c) {
      const auto re = wind.real_part(c);
      const auto im = wind.imag_part(c);
      for (int nz = 0; nz <= k; ++nz)
        for (int ny = -k; ny <= k; ++ny)
          for (int nx = -k; nx <= k; ++nx) {
            if (!lat.live(nx, ny, nz)) continue;
            const std::size_t src = lat.index(nx, ny, nz);
            const std::size_t dst = slot(c, nx, ny, nz);
            in[dst] = re[src];
            in[dst + 1] = im[src];
            if (nz == 0) {  // FFTW reads both halves of the nz = 0 plane
              const std::size_t mirror = slot(c, -nx, -ny, 0);
              in[mirror] = re[src];
              in[mirror + 1] = -im[src];
            }
          }
    }
  }

  int n_ = 0, oversample_ = 1, m_ = 0;
  std::size_t complex_count_ = 0;
  detail::FftwDoubleBuffer in_;
  std::shared_ptr<const detail::FftwPlan> plan_;
};

}  // namespace soaring
