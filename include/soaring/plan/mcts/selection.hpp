#pragma once
// The tree policies of the Mcts planner (MctsParams::tree_policy,
// docs/planning.md#tree-policies): how a playout picks among a node's
// children once every child has been visited (unvisited children are tried
// first, in move order, under every policy).
//
//   TreePolicy::uct: the child with the largest
//       U_c = V_c + 2 C sqrt(2 ln N) / sqrt(N_c),   N = sum_b N_b,
//     the first of equals (UctTables, uct_child).
//   TreePolicy::proportional: a child drawn with probability w_c / sum_b w_b,
//       w_c = (V_c - V_min) / (V_max - V_min) + 1 / sqrt(N_c)
//     (the value term 0 for every child when all means are equal). The
//     reference code's (the authors') rule as intended: a normalised mean in
//     [0, 1] plus an exploration term. The range maps any sign of the means
//     into [0, 1] and is unchanged by adding a constant to every score or by
//     scaling them (the energy gains are negative for a sinking glider,
//     where dividing by the largest mean would flip the ordering); the worst
//     child's value term is 0, so it is kept alive by 1 / sqrt(N_c) alone.
//   TreePolicy::proportional_flt_min: the reference code's
//     normalisation as it is: the normaliser is a running maximum of the
//     children's means started at the smallest positive float,
//       m = max(FLT_MIN, max_b V_b),  w_c = max(0, V_c / m) + 1 / sqrt(N_c).
//     A child with a negative mean has value term 0; when every mean is
//     negative (a sinking glider) the draw is by 1 / sqrt(N_c) alone, which
//     evens out the visits: the search spreads nearly uniformly over the
//     children whatever their values.
//
// The proportional rules take one uniform u in [0, 1) per draw; the planner
// keys it by (seed, glider, decision, playout, tree level) in its own
// RngDomain::tree_policy stream, so a tree is the same on any thread count.
// Visits include a batch's virtual visits (MctsParams::batch).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "soaring/plan/mcts/params.hpp"

namespace soaring {

// sqrt(2 ln n) and 1 / sqrt(n), tabulated for n <= playouts + 1 (the counts
// of one decision; reused subtrees may exceed it and compute directly).
class UctTables {
 public:
  explicit UctTables(int playouts) {
    const auto table = static_cast<std::size_t>(playouts) + 2;
    log_.resize(table);
    inv_sqrt_.resize(table);
    log_[0] = 0.0;
    inv_sqrt_[0] = 0.0;  // never used: unvisited children are tried first
    for (std::size_t n = 1; n < table; ++n) {
      log_[n] = std::sqrt(2.0 * std::log(static_cast<double>(n)));
      inv_sqrt_[n] = 1.0 / std::sqrt(static_cast<double>(n));
    }
  }
  [[nodiscard]] double sqrt_2log(int n) const noexcept {
    return static_cast<std::size_t>(n) < log_.size()
               ? log_[static_cast<std::size_t>(n)]
               : std::sqrt(2.0 * std::log(static_cast<double>(n)));
  }
  [[nodiscard]] double inv_sqrt(int n) const noexcept {
    return static_cast<std::size_t>(n) < inv_sqrt_.size() ? inv_sqrt_[static_cast<std::size_t>(n)]
                                                          : 1.0 / std::sqrt(static_cast<double>(n));
  }

 private:
  std::vector<double> log_, inv_sqrt_;
};

// The UCT child among ch[0, count) (each with members `value` and `visits`,
// all visits >= 1): the index of the largest U_c, the first of equals.
template <class Child>
[[nodiscard]] int uct_child(const Child* ch, int count, double exploration,
                            const UctTables& tables) noexcept {
  int total = 0;
  for (int c = 0; c < count; ++c)
    total += ch[c].visits;
  const double bonus = 2.0 * exploration * tables.sqrt_2log(total);
  int best = 0;
  double best_u = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < count; ++c) {
    const double u = ch[c].value + bonus * tables.inv_sqrt(ch[c].visits);
    if (u > best_u) {
      best_u = u;
      best = c;
    }
  }
  return best;
}

// The weights w_c of a proportional policy (proportional or
// proportional_flt_min) for ch[0, count), all visits >= 1, into w[0, count);
// every weight is > 0.
template <class Child>
void proportional_weights(TreePolicy policy, const Child* ch, int count, double* w) noexcept {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  double m = static_cast<double>(std::numeric_limits<float>::min());  // FLT_MIN
  for (int c = 0; c < count; ++c) {
    lo = std::min(lo, ch[c].value);
    hi = std::max(hi, ch[c].value);
    m = std::max(m, ch[c].value);
  }
  const double range = hi - lo;
  for (int c = 0; c < count; ++c) {
    const double v = ch[c].value;
    const double norm = policy == TreePolicy::proportional ? (range > 0.0 ? (v - lo) / range : 0.0)
                                                           : std::max(0.0, v / m);
    w[c] = norm + 1.0 / std::sqrt(static_cast<double>(ch[c].visits));
  }
}

// The index drawn with probability w_c / sum_b w_b by the uniform u in
// [0, 1): the first c whose cumulative weight exceeds u sum_b w_b.
[[nodiscard]] inline int weighted_draw(const double* w, int count, double u) noexcept {
  double total = 0.0;
  for (int c = 0; c < count; ++c)
    total += w[c];
  const double target = u * total;
  double cumulative = 0.0;
  for (int c = 0; c + 1 < count; ++c) {
    cumulative += w[c];
    if (target < cumulative)
      return c;
  }
  return count - 1;  // also when rounding leaves target >= the last partial sum
}

// The child of a proportional policy drawn by u (proportional_weights,
// weighted_draw). count <= Moves::max_moves.
template <class Child>
[[nodiscard]] int proportional_child(TreePolicy policy, const Child* ch, int count,
                                     double u) noexcept {
  double w[Moves::max_moves];
  proportional_weights(policy, ch, count, w);
  return weighted_draw(w, count, u);
}

}  // namespace soaring
