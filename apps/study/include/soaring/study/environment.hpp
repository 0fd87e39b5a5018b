#pragma once
// The environment of learned policies (docs/python.md#the-environment), the
// C++ core of soaring.env.SoaringEnv: G gliders of one registered dynamics
// model in one FourierWind, each flown by a pilot whose moves come from
// outside (one decision interval per step), with the catalogue's glider
// kinds beside it as baselines that read the same state (plan(kind)).
// Every registered model has one (DynamicsModel::environment).
//
// Equivalence with the study's gliders (tested, python/tests/test_env.py):
// glider g of field seed fs starts at initial_state(dynamics, box, fs, g) and
// a baseline's pilot is the one the study's kind adds for glider g of that
// field (GliderSpec with seeds fs), so flying a baseline's moves through the
// environment reproduces the study's flight of that glider bit for bit. A
// baseline's pilots are made when plan(kind) first asks for them in an
// episode and are fed the samples of the episode so far; its kind's
// on_decision hooks run before each plan() at an instant (not at instants
// where it is not asked), and a planner that keeps state between decisions
// (reuse-subtree) matches the study only when asked at every decision.
// The sample of the current instant is taken when the observation is built
// (sense()), i.e. before the policy decides, with the values the Flight
// computes for it; the Flight's own call for that instant is then skipped.
// Rows: a Flight records the row of a decision instant after the decision
// (bank and c_L as changed by the move); a step ends at the next decision
// instant, whose row the Flight records before that decision is known, so
// the environment keeps its own copy of the rows and sets the bank and c_L
// of that row when the move is applied (as the Flight's record() writes them).
//
// Bad input (a move that is not a move code, the wrong number of moves, a
// query before reset()) throws std::invalid_argument (ValueError in Python).

#include <algorithm>
#include <any>
#include <cmath>
#include <cstdint>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "soaring/study/catalogue.hpp"

namespace soaring::study {

struct EnvironmentConfig {
  WindParams wind;                 // seed replaced by the episode's field seed
  FlightParams flight;
  int history = 8;                 // samples in the observation
  int memory_samples = 40;         // GP window M (0: no GP)
  std::vector<Vec3> gp_points;     // forward, left, up [m] in the heading frame
  MctsParams planner;
  InitialCondition initial = InitialCondition::paper;
  std::size_t field_cache = 16;    // initial fields kept for reuse
};

// The environment of one registered model, behind one interface.
class AnyEnvironment {
 public:
  virtual ~AnyEnvironment() = default;
  virtual void reset(std::uint64_t field_seed, const std::vector<std::uint64_t>& gliders) = 0;
  virtual void step(const std::vector<int>& moves) = 0;
  // The move codes the glider kind `kind` (a registered kind) would take now.
  [[nodiscard]] virtual std::vector<int> plan(const std::string& kind) = 0;
  [[nodiscard]] virtual std::size_t obs_size() const = 0;
  virtual void observation(double* out) const = 0;  // [G, obs_size]
  [[nodiscard]] virtual std::size_t gliders() const = 0;
  [[nodiscard]] virtual double energy(std::size_t g) const = 0;  // m
  [[nodiscard]] virtual double altitude(std::size_t g) const = 0;  // m
  [[nodiscard]] virtual Vec3 position(std::size_t g) const = 0;  // m
  [[nodiscard]] virtual double time() const = 0;  // s
  [[nodiscard]] virtual std::int64_t decision() const = 0;
  [[nodiscard]] virtual std::span<const FlightRow> track(std::size_t g) const = 0;
  [[nodiscard]] virtual std::any state(std::size_t g) const = 0;  // a D::State
  [[nodiscard]] virtual std::vector<int> all_moves() const = 0;
  [[nodiscard]] virtual bool started() const = 0;
  [[nodiscard]] virtual double decision_interval() const = 0;  // s
};

namespace detail_env {

// What one glider of the environment has sensed, and its next move.
template <Dynamics D>
struct EnvSlot {
  int move = 0;
  std::size_t keep = 1;
  std::deque<GpSample> history;  // newest first
  std::vector<GpSample> samples;  // the episode's, oldest first (a new baseline replays them)
  double last_t = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<CatalogueGp> gp;    // the observation's GP
  std::vector<TaskPilot<D>*> baselines;  // the baselines' pilots of this glider

