#pragma once
// The study's three gliders as ready-made types (docs/flight.md), for any
// Dynamics model D (the study flies Glider or Sailplane):
//
//   random               RandomPilot<D>: uniformly random moves;
//   full information     FullPilotOf<D> = SharedMctsPilot<FullInformation<FourierWind>, D>:
//                        MCTS on the exact conditional mean of the current
//                        field (per-mode decay), one predictor per field shared
//                        by its gliders and refreshed at every decision;
//   partial information  PartialPilotOf<D> = MctsPilot<GaussianProcess<Tabulated<KolmogorovKernel>>, D>:
//                        MCTS on a Gaussian process over the glider's own last
//                        M samples, with the paper's Kolmogorov kernel.
//
// StudyFlightOf<D> flies any mix of them in one FourierWind; FullPilot,
// PartialPilot and StudyFlight are the Glider's. The kernel table covers the
// lags and distances a planner asks for (partial_kernel_table) over a
// planning horizon in seconds (planning_horizon). And the paper's and the
// authors' code's settings (paper_glider_params, reference_mcts_params, ...).
// Not part of the umbrella header soaring.hpp.

#include <algorithm>
#include <cmath>
#include <utility>

#include "soaring/dynamics/bank.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/predict/full_information.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/wind/fourier_wind.hpp"

namespace soaring {

using PartialKernel = Tabulated<KolmogorovKernel>;
using PartialPredictor = GaussianProcess<PartialKernel>;
using FullPredictor = FullInformation<FourierWind, ModeDecay>;
template <Dynamics D>
using PartialPilotOf = MctsPilot<PartialPredictor, D>;
template <Dynamics D>
using FullPilotOf = SharedMctsPilot<FullPredictor, D>;
template <Dynamics D>
using StudyFlightOf = Flight<FourierWind, D, RandomPilot<D>, FullPilotOf<D>, PartialPilotOf<D>>;
using PartialPilot = PartialPilotOf<Glider>;
using FullPilot = FullPilotOf<Glider>;
using StudyFlight = StudyFlightOf<Glider>;

// The settings of the published text (paper) and of the authors' code
// (reference): the decision interval (0.5 s; 1 s) and the search (depth 20
// and 10^4 playouts; depth 12 and 1000 playouts).
inline GliderParams paper_glider_params() { return {}; }
inline GliderParams reference_glider_params() {
  GliderParams p;
  p.decision_interval = 1.0;
  return p;
}
inline MctsParams paper_mcts_params() { return {}; }
inline MctsParams reference_mcts_params() {
  MctsParams p;
  p.depth = 12;
  p.playouts = 1000;
  return p;
}

// A kernel tabulated over the distances and lags a planner meets: r up to
// the half box diagonal, or `reach_m` [m] if that is larger (the distance
// the glider can cover over its memory and horizon: NewGlider's tables give
// 1.1 x the start speed x that time, which the fast sailplane needs; beyond
// r_max lookups fall back to the kernel itself, a slow quadrature, and are
// counted), t up to the memory span plus the planning horizon [s]
// (planning_horizon, plan/mcts/params.hpp).
template <class K>
Tabulated<K> planning_kernel_table(K kernel, const WindParams& wind, double horizon_s,
                                   int memory_samples, double sample_interval = 0.5,
                                   double reach_m = 0.0) {
  const Scales& sc = wind.scales;
  const double r_max =
      std::max(sc.length_to_nd(wind.box_size) * std::sqrt(3.0) / 2.0, sc.length_to_nd(reach_m));
  const double t_max = sc.time_to_nd(memory_samples * sample_interval + horizon_s);
  return Tabulated<K>(std::move(kernel), r_max, t_max);
}

// The paper's kernel, tabulated for planning (planning_kernel_table).
inline PartialKernel partial_kernel_table(const WindParams& wind, double horizon_s,
                                          int memory_samples, double sample_interval = 0.5) {
  return planning_kernel_table(KolmogorovKernel(wind), wind, horizon_s, memory_samples,
                               sample_interval);
}

// A full-information predictor whose horizon covers the planner's
// (horizon_s: planning_horizon).
inline FullInformationParams full_information_params(double horizon_s) {
  FullInformationParams p;
  p.horizon = std::max(p.horizon, horizon_s);
  return p;
}

}  // namespace soaring
