#pragma once
// The segment flow map (docs/planning.md#segment-flow-map): a planned segment of
// one decision interval with the wind held, tabulated once per dynamics.
//
// With the wind w held over a segment, the air-relative velocity v = u - w
// obeys dv/dt = f(v, control) alone for models whose acceleration depends
// on u - w only (AirRelativeDynamics), and f commutes with rotations about
// the vertical. So the segment's outcome is a function of the start's
// horizontal and vertical airspeed (v_h, v_z) and the controls, in the
// frame of the start's heading:
//     v(T) = R (a, b, c),   r(T) = r(0) + R (dx, dy, dz) + w T,
// R the rotation by the start heading. Per control index the map stores
// (a, b, c, dx, dy, dz) on a grid in (v_h, v_z), built lazily from the
// exact flow (`substeps` classical RK4 steps, whatever the model's own
// integrator), and interpolates it by bicubic Catmull-Rom. Starts outside the grid return false: the caller
// integrates them (the planner falls back to RK4).
//
// The grid spans airspeeds from speed_min to speed_max (in units of the
// model's cruise airspeed, |u| of its paper start state in still air) and
// vertical airspeeds within +-climb_max of it. docs/planning.md measures the
// map's error against the RK4 it replaces.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/wind/interpolation.hpp"

namespace soaring {

// Models whose acceleration depends on the air velocity u - w only and is
// symmetric under rotations about the vertical (declared by the model).
template <class D>
concept AirRelativeDynamics = Dynamics<D> && requires {
  requires D::air_relative;
};

struct SegmentMapParams {
  int speed_cells = 32;     // grid cells along v_h
  int climb_cells = 32;     // grid cells along v_z
  double speed_min = 0.4;   // v_h range, in units of the cruise airspeed
  double speed_max = 2.2;
  double climb_max = 0.6;   // |v_z| range, in units of the cruise airspeed
  int substeps = 8;         // RK4 steps per segment when building the table

  void validate() const {
    detail::require(speed_cells >= 4 && speed_cells <= 4096, "SegmentMapParams.speed_cells",
                    speed_cells, "an integer in [4, 4096]");
    detail::require(climb_cells >= 4 && climb_cells <= 4096, "SegmentMapParams.climb_cells",
                    climb_cells, "an integer in [4, 4096]");
    detail::require(std::isfinite(speed_min) && speed_min > 0.0, "SegmentMapParams.speed_min",
                    speed_min, "a finite number > 0");
    detail::require(std::isfinite(speed_max) && speed_max > speed_min,
                    "SegmentMapParams.speed_max", speed_max, "a finite number > speed_min");
    detail::require(std::isfinite(climb_max) && climb_max > 0.0, "SegmentMapParams.climb_max",
                    climb_max, "a finite number > 0");
    detail::require(substeps >= 1 && substeps <= 1000, "SegmentMapParams.substeps", substeps,
                    "an integer in [1, 1000]");
  }
};

template <AirRelativeDynamics D>
class SegmentMap {
 public:
  using State = typename D::State;

  // Segments of `duration` (non-dimensional) of the model d.
  SegmentMap(const D& d, double duration, const SegmentMapParams& params = {})
      : d_(d), params_((params.validate(), params)), duration_(duration) {
    detail::require_positive(duration, "SegmentMap duration");
    const State cruise = start_state(d_, Vec3{}, 0.0, InitialCondition::paper, 0.0);
    const double v = norm(cruise.velocity);
    vh0_ = params_.speed_min * v;
    vh_step_ = (params_.speed_max - params_.speed_min) * v / params_.speed_cells;
    vz0_ = -params_.climb_max * v;
    vz_step_ = 2.0 * params_.climb_max * v / params_.climb_cells;
    inv_vh_ = 1.0 / vh_step_;
    inv_vz_ = 1.0 / vz_step_;
    nh_ = params_.speed_cells + 3;  // one ghost node below, two above
    nz_ = params_.climb_cells + 3;
    tables_.resize(static_cast<std::size_t>(d_.control_count()));
  }

