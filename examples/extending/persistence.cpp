// A new glider kind: MCTS on the persistence forecast, the wind ahead taken
// to be the wind last measured, `--kinds persistence`
// (docs/concepts.md#extending-the-catalogue): the forecast a GP must beat.
#include <cmath>

#include <soaring/study/catalogue.hpp>

namespace {

// A Predictor: observe, predict and variance (docs/concepts.md#predictor-soaringpredictconceptshpp).
struct Persistence {
  soaring::Vec3 last{};
  double sigma2 = 1.0;  // the prior variance, v_c^2 (the planner reads only the mean)
  void observe(double, const soaring::Vec3&, const soaring::Vec3& w) { last = w; }
  soaring::Vec3 predict(double, const soaring::Vec3&) const { return last; }
  double variance(double, const soaring::Vec3&) const { return sigma2; }
};

struct PersistenceKind {
  static constexpr const char* name = "persistence";
  static constexpr const char* column = "persistence";
  static constexpr const char* description = "MCTS on the persistence forecast (the last sample)";
  static constexpr bool uses_memory = false;  // one configuration per tau_c
  template <soaring::Dynamics D>
  static void add(soaring::study::NewGlider<D>& g) {
    const soaring::Scales& sc = g.wind_params().scales;
    g.add_mcts(Persistence{{}, std::pow(sc.velocity_to_nd(g.wind_params().sigma), 2)});
  }
};

const bool registered = soaring::study::register_glider_kind<PersistenceKind>();

}  // namespace
