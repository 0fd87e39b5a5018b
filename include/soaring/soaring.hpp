#pragma once
// soaring: gliders harvesting energy from transient turbulence.
// Umbrella header: the numerical components (units, wind fields, kernels,
// predictors, dynamics, planners, flights). Not included here, for the
// programs built on them: soaring/io/csv.hpp (result files) and
// soaring/presets/ (the study's presets and composed gliders).

#include "soaring/core/arithmetic.hpp"
#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/bank.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/kernel/kernel.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/random_planner.hpp"
#include "soaring/predict/concepts.hpp"
#include "soaring/predict/full_information.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/predict/planning.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/diagnostics.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"
#include "soaring/wind/thermal.hpp"

namespace soaring {
static_assert(WindField<FourierWind>, "FourierWind must model WindField");
static_assert(WindField<UniformWind>, "UniformWind must model WindField");
static_assert(Predictor<NoInformation>, "NoInformation must model Predictor");
static_assert(Predictor<KnownWind<Thermal>>, "KnownWind must model Predictor");
static_assert(WindFieldWithJets<Thermal>, "Thermal must model WindFieldWithJets");
static_assert(Dynamics<Glider>, "Glider must model Dynamics");
static_assert(Dynamics<Sailplane>, "Sailplane must model Dynamics");
static_assert(Pilot<RandomPilot<Sailplane>>, "RandomPilot<Sailplane> must model Pilot");
static_assert(Pilot<RandomPilot<Glider>>, "RandomPilot must model Pilot");
static_assert(Pilot<MctsPilot<NoInformation>>, "MctsPilot must model Pilot");
static_assert(Pilot<SharedMctsPilot<NoInformation>>, "SharedMctsPilot must model Pilot");
static_assert(PlanningPredictor<NoInformation> && PlanningPredictor<KnownWind<Thermal>>,
              "NoInformation and KnownWind must offer plans");
static_assert(PlanningPredictor<GaussianProcess<Tabulated<KolmogorovKernel>>>,
              "GaussianProcess must offer plans");
static_assert(PlanningPredictor<FullInformation<FourierWind, ModeDecay>>,
              "FullInformation must offer plans");
static_assert(Kernel<KolmogorovKernel>, "KolmogorovKernel must model Kernel");
static_assert(Kernel<LatticeKernel>, "LatticeKernel must model Kernel");
static_assert(Kernel<SquaredExponentialKernel>, "SquaredExponentialKernel must model Kernel");
static_assert(Kernel<Tabulated<KolmogorovKernel>>,
              "Tabulated<KolmogorovKernel> must model Kernel");
static_assert(Kernel<Tabulated<LatticeKernel, float>>,
              "Tabulated<LatticeKernel, float> must model Kernel");
static_assert(GridKernel<KolmogorovKernel> && GridKernel<LatticeKernel>,
              "the spectral kernels must offer evaluate_grid");
}  // namespace soaring
