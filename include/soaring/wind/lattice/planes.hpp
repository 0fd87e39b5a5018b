#pragma once
// LatticePlanes (docs/wind.md): the lattice of several scaled copies of a
// Fourier field in double precision, one x-plane at a time, for callers with
// their own storage layout.

#include <fftw3.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice/fftw.hpp"

namespace soaring {

namespace detail {

// Cached plans of LatticePlanes (cached and owned as every plan, fftw.hpp).
// x-pass: in-place backward c2c along x (length m, stride rows * zs) of the
// rows * zs lines of a compact [x][row][kz] buffer (rows = n - 1, zs = n / 2).
inline std::shared_ptr<const FftwPlan> x_pass_plan(int m, int n) {
  return cached_plan<FftwPlan>(std::pair<int, int>{m, n}, [&]() -> std::shared_ptr<const FftwPlan> {
    const int rows = n - 1, zs = n / 2;
    auto buf = fftw_doubles(2 * static_cast<std::size_t>(m) * rows * zs);
    auto* c = reinterpret_cast<fftw_complex*>(buf.get());
    const fftw_iodim dim{m, rows * zs, rows * zs};
    const fftw_iodim loops[2] = {{rows, zs, zs}, {zs, 1, 1}};
    fftw_plan p = fftw_plan_guru_dft(1, &dim, 2, loops, c, c, FFTW_BACKWARD, FFTW_ESTIMATE);
    auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
    return plan;
  });
}

// y-pass: in-place backward c2c along y (length m, stride m/2 + 1) of the
// first zs columns of an m x (m/2 + 1) complex plane.
inline std::shared_ptr<const FftwPlan> y_pass_plan(int m, int zs) {
  return cached_plan<FftwPlan>(std::pair<int, int>{m, zs}, [&]() -> std::shared_ptr<const FftwPlan> {
    const int half = m / 2 + 1;
    auto buf = fftw_doubles(2 * static_cast<std::size_t>(m) * half);
    auto* c = reinterpret_cast<fftw_complex*>(buf.get());
    const fftw_iodim dim{m, half, half};
    const fftw_iodim loop{zs, 1, 1};
    fftw_plan p = fftw_plan_guru_dft(1, &dim, 1, &loop, c, c, FFTW_BACKWARD, FFTW_ESTIMATE);
    auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
    return plan;
  });
}

// z-pass: c2r along z of the m rows of an m x (m/2 + 1) complex plane into an
// m x m real plane (destroys its input). FFTW_UNALIGNED: the output is the
// caller's buffer, of any alignment.
inline std::shared_ptr<const FftwPlan> z_pass_plan(int m) {
  return cached_plan<FftwPlan>(m, [&]() -> std::shared_ptr<const FftwPlan> {
    const int half = m / 2 + 1;
    auto in = fftw_doubles(2 * static_cast<std::size_t>(m) * half);
    auto out = fftw_doubles(static_cast<std::size_t>(m) * m);
    const fftw_iodim dim{m, 1, 1};
    const fftw_iodim loop{m, half, m};
    fftw_plan p = fftw_plan_guru_dft_c2r(1, &dim, 1, &loop, reinterpret_cast<fftw_complex*>(in.get()),
                                         out.get(), FFTW_ESTIMATE | FFTW_UNALIGNED);
    auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
    return plan;
  });
}

}  // namespace detail

// The (oversample N)^3 lattice of several scaled copies ("sources") of a
// Fourier field, produced one x-plane at a time: for callers that store the
// values in their own layout (FullInformation interleaves time nodes) and
// would otherwise transform into a full M^3 grid and copy it.
//
// A zero-padded 3-D c2r transform done as its 1-D passes, skipping the zero
// lines of the padded input: load() fills a compact [x][ny][nz] half
// spectrum (only the N - 1 live rows ny and N / 2 planes nz are stored) and
// transforms it along x in place; plane(i) copies plane x = i into a padded
// [y][z] half spectrum and finishes the transform there. With oversampling
// most lines of the padded input are zero, so skipping them saves most of
// the x- and y-pass work of the full 3-D plan (docs/benchmarks.md). Plans are
// FFTW_ESTIMATE, chosen deterministically, so results are reproducible from
// run to run. Values equal LatticeTransform's to rounding
// (tests/test_full_information.cpp).
//
// Threads: load() of different (source, component) pairs and plane() calls
// (each with its own PlaneScratch) may run concurrently; plane() after all
// the load()s it reads.
class LatticePlanes {
 public:
  // Per-thread buffer of plane().
  class PlaneScratch {
   public:
    PlaneScratch() = default;

   private:
    friend class LatticePlanes;
    explicit PlaneScratch(int m)
        : in_(detail::fftw_doubles(2 * static_cast<std::size_t>(m) * (m / 2 + 1))), m_(m) {}
    detail::FftwDoubleBuffer in_;
    int m_ = 0;
  };

