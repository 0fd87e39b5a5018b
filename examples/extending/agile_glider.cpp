// A new dynamics model: the paper's glider with a faster bank control, up
// to two 10-degree steps per decision, `--dynamics agile-glider`
// (docs/concepts.md#extending-the-catalogue). The physics is the Glider's;
// the control space (moves, allowed, hold, apply) is its own.
#include <cmath>
#include <cstdlib>

#include <soaring/study/catalogue.hpp>

namespace {

class AgileGlider : public soaring::Glider {
 public:
  using Glider::Glider;
  soaring::Moves moves(const soaring::GliderState& s) const {
    soaring::Moves m;
    for (int d = -2; d <= 2; ++d)
      if (allowed(s, d)) m.add(d);
    return m;
  }
  soaring::Moves all_moves() const {
    soaring::Moves m;
    for (int d = -2; d <= 2; ++d) m.add(d);
    return m;
  }
  bool allowed(const soaring::GliderState& s, int move) const {
    return std::abs(move) <= 2 && std::abs(level(s) + move) <= params().max_bank_level();
  }
  int hold(const soaring::GliderState& s, int move) const { return allowed(s, move) ? move : 0; }
  void apply(soaring::GliderState& s, int move) const {
    soaring::detail::require(allowed(s, move), "AgileGlider move", move,
                             "-2 .. +2 bank steps, staying inside the bank limit");
    s.bank = (level(s) + move) * params().bank_step();
  }

 private:
  int level(const soaring::GliderState& s) const {
    return static_cast<int>(std::lround(s.bank / params().bank_step()));
  }
};

struct AgileGliderModel {
  static constexpr const char* name = "agile-glider";
  static constexpr const char* description = "the paper's glider, up to two bank steps per move";
  static AgileGlider make(const soaring::study::StudyConfig& c) { return AgileGlider(c.glider); }
  // The steady straight glide's climb rate [m/s]: the Glider's (its physics).
  static double glide_climb(const AgileGlider& g) {
    const double cl = g.params().lift_coefficient, cd = g.params().drag_coefficient;
    const double h = std::hypot(cl, cd);
    return -std::sqrt(1.0 / h) * (cd / h) * g.scales().velocity;
  }
};

const bool registered = soaring::study::register_dynamics<AgileGliderModel>();

}  // namespace
