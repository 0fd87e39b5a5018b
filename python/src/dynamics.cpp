// Glider and Sailplane (docs/dynamics.md), their parameters and states, the
// planner's and the flight's parameters, initial states and the climb rate.

#include "helpers.hpp"
#include "bindings.hpp"

#include <functional>

namespace soaring::python {
namespace {

// A string-constructible enum: MctsChoice("best_mean") or just "best_mean"
// wherever the enum is expected. Its one constructor takes a member's name or
// value (MctsChoice(1)); anything else raises InvalidArgument listing both.
template <class E>
void bind_enum(py::module_& m, const char* name, std::vector<std::pair<const char*, E>> values) {
  py::enum_<E> e(m, name);
  for (const auto& [n, v] : values) e.value(n, v);
  // pybind11's constructor from any integer (MctsChoice(5) made a member
  // that is none) is replaced.
  py::delattr(e, "__init__");
  e.def(py::init([values, name](const py::object& value) {
          using Scalar = std::underlying_type_t<E>;
          std::string names, numbers;
          for (const auto& [n, v] : values) {
            names += (names.empty() ? "'" : ", '") + std::string(n) + "'";
            numbers += (numbers.empty() ? "" : ", ") + std::to_string(static_cast<Scalar>(v));
          }
          if (py::isinstance<py::str>(value)) {
            const std::string s = text_arg(value, name);
            for (const auto& [n, v] : values)
              if (s == n) return v;
            throw soaring::invalid_argument(name, "soaring: invalid " + std::string(name) + " = " +
                                                      one_line(s) + " (allowed: " + names + ")");
          }
          if (!is_bool_like(value) && PyIndex_Check(value.ptr()) && !PyFloat_Check(value.ptr())) {
            // An array of floats or of several values has __index__ but no
            // integer: refused below with the others.
            const auto i = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
            if (!i && !PyErr_ExceptionMatches(PyExc_TypeError)) throw py::error_already_set();
            PyErr_Clear();
            if (i)
              for (const auto& [n, v] : values)
                if (i.equal(py::int_(static_cast<Scalar>(v)))) return v;
          }
          throw soaring::invalid_argument(
              name, "soaring: invalid " + std::string(name) + " = " + one_line_repr(value) +
                        " (allowed: " + names + " or their values " + numbers + ")");
        }),
        py::arg("value"));
  py::implicitly_convertible<py::str, E>();
}

// The wind a single step is flown in: a FourierWind (its current state at
// every stage), a constant (3,) wind, or a callable wind(x, t) -> (3,).
struct StepWind {
  const FourierWind* field = nullptr;
  Vec3 constant{};
  py::object callable;
  bool is_constant = false;
};

StepWind step_wind(const py::object& wind) {
  StepWind w;
  if (py::isinstance<FourierWind>(wind)) {
    w.field = &wind.cast<const FourierWind&>();
  } else if (PyCallable_Check(wind.ptr())) {
    w.callable = wind;
  } else {
    w.constant = as_vec3(wind, "step wind");
    w.is_constant = true;
  }
  return w;
}

template <class D>
typename D::State step_in(const D& d, const typename D::State& s, double t, double h,
                          const py::object& wind) {
  const StepWind w = step_wind(wind);
  if (w.field != nullptr) {
    const FourierWind& f = *w.field;
    py::gil_scoped_release release;
    return d.step(s, t, h, [&f](const Vec3& x, double) { return f.velocity(x); });
  }
  if (w.is_constant) {
    const Vec3 c = w.constant;
    return d.step(s, t, h, [c](const Vec3&, double) { return c; });
  }
  return d.step(s, t, h, [&w](const Vec3& x, double tt) {
    return as_vec3(w.callable(to_array(x), tt), "step wind(x, t)");
  });
}

py::list moves_list(const Moves& mv) {
  py::list out;
  for (int m : mv.view()) out.append(m);
  return out;
}

template <class S, class C>
void state_vectors(C& cls) {
  cls.def_property(
         "position", [](const S& s) { return to_array(s.position); },
         [](S& s, const py::handle& v) { s.position = as_vec3(v, "position"); },
         "position (3,), l_c")
      .def_property(
          "velocity", [](const S& s) { return to_array(s.velocity); },
          [](S& s, const py::handle& v) { s.velocity = as_vec3(v, "velocity"); },
          "ground velocity (3,), v_c")
      .def_readwrite("bank", &S::bank, "bank angle [rad] (a whole number of steps)")
      .def("copy", [](const S& s) { return s; })
      .def("__copy__", [](const S& s) { return s; })
      .def("__deepcopy__", [](const S& s, const py::dict&) { return s; }, py::arg("memo"));
}

// The Dynamics members shared by Glider and Sailplane.
template <class D, class C>
void bind_dynamics_members(C& cls) {
  using S = typename D::State;
  def_checked(
      cls, "step",
      [](const D& d, const S& s, double t, double h, const py::object& wind) {
        return step_in(d, s, t, h, wind);
      },
      py::arg("state"), py::arg("t"), py::arg("h"), py::arg("wind"),
      "One RK4 step of length h (t_c) from time t: wind is a FourierWind (its current "
      "state at every stage), a constant wind (3,) or a callable wind(x, t) -> (3,) (v_c).");
  def_checked(
      cls, "energy",
      [](const D&, const S& s, const py::handle& w) {
        return D::energy(s, as_vec3(w, "energy w"));
      },
      py::arg("state"), py::arg("w"), "eps = V^2 / 2 + z (v_c^2) in wind w (3,)");
  def_checked(
      cls, "acceleration",
      [](const D& d, const S& s, const py::handle& w) {
        return to_array(d.acceleration(s.velocity, as_vec3(w, "acceleration w"), d.control(s)));
      },
      py::arg("state"), py::arg("w"), "du/dt (3,) with the state's controls in wind w (3,)");
  def_checked(
      cls, "drag_power",
      [](const D& d, const S& s, const py::handle& w) {
        return d.drag_power(s.velocity, as_vec3(w, "drag_power w"), d.control(s));
      },
      py::arg("state"), py::arg("w"));
  def_checked(
      cls, "moves", [](const D& d, const S& s) { return moves_list(d.moves(s)); },
      py::arg("state"), "the allowed move codes from the state");
  cls.def("all_moves", [](const D& d) { return moves_list(d.all_moves()); });
  def_checked(cls, "allowed", &D::allowed, py::arg("state"), py::arg("move"));
  def_checked(cls, "hold", &D::hold, py::arg("state"), py::arg("move"),
              "the move with each control that would leave its range held");
  def_checked(
      cls, "apply", [](const D& d, S& s, int move) { d.apply(s, move); }, py::arg("state"),
      py::arg("move"), "applies a move to the state's controls (in place)");
  def_checked(cls, "validate", &D::validate, py::arg("state"));
  def_checked(
      cls, "start",
      [](const D& d, const py::handle& x, double heading, const std::string& kind, double r01) {
        return d.start(as_vec3(x, "start x"), heading, initial_condition(kind), r01);
      },
      py::arg("x"), py::arg("heading"), py::arg("kind") = "paper", py::arg("r01") = 0.0);
  def_checked(cls, "control_index", &D::control_index, py::arg("state"));
  cls.def_property_readonly("control_count", &D::control_count);
  def_checked(cls, "bank", &D::bank, py::arg("state"));
  def_checked(cls, "lift_coefficient", &D::lift_coefficient, py::arg("state"));
  cls.def_property_readonly("decision_interval", &D::decision_interval, "s")
      .def_property_readonly("dt", &D::dt, "s")
      .def_property_readonly("scales", &D::scales)
      .def_property_readonly("params", &D::params);
}

// An argument of the Sailplane's static move helpers (`function`):
// InvalidArgument outside [lo, hi].
int move_arg(int value, const char* function, const char* name, int lo, int hi) {
  if (value < lo || value > hi)
    throw soaring::invalid_argument(
        name, "soaring: invalid Sailplane." + std::string(function) + " " + name + " = " +
                  std::to_string(value) + " (allowed: an integer in [" + std::to_string(lo) +
                  ", " + std::to_string(hi) + "])");
  return value;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  bind_enum<MctsChoice>(m, "MctsChoice",
                        {{"best_mean", MctsChoice::best_mean}, {"most_visited", MctsChoice::most_visited}});
  bind_enum<GustTerm>(m, "GustTerm",
                      {{"residual", GustTerm::residual}, {"integrated", GustTerm::integrated}});

  // ---- GliderParams ----
  py::class_<GliderParams> gp(m, "GliderParams",
                              "The paper's glider (SI and degrees, docs/dynamics.md#parameters-gliderparams-si-and-degrees).");
  gp.def_readwrite("lift_coefficient", &GliderParams::lift_coefficient)
      .def_readwrite("drag_coefficient", &GliderParams::drag_coefficient)
      .def_readwrite("bank_step_deg", &GliderParams::bank_step_deg)
      .def_readwrite("bank_limit_deg", &GliderParams::bank_limit_deg)
      .def_readwrite("decision_interval", &GliderParams::decision_interval)
      .def_readwrite("dt", &GliderParams::dt)
      .def_readwrite("scales", &GliderParams::scales);
  bind_params(gp,
              {"lift_coefficient", "drag_coefficient", "bank_step_deg", "bank_limit_deg",
               "decision_interval", "dt", "scales"},
              [](const GliderParams& p) { p.validate(); });
  gp.def_static("paper", &paper_glider_params).def_static("reference", &reference_glider_params);

  // ---- SailplaneParams ----
  py::class_<SailplaneParams> sp(m, "SailplaneParams",
                                 "The sailplane's polar, wing loading and controls (SI, docs/dynamics.md#the-sailplane).");
  sp.def_readwrite("induced_drag_factor", &SailplaneParams::induced_drag_factor)
      .def_readwrite("zero_lift_drag", &SailplaneParams::zero_lift_drag)
      .def_readwrite("wing_loading", &SailplaneParams::wing_loading)
      .def_readwrite("air_density", &SailplaneParams::air_density)
      .def_readwrite("lift_coefficient_min", &SailplaneParams::lift_coefficient_min)
      .def_readwrite("lift_coefficient_max", &SailplaneParams::lift_coefficient_max)
      .def_readwrite("lift_coefficient_step", &SailplaneParams::lift_coefficient_step)
      .def_readwrite("bank_step_deg", &SailplaneParams::bank_step_deg)
      .def_readwrite("bank_limit_deg", &SailplaneParams::bank_limit_deg)
      .def_readwrite("decision_interval", &SailplaneParams::decision_interval)
      .def_readwrite("dt", &SailplaneParams::dt)
      .def_readwrite("scales", &SailplaneParams::scales);
  bind_params(sp,
              {"induced_drag_factor", "zero_lift_drag", "wing_loading", "air_density",
               "lift_coefficient_min", "lift_coefficient_max", "lift_coefficient_step",
               "bank_step_deg", "bank_limit_deg", "decision_interval", "dt", "scales"},
              [](const SailplaneParams& p) { p.validate(); });
  sp.def_property_readonly("lift_levels", &SailplaneParams::lift_levels)
      .def_property_readonly("wing_loading_factor", &SailplaneParams::wing_loading_factor);

  // ---- states ----
  py::class_<GliderState> gs(m, "GliderState",
                             "Glider state: position (l_c), ground velocity (v_c), bank [rad].");
  def_checked_init(
      gs,
      [](const py::handle& position, const py::handle& velocity, double bank) {
        GliderState s;
        s.position = as_vec3(position, "GliderState position");
        s.velocity = as_vec3(velocity, "GliderState velocity");
        s.bank = bank;
        return s;
      },
      py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
      py::arg("velocity") = py::make_tuple(1.0, 0.0, 0.0), py::arg("bank") = 0.0);
  state_vectors<GliderState>(gs);
  gs.def("__repr__", [](const GliderState& s) {
    return "GliderState(position=" + std::string(py::repr(to_array(s.position))) +
           ", velocity=" + std::string(py::repr(to_array(s.velocity))) +
           ", bank=" + std::string(py::repr(py::float_(s.bank))) + ")";
  });

  py::class_<SailplaneState> ss(m, "SailplaneState",
                                "Sailplane state: position (l_c), ground velocity (v_c), bank "
                                "[rad], lift coefficient.");
  def_checked_init(
      ss,
      [](const py::handle& position, const py::handle& velocity, double bank,
         double lift_coefficient) {
        SailplaneState s;
        s.position = as_vec3(position, "SailplaneState position");
        s.velocity = as_vec3(velocity, "SailplaneState velocity");
        s.bank = bank;
        s.lift_coefficient = lift_coefficient;
        return s;
      },
      py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
      py::arg("velocity") = py::make_tuple(1.0, 0.0, 0.0), py::arg("bank") = 0.0,
      py::arg("lift_coefficient") = 0.8);
  state_vectors<SailplaneState>(ss);
  ss.def_readwrite("lift_coefficient", &SailplaneState::lift_coefficient);
  ss.def("__repr__", [](const SailplaneState& s) {
    return "SailplaneState(position=" + std::string(py::repr(to_array(s.position))) +
           ", velocity=" + std::string(py::repr(to_array(s.velocity))) +
           ", bank=" + std::string(py::repr(py::float_(s.bank))) +
           ", lift_coefficient=" + std::string(py::repr(py::float_(s.lift_coefficient))) + ")";
  });

  // ---- Glider ----
  py::class_<Glider> glider(m, "Glider",
                            "The paper's glider (a Dynamics model): fixed c_L and c_D, bank "
                            "moves -1, 0, +1 steps. States and winds non-dimensional.");
  def_checked_init(
      glider, [](const GliderParams& params) { return Glider(params); },
      py::arg("params") = GliderParams{});
  bind_dynamics_members<Glider>(glider);
  glider.def(
      "accelerations",
      [](const Glider& g, const py::handle& u, const py::handle& w, const py::handle& bank) {
        const std::vector<Vec3> uv = as_points(u, "Glider.accelerations u", nullptr);
        const std::vector<Vec3> wv = as_points(w, "Glider.accelerations w", nullptr);
        std::vector<double> b = as_values(bank, "Glider.accelerations bank");
        if (wv.size() != uv.size())
          value_error("Glider.accelerations: u has " + std::to_string(uv.size()) +
                      " rows but w has " + std::to_string(wv.size()));
        if (b.size() == 1) b.assign(uv.size(), b[0]);
        if (b.size() != uv.size())
          value_error("Glider.accelerations bank: expected a number or shape (" +
                      std::to_string(uv.size()) + ",)");
        std::vector<Vec3> out(uv.size());
        for (std::size_t i = 0; i < uv.size(); ++i) out[i] = g.acceleration(uv[i], wv[i], b[i]);
        return to_array(std::span<const Vec3>(out));
      },
      py::arg("u"), py::arg("w"), py::arg("bank"),
      "du/dt (n, 3) at ground velocities u (n, 3) in winds w (n, 3) with banks [rad] (n,) or "
      "one bank.");
  def_checked(glider, "set_bank", &Glider::set_bank, py::arg("state"), py::arg("bank"));

  // ---- Sailplane ----
  py::class_<Sailplane> sailplane(m, "Sailplane",
                                  "The sailplane (a Dynamics model): parabolic polar, bank and "
                                  "c_L moves coded b + 3 l (b, l in -1, 0, +1).");
  def_checked_init(
      sailplane, [](const SailplaneParams& params) { return Sailplane(params); },
      py::arg("params") = SailplaneParams{});
  bind_dynamics_members<Sailplane>(sailplane);
  sailplane.def_property_readonly("wing_loading_factor", &Sailplane::wing_loading_factor)
      .def_property_readonly("start_lift_level", &Sailplane::start_lift_level)
      .def_property_readonly("start_lift_coefficient", &Sailplane::start_lift_coefficient);
  def_checked(sailplane, "drag_coefficient", &Sailplane::drag_coefficient, py::arg("cl"));
  def_checked(sailplane, "lift_level", &Sailplane::lift_level, py::arg("state"));
  def_checked(
      sailplane, "steady_glide_velocity",
      [](const Sailplane& s, double cl, double heading) {
        return to_array(s.steady_glide_velocity(cl, heading));
      },
      py::arg("cl"), py::arg("heading") = 0.0);
  // Move codes b + 3 l, b and l in -1, 0, +1.
  def_checked_static(
      sailplane, "bank_move",
      [](int move) { return Sailplane::bank_move(move_arg(move, "bank_move", "move", -4, 4)); },
      py::arg("move"));
  def_checked_static(
      sailplane, "lift_move",
      [](int move) { return Sailplane::lift_move(move_arg(move, "lift_move", "move", -4, 4)); },
      py::arg("move"));
  def_checked_static(
      sailplane, "move_code",
      [](int bank, int lift) {
        return Sailplane::move_code(move_arg(bank, "move_code", "bank", -1, 1),
                                    move_arg(lift, "move_code", "lift", -1, 1));
      },
      py::arg("bank"), py::arg("lift"));

  // ---- initial states ----
  def_checked(
      m, "initial_state",
      [](const py::object& dynamics, double box_length, std::uint64_t seed, std::uint64_t index,
         const std::string& kind) -> py::object {
        const InitialCondition ic = initial_condition(kind);
        if (py::isinstance<Glider>(dynamics))
          return py::cast(
              initial_state(dynamics.cast<const Glider&>(), box_length, seed, index, ic));
        if (py::isinstance<Sailplane>(dynamics))
          return py::cast(
              initial_state(dynamics.cast<const Sailplane&>(), box_length, seed, index, ic));
        throw soaring::invalid_argument(
            "dynamics", "soaring: invalid initial_state dynamics = " + one_line_repr(dynamics) +
                            " (allowed: a Glider or a Sailplane)");
      },
      py::arg("dynamics"), py::arg("box_length"), py::arg("seed"), py::arg("index"),
      py::arg("kind") = "paper",
      "The start of glider `index` in a box of edge box_length (l_c), drawn from (seed, index); "
      "dynamics: a Glider or a Sailplane.");

  // ---- MctsParams ----
  py::class_<MctsParams> mp(m, "MctsParams", "The planner's parameters (docs/planning.md#parameters-mctsparams).");
  mp.def_readwrite("depth", &MctsParams::depth)
      .def_readwrite("playouts", &MctsParams::playouts)
      .def_readwrite("exploration", &MctsParams::exploration)
      .def_readwrite("choice", &MctsParams::choice)
      .def_readwrite("reuse_subtree", &MctsParams::reuse_subtree)
      .def_readwrite("segment_steps", &MctsParams::segment_steps)
      .def_readwrite("batch", &MctsParams::batch);
  bind_params(mp,
              {"depth", "playouts", "exploration", "choice", "reuse_subtree", "segment_steps",
               "batch"},
              [](const MctsParams& p) { p.validate(); });
  mp.def_static("paper", &paper_mcts_params).def_static("reference", &reference_mcts_params);

  // ---- FlightParams ----
  py::class_<FlightParams> fp(m, "FlightParams",
                              "Intervals of a flight (s; each a multiple of the dynamics' dt, "
                              "checked by Flight) and the gust term.");
  fp.def_readwrite("sample_interval", &FlightParams::sample_interval)
      .def_readwrite("field_step", &FlightParams::field_step)
      .def_readwrite("record_interval", &FlightParams::record_interval)
      .def_readwrite("gust", &FlightParams::gust);
  bind_params(fp, {"sample_interval", "field_step", "record_interval", "gust"},
              [](const FlightParams& p) {
                detail::require_positive(p.sample_interval, "FlightParams.sample_interval");
                detail::require_positive(p.field_step, "FlightParams.field_step");
                detail::require_positive(p.record_interval, "FlightParams.record_interval");
              });
  def_checked(fp, "validate_for", &FlightParams::validate, py::arg("dt"),
              "The full check against the dynamics' dt [s].");

  // ---- climb rate ----
  def_checked(
      m, "climb_rate",
      [](const py::handle& t, const py::handle& z, double t0, double t1) {
        const std::vector<double> tv = as_values(t, "climb_rate t");
        const std::vector<double> zv = as_values(z, "climb_rate z");
        return climb_rate(tv, zv, t0, t1);
      },
      py::arg("t"), py::arg("z"), py::arg("t0"), py::arg("t1"),
      "Least-squares slope of z against t over t0 <= t <= t1 (soaring::climb_rate).");
}

}  // namespace soaring::python
