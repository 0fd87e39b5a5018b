#pragma once
// LatticeTransform (docs/wind.md): a FourierWind's three components on the
// (oversample N)^3 grid as one GridField, by the zero-padded 3-D c2r done as
// its three 1-D passes that skip the zero lines (LatticeMethod::pruned), or
// by FFTW's full 3-D plan (LatticeMethod::full_plan, a reference).

#include <fftw3.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <utility>

#include "soaring/core/errors.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice/fftw.hpp"

namespace soaring {

namespace detail {

// Three out-of-place c2r transforms of size m^3 (howmany = 3) on buffers
// from fftw_malloc (SIMD-aligned), so one plan serves every such buffer pair.
inline std::shared_ptr<const FftwPlan> c2r_plan(int m) {
  return cached_plan<FftwPlan>(m, [&]() -> std::shared_ptr<const FftwPlan> {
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
    return plan;
  });
}

// The three 1-D passes of LatticeTransform's pruned zero-padded c2r, for an
// N-mode field on M points (zs = N / 2 planes kz = 0 .. N/2 - 1, N rows ky in
// FFT order, the row ky = -N/2 empty):
//   x: out-of-place backward c2c along x of the N zs lines of a
//      [x (M)][ky (N)][kz (zs)] buffer (x stride x_pass_stride(N zs)) into
//      one of the same shape;
//   y: out-of-place backward c2c along y of the zs columns of a
//      [y (M)][kz (zs)] plane into the first zs columns of a
//      [y (M)][kz (M/2 + 1)] plane;
//   z: c2r along z of that plane's M rows into an [y][z] real plane, input
//      preserved, so the columns zs .. M/2 stay zero from construction on.
struct PrunedC2rPlans {
  std::shared_ptr<const FftwPlan> x, y, z;
};

inline std::shared_ptr<const PrunedC2rPlans> pruned_c2r_plans(int m, int n) {
  return cached_plan<PrunedC2rPlans>(std::pair<int, int>{m, n}, [&]() -> std::shared_ptr<const PrunedC2rPlans> {
    const int zs = n / 2, half = m / 2 + 1;
    const std::size_t lines = static_cast<std::size_t>(n) * zs, xs = x_pass_stride(lines);
    auto xin = fftw_doubles(2 * m * xs), xout = fftw_doubles(2 * m * xs);
    auto yin = fftw_doubles(2 * static_cast<std::size_t>(m) * zs);
    auto work = fftw_doubles(2 * static_cast<std::size_t>(m) * half);
    auto real = fftw_doubles(static_cast<std::size_t>(m) * m);
    const auto cplx = [](const FftwDoubleBuffer& b) { return reinterpret_cast<fftw_complex*>(b.get()); };
    auto plans = std::make_shared<PrunedC2rPlans>();
    {
      const int l = static_cast<int>(lines), st = static_cast<int>(xs);
      const fftw_iodim dim{m, st, st};
      const fftw_iodim loop{l, 1, 1};
      plans->x = std::make_shared<const FftwPlan>(
          fftw_plan_guru_dft(1, &dim, 1, &loop, cplx(xin), cplx(xout), FFTW_BACKWARD, FFTW_ESTIMATE),
          FftwPlan::adopt_lock_tag{});
    }
    {
      const fftw_iodim dim{m, zs, half};
      const fftw_iodim loop{zs, 1, 1};
      plans->y = std::make_shared<const FftwPlan>(
          fftw_plan_guru_dft(1, &dim, 1, &loop, cplx(yin), cplx(work), FFTW_BACKWARD, FFTW_ESTIMATE),
          FftwPlan::adopt_lock_tag{});
    }
    {
      const fftw_iodim dim{m, 1, 1};
      const fftw_iodim loop{m, half, m};
      plans->z = std::make_shared<const FftwPlan>(
          fftw_plan_guru_dft_c2r(1, &dim, 1, &loop, cplx(work), real.get(),
                                 FFTW_ESTIMATE | FFTW_PRESERVE_INPUT),
          FftwPlan::adopt_lock_tag{});
    }
    return plans;
  });
}

}  // namespace detail

// How LatticeTransform computes the lattice. Both give the direct mode sum to
// rounding (tests/test_lattice.cpp).
enum class LatticeMethod {
  // The 1-D passes of the zero-padded transform, skipping its zero lines, one
  // component and one x-plane at a time (small buffers, written straight
  // into the GridField).
  pruned,
  // FFTW's 3-D c2r plan of the full padded half spectrum of all three
  // components (the earlier path; a reference for tests and benchmarks).
  full_plan,
};

class LatticeTransform {
 public:
  // Grid of (oversample * N)^3 points for an N-mode field.
  explicit LatticeTransform(int n, int oversample = 1,
                            LatticeMethod method = LatticeMethod::pruned)
      : n_(n), oversample_(oversample), method_(method) {
    detail::require(n >= 4 && n % 2 == 0, "LatticeTransform n", n, "an even integer >= 4");
    detail::require(oversample >= 1 && oversample <= 4, "LatticeTransform oversample",
                    oversample, "1, 2, 3 or 4");
    detail::require(method == LatticeMethod::pruned || method == LatticeMethod::full_plan,
                    "LatticeTransform method", static_cast<int>(method),
                    "LatticeMethod::pruned or LatticeMethod::full_plan");
    m_ = n * oversample;
    if (method_ == LatticeMethod::full_plan) {
      complex_count_ = static_cast<std::size_t>(m_) * m_ * (m_ / 2 + 1);
      in_ = detail::fftw_doubles(2 * 3 * complex_count_);
      plan_ = detail::c2r_plan(m_);
    } else {
      const std::size_t zs = static_cast<std::size_t>(n_ / 2), half = m_ / 2 + 1;
      const std::size_t compact = m_ * detail::x_pass_stride(static_cast<std::size_t>(n_) * zs);
      // Zeroed once: fill_compact() writes only the live lines, the passes
      // never write their inputs, so the padding stays zero.
      xin_ = detail::fftw_doubles(2 * compact);
      xout_ = detail::fftw_doubles(2 * compact);
      yin_ = detail::fftw_doubles(2 * static_cast<std::size_t>(m_) * zs);
      work_ = detail::fftw_doubles(2 * static_cast<std::size_t>(m_) * half);
      std::fill(xin_.get(), xin_.get() + 2 * compact, 0.0);
      std::fill(yin_.get(), yin_.get() + 2 * static_cast<std::size_t>(m_) * zs, 0.0);
      std::fill(work_.get(), work_.get() + 2 * static_cast<std::size_t>(m_) * half, 0.0);
      pruned_ = detail::pruned_c2r_plans(m_, n_);
    }
  }

