#pragma once
// The Fourier field on a lattice by FFTW transforms (docs/wind.md): all
// three components on the N^3 grid or an oversampled (sN)^3 grid (zero
// padding). Lattice values equal the direct mode sum to rounding
// (tests/test_lattice.cpp).
//
// LatticeTransform does the zero-padded 3-D c2r as its three 1-D passes and
// skips the zero lines of the padded input (LatticeMethod::pruned, the
// default), or runs FFTW's full 3-D plan (LatticeMethod::full_plan, the
// earlier path, kept as a reference). LatticePlanes (double) and
// LatticePairs (float, two real fields per complex transform) stream the
// lattice plane by plane for callers with their own storage layout.
//
// Every plan is made with FFTW_ESTIMATE: FFTW's heuristic choice depends only
// on the problem, not on timings, so the same plan (and the same bits) comes
// out in every run. (Wisdom from FFTW_MEASURE planning of the same problems
// in the same process would change that choice: the library never creates
// any.) Plans are cached process-wide; FFTW's planner is not thread-safe, so
// creation is serialised by a mutex, while execution (new-array interface)
// runs concurrently on separate buffers.

#include <fftw3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

struct fftw_adopt_lock_t {};

// RAII owner of an FFTW plan (double or single precision).
template <class Plan, void (*Destroy)(Plan)>
class BasicFftwPlan {
 public:
  using adopt_lock_tag = fftw_adopt_lock_t;
  // Takes ownership of a plan created while holding fftw_planner_mutex().
  BasicFftwPlan(Plan p, adopt_lock_tag) : plan_(p) {
    if (plan_ == nullptr) throw std::runtime_error("soaring: FFTW plan creation failed");
  }
  BasicFftwPlan(const BasicFftwPlan&) = delete;
  BasicFftwPlan& operator=(const BasicFftwPlan&) = delete;
  ~BasicFftwPlan() {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    Destroy(plan_);
  }
  [[nodiscard]] Plan get() const noexcept { return plan_; }

 private:
  Plan plan_;
};
using FftwPlan = BasicFftwPlan<fftw_plan, fftw_destroy_plan>;
using FftwfPlan = BasicFftwPlan<fftwf_plan, fftwf_destroy_plan>;

// One process-wide cache per plan kind (per call site), read and filled
// under the planner lock: make() runs once per key.
template <class T, class Key, class Make>
std::shared_ptr<const T> cached_plan(const Key& key, Make make) {
  std::mutex& mutex = fftw_planner_mutex();  // constructed before (destroyed after) the cache
  static std::map<Key, std::shared_ptr<const T>> cache;
  const std::unique_lock<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  std::shared_ptr<const T> made = make();
  cache.emplace(key, made);
  return made;
}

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

struct FftwfDeleter {
  void operator()(float* p) const noexcept { fftwf_free(p); }
};
using FftwFloatBuffer = std::unique_ptr<float[], FftwfDeleter>;

// fftwf_malloc'ed (SIMD-aligned) floats, zeroed.
inline FftwFloatBuffer fftw_floats(std::size_t count) {
  auto* p = static_cast<float*>(fftwf_malloc(sizeof(float) * (count == 0 ? 1 : count)));
  if (p == nullptr) throw std::bad_alloc();
  std::fill(p, p + count, 0.0f);
  return FftwFloatBuffer(p);
}

// Position of frequency v in [-m/2, m/2) in FFT order (negative ones at the end).
[[nodiscard]] constexpr std::size_t fft_slot(int v, int m) noexcept {
  return static_cast<std::size_t>(v < 0 ? v + m : v);
}

// Distance (complex numbers) between successive x of the x-pass buffers of
// `lines` lines: padded by 8 so that the M points of a line do not all fall
// into the same cache set (N zs is a power of two for the usual N).
[[nodiscard]] constexpr std::size_t x_pass_stride(std::size_t lines) noexcept { return lines + 8; }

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

