#pragma once
// A flight: one wind field and G gliders of one Dynamics model flying in it
// together (docs/flight.md).
//
// Per integration step dt (GliderParams::dt), at time t_n = t_0 + n dt:
//   1. every field_step the field advances (FourierWind: its exact OU update,
//      or Euler-Maruyama with WindParams::update, over the step);
//      the wind is piecewise constant in time, so each glider's energy
//      eps = V^2/2 + z jumps there by 1/2 |u - w_new|^2 - 1/2 |u - w_old|^2,
//      which is the dw/dt part of the gust term and is added to it;
//   2. every sample_interval each pilot observes (t, x, w(x, t)) at its glider;
//   3. every decision interval the on_decision hooks run (e.g. a shared
//      FullInformation predictor's update(field)), then every pilot decides
//      its bank move (OpenMP over gliders);
//   4. every record_interval a row per glider is recorded;
//   5. all gliders take one step of the dynamics' integrator (RK4 unless the
//      model names another, dynamics/integrators.hpp) in the exact wind:
//      the field is evaluated at every stage of every glider in one batch
//      (the mode sum reads the modes once per batch). The drag
//      (Dynamics::drag_power) and updraft w_z components are integrated with
//      the same stages; the gust is the residual
//      eps - eps_0 - drag - updraft at every row (GustTerm::residual, the
//      default) or, for a WindFieldWithJets, integrated: -v . (u . grad) w
//      from the Jacobian at the stages plus the jumps of 1.
//      (GustTerm::integrated, four times the cost of the wind alone).
// The same seed gives the same numbers on any thread count: the field's
// evaluation and update are thread-count independent, each pilot decides
// from its own state and keyed random streams, and nothing is reduced across
// gliders.
//
// Units: FlightParams are SI seconds; the rows (FlightRow) are SI (s, m,
// degrees; energies as energy heights eps l_c in m, so d/dt of them is in
// m/s); states and budgets are non-dimensional.

#include <cmath>
#include <concepts>
#include <cstdint>
#include <exception>
#include <functional>
#include <numbers>
#include <span>
#include <variant>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/wind/concepts.hpp"

namespace soaring {

// How the gust component -v . Dw/Dt is obtained (the other two are always
// integrated with the RK4 stages).
enum class GustTerm {
  // eps - eps_0 - drag - updraft at every row: equal to the integral up to
  // the integrator's error (3e-6 m over 60 s, tests/test_flight.cpp), and the
  // wind alone is evaluated at the stages (one mode sum per stage and glider).
  residual,
  // integrated along the path from the field's Jacobian at every stage plus
  // the jumps at field updates (needs a WindFieldWithJets; four mode sums per
  // stage and glider): the energy identity as an independent check.
  integrated
};

struct FlightParams {
  double sample_interval = 0.5;  // s between samples into each glider's memory
  double field_step = 0.5;       // s between field updates
  double record_interval = 0.5;  // s between recorded rows
  GustTerm gust = GustTerm::residual;

  // Each interval must be a positive integer multiple of the glider's dt.
  // dt: the dynamics' integration step [s].
  void validate(double dt) const {
    const auto check = [&](double v, const char* name) {
      detail::require_positive(v, name);
      const double steps = v / dt;
      detail::require(steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) < 1e-9, name, v,
                      "a positive integer multiple of the dynamics' dt = " +
                          detail::to_text(dt) + " s");
    };
    check(sample_interval, "FlightParams.sample_interval");
    check(field_step, "FlightParams.field_step");
    check(record_interval, "FlightParams.record_interval");
    detail::require(gust == GustTerm::residual || gust == GustTerm::integrated,
                    "FlightParams.gust", static_cast<int>(gust),
                    "GustTerm::residual or GustTerm::integrated");
  }
};

// One recorded row of one glider (SI).
struct FlightRow {
  double t;        // s
  double x, y, z;  // m
  double bank;     // deg
  double energy;   // eps l_c = V^2 / (2 g) + z, m
  double drag, updraft, gust;  // integrated components since the start, m
  double wx, wy, wz;           // the wind at the glider, m/s
  double lift;                 // the lift coefficient c_L held
};