  void observe(double t, const Vec3& x, const Vec3& w) {
    if (t == last_t) return;  // this instant's sample was taken early (sense())
    last_t = t;
    history.push_front(GpSample{t, x, w});
    if (history.size() > keep) history.pop_back();
    samples.push_back(GpSample{t, x, w});
    if (gp) gp->observe(t, x, w);
    for (TaskPilot<D>* p : baselines) p->observe(t, x, w);
  }
};

// The pilot inside the Flight: observes into its slot and returns the move
// the environment set. decide() takes its (time, state) arguments in either
// order.
template <Dynamics D>
class EnvPilot {
 public:
  using dynamics_type = D;
  explicit EnvPilot(EnvSlot<D>* slot) : slot_(slot) {}
  void observe(double t, const Vec3& x, const Vec3& w) { slot_->observe(t, x, w); }
  template <class A, class B>
  [[nodiscard]] int decide(const A& /*time or state*/, const B& /*state or time*/,
                           std::uint64_t /*k*/) const noexcept {
    return slot_->move;
  }

 private:
  EnvSlot<D>* slot_;
};

}  // namespace detail_env

template <Dynamics D>
class Environment final : public AnyEnvironment {
 public:
  using State = typename D::State;
  using EnvPilot = detail_env::EnvPilot<D>;
  using EnvSlot = detail_env::EnvSlot<D>;
  using EnvFlight = Flight<FourierWind, D, EnvPilot>;

  Environment(const D& dynamics, EnvironmentConfig config)
      : dynamics_(dynamics), config_(std::move(config)) {
    config_.wind.validate();
    config_.planner.validate();
    config_.flight.validate(dynamics_.dt());
    detail::require(config_.history >= 1 && config_.history <= 4096, "history", config_.history,
                    "an integer in [1, 4096]");
    if (config_.memory_samples != 0) {
      GpParams gp;
      gp.memory_samples = config_.memory_samples;
      gp.validate();
    }
    detail::require(config_.memory_samples > 0 || config_.gp_points.empty(), "gp_points",
                    static_cast<double>(config_.gp_points.size()),
                    "empty when memory_samples = 0 (no Gaussian process)");
    for (const Vec3& p : config_.gp_points)
      detail::require(is_finite(p), "gp_points", p.x, "finite offsets [m]");
    const auto multiple = [&](double interval, const char* name) {
      const double r = dynamics_.decision_interval() / interval;
      detail::require(std::abs(r - std::round(r)) < 1e-9 && r >= 1.0 - 1e-9, name, interval,
                      "a divisor of the decision interval " +
                          detail::to_text(dynamics_.decision_interval()) + " s");
    };
    multiple(config_.flight.sample_interval, "FlightParams.sample_interval");
    multiple(config_.flight.field_step, "FlightParams.field_step");
    const Scales& sc = dynamics_.scales();
    dt_nd_ = sc.time_to_nd(dynamics_.dt());
    decision_steps_ = std::llround(dynamics_.decision_interval() / dynamics_.dt());
    record_steps_ = std::llround(config_.flight.record_interval / dynamics_.dt());
  }

