// Configurations, tasks and field seeds (soaring/study/tasks.hpp).

#include "soaring/study/tasks.hpp"

#include <cmath>

#include "soaring/core/random.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

std::uint64_t field_seed(std::uint64_t seed, std::uint64_t field) noexcept {
  const CounterRng rng(seed, RngDomain::user);
  return rng.bits(field, 0x5354554459464c44ULL /* "STUDYFLD" */)[0];
}

std::string StudyConfiguration::id() const {
  std::string s = std::isinf(tau_c) ? "frozen" : "tau" + detail::study::shortest(tau_c);
  s += "_";
  s += kind;
  if (memory_samples > 0)
    s += "_tm" + detail::study::shortest(t_m);
  return s;
}

std::string Task::id() const { return configuration.id() + "_f" + std::to_string(field); }

std::vector<StudyConfiguration> configurations(const StudyConfig& c) {
  std::vector<StudyConfiguration> out;
  for (double tau : c.tau_c)
    for (const std::string& k : c.kinds) {
      if (find_glider_kind(k).uses_memory) {
        for (double tm : c.memory_s)
          out.push_back({tau, k, tm, c.memory_samples(tm)});
      } else {
        out.push_back({tau, k, 0.0, 0});
      }
    }
  return out;
}

std::vector<Task> tasks(const StudyConfig& c) {
  std::vector<Task> out;
  for (const StudyConfiguration& conf : configurations(c))
    for (int f = 0; f < c.fields; ++f)
      out.push_back({out.size(), conf, f});
  return out;
}

}  // namespace soaring::study
