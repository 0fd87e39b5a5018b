// The registry of glider kinds and the built-in kinds (soaring/study/kinds.hpp).

#include "soaring/study/kinds.hpp"

#include <cmath>
#include <deque>
#include <string>

#include "soaring/kernel/lattice_kernel.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/predict/full_information.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/presets/gliders.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

namespace {

// The planning horizon [s] of the task's planners.
template <Dynamics D>
double horizon(const TaskGliders<D>& task) {
  return planning_horizon(task.config().planner, task.dynamics().decision_interval());
}

struct RandomKind {
  static constexpr const char* name = "random";
  static constexpr const char* column = "random";
  static constexpr const char* description = "uniformly random moves (the lower bound)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    for (int g = 0; g < task.count(); ++g)
      task.add(RandomPilot<D>(task.dynamics(), task.planner_seed(), task.next()));
  }
};

// MCTS on a Gaussian process with the kernel table `table` and memory M.
template <Dynamics D, class K>
void add_partial_gliders(TaskGliders<D>& task, const K& table) {
  GpParams gp_params;
  gp_params.memory_samples = task.configuration().memory_samples;
  for (int g = 0; g < task.count(); ++g)
    task.add_mcts(GaussianProcess<K>(table, gp_params));
}

struct PartialKind {
  static constexpr const char* name = "partial";
  static constexpr const char* column = "";
  static constexpr const char* description =
      "MCTS on a Gaussian process over the last M samples, Kolmogorov kernel (per t_m)";
  static constexpr bool uses_memory = true;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    const auto& table = task.template hold<PartialKernel>(
        partial_kernel_table(task.wind_params(), horizon(task), task.configuration().memory_samples,
                             task.config().flight.sample_interval));
    add_partial_gliders(task, table);
  }
};

struct PartialLatticeKind {
  static constexpr const char* name = "partial-lattice";
  static constexpr const char* column = "lattice kernel, ";
  static constexpr const char* description =
      "as partial, with the lattice's own covariance (LatticeKernel) as the prior";
  static constexpr bool uses_memory = true;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    using Table = Tabulated<LatticeKernel>;
    const auto& table = task.template hold<Table>(planning_kernel_table(
        LatticeKernel(task.wind_params()), task.wind_params(), horizon(task),
        task.configuration().memory_samples,
        task.config().flight.sample_interval));
    add_partial_gliders(task, table);
  }
};

// MCTS on a full-information predictor P shared by the task's gliders.
template <class P, Dynamics D>
void add_full_gliders(TaskGliders<D>& task) {
  auto& full = task.template hold<P>(
      task.wind(), full_information_params(horizon(task)));
  task.on_decision([&full](const FourierWind& f) { full.update(f); });
  for (int g = 0; g < task.count(); ++g)
    task.add_shared_mcts(full);
}

struct FullKind {
  static constexpr const char* name = "full";
  static constexpr const char* column = "full information";
  static constexpr const char* description =
      "MCTS on the exact conditional mean of the current field (the upper bound)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    add_full_gliders<FullPredictor>(task);
  }
};

struct FullScalarKind {
  static constexpr const char* name = "full-scalar";
  static constexpr const char* column = "full information, scalar decay";
  static constexpr const char* description =
      "as full, with the paper's scalar decay K(0, s) (ScalarDecay)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    add_full_gliders<FullInformation<FourierWind, ScalarDecay>>(task);
  }
};

bool well_formed(const std::string& name) {
  if (name.empty() || name.front() == '-' || name.back() == '-')
    return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'))
      return false;
  return true;
}

// Stable references: kinds are never removed.
std::deque<GliderKind>& registry() {
  static std::deque<GliderKind> kinds{glider_kind<RandomKind>(), glider_kind<PartialKind>(),
                                      glider_kind<FullKind>(), glider_kind<PartialLatticeKind>(),
                                      glider_kind<FullScalarKind>()};
  return kinds;
}

}  // namespace

void register_glider_kind(GliderKind kind) {
  detail::require(well_formed(kind.name), "kinds", kind.name.empty() ? "\"\"" : kind.name,
                  "a kind name of lower-case letters, digits and inner '-'");
  for (const GliderKind& k : registry())
    detail::require(k.name != kind.name, "kinds", kind.name, "a name not registered yet");
  detail::require(static_cast<bool>(kind.build_glider) && static_cast<bool>(kind.build_sailplane),
                  "kinds", kind.name, "a kind with build functions for Glider and Sailplane");
  registry().push_back(std::move(kind));
}

const GliderKind& find_glider_kind(std::string_view name) {
  for (const GliderKind& k : registry())
    if (k.name == name)
      return k;
  detail::throw_invalid("kinds", name.empty() ? std::string("\"\"") : std::string(name),
                        "a non-empty list of " + detail::study::join(glider_kind_names(), ", "));
}

std::vector<std::string> glider_kind_names() {
  std::vector<std::string> out;
  for (const GliderKind& k : registry())
    out.push_back(k.name);
  return out;
}

}  // namespace soaring::study