  LatticePlanes() = default;
  // `sources` scaled copies of an N-mode field on (oversample N)^3 points.
  LatticePlanes(int n, int oversample, int sources) : n_(n), sources_(sources) {
    detail::require(n >= 4 && n % 2 == 0, "LatticePlanes n", n, "an even integer >= 4");
    detail::require(oversample >= 1 && oversample <= 4, "LatticePlanes oversample", oversample,
                    "1, 2, 3 or 4");
    detail::require(sources >= 1, "LatticePlanes sources", sources, "an integer >= 1");
    m_ = n * oversample;
    rows_ = n - 1;
    zs_ = n / 2;
    spectra_.reserve(static_cast<std::size_t>(3 * sources));
    for (int i = 0; i < 3 * sources; ++i) spectra_.push_back(detail::fftw_doubles(2 * compact()));
    x_plan_ = detail::x_pass_plan(m_, n_);
    y_plan_ = detail::y_pass_plan(m_, zs_);
    z_plan_ = detail::z_pass_plan(m_);
  }

  [[nodiscard]] int grid_size() const noexcept { return m_; }
  [[nodiscard]] int sources() const noexcept { return sources_; }
  // Bytes held (the compact spectra: 3 sources (N - 1) (N / 2) M complex).
  [[nodiscard]] std::size_t bytes() const noexcept {
    return spectra_.size() * 2 * compact() * sizeof(double);
  }
  [[nodiscard]] PlaneScratch make_scratch() const { return PlaneScratch(m_); }

  // Source `source`, component `component` := the wind's modes, each times
  // factor[|n|^2] (an empty span: unscaled), transformed along x. The wind
  // is anything with FourierWind's mode accessors (lattice(), n(),
  // real_part(), imag_part(), squared_index()).
  template <class Wind>
  void load(int source, int component, const Wind& wind, std::span<const double> factor = {}) {
    detail::require(source >= 0 && source < sources_, "LatticePlanes::load source", source,
                    "in [0, sources())");
    detail::require(component >= 0 && component < 3, "LatticePlanes::load component",
                    component, "0, 1 or 2");
    if (wind.n() != n_)
      detail::throw_invalid("LatticePlanes::load wind n", wind.n(),
                            "equal to the planes' n = " + detail::to_text(n_));
    const auto& lat = wind.lattice();
    if (!factor.empty() && factor.size() < static_cast<std::size_t>(lat.max_n2()) + 1)
      detail::throw_invalid("LatticePlanes::load factor.size()", factor.size(),
                            ">= max |n|^2 + 1, or 0");
    double* buf = spectra_[static_cast<std::size_t>(3 * source + component)].get();
    std::fill(buf, buf + 2 * compact(), 0.0);  // the x-pass left every line full
    const auto re = wind.real_part(component);
    const auto im = wind.imag_part(component);
    const auto n2 = wind.squared_index();
    const int k = lat.kmax();
    const auto slot = [&](int nx, int ny, int nz) {
      const int ix = nx < 0 ? nx + m_ : nx;
      return 2 * ((static_cast<std::size_t>(ix) * rows_ + (ny + k)) * zs_ + nz);
    };
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t src = lat.index(nx, ny, nz);
          const double f = factor.empty() ? 1.0 : factor[n2[src]];
          const double a = f * re[src], b = f * im[src];
          const std::size_t dst = slot(nx, ny, nz);
          buf[dst] = a;
          buf[dst + 1] = b;
          if (nz == 0) {  // the c2c passes need both halves of the nz = 0 plane
            const std::size_t mirror = slot(-nx, -ny, 0);
            buf[mirror] = a;
            buf[mirror + 1] = -b;
          }
        }
    auto* c = reinterpret_cast<fftw_complex*>(buf);
    fftw_execute_dft(x_plan_->get(), c, c);
  }

  // Component `component` of source `source` on the plane x = i h:
  // out[j * M + l] = value at (i h, j h, l h), out.size() >= M^2.
  void plane(int source, int component, int i, PlaneScratch& scratch,
             std::span<double> out) const {
    if (scratch.m_ != m_) scratch = make_scratch();
    if (out.size() < static_cast<std::size_t>(m_) * m_)
      detail::throw_invalid("LatticePlanes::plane out.size()", out.size(), ">= M^2");
    const double* src = spectra_[static_cast<std::size_t>(3 * source + component)].get() +
                        2 * static_cast<std::size_t>(i) * rows_ * zs_;
    double* in = scratch.in_.get();
    const int half = m_ / 2 + 1;
    const int k = n_ / 2 - 1;
    std::fill(in, in + 2 * static_cast<std::size_t>(m_) * half, 0.0);
    for (int r = 0; r < rows_; ++r) {
      const int y = r - k < 0 ? r - k + m_ : r - k;
      std::copy(src + 2 * r * zs_, src + 2 * (r + 1) * zs_, in + 2 * static_cast<std::size_t>(y) * half);
    }
    auto* c = reinterpret_cast<fftw_complex*>(in);
    fftw_execute_dft(y_plan_->get(), c, c);
    fftw_execute_dft_c2r(z_plan_->get(), c, out.data());
  }

 private:
  [[nodiscard]] std::size_t compact() const noexcept {
    return static_cast<std::size_t>(m_) * rows_ * zs_;
  }

  int n_ = 0, m_ = 0, rows_ = 0, zs_ = 0, sources_ = 0;
  std::vector<detail::FftwDoubleBuffer> spectra_;  // [source][component]
  std::shared_ptr<const detail::FftwPlan> x_plan_, y_plan_, z_plan_;
};

}  // namespace soaring