namespace detail {

// Cached plans of LatticePlanes (same mutex and lifetime rules as c2r_plan).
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

namespace detail {

// Plans of LatticePairs (float, same mutex and lifetime rules as c2r_plan),
// for an N-mode field on M points; spectra in FFT order along every axis
// (N slots each, the slot of -N/2 empty):
//   x: out-of-place backward c2c along x of the N^2 lines of an
//      [x (M)][ky (N)][kz (N)] buffer (x stride x_pass_stride(N^2)) into one
//      of the same shape;
//   y: out-of-place backward c2c along y of N / 2 columns of a
//      [y (M)][kz (N)] plane into N / 2 columns of an [y (M)][z (M)] plane,
//      run twice: columns kz >= 0 to z = kz, kz < 0 to z = M + kz (the
//      other columns stay zero from construction on);
//   z: out-of-place backward c2c along z of that plane's M rows.
struct PairPlans {
  std::shared_ptr<const FftwfPlan> x, y, z;
};

inline std::shared_ptr<const PairPlans> pair_plans(int m, int n) {
  return cached_plan<PairPlans>(std::pair<int, int>{m, n}, [&]() -> std::shared_ptr<const PairPlans> {
    const std::size_t lines = static_cast<std::size_t>(n) * n, xs = x_pass_stride(lines);
    const std::size_t mm = static_cast<std::size_t>(m) * m;
    auto xin = fftw_floats(2 * m * xs), xout = fftw_floats(2 * m * xs);
    auto yin = fftw_floats(2 * static_cast<std::size_t>(m) * n);
    auto work = fftw_floats(2 * mm), out = fftw_floats(2 * mm);
    const auto cplx = [](const FftwFloatBuffer& b) { return reinterpret_cast<fftwf_complex*>(b.get()); };
    auto plans = std::make_shared<PairPlans>();
    const auto adopt = [](fftwf_plan p) {
      return std::make_shared<const FftwfPlan>(p, FftwPlan::adopt_lock_tag{});
    };
    {
      const int l = static_cast<int>(lines), st = static_cast<int>(xs);
      const fftw_iodim dim{m, st, st};
      const fftw_iodim loop{l, 1, 1};
      plans->x = adopt(fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(xin), cplx(xout), FFTW_BACKWARD,
                                           FFTW_ESTIMATE));
    }
    {
      // The second run starts N / 2 complex floats in: SIMD-aligned like the
      // first only if N / 2 is even.
      const unsigned flags = FFTW_ESTIMATE | (n % 4 == 0 ? 0u : static_cast<unsigned>(FFTW_UNALIGNED));
      const fftw_iodim dim{m, n, m};
      const fftw_iodim loop{n / 2, 1, 1};
      plans->y = adopt(
          fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(yin), cplx(work), FFTW_BACKWARD, flags));
    }
    {
      const fftw_iodim dim{m, 1, 1};
      const fftw_iodim loop{m, m, m};
      plans->z = adopt(fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(work), cplx(out), FFTW_BACKWARD,
                                           FFTW_ESTIMATE));
    }
    return plans;
  });
}

}  // namespace detail

// The (oversample N)^3 lattice of real fields taken two at a time ("pairs"),
// in single precision, produced one x-plane at a time (as LatticePlanes).
// Each pair is one complex field a + i b whose spectrum is A + i B over the
// whole mode cube, so one complex transform yields two real ones and every
// pass is a c2c (FFTW's fastest kind); the three 1-D passes skip the zero
// lines of the padded input. For callers that keep the values in float
// anyway (FullInformation): float transforms move half the bytes and fill
// twice the SIMD lanes, and their rounding (measured in
// tests/test_full_information.cpp) stays far below the interpolation error.
//
// Threads: load() of different pairs (each with its own Scratch) and
// plane() calls (each with its own Scratch) may run concurrently; plane()
// after all the load()s it reads. Nothing is allocated after construction
// but by make_scratch().
class LatticePairs {
 public:
  // Per-thread buffers of load() and plane().
  class Scratch {
   public:
    Scratch() = default;

