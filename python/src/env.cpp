// The core of soaring.env.SoaringEnv (docs/python.md#the-environment): G
// gliders of one Dynamics model in one FourierWind, each flown by a pilot
// whose moves come from outside (the learned policy, one decision interval
// per step), with the study's planners beside it as baselines that read the
// same state.
//
// Equivalence with the study's gliders (tested, python/tests/test_env.py):
// glider g of field seed fs starts at initial_state(dynamics, box, fs, g) and
// the baselines are keyed by (fs, g) exactly as RandomPilot, FullPilotOf and
// PartialPilotOf in the study, so flying a baseline's moves through the
// environment reproduces the study's flight of that glider bit for bit. The
// sample of the current instant is taken when the observation is built
// (sense()), i.e. before the policy decides, with the values the Flight
// computes for it; the Flight's own call for that instant is then skipped.
// Rows: a Flight records the row of a decision instant after the decision
// (bank and c_L as changed by the move); a step ends at the next decision
// instant, whose row the Flight records before that decision is known, so
// the environment keeps its own copy of the rows and sets the bank and c_L
// of that row when the move is applied (as the Flight's record() writes them).

#include "helpers.hpp"
#include "bindings.hpp"

#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

namespace soaring::python {
namespace {

// What one glider of the environment has sensed, and its next move.
struct EnvSlot {
  int move = 0;
  std::size_t keep = 1;
  std::deque<GpSample> history;  // newest first
  double last_t = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<PartialPredictor> gp;

  void observe(double t, const Vec3& x, const Vec3& w) {
    if (t == last_t) return;  // this instant's sample was taken early (sense())
    last_t = t;
    history.push_front(GpSample{t, x, w});
    if (history.size() > keep) history.pop_back();
    if (gp) gp->observe(t, x, w);
  }
};

// The pilot inside the Flight: observes into its slot and returns the move
// the environment set. decide() takes its (time, state) arguments in either
// order.
template <class D>
class EnvPilot {
 public:
  using dynamics_type = D;
  explicit EnvPilot(EnvSlot* slot) : slot_(slot) {}
  void observe(double t, const Vec3& x, const Vec3& w) { slot_->observe(t, x, w); }
  template <class A, class B>
  [[nodiscard]] int decide(const A& /*time or state*/, const B& /*state or time*/,
                           std::uint64_t /*k*/) const noexcept {
    return slot_->move;
  }

 private:
  EnvSlot* slot_;
};

struct EnvConfig {
  WindParams wind;                 // seed replaced by the episode's field seed
  FlightParams flight;
  int history = 8;                 // samples in the observation
  int memory_samples = 40;         // GP window M (0: no GP)
  std::vector<Vec3> gp_points;     // forward, left, up [m] in the heading frame
  MctsParams planner;
  InitialCondition initial = InitialCondition::paper;
  std::size_t field_cache = 16;    // initial fields kept for reuse
};

struct AnyEnv {
  virtual ~AnyEnv() = default;
  virtual void reset(std::uint64_t field_seed, const std::vector<std::uint64_t>& gliders) = 0;
  virtual void step(const std::vector<int>& moves) = 0;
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
  [[nodiscard]] virtual py::object state(std::size_t g) const = 0;
  [[nodiscard]] virtual std::vector<int> all_moves() const = 0;
  [[nodiscard]] virtual bool started() const = 0;
};

template <class D>
class EnvCore final : public AnyEnv {
 public:
  using State = typename D::State;
  using EnvFlight = Flight<FourierWind, D, EnvPilot<D>>;

  EnvCore(const D& dynamics, EnvConfig config) : dynamics_(dynamics), config_(std::move(config)) {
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
    partial_planners_.clear();
    full_planners_.clear();
    full_.reset();
    flight_.reset();
    slots_.clear();
    rows_.clear();
    field_seed_ = field_seed;
    ids_ = gliders;
    wind_ = std::make_unique<FourierWind>(initial_field(field_seed));
    if (config_.memory_samples > 0 && !table_)
      table_.emplace(partial_kernel_table(
          config_.wind, planning_horizon(config_.planner, dynamics_.decision_interval()),
          config_.memory_samples, config_.flight.sample_interval));
    flight_ = std::make_unique<EnvFlight>(*wind_, dynamics_, config_.flight);
    GpParams gp;
    gp.memory_samples = std::max(1, config_.memory_samples);
    for (std::uint64_t id : ids_) {
      auto slot = std::make_unique<EnvSlot>();
      slot->keep = static_cast<std::size_t>(config_.history);
      if (config_.memory_samples > 0) slot->gp = std::make_unique<PartialPredictor>(*table_, gp);
      flight_->add(EnvPilot<D>(slot.get()),
                   initial_state(dynamics_, wind_->box_length(), field_seed, id, config_.initial));
      slots_.push_back(std::move(slot));
      rows_.emplace_back();
    }
    t0_ = wind_->time();
    full_step_ = -1;
    sense();
  }

