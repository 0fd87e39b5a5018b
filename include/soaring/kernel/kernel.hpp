#pragma once
// Covariance kernels (docs/kernels.md): the Kernel concept, the paper's
// continuum Kolmogorov kernel, the lattice field's own covariance, the
// tabulated kernel with a measured error bound, a squared-exponential
// kernel for tests, and AnyKernel (any kernel behind one type). See
// docs/kernels.md.

#include "soaring/kernel/any_kernel.hpp"
#include "soaring/kernel/concepts.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/lattice_kernel.hpp"
#include "soaring/kernel/squared_exponential.hpp"
#include "soaring/kernel/tabulated.hpp"