   private:
    friend class LatticePairs;
    Scratch(int m, int n)
        : xin_(detail::fftw_floats(2 * m * detail::x_pass_stride(static_cast<std::size_t>(n) * n))),
          yin_(detail::fftw_floats(2 * static_cast<std::size_t>(m) * n)),
          work_(detail::fftw_floats(2 * static_cast<std::size_t>(m) * m)),
          m_(m),
          n_(n) {}
    // Zero but for the live slots, which every load() rewrites, and the
    // passes never write their inputs: the padding stays zero.
    detail::FftwFloatBuffer xin_, yin_, work_;
    int m_ = 0, n_ = 0;
  };

  // One real field of a pair: component `component` (-1: none, zero) of a
  // field's modes, each times factor[|n|^2] (an empty span: unscaled).
  struct Part {
    int component = -1;
    std::span<const double> factor{};
  };

  LatticePairs() = default;
  // `pairs` pairs of real fields of an N-mode field on (oversample N)^3 points.
  LatticePairs(int n, int oversample, int pairs) : n_(n), pairs_(pairs) {
    detail::require(n >= 4 && n % 2 == 0, "LatticePairs n", n, "an even integer >= 4");
    detail::require(oversample >= 1 && oversample <= 4, "LatticePairs oversample", oversample,
                    "1, 2, 3 or 4");
    detail::require(pairs >= 1, "LatticePairs pairs", pairs, "an integer >= 1");
    m_ = n * oversample;
    xs_ = detail::x_pass_stride(static_cast<std::size_t>(n) * n);
    spectra_.reserve(static_cast<std::size_t>(pairs));
    for (int i = 0; i < pairs; ++i) spectra_.push_back(detail::fftw_floats(2 * m_ * xs_));
    zeros_.assign(ModeLattice(n).size(), 0.0);
    plans_ = detail::pair_plans(m_, n_);
  }

  [[nodiscard]] int grid_size() const noexcept { return m_; }
  [[nodiscard]] int pairs() const noexcept { return pairs_; }
  // Bytes held (the pairs' spectra after the x-pass).
  [[nodiscard]] std::size_t bytes() const noexcept {
    return spectra_.size() * 2 * m_ * xs_ * sizeof(float);
  }
  [[nodiscard]] Scratch make_scratch() const { return Scratch(m_, n_); }

