#pragma once
// The tree policies of the Mcts planner (docs/planning.md#tree-policies):
// how a playout picks among a node's children. A tree policy is a type, the
// third template argument of Mcts<P, D, Tree>:
//
//   | expression                     | type | meaning                                       |
//   | ------------------------------ | ---- | --------------------------------------------- |
//   | T t(params)                    |      | from the planner's MctsParams                 |
//   | t.select(ch, count, n, draw)   | int  | the index in [0, count) of the child to visit |
//
// for children ch[0, count) with members `value` (the running mean score)
// and `visits` (a batch's virtual visits included, MctsParams::batch), n the
// parent's visits, and `draw()` a uniform in [0, 1) that a randomised rule
// may call once (the
// planner keys it by (seed, glider, decision, playout, tree level) in a
// stream of its own, RngDomain::tree_policy, so a tree is the same on any
// thread count). select must not allocate. Two optional traits change the
// descent: `T::tries_unvisited_first` (default true: the planner visits a
// node's unvisited children first, in move order, and calls select only
// when every child has been visited, visits >= 1) and
// `T::expands_random_child` (default false: a playout adds one node, the
// first unvisited one it reaches; true: also one uniformly drawn child of
// it). Policies:
//
//   Uct: the child with the largest
//       U_c = V_c + 2 C sqrt(2 ln N) / sqrt(N_c),   N = sum_b N_b,
//     the first of equals, C = MctsParams::exploration (the default).
//   Proportional: a child drawn with probability w_c / sum_b w_b,
//       w_c = (V_c - V_min) / (V_max - V_min) + 1 / sqrt(N_c)
//     (the value term 0 for every child when all means are equal): a
//     normalised mean in [0, 1] plus an exploration term. The range maps
//     any sign of the means into [0, 1] and is unchanged by adding a
//     constant to every score or by scaling them (the energy gains are
//     negative for a sinking glider, where dividing by the largest mean
//     would flip the ordering); the worst child's value term is 0, so it is
//     kept alive by 1 / sqrt(N_c) alone.
//   ProportionalFltMin: the normaliser is a running maximum of the
//     children's means started at the smallest positive float,
//       m = max(FLT_MIN, max_b V_b),  w_c = max(0, V_c / m) + 1 / sqrt(N_c).
//     A child with a negative mean has value term 0; when every mean is
//     negative (a sinking glider) the draw is by 1 / sqrt(N_c) alone, which
//     evens out the visits: the search spreads nearly uniformly over the
//     children whatever their values.
//   ReferenceRoulette<U = std::ratio<1, 2>>: the authors' code's rule. Unvisited
//     children are not tried first: while at most one child has been
//     visited, a child is drawn uniformly; otherwise by roulette with
//       w_c = (V_c - V_min) / (max(FLT_MIN, V_max) - V_min) + 1 / sqrt(n)
//     for a visited child (V_min, V_max over the visited children; the
//     value term 0 when V_max = V_min > 0, where the expression is 0 / 0)
//     and w_c = U + 1 / sqrt(n) for an unvisited one (U = 1 in an older
//     revision: ReferenceRoulette<std::ratio<1>>). A playout that reaches a new node
//     also adds one uniformly drawn child of it.
// The proportional rules and the roulette ignore MctsParams::exploration.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <ratio>
#include <vector>

#include "soaring/dynamics/concepts.hpp"
#include "soaring/plan/mcts/params.hpp"

namespace soaring {

// A child's statistics as the tree policies read them (the planner passes
// its own node records, which have these members).
struct TreeChild {
  double value = 0.0;
  int visits = 0;
};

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

class Uct {
 public:
  explicit Uct(const MctsParams& p) : exploration_(p.exploration), tables_(p.playouts) {}

  template <class Child, class Draw>
  [[nodiscard]] int select(const Child* ch, int count, int /*parent_visits*/,
                           Draw&& /*draw*/) const noexcept {
    int total = 0;
    for (int c = 0; c < count; ++c)
      total += ch[c].visits;
    const double bonus = 2.0 * exploration_ * tables_.sqrt_2log(total);
    int best = 0;
    double best_u = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < count; ++c) {
      const double u = ch[c].value + bonus * tables_.inv_sqrt(ch[c].visits);
      if (u > best_u) {
        best_u = u;
        best = c;
      }
    }
    return best;
  }

 private:
  double exploration_;
  UctTables tables_;
};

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

