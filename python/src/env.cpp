// The Python binding of the environment's C++ core (soaring/study/
// environment.hpp, docs/python.md#the-environment): soaring.env.SoaringEnv
// drives it; the baselines are the catalogue's glider kinds.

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

struct PyEnvCore {
  std::unique_ptr<study::AnyEnvironment> impl;
  py::object dynamics;
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<PyEnvCore> core(m, "EnvCore",
                             "The C++ core of soaring.env.SoaringEnv: gliders of one field flown "
                             "one decision interval per step, with the study's planners as "
                             "baselines. Use soaring.env.SoaringEnv.");
  def_checked_init(
      core,
      [](const WindParams& wind, const py::object& dynamics, const FlightParams& flight,
         int history, int memory_samples, const py::object& gp_points, const MctsParams& planner,
         const std::string& initial, std::size_t field_cache) {
        study::EnvironmentConfig c;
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
        const DynamicsArg d = dynamics_arg(dynamics, "EnvCore dynamics");
        e.impl = d.model->environment(d.value, c);
        return e;
      },
      py::arg("wind"), py::arg("dynamics"), py::kw_only(), py::arg("flight") = FlightParams{},
      py::arg("history") = 8, py::arg("memory_samples") = 40, py::arg("gp_points") = py::none(),
      py::arg("planner") = MctsParams{}, py::arg("initial") = "paper",
      py::arg("field_cache") = 16);
  def_checked(
      core, "reset",
      [](PyEnvCore& e, std::uint64_t field_seed, const std::vector<std::uint64_t>& gliders) {
        py::gil_scoped_release release;
        e.impl->reset(field_seed, gliders);
      },
      py::arg("field_seed"), py::arg("gliders"));
  def_checked(
      core, "step",
      [](PyEnvCore& e, const std::vector<int>& moves) {
        py::gil_scoped_release release;
        e.impl->step(moves);
      },
      py::arg("moves"));
  def_checked(
      core, "plan",
      [](PyEnvCore& e, const std::string& kind) {
        py::gil_scoped_release release;
        return e.impl->plan(kind);
      },
      py::arg("kind"),
      "The move codes the glider kind `kind` (any registered kind, glider_kinds()) would "
      "take now: its pilots are made on the first call of an episode and fed the "
      "episode's samples so far.");
  def_checked(
      core, "track", [](const PyEnvCore& e, std::size_t g) { return rows_array(e.impl->track(g)); },
      py::arg("g"));
  def_checked(
      core, "state",
      [](const PyEnvCore& e, std::size_t g) { return state_object(e.impl->state(g)); },
      py::arg("g"));
  core.def("observation",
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
      .def_property_readonly("decision_interval",
                             [](const PyEnvCore& e) { return e.impl->decision_interval(); },
                             "s")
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
           });
}

}  // namespace soaring::python