  // Flies s (controls held) over one segment in the held wind w: true and s
  // updated when the start is on the grid, false (s unchanged) otherwise.
  bool fly(State& s, const Vec3& w) {
    const Vec3 v = s.velocity - w;
    const double vh2 = v.x * v.x + v.y * v.y;
    const double vh = std::sqrt(vh2);
    const double gx = (vh - vh0_) * inv_vh_;
    const double gz = (v.z - vz0_) * inv_vz_;
    const double lim_h = params_.speed_cells, lim_z = params_.climb_cells;
    if (!(gx >= 0.0 && gx < lim_h && gz >= 0.0 && gz < lim_z)) return false;
    const auto c = static_cast<std::size_t>(d_.control_index(s));
    if (!tables_[c]) build(c, s);
    const int ix = static_cast<int>(gx), iz = static_cast<int>(gz);
    const double fx = gx - ix, fz = gz - iz;
    double wx[4], wz[4];
    detail::catmull_rom(fx, wx);
    detail::catmull_rom(fz, wz);
    // Nodes ix - 1 .. ix + 2 are stored at ix .. ix + 3 (one ghost below).
    // Each node is one 8-lane vector (a, b, c, dx, dy, dz, pad, pad).
    const double* base = tables_[c]->data() + (static_cast<std::size_t>(ix) * nz_ + iz) * lanes;
    lane_vec out = {};
    for (int a = 0; a < 4; ++a) {
      const double* p = base + static_cast<std::size_t>(a) * nz_ * lanes;
      lane_vec n0, n1, n2, n3;
      load(n0, p);
      load(n1, p + lanes);
      load(n2, p + 2 * lanes);
      load(n3, p + 3 * lanes);
      const lane_vec row = wz[0] * n0 + wz[1] * n1 + wz[2] * n2 + wz[3] * n3;
      out += wx[a] * row;
    }
    const double inv = 1.0 / vh;
    const double ch = v.x * inv, sh = v.y * inv;
    const Vec3 v1{ch * out[0] - sh * out[1], sh * out[0] + ch * out[1], out[2]};
    const Vec3 dr{ch * out[3] - sh * out[4], sh * out[3] + ch * out[4], out[5]};
    s.position += dr + w * duration_;
    s.velocity = v1 + w;
    return true;
  }

  [[nodiscard]] const SegmentMapParams& params() const noexcept { return params_; }
  // Bytes of the tables built so far.
  [[nodiscard]] std::size_t bytes() const noexcept {
    std::size_t b = 0;
    for (const auto& t : tables_)
      if (t) b += t->size() * sizeof(double);
    return b;
  }

 private:
  static constexpr int lanes = 8;  // a, b, c, dx, dy, dz and two pad lanes
  // One node as a vector (GCC/Clang vector extension: AVX-512, two AVX or
  // four SSE2 registers, whatever the target has).
  using lane_vec = double __attribute__((vector_size(lanes * sizeof(double))));
  // By reference: a vector return value would change the ABI on targets
  // without 512-bit registers (GCC's -Wpsabi).
  static void load(lane_vec& v, const double* p) noexcept { std::memcpy(&v, p, sizeof v); }

  // The exact (substeps RK4) segment from every grid node, with the controls
  // of `like`.
  void build(std::size_t c, const State& like) {
    auto t = std::make_shared<std::vector<double>>(static_cast<std::size_t>(nh_) * nz_ * lanes,
                                                   0.0);
    const auto still = [](const Vec3&, double) { return Vec3{}; };
    const double h = duration_ / params_.substeps;
    for (int i = 0; i < nh_; ++i)
      for (int j = 0; j < nz_; ++j) {
        State s = like;
        s.position = Vec3{};
        // Ghost nodes below the range may reach v_h <= 0: clamp them to a
        // small positive speed (they only weight the first interval).
        const double vh = std::max(vh0_ + (i - 1) * vh_step_, 0.25 * vh_step_);
        s.velocity = Vec3{vh, 0.0, vz0_ + (j - 1) * vz_step_};
        for (int k = 0; k < params_.substeps; ++k) s = rk4_step(d_, s, 0.0, h, still);
        double* out = t->data() + (static_cast<std::size_t>(i) * nz_ + j) * lanes;
        out[0] = s.velocity.x;
        out[1] = s.velocity.y;
        out[2] = s.velocity.z;
        out[3] = s.position.x;
        out[4] = s.position.y;
        out[5] = s.position.z;
      }
    tables_[c] = std::move(t);
  }

  D d_;
  SegmentMapParams params_;
  double duration_;
  double vh0_ = 0.0, vh_step_ = 1.0, vz0_ = 0.0, vz_step_ = 1.0, inv_vh_ = 1.0, inv_vz_ = 1.0;
  int nh_ = 0, nz_ = 0;
  std::vector<std::shared_ptr<const std::vector<double>>> tables_;  // shared by copies
};

}  // namespace soaring
