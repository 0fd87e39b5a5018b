// The C++ oracle of the Python tests (python/tests/test_*.py): computes with
// the C++ API what a test computes through the bindings, for the same
// inputs, and prints the results as hexadecimal floats (exact). Built from
// the same headers with the same flags as the module.
//
//   soaring_py_oracle <command> [numbers...] < inputs
//
// Arguments and stdin are numbers (decimal or C99 hex floats); stdout has
// one line per output array: "<name> <count> <values...>" (values %a).
// Commands:
//   wind n tau_c sigma box seed advance_dt advances   stdin: points (x y z)*
//        -> velocities, jets (wind, dx, dy, dz per point)
//   lattice n seed oversample                         -> values [3, M, M, M]
//   spectrum n seed                                   -> k, energy, modes
//   kernel kind n tau_c box                           stdin: (r t)*
//        kind 0: KolmogorovKernel, 1: LatticeKernel, 2: partial_kernel_table(memory_samples 20)
//        -> values
//   gp n tau_c memory_samples samples                 stdin: samples x (t x y z wx wy wz),
//        then queries (t x y z)*  (the partial_kernel_table kernel)
//        -> mean, variance
//   step dynamics steps n seed                        stdin: x y z ux uy uz bank [cl]
//        dynamics 0: Glider, 1: Sailplane; RK4 steps of dt in the FourierWind (seed, n)
//        -> state (x y z ux uy uz bank cl) after each step
//   flight dynamics kind n tau_c seed duration gliders playouts depth memory_samples
//        kind 0 random, 1 full, 2 partial: the study's gliders 0..gliders-1 of one
//        field seeded `seed`, each keyed (seed, g), flown by the catalogue as a
//        study task flies them -> track<g> (13 doubles per row)

#include <soaring/presets/gliders.hpp>
#include <soaring/soaring.hpp>
#include <soaring/study/catalogue.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <any>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace soaring;

std::vector<double> read_stdin() {
  std::vector<double> v;
  std::string token;
  while (std::cin >> token) v.push_back(std::strtod(token.c_str(), nullptr));
  return v;
}

void print(const std::string& name, const std::vector<double>& v) {
  std::printf("%s %zu", name.c_str(), v.size());
  for (double x : v) std::printf(" %a", x);
  std::printf("\n");
}

double arg(char** argv, int i) { return std::strtod(argv[i], nullptr); }

WindParams wind_params(int n, double tau_c, std::uint64_t seed) {
  WindParams p;
  p.n = n;
  p.tau_c = tau_c;
  p.seed = seed;
  return p;
}

int wind(char** argv) {
  WindParams p = wind_params(static_cast<int>(arg(argv, 2)), arg(argv, 3),
                             static_cast<std::uint64_t>(arg(argv, 6)));
  p.sigma = arg(argv, 4);
  p.box_size = arg(argv, 5);
  FourierWind w(p);
  const double dt = arg(argv, 7);
  const int advances = static_cast<int>(arg(argv, 8));
  for (int i = 0; i < advances; ++i) w.advance(dt);
  const std::vector<double> in = read_stdin();
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i + 2 < in.size(); i += 3) pts.push_back({in[i], in[i + 1], in[i + 2]});
  std::vector<Vec3> out(pts.size());
  w.velocities(pts, out);
  std::vector<double> v;
  for (const Vec3& o : out) v.insert(v.end(), {o.x, o.y, o.z});
  print("velocities", v);
  std::vector<WindJet> jets(pts.size());
  w.jets(pts, jets);
  v.clear();
  for (const WindJet& j : jets)
    for (const Vec3& q : {j.wind, j.dx, j.dy, j.dz}) v.insert(v.end(), {q.x, q.y, q.z});
  print("jets", v);
  return 0;
}

int lattice(char** argv) {
  const FourierWind w(wind_params(static_cast<int>(arg(argv, 2)), 32.0,
                                  static_cast<std::uint64_t>(arg(argv, 3))));
  LatticeTransform t(w.n(), static_cast<int>(arg(argv, 4)));
  const GridField g = t.transform(w);
  std::vector<double> v;
  for (int c = 0; c < 3; ++c) {
    const auto comp = g.component(c);
    v.insert(v.end(), comp.begin(), comp.end());
  }
  print("lattice", v);
  return 0;
}

int spectrum(char** argv) {
  const FourierWind w(wind_params(static_cast<int>(arg(argv, 2)), 32.0,
                                  static_cast<std::uint64_t>(arg(argv, 3))));
  const ShellSpectrum s = shell_spectrum(w);
  print("k", s.k);
  print("energy", s.energy);
  print("modes", std::vector<double>(s.modes.begin(), s.modes.end()));
  return 0;
}

int kernel(char** argv) {
  const int kind = static_cast<int>(arg(argv, 2));
  WindParams p = wind_params(static_cast<int>(arg(argv, 3)), arg(argv, 4), 0);
  p.box_size = arg(argv, 5);
  const std::vector<double> in = read_stdin();
  std::vector<double> v;
  const KolmogorovKernel kol(p);
  const LatticeKernel lat(p);
  const PartialKernel tab =
      partial_kernel_table(p, planning_horizon(MctsParams{}, GliderParams{}.decision_interval), 20);
  for (std::size_t i = 0; i + 1 < in.size(); i += 2) {
    const double r = in[i], t = in[i + 1];
    v.push_back(kind == 0 ? kol(r, t) : kind == 1 ? lat(r, t) : tab(r, t));
  }
  print("values", v);
  return 0;
}

