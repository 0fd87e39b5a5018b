#pragma once
// What the lattice transforms share (docs/wind.md): RAII owners of FFTW
// plans, the process-wide plan caches (FFTW's planner is not thread-safe:
// plans are created under one mutex, executed concurrently on separate
// buffers), SIMD-aligned float buffers, and FFT-order indexing.

#include <fftw3.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>

namespace soaring::detail {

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

}  // namespace soaring::detail