// Initial states (docs/flight.md#initial-states-initial_state): position
// uniform in the box, heading uniform, the rest by the dynamics
// (Dynamics::start with the InitialCondition). For the Glider, paper:
// horizontal ground velocity 10 m/s, bank 0; reference (the authors' code):
// bank uniform over the levels, velocity the steady straight glide in still
// air (airspeed 9.99 m/s, sink 0.6645 m/s). Drawn from (seed, glider) alone.
template <Dynamics D>
typename D::State initial_state(const D& dynamics, double box_length, std::uint64_t seed,
                                std::uint64_t index,
                                InitialCondition kind = InitialCondition::paper) {
  detail::require_positive(box_length, "initial_state box_length");
  const CounterRng rng(seed, RngDomain::glider_initial);
  const auto b = rng.bits(index, 0);
  const auto b2 = rng.bits(index, 1);
  const Vec3 x = Vec3{detail::u01_closed_open(b[0]), detail::u01_closed_open(b[1]),
                      detail::u01_closed_open(b[2])} *
                 box_length;
  const double heading = 2.0 * std::numbers::pi * detail::u01_closed_open(b[3]);
  return start_state(dynamics, x, heading, kind, detail::u01_closed_open(b2[0]));
}

template <WindField Field, Dynamics D, Pilot... Pilots>
class Flight {
  static_assert((std::same_as<typename Pilots::dynamics_type, D> && ...),
                "Flight<Field, D, Pilots...>: every pilot must fly the dynamics D");

 public:
  using State = typename D::State;
  using Step = typename integrator_t<D>::template Step<State>;
  using AnyPilot = std::variant<Pilots...>;
  static constexpr bool has_jets = WindFieldWithJets<Field>;

  Flight(Field& field, const D& dynamics, const FlightParams& params = {})
      : field_(&field), dynamics_(dynamics), params_((params.validate(dynamics.dt()), params)) {
    if (params_.gust == GustTerm::integrated && !has_jets)
      detail::throw_invalid("FlightParams.gust", static_cast<int>(params_.gust),
                            "GustTerm::residual for a field without jets (WindFieldWithJets)");
    integrate_gust_ = params_.gust == GustTerm::integrated;
    const Scales& sc = dynamics_.scales();
    dt_ = sc.time_to_nd(dynamics_.dt());
    length_ = sc.length();
    velocity_ = sc.velocity;
    time_si_ = sc.time;
    const auto steps = [&](double seconds) {
      return static_cast<std::int64_t>(std::llround(seconds / dynamics_.dt()));
    };
    field_steps_ = steps(params_.field_step);
    sample_steps_ = steps(params_.sample_interval);
    decision_steps_ = steps(dynamics_.decision_interval());
    record_steps_ = steps(params_.record_interval);
    field_dt_ = sc.time_to_nd(params_.field_step);
    t0_ = field.time();
  }

  // Adds a glider flown by `pilot` from `start` (a valid state of the
  // dynamics); returns its index. Gliders can be added before the first
  // run() only.
  std::size_t add(AnyPilot pilot, const State& start) {
    detail::require(n_ == 0, "Flight::add", static_cast<double>(n_),
                    "before the first run() (step 0)");
    validate_state(dynamics_, start);
    pilots_.push_back(std::move(pilot));
    states_.push_back(start);
    budgets_.emplace_back();
    start_energy_.push_back(0.0);
    tracks_.emplace_back();
    return pilots_.size() - 1;
  }

  // Runs before the pilots decide, once per decision instant, with the field
  // at that instant (e.g. [&](const FourierWind& f) { full.update(f); }).
  void on_decision(std::function<void(const Field&)> hook) { hooks_.push_back(std::move(hook)); }

  // The longest flight (s of flight time): its rows (every record interval,
  // per glider) stay bounded.
  static constexpr double max_seconds = 1e6;

