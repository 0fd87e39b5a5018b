// The catalogue's registries and its built-in kernels and dynamics models
// (soaring/study/catalogue.hpp). The built-in kinds are compiled for the
// Glider here and for the Sailplane in catalogue_sailplane.cpp (two
// translation units: the planner's instantiations build in parallel).

#include "soaring/study/catalogue.hpp"

#include <cmath>
#include <deque>
#include <string>

#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/lattice_kernel.hpp"
#include "soaring/kernel/squared_exponential.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

// catalogue_sailplane.cpp: the built-in kinds' adders for the Sailplane.
void add_builtin_sailplane_adders(std::deque<GliderKind>& kinds);

namespace {

bool well_formed(const std::string& name) {
  if (name.empty() || name.front() == '-' || name.back() == '-')
    return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'))
      return false;
  return true;
}

std::string shown(std::string_view name) {
  return name.empty() ? std::string("\"\"") : std::string(name);
}

// A registry: entries never removed (stable references), names unique.
template <class T>
void check_new(const std::deque<T>& entries, const std::string& name, const char* key) {
  detail::require(well_formed(name), key, shown(name),
                  "a name of lower-case letters, digits and inner '-'");
  for (const T& e : entries)
    detail::require(e.name != name, key, name, "a name not registered yet");
}
template <class T>
std::vector<std::string> names_of(const std::deque<T>& entries) {
  std::vector<std::string> out;
  for (const T& e : entries)
    out.push_back(e.name);
  return out;
}

// ---- kernels ----

std::deque<KernelModel>& kernels() {
  static std::deque<KernelModel> k = [] {
    std::deque<KernelModel> out;
    out.push_back({"kolmogorov", "the paper's continuum Kolmogorov kernel (KolmogorovKernel)",
                   [](const WindParams& w) { return AnyKernel(KolmogorovKernel(w)); }});
    out.push_back({"lattice", "the lattice's own covariance: the field's modes (LatticeKernel)",
                   [](const WindParams& w) { return AnyKernel(LatticeKernel(w)); }});
    out.push_back({"squared-exponential",
                   "a squared-exponential kernel with K = 1/2 at 53.3 m (as Kolmogorov's) "
                   "and time scale tau_c",
                   [](const WindParams& w) {
                     const Scales& sc = w.scales;
                     SquaredExponentialKernel k;
                     k.length = sc.length_to_nd(53.3) / std::sqrt(2.0 * std::log(2.0));
                     k.time = std::isinf(w.tau_c) ? w.tau_c : sc.time_to_nd(w.tau_c);
                     k.sigma2 = std::pow(sc.velocity_to_nd(w.sigma), 2);
                     k.validate();
                     return AnyKernel(k);
                   }});
    return out;
  }();
  return k;
}

// ---- kinds ----

template <class K>
GliderKind glider_only_kind() {
  GliderKind kind{std::string(K::name), std::string(K::column), std::string(K::description),
                  K::uses_memory, {}};
  add_kind_adder<K, Glider>(kind);
  return kind;
}

std::deque<GliderKind>& kinds() {
  static std::deque<GliderKind> k = [] {
    std::deque<GliderKind> out;
    [&]<class... Ks>(std::tuple<Ks...>*) {
      (out.push_back(glider_only_kind<Ks>()), ...);
    }(static_cast<BuiltinKinds*>(nullptr));
    add_builtin_sailplane_adders(out);
    return out;
  }();
  return k;
}

// ---- dynamics models ----

struct GliderModel {
  static constexpr const char* name = "glider";
  static constexpr const char* description =
      "the paper's glider: c_L = 1, c_D = 1/15, bank control, ~10 m/s";
  static Glider make(const StudyConfig& c) { return Glider(c.glider); }
  // c_L V^2 and c_D V^2 balance gravity (1): V^2 = 1 / |(c_L, c_D)|, and the
  // glide angle has sin(gamma) = c_D / |(c_L, c_D)|.
  static double glide_climb(const Glider& g) {
    const double cl = g.params().lift_coefficient, cd = g.params().drag_coefficient;
    const double h = std::hypot(cl, cd);
    return -std::sqrt(1.0 / h) * (cd / h) * g.scales().velocity;
  }
};

struct SailplaneModel {
  static constexpr const char* name = "sailplane";
  static constexpr const char* description =
      "a 15 m sailplane: parabolic polar, bank and c_L control, ~20-30 m/s (keys "
      "sailplane-cd0, sailplane-k, wing-loading, sailplane-cl-min, sailplane-cl-max)";
  static Sailplane make(const StudyConfig& c) { return Sailplane(c.sailplane_params()); }
  static double glide_climb(const Sailplane& s) {
    return s.steady_glide_velocity(s.start_lift_coefficient(), 0.0).z * s.scales().velocity;
  }
  // The c_L range only when not the default (earlier runs' files unchanged).
  static std::string config_keys(const StudyConfig& c) {
    const SailplaneParams d{};
    std::string range;
    if (c.sailplane.lift_coefficient_min != d.lift_coefficient_min)
      range += "sailplane-cl-min = " + detail::study::shortest(c.sailplane.lift_coefficient_min) + "\n";
    if (c.sailplane.lift_coefficient_max != d.lift_coefficient_max)
      range += "sailplane-cl-max = " + detail::study::shortest(c.sailplane.lift_coefficient_max) + "\n";
    return "sailplane-cd0 = " + detail::study::shortest(c.sailplane.zero_lift_drag) +
           "\nsailplane-k = " + detail::study::shortest(c.sailplane.induced_drag_factor) +
           "\nwing-loading = " + detail::study::shortest(c.sailplane.wing_loading) + "\n" + range;
  }
};

std::deque<DynamicsModel>& models() {
  static std::deque<DynamicsModel> m{dynamics_model<GliderModel>(),
                                     dynamics_model<SailplaneModel>()};
  return m;
}

std::string described(const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string out;
  for (const auto& [name, description] : entries)
    out += "  " + name + std::string(name.size() < 20 ? 20 - name.size() : 1, ' ') + description +
           "\n";
  return out;
}

}  // namespace

