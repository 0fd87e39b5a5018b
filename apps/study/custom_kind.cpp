// The study driver with one more glider kind: "partial-se", the
// partial-information glider with a squared-exponential prior instead of
// the Kolmogorov kernel (docs/reproducing.md#adding-a-glider-kind; the same
// prior is also `--kernel squared-exponential` for the kind partial). The
// kind is one struct and one registration; every key, file, the resume
// logic and the tables of the study work for it unchanged:
//
//   study_custom_kind --kinds random,partial,partial-se,full --memory 10 ...

#include <soaring/soaring.hpp>
#include <soaring/study/cli.hpp>
#include <soaring/study/catalogue.hpp>

namespace {

struct SquaredExponentialPartial {
  static constexpr const char* name = "partial-se";
  static constexpr const char* column = "squared-exponential, ";  // "..., t_m = 10 s"
  static constexpr const char* description =
      "as partial, with a squared-exponential prior (K = 1/2 at 53 m; time scale tau_c)";
  static constexpr bool uses_memory = true;

  // One glider: MCTS on a Gaussian process over the registered kernel
  // "squared-exponential", tabulated for this glider's horizon and memory.
  template <soaring::Dynamics D>
  static void add(soaring::study::NewGlider<D>& g) {
    soaring::GpParams gp;
    gp.memory_samples = g.memory_samples();
    g.add_mcts(soaring::study::CatalogueGp(g.kernel_table("squared-exponential"), gp));
  }
};

}  // namespace

int main(int argc, char** argv) {
  soaring::study::register_glider_kind<SquaredExponentialPartial>();
  return soaring::study::cli(argc, argv);
}