  void reset(std::uint64_t field_seed, const std::vector<std::uint64_t>& gliders) override {
    detail::require(!gliders.empty(), "gliders", 0.0, "at least one glider");
    // Drop the previous episode (pilots point into the slots, planners into the field).
    baselines_.clear();
    flight_.reset();
    slots_.clear();
    rows_.clear();
    field_seed_ = field_seed;
    ids_ = gliders;
    wind_ = std::make_unique<FourierWind>(initial_field(field_seed));
    if (config_.memory_samples > 0 && !table_)
      table_.emplace(kernel_table(
          "kolmogorov", config_.wind,
          planning_horizon(config_.planner, dynamics_.decision_interval()),
          config_.memory_samples, config_.flight.sample_interval));
    flight_ = std::make_unique<EnvFlight>(*wind_, dynamics_, config_.flight);
    GpParams gp;
    gp.memory_samples = std::max(1, config_.memory_samples);
    for (std::uint64_t id : ids_) {
      auto slot = std::make_unique<EnvSlot>();
      slot->keep = static_cast<std::size_t>(config_.history);
      if (config_.memory_samples > 0) slot->gp = std::make_unique<CatalogueGp>(*table_, gp);
      flight_->add(EnvPilot(slot.get()),
                   initial_state(dynamics_, wind_->box_length(), field_seed, id, config_.initial));
      slots_.push_back(std::move(slot));
      rows_.emplace_back();
    }
    t0_ = wind_->time();
    sense();
  }

  void step(const std::vector<int>& moves) override {
    require_started();
    if (moves.size() != slots_.size())
      throw std::invalid_argument("step: expected " + std::to_string(slots_.size()) + " moves, got " +
                  std::to_string(moves.size()));
    const Moves all = dynamics_.all_moves();
    for (std::size_t g = 0; g < slots_.size(); ++g) {
      if (!all.contains(moves[g]))
        throw std::invalid_argument("step: move " + std::to_string(moves[g]) + " of glider " + std::to_string(g) +
                    " is not a move code of the dynamics");
      slots_[g]->move = dynamics_.hold(flight_->state(g), moves[g]);
    }
    // The row of this instant (recorded at the end of the last step) with
    // the controls after the move, as Flight::record() writes them.
    if (flight_->steps() > 0 && flight_->steps() % record_steps_ == 0)
      for (std::size_t g = 0; g < slots_.size(); ++g) {
        State s = flight_->state(g);
        dynamics_.apply(s, slots_[g]->move);
        FlightRow& row = rows_[g].back();
        row.bank = dynamics_.bank(s) * 180.0 / std::numbers::pi;
        row.lift = dynamics_.lift_coefficient(s);
      }
    flight_->run(dynamics_.decision_interval());
    for (std::size_t g = 0; g < slots_.size(); ++g) {
      const auto rows = flight_->track(g);
      rows_[g].insert(rows_[g].end(), rows.begin() + static_cast<std::ptrdiff_t>(rows_[g].size()),
                      rows.end());
    }
    sense();
  }

  [[nodiscard]] std::vector<int> plan(const std::string& kind) override {
    require_started();
    const GliderKind& k = find_glider_kind(kind);
    if (k.uses_memory && config_.memory_samples <= 0)
      throw soaring::invalid_argument("memory_samples",
                                      "soaring: invalid memory_samples = 0 (allowed: >= 1 "
                                      "for a kind with a memory, " + kind + ")");
    Baseline& b = baseline(k);
    if (b.hooks_step != flight_->steps()) {
      for (const auto& hook : b.hooks) hook(*wind_);
      b.hooks_step = flight_->steps();
    }
    const auto step = static_cast<std::uint64_t>(decision());
    const double t = now();
    const auto count = static_cast<std::ptrdiff_t>(slots_.size());
    std::vector<int> out(slots_.size(), 0);
    run_parallel(count, out, [&](std::ptrdiff_t g) {
      return b.pilots[static_cast<std::size_t>(g)].decide(flight_->state(g), t, step);
    });
    return out;
  }

  [[nodiscard]] std::size_t obs_size() const override {
    return 6 + 6 * static_cast<std::size_t>(config_.history) + 4 * config_.gp_points.size();
  }