bool register_kernel(KernelModel model) {
  check_new(kernels(), model.name, "kernel");
  detail::require(static_cast<bool>(model.make), "kernel", model.name,
                  "a kernel with a make function");
  kernels().push_back(std::move(model));
  return true;
}

const KernelModel& find_kernel(std::string_view name) {
  for (const KernelModel& k : kernels())
    if (k.name == name)
      return k;
  detail::throw_invalid("kernel", shown(name), detail::study::join(kernel_names(), ", "));
}

std::vector<std::string> kernel_names() { return names_of(kernels()); }

KernelTable kernel_table(std::string_view name, const WindParams& wind, double horizon_s,
                         int memory_samples, double sample_interval, double reach_m) {
  return planning_kernel_table(find_kernel(name).make(wind), wind, horizon_s, memory_samples,
                               sample_interval, reach_m);
}

bool register_glider_kind(GliderKind kind) {
  check_new(kinds(), kind.name, "kinds");
  detail::require(!kind.adders.empty(), "kinds", kind.name,
                  "a kind compiled for at least one dynamics model");
  kinds().push_back(std::move(kind));
  return true;
}

const GliderKind& find_glider_kind(std::string_view name) {
  for (const GliderKind& k : kinds())
    if (k.name == name)
      return k;
  detail::throw_invalid("kinds", shown(name),
                        "a non-empty list of " + detail::study::join(glider_kind_names(), ", "));
}

GliderKind& mutable_glider_kind(std::string_view name) {
  for (GliderKind& k : kinds())
    if (k.name == name)
      return k;
  detail::throw_invalid("kinds", shown(name), detail::study::join(glider_kind_names(), ", "));
}

std::vector<std::string> glider_kind_names() { return names_of(kinds()); }

bool register_dynamics(DynamicsModel model) {
  check_new(models(), model.name, "dynamics");
  for (const DynamicsModel& m : models())
    detail::require(m.type != model.type, "dynamics", model.name,
                    "a type not registered under another name (" + m.name + ")");
  detail::require(model.make && model.flight && model.environment && model.glide_climb &&
                      model.config_keys,
                  "dynamics", model.name,
                  "a model with make, flight, environment, glide_climb and config_keys");
  models().push_back(std::move(model));
  return true;
}

const DynamicsModel& find_dynamics(std::string_view name) {
  for (const DynamicsModel& m : models())
    if (m.name == name)
      return m;
  detail::throw_invalid("dynamics", shown(name), detail::study::join(dynamics_names(), ", "));
}

const DynamicsModel* find_dynamics(std::type_index type) {
  for (const DynamicsModel& m : models())
    if (m.type == type)
      return &m;
  return nullptr;
}

std::vector<std::string> dynamics_names() { return names_of(models()); }

std::string catalogue_text() {
  std::vector<std::pair<std::string, std::string>> k, d, r;
  for (const GliderKind& x : kinds())
    k.emplace_back(x.name, x.description);
  for (const DynamicsModel& x : models())
    d.emplace_back(x.name, x.description);
  for (const KernelModel& x : kernels())
    r.emplace_back(x.name, x.description);
  return "Glider kinds (--kinds; a kind with memory is flown once per --memory):\n" +
         described(k) + "Dynamics models (--dynamics):\n" + described(d) +
         "Kernels (--kernel, the partial kind's prior):\n" + described(r);
}

}  // namespace soaring::study
