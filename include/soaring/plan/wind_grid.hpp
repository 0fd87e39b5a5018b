#pragma once
// A lazily filled local grid of a plan's winds (docs/planning.md#wind-grid):
// the planner's approximation of the predicted wind by trilinear
// interpolation between grid nodes, each node predicted once per decision.
//
// A decision's planned paths stay near the glider: segment k ends within
// (k + 1) T V of the start (T the decision interval, V the ground speed),
// and a playout queries slice k only there. Per slice k the grid is a box of
// nodes with the given spacing around the start that covers that reach
// (horizontally (k + 1) T V reach_factor + one spacing; vertically a
// quarter of that), and a node's wind is predicted (plan[k].predict at the
// node) the first time a query needs it in a decision. Points outside a box
// are answered by the plan itself. Stamps mark the nodes filled in this
// decision, so a new decision costs no clearing.
//
// Works with any plan (predict/planning.hpp). Winds are stored in float
// (rounding ~1e-8 v_c against interpolation errors of ~1e-3 v_c).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

struct WindGridParams {
  static constexpr std::size_t node_bytes = 16;  // one node: 3 floats and a stamp
  double spacing = 0.0;       // m between nodes (10 m suggested); 0: no grid
  double reach_factor = 1.25; // box half-width, in units of the paths' reach

  // The nodes of the grids of `slices` segments of `interval` [s] at ground
  // speed `speed` [m/s] (the boxes WindGrid::reset sizes), for sizing
  // checks before any work; 0 with no grid.
  [[nodiscard]] double nodes(std::size_t slices, double interval, double speed) const noexcept {
    if (!(spacing > 0.0)) return 0.0;
    double total = 0.0;
    for (std::size_t k = 0; k < slices; ++k) {
      const double reach = (static_cast<double>(k) + 1.0) * interval * speed * reach_factor + spacing;
      const double zreach = 0.25 * reach + spacing;
      const double nx = std::ceil(2.0 * reach / spacing) + 2.0;
      total += nx * nx * (std::ceil(2.0 * zreach / spacing) + 2.0);
    }
    return total;
  }

  void validate() const {
    detail::require(std::isfinite(spacing) && spacing >= 0.0, "WindGridParams.spacing", spacing,
                    "a finite number of metres >= 0 (0: no grid)");
    detail::require(std::isfinite(reach_factor) && reach_factor >= 1.0,
                    "WindGridParams.reach_factor", reach_factor, "a finite number >= 1");
  }
};

template <class Plan>
class WindGrid {
 public:
  // Sets the boxes for a decision from x0 (non-dimensional) with ground speed
  // `speed`, `slices` segments of `interval`, node spacing h (all
  // non-dimensional), over `plan`, which must outlive the decision.
  void reset(const Plan& plan, std::size_t slices, const Vec3& x0, double speed,
             double interval, double h, double reach_factor) {
    plan_ = &plan;
    h_ = h;
    inv_h_ = 1.0 / h;
    if (++stamp_ == 0) {  // wrapped: forget every stamp
      for (Node& n : nodes_) n.stamp = 0;
      stamp_ = 1;
    }
    boxes_.resize(slices);
    std::size_t total = 0;
    for (std::size_t k = 0; k < slices; ++k) {
      const double reach = (static_cast<double>(k) + 1.0) * interval * speed * reach_factor + h;
      const double zreach = 0.25 * reach + h;
      Box& b = boxes_[k];
      b.nx = b.ny = static_cast<int>(std::ceil(2.0 * reach * inv_h_)) + 2;
      b.nz = static_cast<int>(std::ceil(2.0 * zreach * inv_h_)) + 2;
      b.origin = Vec3{x0.x - reach, x0.y - reach, x0.z - zreach};
      b.first = total;
      total += static_cast<std::size_t>(b.nx) * b.ny * b.nz;
    }
    if (nodes_.size() < total) nodes_.resize(total);
  }

  // The wind of slice k at x: trilinear between the box's nodes, or the plan
  // itself outside the box.
  [[nodiscard]] Vec3 predict(std::size_t k, const Vec3& x) {
    const Box& b = boxes_[k];
    const double gx = (x.x - b.origin.x) * inv_h_;
    const double gy = (x.y - b.origin.y) * inv_h_;
    const double gz = (x.z - b.origin.z) * inv_h_;
    const double fx0 = std::floor(gx), fy0 = std::floor(gy), fz0 = std::floor(gz);
    if (!(fx0 >= 0.0 && fy0 >= 0.0 && fz0 >= 0.0 && fx0 < b.nx - 1 && fy0 < b.ny - 1 &&
          fz0 < b.nz - 1)) [[unlikely]] {
      ++outside_;
      return (*plan_)[k].predict(x);
    }
    const int ix = static_cast<int>(fx0), iy = static_cast<int>(fy0), iz = static_cast<int>(fz0);
    const double fx = gx - fx0, fy = gy - fy0, fz = gz - fz0;
    const std::size_t sy = static_cast<std::size_t>(b.nz);
    const std::size_t sx = static_cast<std::size_t>(b.ny) * sy;
    const std::size_t base = b.first + static_cast<std::size_t>(ix) * sx +
                             static_cast<std::size_t>(iy) * sy + static_cast<std::size_t>(iz);
    Vec3 c[2][2][2];
    for (int a = 0; a < 2; ++a)
      for (int e = 0; e < 2; ++e)
        for (int f = 0; f < 2; ++f) {
          Node& n = nodes_[base + a * sx + e * sy + static_cast<std::size_t>(f)];
          if (n.stamp != stamp_) [[unlikely]]
            fill(n, k, b, ix + a, iy + e, iz + f);
          c[a][e][f] = Vec3{n.w[0], n.w[1], n.w[2]};
        }
    const auto lerp = [](const Vec3& p, const Vec3& q, double t) { return p + (q - p) * t; };
    const Vec3 x00 = lerp(c[0][0][0], c[0][0][1], fz), x01 = lerp(c[0][1][0], c[0][1][1], fz);
    const Vec3 x10 = lerp(c[1][0][0], c[1][0][1], fz), x11 = lerp(c[1][1][0], c[1][1][1], fz);
    return lerp(lerp(x00, x01, fy), lerp(x10, x11, fy), fx);
  }

  // Queries answered by the plan (outside every box) and nodes filled, since
  // construction.
  [[nodiscard]] std::uint64_t outside() const noexcept { return outside_; }
  [[nodiscard]] std::uint64_t filled() const noexcept { return filled_; }

 private:
  struct Node {
    float w[3] = {0.0f, 0.0f, 0.0f};
    std::uint32_t stamp = 0;
  };
  struct Box {
    Vec3 origin;
    int nx = 0, ny = 0, nz = 0;
    std::size_t first = 0;
  };

  void fill(Node& n, std::size_t k, const Box& b, int i, int j, int l) {
    const Vec3 x = b.origin + Vec3{i * h_, j * h_, l * h_};
    const Vec3 w = (*plan_)[k].predict(x);
    n.w[0] = static_cast<float>(w.x);
    n.w[1] = static_cast<float>(w.y);
    n.w[2] = static_cast<float>(w.z);
    n.stamp = stamp_;
    ++filled_;
  }

  const Plan* plan_ = nullptr;
  double h_ = 1.0, inv_h_ = 1.0;
  std::uint32_t stamp_ = 0;
  std::vector<Box> boxes_;
  std::vector<Node> nodes_;
  std::uint64_t outside_ = 0, filled_ = 0;
};

}  // namespace soaring
