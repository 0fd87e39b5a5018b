#pragma once
// How the Mcts planner runs a decision's playouts (docs/planning.md#batched-playouts):
// the type Play, the fifth template argument of Mcts<P, D, Tree, Seg, Play>.
//
//   | expression                  | type | meaning                                          |
//   | --------------------------- | ---- | ------------------------------------------------ |
//   | S::in_flight(params)        | int  | playouts in flight (checks MctsParams.batch)     |
//   | S::Playouts<Search> r(params) |    | the schedule's state for one planner             |
//   | r.run(search, decision, n)  |      | runs playouts 0 .. n - 1 of the decision         |
//
// A schedule drives the planner through its search steps (the Search
// argument is the Mcts, which befriends the schedule): descend(virtual,
// decision, p) appends playout p's tree path to path() and returns its leaf;
// start_lane / lane_step / lane_done fly the random completion below the
// leaf; backup(path, len, lane) scores it into the path's nodes;
// undo_virtual_visits() takes back the visits a batch's descents counted.
//
//   Sequential: one playout after another, plain UCT (the default);
//     MctsParams::batch must be 1.
//   Batched: MctsParams::batch playouts in flight. The planner descends
//     `batch` times in a row, each descent counting the earlier ones of the
//     batch as visits without a value (virtual visits), flies their random
//     completions interleaved (independent dependency chains for the CPU to
//     overlap), undoes the virtual visits and backs the scores up in
//     playout order. Each playout draws the random moves it draws under
//     Sequential, so the result is deterministic for any batch; with
//     batch = 1 it builds Sequential's tree.

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "soaring/core/errors.hpp"
#include "soaring/plan/mcts/params.hpp"

namespace soaring {

template <class S>
concept PlayoutSchedule = requires(const MctsParams& p) {
  { S::in_flight(p) } -> std::convertible_to<int>;
};

struct Sequential {
  [[nodiscard]] static int in_flight(const MctsParams& p) {
    detail::require(p.batch == 1, "MctsParams.batch", p.batch,
                    "1 for Sequential playouts (Batched keeps more in flight)");
    return 1;
  }

  template <class Search>
  class Playouts {
   public:
    explicit Playouts(const MctsParams& p) { (void)in_flight(p); }
    void run(Search& s, std::uint64_t decision, int playouts) {
      for (int i = 0; i < playouts; ++i) {
        const auto p = static_cast<std::uint64_t>(i);
        s.clear_path();
        const int leaf = s.descend(false, decision, p);
        s.start_lane(lane_, leaf, p);
        while (!s.lane_done(lane_)) s.lane_step(lane_, decision);
        s.backup(s.path().data(), s.path().size(), lane_);
      }
    }

   private:
    typename Search::Lane lane_{};
  };
};

struct Batched {
  [[nodiscard]] static int in_flight(const MctsParams& p) {
    detail::require(p.batch >= 1 && p.batch <= MctsParams::max_batch, "MctsParams.batch", p.batch,
                    "an integer in [1, 64]");
    return p.batch;
  }

  template <class Search>
  class Playouts {
   public:
    explicit Playouts(const MctsParams& p) : batch_(in_flight(p)) {}
    void run(Search& s, std::uint64_t decision, int playouts) {
      for (int p0 = 0; p0 < playouts; p0 += batch_)
        run_batch(s, decision, p0, std::min(batch_, playouts - p0));
    }

   private:
    // Playouts p0 .. p0 + count - 1, with the earlier ones' virtual visits.
    void run_batch(Search& s, std::uint64_t decision, int p0, int count) {
      s.clear_path();
      const auto n = static_cast<std::size_t>(count);
      for (std::size_t b = 0; b < n; ++b) {
        start_[b] = s.path().size();
        const std::uint64_t p = static_cast<std::uint64_t>(p0) + b;
        const int leaf = s.descend(true, decision, p);
        s.start_lane(lanes_[b], leaf, p);
      }
      start_[n] = s.path().size();
      // The backups below count each playout once.
      s.undo_virtual_visits();
      // Interleaved completions: one segment of every unfinished lane per round.
      for (bool busy = true; busy;) {
        busy = false;
        for (std::size_t b = 0; b < n; ++b)
          if (!s.lane_done(lanes_[b])) {
            s.lane_step(lanes_[b], decision);
            busy = true;
          }
      }
      for (std::size_t b = 0; b < n; ++b)
        s.backup(s.path().data() + start_[b], start_[b + 1] - start_[b], lanes_[b]);
    }

    int batch_;
    std::array<std::size_t, MctsParams::max_batch + 1> start_{};  // each playout's path
    std::array<typename Search::Lane, MctsParams::max_batch> lanes_{};
  };
};

static_assert(PlayoutSchedule<Sequential> && PlayoutSchedule<Batched>);

}  // namespace soaring