  [[nodiscard]] int grid_size() const noexcept { return m_; }
  [[nodiscard]] int oversample() const noexcept { return oversample_; }
  [[nodiscard]] LatticeMethod method() const noexcept { return method_; }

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
    if (method_ == LatticeMethod::full_plan) {
      fill_input(wind);
      fftw_execute_dft_c2r(plan_->get(), complex_in(), out.data());
      return;
    }
    const std::size_t mm = static_cast<std::size_t>(m_) * m_;
    const std::size_t zs = static_cast<std::size_t>(n_ / 2);
    const std::size_t plane = detail::x_pass_stride(static_cast<std::size_t>(n_) * zs);
    const std::size_t block = (n_ / 2) * zs;                      // rows ky >= 0 (or < 0)
    auto* xin = reinterpret_cast<fftw_complex*>(xin_.get());
    auto* xout = reinterpret_cast<fftw_complex*>(xout_.get());
    auto* yin = reinterpret_cast<fftw_complex*>(yin_.get());
    auto* work = reinterpret_cast<fftw_complex*>(work_.get());
    for (int c = 0; c < 3; ++c) {
      fill_compact(wind, c);
      fftw_execute_dft(pruned_->x->get(), xin, xout);
      double* dst = out.component(c).data();
      for (int i = 0; i < m_; ++i) {
        auto* src = xout + static_cast<std::size_t>(i) * plane;
        if (m_ == n_) {  // the plane is the y-pass input as it stands
          fftw_execute_dft(pruned_->y->get(), src, work);
        } else {
          // Rows ky = 0 .. N/2 - 1 to y = ky, rows ky = -N/2 .. -1 to y = M + ky.
          std::copy(src[0], src[0] + 2 * block, yin_.get());
          std::copy(src[block], src[block] + 2 * block,
                    yin_.get() + 2 * static_cast<std::size_t>(m_ - n_ / 2) * zs);
          fftw_execute_dft(pruned_->y->get(), yin, work);
        }
        fftw_execute_dft_c2r(pruned_->z->get(), work, dst + static_cast<std::size_t>(i) * mm);
      }
    }
  }

 private:
  fftw_complex* complex_in() noexcept { return reinterpret_cast<fftw_complex*>(in_.get()); }

  // Component c's half spectrum into xin_ ([kx][ky][kz], FFT order in kx and
  // ky): every slot of the live cube but (0, 0, 0), which stays zero.
  void fill_compact(const FourierWind& wind, int c) {
    double* in = xin_.get();
    const ModeLattice& lat = wind.lattice();
    const int k = lat.kmax(), n = n_, zs = n_ / 2;
    const std::size_t xs = detail::x_pass_stride(static_cast<std::size_t>(n) * zs);
    const auto slot = [&](int nx, int ny, int nz) {
      return 2 * (detail::fft_slot(nx, m_) * xs + detail::fft_slot(ny, n) * zs + nz);
    };
    const auto re = wind.real_part(c);
    const auto im = wind.imag_part(c);
    // Source order (nx fastest): the scattered writes cost less than scattered reads.
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t src = lat.index(nx, ny, nz);
          const std::size_t dst = slot(nx, ny, nz);
          in[dst] = re[src];
          in[dst + 1] = im[src];
          if (nz == 0) {  // the c2c passes need both halves of the nz = 0 plane
            const std::size_t mirror = slot(-nx, -ny, 0);
            in[mirror] = re[src];
            in[mirror + 1] = -im[src];
          }
        }
  }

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
  LatticeMethod method_ = LatticeMethod::pruned;
  // full_plan
  std::size_t complex_count_ = 0;
  detail::FftwDoubleBuffer in_;
  std::shared_ptr<const detail::FftwPlan> plan_;
  // pruned
  detail::FftwDoubleBuffer xin_, xout_, yin_, work_;
  std::shared_ptr<const detail::PrunedC2rPlans> pruned_;
};

}  // namespace soaring