  // Flies every glider for `duration` seconds (a multiple of dt; the flight's
  // time stays within max_seconds). Events of the final instant that need no
  // decision (field update, row) happen at its end, so a 100 s run has its
  // last row at 100 s.
  void run(double duration) {
    run(duration, [] {});
  }
  // The same, calling check() before every step: a long run can be stopped
  // by an exception from it (the Python binding's Ctrl-C).
  template <class Check>
  void run(double duration, Check&& check) {
    detail::require(std::isfinite(duration) && duration >= 0.0, "Flight::run duration",
                    duration, "a finite number of seconds >= 0");
    const double steps_real = duration / dynamics_.dt();
    detail::require(std::abs(steps_real - std::round(steps_real)) < 1e-9, "Flight::run duration",
                    duration, "a multiple of the dynamics' dt");
    detail::require(time() + duration <= max_seconds * (1.0 + 1e-12), "Flight::run duration",
                    duration,
                    "seconds that keep the flight within " + detail::to_text(max_seconds) +
                        " s (it has flown " + detail::to_text(time()) + " s)");
    const auto steps = static_cast<std::int64_t>(std::llround(steps_real));
    if (n_ == 0 && !started_) start();
    for (std::int64_t i = 0; i < steps; ++i) {
      check();
      instant(true);
      step();
    }
    instant(false);
  }

  [[nodiscard]] std::size_t size() const noexcept { return pilots_.size(); }
  [[nodiscard]] const State& state(std::size_t i) const { return states_.at(i); }
  [[nodiscard]] const EnergyBudget& budget(std::size_t i) const { return budgets_.at(i); }
  [[nodiscard]] std::span<const FlightRow> track(std::size_t i) const { return tracks_.at(i); }
  [[nodiscard]] AnyPilot& pilot(std::size_t i) { return pilots_.at(i); }
  [[nodiscard]] const AnyPilot& pilot(std::size_t i) const { return pilots_.at(i); }
  [[nodiscard]] const Field& field() const noexcept { return *field_; }
  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }
  // Time since the start of the flight, s; integration steps taken.
  [[nodiscard]] double time() const noexcept { return static_cast<double>(n_) * dt_ * time_si_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return n_; }

 private:
  void start() {
    started_ = true;
    winds(states_, wind_now_);
    for (std::size_t i = 0; i < states_.size(); ++i)
      start_energy_[i] = dynamics_.energy(states_[i], wind_now_[i]);
    wind_valid_ = true;
  }

  [[nodiscard]] double now() const noexcept { return t0_ + static_cast<double>(n_) * dt_; }

  // Events of instant n_ (decide: whether samples and decisions happen; the
  // end of run() only updates the field and records).
  void instant(bool decide) {
    if (n_ > 0 && n_ % field_steps_ == 0 && field_done_ != n_) {
      if (!wind_valid_) winds(states_, wind_now_);
      old_wind_ = wind_now_;
      field_->advance(field_dt_);
      winds(states_, wind_now_);
      if (integrate_gust_)
        for (std::size_t i = 0; i < states_.size(); ++i)
          budgets_[i].gust += dynamics_.energy(states_[i], wind_now_[i]) -
                              dynamics_.energy(states_[i], old_wind_[i]);
      wind_valid_ = true;
      field_done_ = n_;
    }
    if (decide && n_ % sample_steps_ == 0 && sample_done_ != n_) {
      if (!wind_valid_) winds(states_, wind_now_);
      wind_valid_ = true;
      const double t = now();
      for (std::size_t i = 0; i < pilots_.size(); ++i)
        std::visit([&](auto& p) { p.observe(t, states_[i].position, wind_now_[i]); },
                   pilots_[i]);
      sample_done_ = n_;
    }
    if (decide && n_ % decision_steps_ == 0 && decide_done_ != n_) {
      for (auto& hook : hooks_) hook(*field_);
      decide_all();
      decide_done_ = n_;
    }
    if (n_ % record_steps_ == 0 && record_done_ != n_) {
      if (!wind_valid_) winds(states_, wind_now_);
      wind_valid_ = true;
      record();
      record_done_ = n_;
    }
  }

  void decide_all() {
    const double t = now();
    const auto k = static_cast<std::uint64_t>(n_ / decision_steps_);
    const auto count = static_cast<std::int64_t>(pilots_.size());
    std::vector<std::exception_ptr>& errors = errors_;  // one slot per glider, reused
    errors.assign(pilots_.size(), nullptr);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1)
