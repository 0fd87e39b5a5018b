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

#include <algorithm>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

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

namespace detail {

// Cached plans of LatticePlanes (same mutex and lifetime rules as c2r_plan).
// x-pass: in-place backward c2c along x (length m, stride rows * zs) of the
// rows * zs lines of a compact [x][row][kz] buffer (rows = n - 1, zs = n / 2).
inline std::shared_ptr<const FftwPlan> x_pass_plan(int m, int n) {
  std::mutex& mutex = fftw_planner_mutex();
  static std::map<std::pair<int, int>, std::shared_ptr<const FftwPlan>> cache;
  const std::unique_lock<std::mutex> lock(mutex);
  auto it = cache.find({m, n});
  if (it != cache.end()) return it->second;
  const int rows = n - 1, zs = n / 2;
  auto buf = fftw_doubles(2 * static_cast<std::size_t>(m) * rows * zs);
  auto* c = reinterpret_cast<fftw_complex*>(buf.get());
  const fftw_iodim dim{m, rows * zs, rows * zs};
  const fftw_iodim loops[2] = {{rows, zs, zs}, {zs, 1, 1}};
  fftw_plan p = fftw_plan_guru_dft(1, &dim, 2, loops, c, c, FFTW_BACKWARD, FFTW_ESTIMATE);
  auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
  cache.emplace(std::pair<int, int>{m, n}, plan);
  return plan;
}

// y-pass: in-place backward c2c along y (length m, stride m/2 + 1) of the
// first zs columns of an m x (m/2 + 1) complex plane.
inline std::shared_ptr<const FftwPlan> y_pass_plan(int m, int zs) {
  std::mutex& mutex = fftw_planner_mutex();
  static std::map<std::pair<int, int>, std::shared_ptr<const FftwPlan>> cache;
  const std::unique_lock<std::mutex> lock(mutex);
  auto it = cache.find({m, zs});
  if (it != cache.end()) return it->second;
  const int half = m / 2 + 1;
  auto buf = fftw_doubles(2 * static_cast<std::size_t>(m) * half);
  auto* c = reinterpret_cast<fftw_complex*>(buf.get());
  const fftw_iodim dim{m, half, half};
  const fftw_iodim loop{zs, 1, 1};
  fftw_plan p = fftw_plan_guru_dft(1, &dim, 1, &loop, c, c, FFTW_BACKWARD, FFTW_ESTIMATE);
  auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
  cache.emplace(std::pair<int, int>{m, zs}, plan);
  return plan;
}

// z-pass: c2r along z of the m rows of an m x (m/2 + 1) complex plane into an
// m x m real plane (destroys its input). FFTW_UNALIGNED: the output is the
// caller's buffer, of any alignment.
inline std::shared_ptr<const FftwPlan> z_pass_plan(int m) {
  std::mutex& mutex = fftw_planner_mutex();
  static std::map<int, std::shared_ptr<const FftwPlan>> cache;
  const std::unique_lock<std::mutex> lock(mutex);
  auto it = cache.find(m);
  if (it != cache.end()) return it->second;
  const int half = m / 2 + 1;
  auto in = fftw_doubles(2 * static_cast<std::size_t>(m) * half);
  auto out = fftw_doubles(static_cast<std::size_t>(m) * m);
  const fftw_iodim dim{m, 1, 1};
  const fftw_iodim loop{m, half, m};
  fftw_plan p = fftw_plan_guru_dft_c2r(1, &dim, 1, &loop, reinterpret_cast<fftw_complex*>(in.get()),
                                       out.get(), FFTW_ESTIMATE | FFTW_UNALIGNED);
  auto plan = std::make_shared<const FftwPlan>(p, FftwPlan::adopt_lock_tag{});
  cache.emplace(m, plan);
  return plan;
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
// [y][z] half spectrum and finishes the transform there. For M = 128 (N = 64)
// this is ~7 ms per component instead of ~16 ms for the full 3-D plan
// (FFTW_ESTIMATE plans, chosen deterministically, so results are
// reproducible from run to run). Values equal LatticeTransform's to rounding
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
