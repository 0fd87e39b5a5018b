#pragma once
// soaring: gliders harvesting energy from transient turbulence.
// Umbrella header: includes every public component.

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/kernel/kernel.hpp"
#include "soaring/plan/random_policy.hpp"
#include "soaring/predict/concepts.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/diagnostics.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring {
static_assert(WindField<FourierWind>, "FourierWind must model WindField");
static_assert(WindField<UniformWind>, "UniformWind must model WindField");
static_assert(Predictor<NoInformation>, "NoInformation must model Predictor");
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