  void observation(double* out) const override {
    require_started();
    const Scales& sc = dynamics_.scales();
    const double lc = sc.length(), vc = sc.velocity;
    const double t = now();
    const std::size_t size = obs_size();
    for (std::size_t g = 0; g < slots_.size(); ++g) {
      double* o = out + g * size;
      const State& s = flight_->state(g);
      const Vec3& w = wind_now_[g];
      const Vec3 u = s.velocity;
      *o++ = u.x * vc;
      *o++ = u.y * vc;
      *o++ = u.z * vc;
      *o++ = dynamics_.bank(s) * 180.0 / std::numbers::pi;
      *o++ = dynamics_.lift_coefficient(s);
      *o++ = norm(u - w) * vc;
      const auto& h = slots_[g]->history;
      for (int j = 0; j < config_.history; ++j) {
        const GpSample& smp = h[std::min<std::size_t>(static_cast<std::size_t>(j), h.size() - 1)];
        const Vec3 d = (smp.x - s.position) * lc;
        *o++ = d.x;
        *o++ = d.y;
        *o++ = d.z;
        *o++ = smp.w.x * vc;
        *o++ = smp.w.y * vc;
        *o++ = smp.w.z * vc;
      }
      if (!config_.gp_points.empty()) {
        const double heading = std::atan2(u.y, u.x);
        const double ch = std::cos(heading), sh = std::sin(heading);
        const double speed = std::max(std::hypot(u.x, u.y), 1e-9);
        for (const Vec3& p : config_.gp_points) {
          const Vec3 offset{p.x * ch - p.y * sh, p.x * sh + p.y * ch, p.z};
          const Vec3 x = s.position + offset / lc;
          const double lead = std::max(p.x, 0.0) / lc / speed;
          const Vec3 mean = slots_[g]->gp->predict(t + lead, x);
          *o++ = mean.x * vc;
          *o++ = mean.y * vc;
          *o++ = mean.z * vc;
          *o++ = slots_[g]->gp->variance(t + lead, x) * vc * vc;
        }
      }
    }
  }

  [[nodiscard]] std::size_t gliders() const override { return slots_.size(); }
  [[nodiscard]] std::int64_t decision_steps() const { return decision_steps_; }
  [[nodiscard]] double energy(std::size_t g) const override {
    require_started();
    return dynamics_.energy(flight_->state(g), wind_now_.at(g)) * dynamics_.scales().length();
  }
  [[nodiscard]] double altitude(std::size_t g) const override {
    require_started();
    return flight_->state(g).position.z * dynamics_.scales().length();
  }
  [[nodiscard]] Vec3 position(std::size_t g) const override {
    require_started();
    return flight_->state(g).position * dynamics_.scales().length();
  }
  [[nodiscard]] double time() const override { return started() ? flight_->time() : 0.0; }
  [[nodiscard]] std::int64_t decision() const override {
    return started() ? flight_->steps() / decision_steps_ : 0;
  }
  [[nodiscard]] std::span<const FlightRow> track(std::size_t g) const override {
    require_started();
    return rows_.at(g);
  }
  [[nodiscard]] std::any state(std::size_t g) const override {
    require_started();
    return flight_->state(g);
  }
  [[nodiscard]] std::vector<int> all_moves() const override {
    const Moves m = dynamics_.all_moves();
    return {m.view().begin(), m.view().end()};
  }
  [[nodiscard]] bool started() const override { return flight_ != nullptr; }
  [[nodiscard]] double decision_interval() const override {
    return dynamics_.decision_interval();
  }

 private:
  // One kind's pilots, one per glider, and what they share.
  struct Baseline {
    SharedObjects shared;  // before pilots: they point into it
    std::deque<TaskPilot<D>> pilots;  // stable addresses (the slots point to them)
    std::vector<std::function<void(const FourierWind&)>> hooks;
    std::int64_t hooks_step = -1;
  };

