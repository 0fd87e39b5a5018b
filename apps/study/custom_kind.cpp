// The study driver with one more glider kind: "partial-se", the
// partial-information glider with a squared-exponential prior instead of
// the Kolmogorov kernel (docs/reproducing.md#adding-a-glider-kind). The kind
// is one struct and one registration; every key, file, the resume logic and
// the tables of the study work for it unchanged:
//
//   study_custom_kind --kinds random,partial,partial-se,full --memory 10 ...

#include <cmath>

#include <soaring/soaring.hpp>
#include <soaring/study/cli.hpp>
#include <soaring/study/kinds.hpp>

namespace {

struct SquaredExponentialPartial {
  static constexpr const char* name = "partial-se";
  static constexpr const char* column = "squared-exponential, ";  // "..., t_m = 10 s"
  static constexpr const char* description =
      "as partial, with a squared-exponential prior (K = 1/2 at 53 m; time scale tau_c)";
  static constexpr bool uses_memory = true;

  template <soaring::Dynamics D>
  static void build(soaring::study::TaskGliders<D>& task) {
    using namespace soaring;
    const WindParams& wind = task.wind_params();
    const Scales& sc = wind.scales;
    // Half correlation at 53.3 m, as the Kolmogorov kernel (non-dimensional).
    SquaredExponentialKernel kernel;
    kernel.length = sc.length_to_nd(53.3) / std::sqrt(2.0 * std::log(2.0));
    kernel.time = std::isinf(wind.tau_c) ? wind.tau_c : sc.time_to_nd(wind.tau_c);
    kernel.sigma2 = std::pow(sc.velocity_to_nd(wind.sigma), 2);
    kernel.validate();
    GpParams gp_params;
    gp_params.memory_samples = task.configuration().memory_samples;
    using Gp = GaussianProcess<SquaredExponentialKernel>;
    for (int g = 0; g < task.count(); ++g)
      task.add_mcts(Gp(kernel, gp_params));
  }
};

}  // namespace

int main(int argc, char** argv) {
  soaring::study::register_glider_kind<SquaredExponentialPartial>();
  return soaring::study::cli(argc, argv);
}