int gp(char** argv) {
  const WindParams p = wind_params(static_cast<int>(arg(argv, 2)), arg(argv, 3), 0);
  GpParams params;
  params.memory_samples = static_cast<int>(arg(argv, 4));
  const auto samples = static_cast<std::size_t>(arg(argv, 5));
  PartialPredictor g(
      partial_kernel_table(p, planning_horizon(MctsParams{}, GliderParams{}.decision_interval),
                           params.memory_samples),
      params);
  const std::vector<double> in = read_stdin();
  std::size_t i = 0;
  for (std::size_t s = 0; s < samples; ++s, i += 7)
    g.observe(in[i], {in[i + 1], in[i + 2], in[i + 3]}, {in[i + 4], in[i + 5], in[i + 6]});
  std::vector<double> mean, var;
  for (; i + 3 < in.size(); i += 4) {
    const Vec3 x{in[i + 1], in[i + 2], in[i + 3]};
    const Vec3 m = g.predict(in[i], x);
    mean.insert(mean.end(), {m.x, m.y, m.z});
    var.push_back(g.variance(in[i], x));
  }
  print("mean", mean);
  print("variance", var);
  return 0;
}

template <class D>
void steps(const D& d, typename D::State s, int count, const FourierWind& w) {
  std::vector<double> v;
  double t = 0.0;
  const double h = d.scales().time_to_nd(d.dt());
  for (int i = 0; i < count; ++i) {
    s = d.step(s, t, h, [&w](const Vec3& x, double) { return w.velocity(x); });
    t += h;
    v.insert(v.end(), {s.position.x, s.position.y, s.position.z, s.velocity.x, s.velocity.y,
                       s.velocity.z, s.bank, d.lift_coefficient(s)});
  }
  print("states", v);
}

int step(char** argv) {
  const int dynamics = static_cast<int>(arg(argv, 2));
  const int count = static_cast<int>(arg(argv, 3));
  const FourierWind w(wind_params(static_cast<int>(arg(argv, 4)), 32.0,
                                  static_cast<std::uint64_t>(arg(argv, 5))));
  const std::vector<double> in = read_stdin();
  if (dynamics == 0) {
    GliderState s{{in[0], in[1], in[2]}, {in[3], in[4], in[5]}, in[6]};
    steps(Glider{}, s, count, w);
  } else {
    SailplaneState s{{in[0], in[1], in[2]}, {in[3], in[4], in[5]}, in[6], in[7]};
    steps(Sailplane{}, s, count, w);
  }
  return 0;
}

// The study's gliders through the catalogue (the flight of a study task).
int flight(char** argv) {
  const int dynamics = static_cast<int>(arg(argv, 2));
  const int kind = static_cast<int>(arg(argv, 3));
  const auto seed = static_cast<std::uint64_t>(arg(argv, 6));
  const WindParams p = wind_params(static_cast<int>(arg(argv, 4)), arg(argv, 5), seed);
  const double duration = arg(argv, 7);
  const int gliders = static_cast<int>(arg(argv, 8));
  study::GliderSpec spec;
  spec.field_seed = spec.planner_seed = seed;
  spec.planner.playouts = static_cast<int>(arg(argv, 9));
  spec.planner.depth = static_cast<int>(arg(argv, 10));
  spec.memory_samples = static_cast<int>(arg(argv, 11));
  FourierWind wind(p);
  const study::DynamicsModel& model = study::find_dynamics(dynamics == 0 ? "glider" : "sailplane");
  const std::any d = dynamics == 0 ? std::any(Glider{}) : std::any(Sailplane{});
  const auto flight = model.flight(wind, d, FlightParams{});
  const char* names[] = {"random", "full", "partial"};
  for (int g = 0; g < gliders; ++g) {
    spec.glider = static_cast<std::uint64_t>(g);
    flight->add(study::find_glider_kind(names[kind]), spec, std::any{}, InitialCondition::paper);
  }
  flight->run(duration);
  for (int g = 0; g < gliders; ++g) {
    std::vector<double> v;
    for (const FlightRow& r : flight->track(static_cast<std::size_t>(g)))
      v.insert(v.end(), {r.t, r.x, r.y, r.z, r.bank, r.energy, r.drag, r.updraft, r.gust, r.wx,
                         r.wy, r.wz, r.lift});
    print("track" + std::to_string(g), v);
  }
  return 0;
}


}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: soaring_py_oracle <command> [numbers...]\n");
    return 2;
  }
  const std::string cmd = argv[1];
  const auto need = [&](int n) {
    if (argc < n + 2) {
      std::fprintf(stderr, "soaring_py_oracle %s: %d arguments needed\n", cmd.c_str(), n);
      std::exit(2);
    }
  };
  try {
    if (cmd == "wind") return need(7), wind(argv);
    if (cmd == "lattice") return need(3), lattice(argv);
    if (cmd == "spectrum") return need(2), spectrum(argv);
    if (cmd == "kernel") return need(4), kernel(argv);
    if (cmd == "gp") return need(4), gp(argv);
    if (cmd == "step") return need(4), step(argv);
    if (cmd == "flight") return need(10), flight(argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soaring_py_oracle: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "soaring_py_oracle: unknown command %s\n", cmd.c_str());
  return 2;
}
