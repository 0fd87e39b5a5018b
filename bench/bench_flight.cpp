// One simulated second of one N = 64 field with 20 gliders, excluding
// planning (random pilots): two exact OU updates, the exact wind at 4 RK4
// stages x 20 steps x 20 gliders (one batch per stage; with
// GustTerm::integrated also its Jacobian), the dynamics, the samples and the
// rows. Run:
//   OMP_NUM_THREADS=1 build/release/bench/soaring_bench --benchmark_filter=Flight

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>

#include <cstdint>

namespace {

void flight_second(benchmark::State& state, soaring::GustTerm gust) {
  soaring::WindParams p;  // N = 64
  p.seed = 5;
  soaring::FourierWind wind(p);
  const soaring::Glider glider;
  const auto gliders = static_cast<std::uint64_t>(state.range(0));
  soaring::FlightParams fp;
  fp.gust = gust;
  soaring::Flight<soaring::FourierWind, soaring::Glider, soaring::RandomPilot<soaring::Glider>> flight(wind, glider, fp);
  for (std::uint64_t i = 0; i < gliders; ++i)
    flight.add(soaring::RandomPilot<soaring::Glider>(glider, 5, i),
               soaring::initial_state(glider, wind.box_length(), 5, i));
  for (auto _ : state) flight.run(1.0);
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FlightSecond(benchmark::State& state) { flight_second(state, soaring::GustTerm::residual); }
BENCHMARK(BM_FlightSecond)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FlightSecondIntegratedGust(benchmark::State& state) {
  flight_second(state, soaring::GustTerm::integrated);
}
BENCHMARK(BM_FlightSecondIntegratedGust)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
