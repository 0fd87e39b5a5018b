// Benchmarks of the wind field's hot paths (docs/wind.md): the off-lattice
// mode sum (one point and batches), the exact OU update, the FFT lattice and
// its interpolation, and the Jacobian (jets).
// Run: build/dev/bench/soaring_bench --benchmark_filter=Wind
// (BM_FourierWindJets: --benchmark_filter=Jet)
// Thread count: set OMP_NUM_THREADS (1 for the single-thread figures).
// BM_WindLatticeFft (ours) runs beside BM_WindLatticeFftFullPlan (the
// earlier path) and BM_WindLatticeFftFftwBest (FFTW's best plan).

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>

#include <fftw3.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace {

soaring::FourierWind make_wind(int n) {
  soaring::WindParams p;
  p.n = n;
  p.seed = 42;
  return soaring::FourierWind(p);
}

std::vector<soaring::Vec3> random_points(std::size_t count, double box, std::uint64_t seed) {
  const soaring::CounterRng rng(seed, soaring::RngDomain::user);
  std::vector<soaring::Vec3> pts(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto b = rng.bits(i);
    pts[i] = {box * soaring::detail::u01_closed_open(b[0]),
              box * soaring::detail::u01_closed_open(b[1]),
              box * soaring::detail::u01_closed_open(b[2])};
  }
  return pts;
}

// Microseconds per point of a batch of `count` points (per iteration, so
// iteration-invariant: kIsRate alone would divide by the total of all iterations).
benchmark::Counter us_per_point(std::size_t count) {
  return benchmark::Counter(static_cast<double>(count) * 1e-6,
                            benchmark::Counter::kIsIterationInvariantRate |
                                benchmark::Counter::kInvert);
}