namespace detail {
// A proportional rule from its weights: Rule::weights(ch, count, w) fills
// w[0, count) with the (positive) weights, select draws by them.
template <class Rule>
struct ProportionalDraw {
  template <class Child, class Draw>
  [[nodiscard]] int select(const Child* ch, int count, int /*parent_visits*/,
                           Draw&& draw) const noexcept {
    double w[Moves::max_moves];
    Rule::weights(ch, count, w);
    return weighted_draw(w, count, draw());
  }
};
}  // namespace detail

struct Proportional : detail::ProportionalDraw<Proportional> {
  Proportional() = default;
  explicit Proportional(const MctsParams&) {}
  template <class Child>
  static void weights(const Child* ch, int count, double* w) noexcept {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int c = 0; c < count; ++c) {
      lo = std::min(lo, ch[c].value);
      hi = std::max(hi, ch[c].value);
    }
    const double range = hi - lo;
    for (int c = 0; c < count; ++c)
      w[c] = (range > 0.0 ? (ch[c].value - lo) / range : 0.0) +
             1.0 / std::sqrt(static_cast<double>(ch[c].visits));
  }
};

struct ProportionalFltMin : detail::ProportionalDraw<ProportionalFltMin> {
  ProportionalFltMin() = default;
  explicit ProportionalFltMin(const MctsParams&) {}
  template <class Child>
  static void weights(const Child* ch, int count, double* w) noexcept {
    double m = static_cast<double>(std::numeric_limits<float>::min());  // FLT_MIN
    for (int c = 0; c < count; ++c)
      m = std::max(m, ch[c].value);
    for (int c = 0; c < count; ++c)
      w[c] = std::max(0.0, ch[c].value / m) + 1.0 / std::sqrt(static_cast<double>(ch[c].visits));
  }
};

// Unvisited: the unvisited children's value term as a std::ratio (1/2, or
// std::ratio<1> for the older revision; a ratio rather than a double
// template argument, which not every C++20 compiler takes yet).
template <class Unvisited = std::ratio<1, 2>>
struct ReferenceRoulette {
  static constexpr bool tries_unvisited_first = false;
  static constexpr bool expands_random_child = true;
  static constexpr double unvisited_weight =
      static_cast<double>(Unvisited::num) / static_cast<double>(Unvisited::den);

  ReferenceRoulette() = default;
  explicit ReferenceRoulette(const MctsParams&) {}

  // The weights of the roulette (at least two children visited).
  template <class Child>
  static void weights(const Child* ch, int count, int parent_visits, double* w) noexcept {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int c = 0; c < count; ++c)
      if (ch[c].visits > 0) {
        lo = std::min(lo, ch[c].value);
        hi = std::max(hi, ch[c].value);
      }
    const double range = std::max(static_cast<double>(std::numeric_limits<float>::min()), hi) - lo;
    const double explore = 1.0 / std::sqrt(static_cast<double>(std::max(parent_visits, 1)));
    for (int c = 0; c < count; ++c)
      w[c] = (ch[c].visits > 0 ? (range > 0.0 ? (ch[c].value - lo) / range : 0.0) : unvisited_weight) +
             explore;
  }

  template <class Child, class Draw>
  [[nodiscard]] int select(const Child* ch, int count, int parent_visits,
                           Draw&& draw) const noexcept {
    int visited = 0;
    for (int c = 0; c < count; ++c) visited += ch[c].visits > 0;
    if (visited <= 1) return std::min(count - 1, static_cast<int>(draw() * count));
    double w[Moves::max_moves];
    weights(ch, count, parent_visits, w);
    return weighted_draw(w, count, draw());
  }
};

namespace detail {
struct ZeroDraw {
  double operator()() const noexcept { return 0.0; }
};
}  // namespace detail

// A tree policy (the table above).
template <class T>
concept TreePolicy =
    std::constructible_from<T, const MctsParams&> &&
    requires(const T t, const TreeChild* ch, int count, int n, detail::ZeroDraw draw) {
      { t.select(ch, count, n, draw) } -> std::convertible_to<int>;
    };

// The optional traits of a tree policy (defaults: true, false).
template <class T>
inline constexpr bool tries_unvisited_first = [] {
  if constexpr (requires { T::tries_unvisited_first; })
    return static_cast<bool>(T::tries_unvisited_first);
  else
    return true;
}();
template <class T>
inline constexpr bool expands_random_child = [] {
  if constexpr (requires { T::expands_random_child; })
    return static_cast<bool>(T::expands_random_child);
  else
    return false;
}();

static_assert(TreePolicy<Uct> && TreePolicy<Proportional> && TreePolicy<ProportionalFltMin> &&
              TreePolicy<ReferenceRoulette<>>);

}  // namespace soaring