  void step(const std::vector<int>& moves) override {
    require_started();
    if (moves.size() != slots_.size())
      value_error("step: expected " + std::to_string(slots_.size()) + " moves, got " +
                  std::to_string(moves.size()));
    const Moves all = dynamics_.all_moves();
    for (std::size_t g = 0; g < slots_.size(); ++g) {
      if (!all.contains(moves[g]))
        value_error("step: move " + std::to_string(moves[g]) + " of glider " + std::to_string(g) +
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
    const auto k = static_cast<std::uint64_t>(decision());
    const double t = now();
    const auto count = static_cast<std::ptrdiff_t>(slots_.size());
    std::vector<int> out(slots_.size(), 0);
    if (kind == "random") {
      for (std::ptrdiff_t g = 0; g < count; ++g)
        out[g] = RandomPlanner<D>(dynamics_, field_seed_, ids_[g])
                     .decide(flight_->state(g), NoInformation{}, 0.0, k)
                     .move;
      return out;
    }
    if (kind == "partial") {
      if (config_.memory_samples <= 0)
        throw soaring::invalid_argument("memory_samples",
                                        "soaring: invalid memory_samples = 0 (allowed: >= 1 "
                                        "for the partial-information planner)");
      if (partial_planners_.empty())
        for (std::uint64_t id : ids_)
          partial_planners_.push_back(std::make_unique<Mcts<PartialPredictor, D>>(
              dynamics_, config_.planner, field_seed_, id));
      run_parallel(count, out, [&](std::ptrdiff_t g) {
        return partial_planners_[g]->decide(flight_->state(g), *slots_[g]->gp, t, k).move;
      });
      return out;
    }
    if (kind == "full") {
      if (!full_)
        full_ = std::make_unique<FullPredictor>(*wind_,
                                                full_information_params(planning_horizon(
                                                    config_.planner, dynamics_.decision_interval())));
      if (full_step_ != flight_->steps()) {
        full_->update(*wind_);
        full_step_ = flight_->steps();
      }
      if (full_planners_.empty())
        for (std::uint64_t id : ids_)
          full_planners_.push_back(std::make_unique<Mcts<FullPredictor, D>>(
              dynamics_, config_.planner, field_seed_, id));
      run_parallel(count, out, [&](std::ptrdiff_t g) {
        return full_planners_[g]->decide(flight_->state(g), *full_, t, k).move;
      });
      return out;
    }
    throw soaring::invalid_argument("kind", "soaring: invalid kind = " + kind +
                                                " (allowed: 'random', 'full' or 'partial')");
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
  [[nodiscard]] py::object state(std::size_t g) const override {
    require_started();
    return py::cast(flight_->state(g));
  }
  [[nodiscard]] std::vector<int> all_moves() const override {
    const Moves m = dynamics_.all_moves();
    return {m.view().begin(), m.view().end()};
  }
  [[nodiscard]] bool started() const override { return flight_ != nullptr; }

 private:
  void require_started() const {
    if (!flight_) throw py::value_error("the environment has no episode: call reset() first");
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
  EnvConfig config_;
  double dt_nd_ = 0.05, t0_ = 0.0;
  std::int64_t decision_steps_ = 10, record_steps_ = 10;
  std::optional<PartialKernel> table_;
  std::map<std::uint64_t, FourierWind> cache_;
  std::uint64_t field_seed_ = 0;
  std::vector<std::uint64_t> ids_;
  std::unique_ptr<FourierWind> wind_;
  std::vector<std::unique_ptr<EnvSlot>> slots_;
  std::vector<std::vector<FlightRow>> rows_;  // the Flight's rows, decision rows completed
  std::unique_ptr<EnvFlight> flight_;
  std::unique_ptr<FullPredictor> full_;
  std::int64_t full_step_ = -1;
  std::vector<std::unique_ptr<Mcts<PartialPredictor, D>>> partial_planners_;
  std::vector<std::unique_ptr<Mcts<FullPredictor, D>>> full_planners_;
  std::vector<Vec3> points_, wind_now_;
};

struct PyEnvCore {
  std::unique_ptr<AnyEnv> impl;
  py::object dynamics;
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<PyEnvCore>(m, "EnvCore",
                        "The C++ core of soaring.env.SoaringEnv: gliders of one field flown "
                        "one decision interval per step, with the study's planners as "
                        "baselines. Use soaring.env.SoaringEnv.")
      .def(py::init([](const WindParams& wind, const py::object& dynamics,
                       const FlightParams& flight, int history, int memory_samples,
                       const py::object& gp_points, const MctsParams& planner,
                       const std::string& initial, std::size_t field_cache) {
             EnvConfig c;
             c.wind = wind;
             c.flight = flight;
             c.history = history;
             c.memory_samples = memory_samples;
             if (!gp_points.is_none()) {
               const Array a = as_array(gp_points, "gp_points");
               if (a.size() > 0) c.gp_points = as_points(gp_points, "gp_points", nullptr);
             }
             c.planner = planner;
             c.initial = initial_condition(initial);
             c.field_cache = std::max<std::size_t>(1, field_cache);
             PyEnvCore e;
             e.dynamics = dynamics;
             if (py::isinstance<Sailplane>(dynamics))
               e.impl = std::make_unique<EnvCore<Sailplane>>(dynamics.cast<const Sailplane&>(), c);
             else if (py::isinstance<Glider>(dynamics))
               e.impl = std::make_unique<EnvCore<Glider>>(dynamics.cast<const Glider&>(), c);
             else
               value_error("EnvCore dynamics: expected a Glider or a Sailplane");
             return e;
           }),
           py::arg("wind"), py::arg("dynamics"), py::kw_only(),
           py::arg("flight") = FlightParams{}, py::arg("history") = 8,
           py::arg("memory_samples") = 40,
           py::arg("gp_points") = py::none(), py::arg("planner") = MctsParams{},
           py::arg("initial") = "paper", py::arg("field_cache") = 16)
      .def(
          "reset",
          [](PyEnvCore& e, std::uint64_t field_seed, const std::vector<std::uint64_t>& gliders) {
            py::gil_scoped_release release;
            e.impl->reset(field_seed, gliders);
          },
          py::arg("field_seed"), py::arg("gliders"))
      .def(
          "step",
          [](PyEnvCore& e, const std::vector<int>& moves) {
            py::gil_scoped_release release;
            e.impl->step(moves);
          },
          py::arg("moves"))
      .def(
          "plan",
          [](PyEnvCore& e, const std::string& kind) {
            py::gil_scoped_release release;
            return e.impl->plan(kind);
          },
          py::arg("kind"),
          "The move codes the study's 'random', 'full' or 'partial' glider would take now.")
      .def("observation",
           [](const PyEnvCore& e) {
             py::array_t<double> out({static_cast<py::ssize_t>(e.impl->gliders()),
                                      static_cast<py::ssize_t>(e.impl->obs_size())});
             e.impl->observation(out.mutable_data());
             return out;
           })
      .def_property_readonly("obs_size", [](const PyEnvCore& e) { return e.impl->obs_size(); })
      .def_property_readonly("gliders", [](const PyEnvCore& e) { return e.impl->gliders(); })
      .def_property_readonly("time", [](const PyEnvCore& e) { return e.impl->time(); })
      .def_property_readonly("decision", [](const PyEnvCore& e) { return e.impl->decision(); })
      .def_property_readonly("started", [](const PyEnvCore& e) { return e.impl->started(); })
      .def_property_readonly("all_moves", [](const PyEnvCore& e) { return e.impl->all_moves(); })
      .def_property_readonly("dynamics", [](const PyEnvCore& e) { return e.dynamics; })
      .def("energies",
           [](const PyEnvCore& e) {
             std::vector<double> v(e.impl->gliders());
             for (std::size_t g = 0; g < v.size(); ++g) v[g] = e.impl->energy(g);
             return to_array(std::span<const double>(v));
           })
      .def("altitudes",
           [](const PyEnvCore& e) {
             std::vector<double> v(e.impl->gliders());
             for (std::size_t g = 0; g < v.size(); ++g) v[g] = e.impl->altitude(g);
             return to_array(std::span<const double>(v));
           })
      .def("positions",
           [](const PyEnvCore& e) {
             std::vector<Vec3> v(e.impl->gliders());
             for (std::size_t g = 0; g < v.size(); ++g) v[g] = e.impl->position(g);
             return to_array(std::span<const Vec3>(v));
           })
      .def(
          "track", [](const PyEnvCore& e, std::size_t g) { return rows_array(e.impl->track(g)); },
          py::arg("g"))
      .def(
          "state", [](const PyEnvCore& e, std::size_t g) { return e.impl->state(g); },
          py::arg("g"));
}

}  // namespace soaring::python
