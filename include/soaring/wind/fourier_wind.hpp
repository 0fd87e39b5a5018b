#pragma once
// Kinematic turbulence from Fourier modes (docs/wind.md).
//
// The parts (soaring/wind/fourier_wind/):
//   phases.hpp  the phase rows exp(i 2 pi n_a x_a / L) of a batch of points
//               (and of their spatial derivatives), read by the mode sums;
//   transition.hpp  the per-step update of the modes: the exact
//               Ornstein-Uhlenbeck transition or the Euler-Maruyama step;
//   field.hpp   FourierWind: the modes, their Ornstein-Uhlenbeck evolution
//               and the mode sums (winds and jets).
// Include this header (not the parts) to get all of them.

#include "soaring/wind/fourier_wind/field.hpp"
#include "soaring/wind/fourier_wind/phases.hpp"
#include "soaring/wind/fourier_wind/transition.hpp"