void BM_WindPoint(benchmark::State& state) {
  const auto wind = make_wind(static_cast<int>(state.range(0)));
  const auto pts = random_points(64, wind.box_length(), 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wind.velocity(pts[i++ & 63]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WindPoint)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_WindBatch(benchmark::State& state) {
  const auto wind = make_wind(64);
  const auto count = static_cast<std::size_t>(state.range(0));
  const auto pts = random_points(count, wind.box_length(), 2);
  std::vector<soaring::Vec3> out(count);
  for (auto _ : state) {
    wind.velocities(pts, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count));
  state.counters["us_per_point"] = us_per_point(count);
}
BENCHMARK(BM_WindBatch)->Arg(20)->Arg(80)->Arg(256)->Unit(benchmark::kMicrosecond);

// Wind and spatial Jacobian (WindJet) at N = 64: each point is four
// pseudo-points of the velocity kernel. Compare with BM_WindPoint (batch 1)
// and BM_WindBatch (20, 80).
void BM_FourierWindJets(benchmark::State& state) {
  const auto wind = make_wind(64);
  const auto count = static_cast<std::size_t>(state.range(0));
  const auto pts = random_points(count, wind.box_length(), 2);
  std::vector<soaring::WindJet> out(count);
  for (auto _ : state) {
    wind.jets(pts, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count));
  state.counters["us_per_point"] = us_per_point(count);
}
BENCHMARK(BM_FourierWindJets)->Arg(1)->Arg(20)->Arg(80)->Unit(benchmark::kMicrosecond);

void BM_WindAdvance(benchmark::State& state) {
  auto wind = make_wind(64);
  for (auto _ : state) {
    wind.advance(0.05);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_WindAdvance)->Unit(benchmark::kMillisecond);

void BM_WindLatticeFft(benchmark::State& state) {
  const auto wind = make_wind(64);
  soaring::LatticeTransform fft(64, static_cast<int>(state.range(0)));
  soaring::GridField grid(fft.grid_size(), wind.box_length());
  for (auto _ : state) {
    fft.transform(wind, grid);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(fft.grid_size()) + "^3");
}
BENCHMARK(BM_WindLatticeFft)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The earlier path: FFTW's 3-D c2r plan (FFTW_ESTIMATE) of the full padded
// half spectrum.
void BM_WindLatticeFftFullPlan(benchmark::State& state) {
  const auto wind = make_wind(64);
  soaring::LatticeTransform fft(64, static_cast<int>(state.range(0)),
                                soaring::LatticeMethod::full_plan);
  soaring::GridField grid(fft.grid_size(), wind.box_length());
  for (auto _ : state) {
    fft.transform(wind, grid);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(fft.grid_size()) + "^3");
}
BENCHMARK(BM_WindLatticeFftFullPlan)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Reference: FFTW's best plan (FFTW_PATIENT) of the same transform, three
// out-of-place 3-D c2r of the zero-padded half spectrum of the same field.
// Only fftw_execute is timed: restoring the input it destroys is not (the
// library's path above includes filling its input from the modes). Plans
// are made once per size and kept for the process; the wisdom is then
// forgotten, so that the library's FFTW_ESTIMATE plans made later in this
// process are the ones they would be anywhere else.
struct FftwBest {
  int m = 0;
  std::size_t complex_count = 0;
  soaring::detail::FftwDoubleBuffer in, saved, out;
  fftw_plan plan = nullptr;
};

FftwBest& fftw_best(int oversample) {
  static std::map<int, FftwBest> cache;
  auto it = cache.find(oversample);
  if (it != cache.end()) return it->second;
  const auto wind = make_wind(64);
  FftwBest& b = cache[oversample];
  b.m = 64 * oversample;
  const int m = b.m;
  b.complex_count = static_cast<std::size_t>(m) * m * (m / 2 + 1);
  const std::size_t real_count = static_cast<std::size_t>(m) * m * m;
  b.in = soaring::detail::fftw_doubles(2 * 3 * b.complex_count);
  b.saved = soaring::detail::fftw_doubles(2 * 3 * b.complex_count);
  b.out = soaring::detail::fftw_doubles(3 * real_count);
  {
    const std::lock_guard<std::mutex> lock(soaring::detail::fftw_planner_mutex());
    const int dims[3] = {m, m, m};
    b.plan = fftw_plan_many_dft_c2r(
        3, dims, 3, reinterpret_cast<fftw_complex*>(b.in.get()), nullptr, 1,
        static_cast<int>(b.complex_count), b.out.get(), nullptr, 1, static_cast<int>(real_count),
        FFTW_PATIENT);
    fftw_forget_wisdom();
  }
  // The padded half spectrum of the field (as LatticeMethod::full_plan fills it).
  std::fill(b.saved.get(), b.saved.get() + 2 * 3 * b.complex_count, 0.0);
  const soaring::ModeLattice& lat = wind.lattice();
  const int k = lat.kmax(), half = m / 2 + 1;
  const auto slot = [&](int c, int nx, int ny, int nz) {
    const int ix = (nx + m) % m, iy = (ny + m) % m;
    return 2 * (c * b.complex_count + (static_cast<std::size_t>(ix) * m + iy) * half + nz);
  };
  double* s = b.saved.get();
  for (int c = 0; c < 3; ++c)
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t src = lat.index(nx, ny, nz);
          const std::size_t d = slot(c, nx, ny, nz);
          s[d] = wind.real_part(c)[src];
          s[d + 1] = wind.imag_part(c)[src];
          if (nz == 0) {
            const std::size_t e = slot(c, -nx, -ny, 0);
            s[e] = wind.real_part(c)[src];
            s[e + 1] = -wind.imag_part(c)[src];
          }
        }
  return b;
}

void BM_WindLatticeFftFftwBest(benchmark::State& state) {
  const int os = static_cast<int>(state.range(0));
  // The library's plans of this size first (see above).
  soaring::LatticeTransform ours(64, os), old(64, os, soaring::LatticeMethod::full_plan);
  FftwBest& b = fftw_best(os);
  const std::size_t doubles = 2 * 3 * b.complex_count;
  for (auto _ : state) {
    state.PauseTiming();
    std::copy(b.saved.get(), b.saved.get() + doubles, b.in.get());
    state.ResumeTiming();
    fftw_execute(b.plan);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(b.m) + "^3, FFTW_PATIENT");
}
BENCHMARK(BM_WindLatticeFftFftwBest)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

template <soaring::Interpolation How>
void BM_WindInterpolate(benchmark::State& state) {
  const auto wind = make_wind(64);
  soaring::LatticeTransform fft(64, static_cast<int>(state.range(0)));
  const auto grid = fft.transform(wind);
  const auto pts = random_points(4096, wind.box_length(), 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(grid.velocity(pts[i++ & 4095], How));
  }
  state.SetLabel(std::to_string(fft.grid_size()) + "^3");
}
BENCHMARK(BM_WindInterpolate<soaring::Interpolation::trilinear>)->Arg(1)->Arg(2);
BENCHMARK(BM_WindInterpolate<soaring::Interpolation::tricubic>)->Arg(1)->Arg(2);

void BM_WindConstruct(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(make_wind(static_cast<int>(state.range(0))));
  }
}
BENCHMARK(BM_WindConstruct)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