#endif
    for (std::int64_t i = 0; i < count; ++i) {
      try {
        State& s = states_[i];
        const int move = std::visit([&](auto& p) { return int(p.decide(s, t, k)); }, pilots_[i]);
        detail::require(is_allowed(dynamics_, s, move), "Flight pilot move", move,
                        "a move the dynamics allows from the glider's state");
        dynamics_.apply(s, move);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  void record() {
    const double t = static_cast<double>(n_) * dt_ * time_si_;
    for (std::size_t i = 0; i < states_.size(); ++i) {
      const State& s = states_[i];
      const double eps = dynamics_.energy(s, wind_now_[i]);
      EnergyBudget& b = budgets_[i];
      if (!integrate_gust_) b.gust = eps - start_energy_[i] - b.drag - b.updraft;
      tracks_[i].push_back(FlightRow{t, s.position.x * length_, s.position.y * length_,
                                     s.position.z * length_,
                                     record_bank(dynamics_, s) * 180.0 / std::numbers::pi,
                                     eps * length_, b.drag * length_, b.updraft * length_,
                                     b.gust * length_, wind_now_[i].x * velocity_,
                                     wind_now_[i].y * velocity_, wind_now_[i].z * velocity_,
                                     record_lift_coefficient(dynamics_, s)});
    }
  }

  // The exact wind at the gliders' positions, one batch.
  void winds(const std::vector<State>& s, std::vector<Vec3>& out) {
    points_.resize(s.size());
    out.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) points_[i] = s[i].position;
    field_->velocities(points_, out);
  }

  // One integrator step of every glider in the exact (frozen over the step) wind,
  // the stages of all gliders in lockstep so that each stage's winds are one
  // batch.
  void step() {
    const std::size_t g = states_.size();
    steps_.clear();
    controls_.clear();
    for (std::size_t i = 0; i < g; ++i) {
      steps_.emplace_back(states_[i], dt_);
      controls_.push_back(dynamics_.control(states_[i]));
    }
    stage_r_.resize(g);
    stage_w_.resize(g);
    for (int st = 0; st < Step::stages; ++st) {
      for (std::size_t i = 0; i < g; ++i) stage_r_[i] = steps_[i].position();
      if constexpr (has_jets) {
        if (integrate_gust_) {
          jets_.resize(g);
          field_->jets(stage_r_, jets_);
          for (std::size_t i = 0; i < g; ++i) stage_w_[i] = jets_[i].wind;
        }
      }
      if (!integrate_gust_) field_->velocities(stage_r_, stage_w_);
      for (std::size_t i = 0; i < g; ++i) {
        const Vec3& u = steps_[i].velocity();
        const Vec3& w = stage_w_[i];
        Vec3 along{};
        if constexpr (has_jets)
          if (integrate_gust_) along = jets_[i].along(u);
        steps_[i].supply(dynamics_.acceleration(u, w, controls_[i]),
                         energy_rates(dynamics_, u, w, along, controls_[i]));
      }
    }
    for (std::size_t i = 0; i < g; ++i) {
      State& s = states_[i];
      s = steps_[i].result();
      const Vec3 e = steps_[i].integral();
      budgets_[i].drag += e.x;
      budgets_[i].updraft += e.y;
      if (integrate_gust_) budgets_[i].gust += e.z;
      detail::require(is_finite(s.position) && is_finite(s.velocity), "Flight glider state",
                      static_cast<double>(i), "finite (a NaN or infinite wind reached a glider)");
    }
    ++n_;
    wind_valid_ = false;
  }

  Field* field_;
  D dynamics_;
  FlightParams params_;
  double dt_ = 0.05, length_ = 10.0, velocity_ = 10.0, time_si_ = 1.0, field_dt_ = 0.5, t0_ = 0.0;
  std::int64_t field_steps_ = 10, sample_steps_ = 10, decision_steps_ = 10, record_steps_ = 10;
  std::int64_t n_ = 0;
  std::int64_t field_done_ = -1, sample_done_ = -1, decide_done_ = -1, record_done_ = -1;
  bool started_ = false, wind_valid_ = false, integrate_gust_ = false;
  std::vector<AnyPilot> pilots_;
  std::vector<State> states_;
  std::vector<EnergyBudget> budgets_;
  std::vector<double> start_energy_;
  std::vector<std::vector<FlightRow>> tracks_;
  std::vector<std::function<void(const Field&)>> hooks_;
  // Scratch, reused every step.
  std::vector<Vec3> points_, wind_now_, old_wind_, stage_r_, stage_w_;
  std::vector<WindJet> jets_;
  std::vector<Step> steps_;
  std::vector<typename D::Control> controls_;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace soaring
