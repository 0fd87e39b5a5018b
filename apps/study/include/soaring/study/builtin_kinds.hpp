#pragma once
// The built-in glider kinds of the catalogue (soaring/study/catalogue.hpp),
// in a header so that a dynamics model registered later is compiled with
// each of them (register_dynamics<M, Kinds...>(), defined here):
//
//   random           uniformly random moves (the tables' lower bound);
//   partial          MCTS on a Gaussian process over the glider's last M
//                    samples, with the kernel of the key `kernel` (the
//                    paper's Kolmogorov kernel by default; one per t_m);
//   full             MCTS on the exact conditional mean of the current field
//                    (per-mode decay; the tables' upper bound);
//   partial-lattice  as partial, with the lattice's own covariance as prior;
//   full-scalar      as full, with the paper's scalar decay K(0, s).

#include <algorithm>
#include <string>
#include <tuple>

#include "soaring/predict/full_information.hpp"
#include "soaring/presets/gliders.hpp"
#include "soaring/study/catalogue.hpp"

namespace soaring::study {

struct RandomKind {
  static constexpr const char* name = "random";
  static constexpr const char* column = "random";
  static constexpr const char* description = "uniformly random moves (the lower bound)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    g.add(RandomPilot<D>(g.dynamics(), g.seed(), g.index()));
  }
};

// MCTS on a Gaussian process over the table `table` and the spec's memory.
template <Dynamics D>
void add_partial_glider(NewGlider<D>& g, const KernelTable& table) {
  GpParams gp;
  gp.memory_samples = g.memory_samples();
  g.add_mcts(CatalogueGp(table, gp));
}

struct PartialKind {
  static constexpr const char* name = "partial";
  static constexpr const char* column = "";
  static constexpr const char* description =
      "MCTS on a Gaussian process over the last M samples, with the kernel of `kernel` "
      "(per t_m)";
  static constexpr bool uses_memory = true;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    add_partial_glider(g, g.kernel_table());
  }
};

struct PartialLatticeKind {
  static constexpr const char* name = "partial-lattice";
  static constexpr const char* column = "lattice kernel, ";
  static constexpr const char* description =
      "as partial, with the lattice's own covariance (kernel lattice) as the prior";
  static constexpr bool uses_memory = true;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    add_partial_glider(g, g.kernel_table("lattice"));
  }
};

// MCTS on a full-information predictor P that the flight's gliders of the
// same horizon share, refreshed at every decision.
template <class P, Dynamics D>
void add_full_glider(NewGlider<D>& g, const std::string& name) {
  const std::string key = name + " " + std::to_string(g.horizon());
  P* full = g.template find_shared<P>(key);
  if (full == nullptr) {
    full = &g.template add_shared<P>(key, g.wind(), full_information_params(g.horizon()));
    g.on_decision([full](const FourierWind& f) { full->update(f); });
  }
  g.add_shared_mcts(*full);
}

struct FullKind {
  static constexpr const char* name = "full";
  static constexpr const char* column = "full information";
  static constexpr const char* description =
      "MCTS on the exact conditional mean of the current field (the upper bound)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    add_full_glider<FullPredictor>(g, name);
  }
};

struct FullScalarKind {
  static constexpr const char* name = "full-scalar";
  static constexpr const char* column = "full information, scalar decay";
  static constexpr const char* description =
      "as full, with the paper's scalar decay K(0, s) (ScalarDecay)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    add_full_glider<FullInformation<FourierWind, ScalarDecay>>(g, name);
  }
};

using BuiltinKinds =
    std::tuple<RandomKind, PartialKind, FullKind, PartialLatticeKind, FullScalarKind>;

// The model is registered first (a taken name changes nothing), then the
// kinds are compiled for its type.
template <class M, class... Kinds>
bool register_dynamics() {
  using D = model_type_t<M>;
  register_dynamics(dynamics_model<M>());
  [&]<class... Ks>(std::tuple<Ks...>*) {
    (add_kind_adder<Ks, D>(mutable_glider_kind(Ks::name)), ...);
  }(static_cast<BuiltinKinds*>(nullptr));
  (
      [&] {
        const auto names = glider_kind_names();
        if (std::find(names.begin(), names.end(), std::string(Kinds::name)) == names.end())
          register_glider_kind<Kinds, D>();
        else
          add_kind_adder<Kinds, D>(mutable_glider_kind(Kinds::name));
      }(),
      ...);
  return true;
}

}  // namespace soaring::study
