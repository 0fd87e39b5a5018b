#pragma once
// The options of FullInformation (docs/full_information.md): the decay tags
// ScalarDecay and ModeDecay, the spatial lookup and the lattice transforms,
// FullInformationParams (SI), and ModalWindField, what the predictor needs of
// a field.

#include <cmath>
#include <concepts>
#include <span>

#include "soaring/core/errors.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring {

// The paper's decay: w(x, t0 + s) = K(0, s) w(x, t0).
struct ScalarDecay {};
// The exact conditional mean: each mode times e^(-s / tau_n).
struct ModeDecay {};

enum class SpatialLookup { lattice, direct };

// How the lattice path computes its lattices (both deterministic; they differ
// by float rounding, tests/test_full_information.cpp).
enum class LatticeFft {
  // LatticePairs: float transforms, two real fields per complex transform.
  paired_float,
  // LatticePlanes: one double c2r per real field (the earlier path, kept as
  // a reference for tests and benchmarks).
  planes_double,
};

// Runtime parameters of FullInformation (SI; docs/full_information.md).
struct FullInformationParams {
  // Most time nodes of the lattice path (bounds memory: J x 3 floats per point).
  static constexpr int max_nodes = 64;

  // Lattice (fast, interpolated) or direct mode sum (exact, slow).
  SpatialLookup lookup = SpatialLookup::lattice;
  // Transforms of the lattice path.
  LatticeFft lattice_fft = LatticeFft::paired_float;
  // Lattice points per mode and axis: the grid is (oversample N)^3. 1..4.
  // 2 is needed for ~1% error (1: 8% tricubic, docs/full_information.md).
  int oversample = 2;
  // Spatial interpolation of the lattice (tricubic: 0.9% at oversample 2,
  // trilinear: 3.7%).
  Interpolation interpolation = Interpolation::tricubic;
  // H [s]: the longest lead answered (longer ones are clamped to it). The
  // planner's 20 decisions of 0.5 s reach 10 s (winds held at segment
  // midpoints: 9.75 s). > 0.
  double horizon = 10.5;
  // h [s]: spacing of the ModeDecay time nodes (lattice path). 3.5 s gives
  // 4 nodes for H = 10.5 s and a Lagrange error <= 3.6e-4 of the field RMS at
  // tau_c = 16 s, 25x below the spatial error (2.5 s: 6 nodes, 1.1e-4).
  // > 0, and H / h <= max_nodes - 1.
  double node_spacing = 3.5;

  void validate() const {
    detail::require(lookup == SpatialLookup::lattice || lookup == SpatialLookup::direct,
                    "FullInformationParams.lookup", static_cast<int>(lookup),
                    "SpatialLookup::lattice or SpatialLookup::direct");
    detail::require(lattice_fft == LatticeFft::paired_float ||
                        lattice_fft == LatticeFft::planes_double,
                    "FullInformationParams.lattice_fft", static_cast<int>(lattice_fft),
                    "LatticeFft::paired_float or LatticeFft::planes_double");
    detail::require(oversample >= 1 && oversample <= 4, "FullInformationParams.oversample",
                    oversample, "1, 2, 3 or 4");
    detail::require(interpolation == Interpolation::tricubic ||
                        interpolation == Interpolation::trilinear,
                    "FullInformationParams.interpolation", static_cast<int>(interpolation),
                    "Interpolation::tricubic or Interpolation::trilinear");
    detail::require(std::isfinite(horizon) && horizon > 0.0, "FullInformationParams.horizon",
                    horizon, "a finite number > 0 [s]");
    detail::require(std::isfinite(node_spacing) && node_spacing > 0.0,
                    "FullInformationParams.node_spacing", node_spacing,
                    "a finite number > 0 [s]");
    detail::require(horizon / node_spacing <= max_nodes - 1, "FullInformationParams.node_spacing",
                    node_spacing,
                    ">= horizon / " + detail::to_text(max_nodes - 1) + " [s] (at most " +
                        detail::to_text(max_nodes) + " time nodes)");
  }
};

// What FullInformation needs of a field: a WindField with FourierWind's
// mode accessors and scale_modes(), copyable.
template <class F>
concept ModalWindField =
    WindField<F> && std::copy_constructible<F> &&
    requires(F f, const F cf, std::span<const double> factor) {
      f.scale_modes(factor);
      { cf.params() } -> std::convertible_to<const WindParams&>;
      { cf.spectrum() } -> std::convertible_to<const KolmogorovSpectrum&>;
      { cf.lattice() } -> std::convertible_to<const ModeLattice&>;
      { cf.n() } -> std::convertible_to<int>;
      { cf.box_length() } -> std::convertible_to<double>;
      cf.real_part(0);
      cf.imag_part(0);
      cf.squared_index();
    };

}  // namespace soaring
