#pragma once
// Partial-information predictor (docs/gaussian_process.md): Gaussian-process
// regression on a sliding window of the glider's last M wind measurements.
//
// The parts (soaring/predict/gaussian_process/):
//   sliding_inverse.hpp  SlidingInverse: A^{-1} of the window's kernel matrix,
//                        kept by bordering and rank-2 Woodbury updates, with
//                        the refactorisation guards;
//   kernel_slices.hpp    the distance formula and the traits of kernels with
//                        fixed-lag slices (Tabulated<K>), shared below;
//   predictor.hpp        GpParams, GpSample and GaussianProcess<K>;
//   time_slice.hpp       GaussianProcess<K>::TimeSlice (the predictor at one
//                        fixed time) and GaussianProcess<K>::LagCache.
// Include this header (not the parts) to get all of them.

#include "soaring/predict/gaussian_process/sliding_inverse.hpp"  // first: includes Eigen

#include "soaring/predict/gaussian_process/kernel_slices.hpp"
#include "soaring/predict/gaussian_process/predictor.hpp"
#include "soaring/predict/gaussian_process/time_slice.hpp"