  // Pair `pair` := re + i im, both parts from the wind's modes, transformed
  // along x. The wind is anything with FourierWind's mode accessors
  // (lattice(), n(), real_part(), imag_part(), squared_index()).
  template <class Wind>
  void load(int pair, const Wind& wind, const Part& re, const Part& im, Scratch& scratch) {
    detail::require(pair >= 0 && pair < pairs_, "LatticePairs::load pair", pair,
                    "in [0, pairs())");
    detail::require(re.component >= -1 && re.component < 3 && im.component >= -1 &&
                        im.component < 3,
                    "LatticePairs::load component", std::max(re.component, im.component),
                    "-1 (none), 0, 1 or 2");
    if (wind.n() != n_)
      detail::throw_invalid("LatticePairs::load wind n", wind.n(),
                            "equal to the pairs' n = " + detail::to_text(n_));
    const auto& lat = wind.lattice();
    if (lat.size() > zeros_.size())
      detail::throw_invalid("LatticePairs::load wind.lattice().size()", lat.size(),
                            "<= ModeLattice(n).size()");
    for (const Part* part : {&re, &im})
      if (!part->factor.empty() &&
          part->factor.size() < static_cast<std::size_t>(lat.max_n2()) + 1)
        detail::throw_invalid("LatticePairs::load factor.size()", part->factor.size(),
                              ">= max |n|^2 + 1, or 0");
    if (scratch.m_ != m_ || scratch.n_ != n_) scratch = make_scratch();
    float* in = scratch.xin_.get();
    const int k = lat.kmax(), n = n_;
    const auto slot = [&](int nx, int ny, int nz) {
      return 2 * (detail::fft_slot(nx, m_) * xs_ + detail::fft_slot(ny, n) * n +
                  detail::fft_slot(nz, n));
    };
    const std::uint32_t* n2 = wind.squared_index().data();
    // A missing part reads zeros (a zero factor), an unscaled one unit factors.
    const std::vector<double>& zeros = zeros_;
    struct Source {
      const double *re, *im, *factor;
      bool scaled;
    };
    const auto source = [&](const Part& p) {
      if (p.component < 0) return Source{zeros.data(), zeros.data(), nullptr, false};
      return Source{wind.real_part(p.component).data(), wind.imag_part(p.component).data(),
                    p.factor.empty() ? nullptr : p.factor.data(), !p.factor.empty()};
    };
    const Source sa = source(re), sb = source(im);
    const auto part_of = [&](const Source& p, std::size_t src, double& a, double& b) {
      const double f = p.scaled ? p.factor[n2[src]] : 1.0;
      a = f * p.re[src];
      b = f * p.im[src];
    };
    // Source order (nx fastest). Every mode n of the half lattice gives the
    // slots n and -n: Z(n) = A(n) + i B(n), Z(-n) = conj A(n) + i conj B(n).
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t src = lat.index(nx, ny, nz);
          double ar, ai, br, bi;
          part_of(sa, src, ar, ai);
          part_of(sb, src, br, bi);
          const std::size_t d = slot(nx, ny, nz), e = slot(-nx, -ny, -nz);
          in[d] = static_cast<float>(ar - bi);
          in[d + 1] = static_cast<float>(ai + br);
          in[e] = static_cast<float>(ar + bi);
          in[e + 1] = static_cast<float>(br - ai);
        }
    auto* out = reinterpret_cast<fftwf_complex*>(spectra_[static_cast<std::size_t>(pair)].get());
    fftwf_execute_dft(plans_->x->get(), reinterpret_cast<fftwf_complex*>(in), out);
  }

  // Pair `pair` on the plane x = i h: out[2 (j M + l)] = re and
  // out[2 (j M + l) + 1] = im at (i h, j h, l h). `out` must hold 2 M^2
  // floats and come from fftwf_malloc (SIMD alignment, as the plans').
  void plane(int pair, int i, Scratch& scratch, float* out) const {
    if (scratch.m_ != m_ || scratch.n_ != n_) scratch = make_scratch();
    const auto* src = reinterpret_cast<const fftwf_complex*>(
                          spectra_[static_cast<std::size_t>(pair)].get()) +
                      static_cast<std::size_t>(i) * xs_;
    // FFTW's new-array execute takes non-const inputs; these passes are
    // out-of-place c2c and do not write them.
    auto* plane_in = const_cast<fftwf_complex*>(src);
    auto* yin = reinterpret_cast<fftwf_complex*>(scratch.yin_.get());
    auto* work = reinterpret_cast<fftwf_complex*>(scratch.work_.get());
    const std::size_t half_rows = static_cast<std::size_t>(n_ / 2) * n_;
    if (m_ != n_) {
      // Rows ky = 0 .. N/2 - 1 to y = ky, rows ky = -N/2 .. -1 to y = M + ky.
      std::copy(src[0], src[0] + 2 * half_rows, scratch.yin_.get());
      std::copy(src[half_rows], src[half_rows] + 2 * half_rows,
                scratch.yin_.get() + 2 * static_cast<std::size_t>(m_ - n_ / 2) * n_);
      plane_in = yin;
    }
    fftwf_execute_dft(plans_->y->get(), plane_in, work);
    fftwf_execute_dft(plans_->y->get(), plane_in + n_ / 2, work + (m_ - n_ / 2));
    fftwf_execute_dft(plans_->z->get(), work, reinterpret_cast<fftwf_complex*>(out));
  }

 private:
  int n_ = 0, m_ = 0, pairs_ = 0;
  std::size_t xs_ = 0;
  std::vector<double> zeros_;  // the modes of a missing part
  std::vector<detail::FftwFloatBuffer> spectra_;
  std::shared_ptr<const detail::PairPlans> plans_;
};

}  // namespace soaring
