// polar: the still-air polars of the two dynamics models (docs/dynamics.md),
// sink rate against airspeed in steady flight.
//
//   Glider     its straight glide and its steady turns at bank 10 .. 40 deg
//              (c_L = 1 fixed);
//   Sailplane  every lift level c_L_min .. c_L_max, straight and at one bank
//              (--bank, default 30 deg).
//
// Each point is flown by the library's RK4 from level flight at the closed
// form's airspeed until the phugoid has died out (3000 s), then measured over
// 100 s; the closed form of the steady helix,
//   V^2 = 1 / (kappa sqrt((c_L cos mu)^2 + c_D^2)),  sin(gamma) = kappa c_D V^2,
//   sink = V sin(gamma),  radius = cos^2(gamma) / (kappa c_L sin mu),
// is written beside it, and the program fails if they differ by more than
// 1e-5 m/s: the straight glide is a fixed point of RK4, but in a turn the
// velocity rotates and RK4's error of O((omega dt)^4) shifts the helix
// slightly (1e-7 of the airspeed at the Glider's 40 deg, omega dt = 0.037). CSV columns (SI): model, bank_deg, lift_coefficient,
// airspeed_mps, sink_mps (integrated), airspeed_closed_mps, sink_closed_mps,
// radius_m (empty when straight).
//
//   polar [--out polar.csv] [--bank 30] [--sailplane-cd0 ...] [--sailplane-k ...]
//         [--wing-loading 35]
// Plot: examples/plots/polar.py polar.csv docs/figures/polar.png

#include <CLI/CLI.hpp>
#include <soaring/io/csv.hpp>
#include <soaring/soaring.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace {

using soaring::Vec3;

constexpr double deg = std::numbers::pi / 180.0;

// Ten significant digits: the levels' rounding (0.30000000000000004) hidden.
std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

struct Point {
  double airspeed = 0, sink = 0, radius = 0;  // non-dimensional
};

// The closed form of the steady helix in still air (see the header comment).
Point closed_form(double kappa, double cl, double cd, double bank) {
  const double a = cl * std::cos(bank);
  const double v2 = 1.0 / (kappa * std::sqrt(a * a + cd * cd));
  const double sin_gamma = kappa * cd * v2;
  const double cos2 = 1.0 - sin_gamma * sin_gamma;
  Point p;
  p.airspeed = std::sqrt(v2);
  p.sink = p.airspeed * sin_gamma;
  p.radius = bank == 0.0 ? INFINITY : cos2 / (kappa * cl * std::sin(bank));
  return p;
}

// Flies state s (its controls held) in still air: 3000 s to settle, then
// 100 s measured (sink from the height lost, radius from the turn rate).
template <soaring::Dynamics D>
Point integrate(const D& d, typename D::State s) {
  const auto still = [](const Vec3&, double) { return Vec3{}; };
  const double dt = d.scales().time_to_nd(d.dt());
  const auto steps = [&](double t) { return static_cast<long>(std::lround(t / dt)); };
  for (long i = 0; i < steps(3000.0); ++i) s = soaring::rk4_step(d, s, 0.0, dt, still);
  const double z0 = s.position.z;
  double turned = 0.0, prev = std::atan2(s.velocity.y, s.velocity.x);
  const long n = steps(100.0);
  for (long i = 0; i < n; ++i) {
    s = soaring::rk4_step(d, s, 0.0, dt, still);
    const double h = std::atan2(s.velocity.y, s.velocity.x);
    turned += std::remainder(h - prev, 2.0 * std::numbers::pi);
    prev = h;
  }
  const double time = static_cast<double>(n) * dt;
  Point p;
  p.airspeed = soaring::norm(s.velocity);
  p.sink = (z0 - s.position.z) / time;
  const double omega = turned / time;
  p.radius = std::abs(omega) < 1e-12 ? INFINITY
                                     : std::hypot(s.velocity.x, s.velocity.y) / std::abs(omega);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"polar: still-air sink rate against airspeed of the Glider and the Sailplane"};
  std::string out = "polar.csv";
  double bank_deg = 30.0;
  soaring::SailplaneParams sp;
  app.add_option("--out", out, "CSV file to write");
  app.add_option("--bank", bank_deg, "the sailplane's turning bank [deg] (a whole bank step)");
  app.add_option("--sailplane-cd0", sp.zero_lift_drag, "zero-lift drag coefficient c_D0");
  app.add_option("--sailplane-k", sp.induced_drag_factor, "induced-drag factor k");
  app.add_option("--wing-loading", sp.wing_loading, "wing loading m/S [kg/m^2]");
  CLI11_PARSE(app, argc, argv);

  try {
    using namespace soaring;
    const Glider glider;
    const Sailplane sail(sp);
    const Scales& sc = sail.scales();
    CsvWriter csv(out,
                  "model,bank_deg,lift_coefficient,airspeed_mps,sink_mps,airspeed_closed_mps,"
                  "sink_closed_mps,radius_m");
    double worst = 0.0;
    const auto row = [&](const char* model, double bank, double cl, const Point& f,
                         const Point& c) {
      worst = std::max({worst, std::abs(f.sink - c.sink) * sc.velocity,
                        std::abs(f.airspeed - c.airspeed) * sc.velocity});
      const std::string radius = std::isinf(f.radius) ? "" : text(sc.length_to_si(f.radius));
      csv.row(model, text(bank / deg), text(cl), text(sc.velocity_to_si(f.airspeed)),
              text(sc.velocity_to_si(f.sink)), text(sc.velocity_to_si(c.airspeed)),
              text(sc.velocity_to_si(c.sink)), radius);
    };

    const GliderParams& glider_params = glider.params();
    for (int level = 0; level <= glider_params.max_bank_level(); ++level) {
      const double bank = level * glider_params.bank_step();
      const Point c = closed_form(1.0, glider_params.lift_coefficient,
                                  glider_params.drag_coefficient, bank);
      GliderState s;
      s.velocity = {c.airspeed, 0.0, 0.0};
      glider.set_bank(s, bank);
      row("glider", bank, glider_params.lift_coefficient, integrate(glider, s), c);
    }
    const SailplaneParams& p = sail.params();
    for (const double bank : {0.0, bank_deg * deg}) {
      for (int l = 0; l < p.lift_levels(); ++l) {
        const double cl = p.lift_coefficient_of(l);
        const Point c = closed_form(sail.wing_loading_factor(), cl, sail.drag_coefficient(cl), bank);
        SailplaneState s;
        s.velocity = {c.airspeed, 0.0, 0.0};
        s.bank = bank;
        s.lift_coefficient = cl;
        sail.validate(s);
        row("sailplane", bank, cl, integrate(sail, s), c);
      }
    }
    csv.commit();
    std::fprintf(stderr,
                 "polar: wrote %s; integrated vs closed form: largest difference %.2e m/s\n",
                 out.c_str(), worst);
    if (!(worst < 1e-5)) {
      std::fprintf(stderr, "polar: the integration does not reproduce the closed form\n");
      return 1;
    }
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "polar: %s\n", e.what());
    return 2;
  }
  return 0;
}
