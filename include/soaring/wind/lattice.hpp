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
//
// The parts (soaring/wind/lattice/):
//   fftw.hpp       plan owners, the plan caches, float buffers, FFT indexing;
//   transform.hpp  LatticeMethod and LatticeTransform;
//   planes.hpp     LatticePlanes;
//   pairs.hpp      LatticePairs.

#include "soaring/wind/lattice/fftw.hpp"
#include "soaring/wind/lattice/pairs.hpp"
#include "soaring/wind/lattice/planes.hpp"
#include "soaring/wind/lattice/transform.hpp"