  // The baseline of kind k in this episode, made (and fed the episode's
  // samples) on first use.
  Baseline& baseline(const GliderKind& k) {
    const auto found = baselines_.find(k.name);
    if (found != baselines_.end()) return found->second;
    const auto* adder = k.template adder<D>();
    detail::require(adder != nullptr, "kind", k.name,
                    "a kind compiled for this dynamics model");
    Baseline& b = baselines_[k.name];
    for (std::size_t g = 0; g < slots_.size(); ++g) {
      GliderSpec spec;
      spec.glider = ids_[g];
      spec.field_seed = field_seed_;
      spec.planner_seed = field_seed_;
      spec.planner = config_.planner;
      spec.memory_samples = std::max(1, config_.memory_samples);
      spec.sample_interval = config_.flight.sample_interval;
      NewGlider<D> glider(
          spec, *wind_, dynamics_, b.shared,
          [&](TaskPilot<D> pilot) { b.pilots.push_back(std::move(pilot)); },
          [&](std::function<void(const FourierWind&)> hook) { b.hooks.push_back(std::move(hook)); });
      (*adder)(glider);
      detail::require(glider.added(), "kind", k.name, "a kind whose add() adds one glider");
      TaskPilot<D>& pilot = b.pilots.back();
      for (const GpSample& s : slots_[g]->samples) pilot.observe(s.t, s.x, s.w);
      slots_[g]->baselines.push_back(&pilot);
    }
    return b;
  }

  void require_started() const {
    if (!flight_) throw std::invalid_argument("the environment has no episode: call reset() first");
  }
  // The Flight's time of its current instant (t0 + n dt, as Flight::now()).
  [[nodiscard]] double now() const {
    return t0_ + static_cast<double>(flight_->steps()) * dt_nd_;
  }

  // The sample of the current instant: the wind at every glider, one batch
  // (the values the Flight computes for the instant), observed by each slot.
  void sense() {
    const std::size_t g = slots_.size();
    points_.resize(g);
    wind_now_.resize(g);
    for (std::size_t i = 0; i < g; ++i) points_[i] = flight_->state(i).position;
    wind_->velocities(points_, wind_now_);
    const double t = now();
    for (std::size_t i = 0; i < g; ++i) slots_[i]->observe(t, points_[i], wind_now_[i]);
  }

  template <class F>
  void run_parallel(std::ptrdiff_t count, std::vector<int>& out, F&& f) {
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (count > 1)
#endif
    for (std::ptrdiff_t g = 0; g < count; ++g) {
      try {
        out[g] = f(g);
      } catch (...) {
        errors[g] = std::current_exception();
      }
    }
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  const FourierWind& initial_field(std::uint64_t seed) {
    auto it = cache_.find(seed);
    if (it == cache_.end()) {
      if (cache_.size() >= config_.field_cache) cache_.erase(cache_.begin());
      WindParams p = config_.wind;
      p.seed = seed;
      it = cache_.emplace(seed, FourierWind(p)).first;
    }
    return it->second;
  }

  D dynamics_;
  EnvironmentConfig config_;
  double dt_nd_ = 0.05, t0_ = 0.0;
  std::int64_t decision_steps_ = 10, record_steps_ = 10;
  std::optional<KernelTable> table_;
  std::map<std::uint64_t, FourierWind> cache_;
  std::uint64_t field_seed_ = 0;
  std::vector<std::uint64_t> ids_;
  std::unique_ptr<FourierWind> wind_;
  std::vector<std::unique_ptr<EnvSlot>> slots_;
  std::vector<std::vector<FlightRow>> rows_;  // the Flight's rows, decision rows completed
  std::unique_ptr<EnvFlight> flight_;
  std::map<std::string, Baseline> baselines_;  // this episode's, by kind
  std::vector<Vec3> points_, wind_now_;
};


}  // namespace soaring::study
