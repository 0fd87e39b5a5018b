// Flights of one FourierWind with gliders of the catalogue's kinds
// (docs/concepts.md#the-catalogue): the catalogue's AnyFlight of a
// registered dynamics model, the same flight as a study task's.

#include "helpers.hpp"
#include "bindings.hpp"

#include <soaring/study/text.hpp>

#include <any>
#include <memory>
#include <string>

namespace soaring::python {

namespace {

struct PyFlight {
  std::unique_ptr<study::AnyFlight> impl;
  py::object wind;      // kept alive: the flight advances it
  py::object dynamics;  // the model flown, as given
  std::size_t size() const { return impl->size(); }
  void check(std::size_t i) const {
    if (i >= impl->size())
      throw py::index_error("Flight: glider " + std::to_string(i) + " of " +
                            std::to_string(impl->size()));
  }
};

// The kernel argument of Flight.add: None (the registered kernel
// 'kolmogorov'), a registered kernel's name, or a TabulatedKernel.
void kernel_arg(const py::object& kernel, study::GliderSpec& spec) {
  if (kernel.is_none()) return;
  if (py::isinstance<py::str>(kernel)) {
    spec.kernel = study::find_kernel(text_arg(kernel, "Flight.add kernel")).name;
    return;
  }
  if (py::isinstance<TabulatedKernel>(kernel)) {
    spec.table = std::make_shared<const study::KernelTable>(kernel.cast<const TabulatedKernel&>().table);
    return;
  }
  value_error("Flight.add kernel: expected None, a registered kernel's name (" +
              detail::study::join(study::kernel_names(), ", ") + ") or a TabulatedKernel");
}

}  // namespace

void bind_flight(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(FlightRow, t, x, y, z, bank, energy, drag, updraft, gust, wx, wy, wz, lift);
  m.attr("FLIGHT_ROW_DTYPE") = py::dtype::of<FlightRow>();

  m.def("glider_kinds", &study::glider_kind_names,
        "The registered glider kinds (the catalogue, docs/concepts.md#the-catalogue).");
  m.def("dynamics_names", &study::dynamics_names, "The registered dynamics models.");
  m.def("kernel_names", &study::kernel_names, "The registered kernels.");
  m.def(
      "catalogue",
      [] {
        py::dict kinds, models, kernels;
        for (const std::string& n : study::glider_kind_names())
          kinds[py::str(n)] = study::find_glider_kind(n).description;
        for (const std::string& n : study::dynamics_names())
          models[py::str(n)] = study::find_dynamics(n).description;
        for (const std::string& n : study::kernel_names())
          kernels[py::str(n)] = study::find_kernel(n).description;
        py::dict out;
        out["kinds"] = kinds;
        out["dynamics"] = models;
        out["kernels"] = kernels;
        return out;
      },
      "The catalogue: {'kinds', 'dynamics', 'kernels'}, each {name: description}.");

  py::class_<PyFlight> flight(
      m, "Flight",
      "One FourierWind and its gliders of any registered kinds (the catalogue's flight, "
      "docs/flight.md), all flying one registered dynamics model. The flight advances the wind "
      "it flies in. Rows (tracks) are SI.");
  def_checked_init(
      flight,
      [](const py::object& wind, const py::object& dynamics, const FlightParams& params) {
        if (!py::isinstance<FourierWind>(wind)) value_error("Flight wind: expected a FourierWind");
        auto& w = wind.cast<FourierWind&>();
        const DynamicsArg d = dynamics_arg(dynamics, "Flight dynamics");
        PyFlight f;
        f.wind = wind;
        f.dynamics = dynamics;
        f.impl = d.model->flight(w, d.value, params);
        return f;
      },
      py::arg("wind"), py::arg("dynamics"), py::arg("params") = FlightParams{},
      "dynamics: a Glider, a Sailplane or a registered model's name (dynamics_names()).");
  def_checked(
      flight, "add",
      [](PyFlight& f, const std::string& kind, const py::object& start, std::uint64_t seed,
         std::uint64_t glider, const MctsParams& planner, int memory_samples,
         const py::object& kernel, const std::string& tree_policy, bool segment_map,
         const std::string& initial) {
        const study::GliderKind& k = study::find_glider_kind(kind);
        planner.validate();
        GpParams gp;
        gp.memory_samples = memory_samples;
        gp.validate();
        study::GliderSpec spec;
        spec.glider = glider;
        spec.field_seed = seed;
        spec.planner_seed = seed;
        spec.planner = planner;
        spec.memory_samples = memory_samples;
        spec.tree_policy = tree_policy_arg(tree_policy);
        spec.segment_map = segment_map;
        kernel_arg(kernel, spec);
        const std::any s = state_arg(start, "Flight.add start");
        const InitialCondition ic = initial_condition(initial);
        py::gil_scoped_release release;  // kernel tables and predictors are built here
        return f.impl->add(k, spec, s, ic);
      },
      py::arg("kind"), py::arg("start") = py::none(), py::arg("seed") = 1, py::arg("glider") = 0,
      py::kw_only(), py::arg("planner") = MctsParams{}, py::arg("memory_samples") = 40,
      py::arg("kernel") = py::none(), py::arg("tree_policy") = "uct",
      py::arg("segment_map") = false, py::arg("initial") = "paper",
      "Adds a glider of a registered kind (glider_kinds()) from state `start`, or from "
      "the study's initial state of glider `glider` of field seed `seed` when start is "
      "None; its policy or planner is keyed by (seed, glider) as in the study. Kinds "
      "with a memory use a GP of `memory_samples` samples over `kernel` (None: "
      "'kolmogorov'; a registered kernel's name; or a TabulatedKernel). tree_policy "
      "('uct', 'proportional', 'proportional-flt-min', 'reference') and segment_map are "
      "the study's keys. Returns its index. Only before the first run().");
  def_checked(
      flight, "run",
      [](PyFlight& f, double duration) {
        // Ctrl-C: the signal check, with the GIL, every 20 steps (1 s of
        // flight for the paper's glider).
        const auto check = [n = 0]() mutable {
          if (++n % 20 != 0) return;
          py::gil_scoped_acquire acquire;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
        py::gil_scoped_release release;
        f.impl->run(duration, check);
      },
      py::arg("duration"),
      "Flies every glider for `duration` seconds (a multiple of dt; the flight's time at "
      "most 10^6 s). Ctrl-C stops it between two steps (KeyboardInterrupt).");
  flight.def("__len__", [](const PyFlight& f) { return f.impl->size(); })
      .def_property_readonly("size", [](const PyFlight& f) { return f.impl->size(); })
      .def_property_readonly("time", [](const PyFlight& f) { return f.impl->time(); },
                             "seconds since the start")
      .def_property_readonly("steps", [](const PyFlight& f) { return f.impl->steps(); })
      .def_property_readonly("wind", [](const PyFlight& f) { return f.wind; })
      .def_property_readonly("dynamics", [](const PyFlight& f) { return f.dynamics; });
  def_checked(
      flight, "track",
      [](const PyFlight& f, std::size_t i) {
        f.check(i);
        return rows_array(f.impl->track(i));
      },
      py::arg("i"),
      "Glider i's rows as a structured array (FLIGHT_ROW_DTYPE: t [s], x, y, z [m], bank "
      "[deg], energy, drag, updraft, gust [m], wx, wy, wz [m/s], lift).");
  def_checked(
      flight, "track_dict",
      [](const PyFlight& f, std::size_t i) {
        f.check(i);
        return rows_dict(f.impl->track(i));
      },
      py::arg("i"), "Glider i's rows as a dict of arrays.");
  def_checked(
      flight, "state",
      [](const PyFlight& f, std::size_t i) {
        f.check(i);
        return state_object(f.impl->state(i));
      },
      py::arg("i"));
  def_checked(
      flight, "budget",
      [](const PyFlight& f, std::size_t i) {
        f.check(i);
        return budget_dict(f.impl->budget(i));
      },
      py::arg("i"), "integrated drag, updraft, gust (v_c^2)");
  def_checked(
      flight, "kind",
      [](const PyFlight& f, std::size_t i) {
        f.check(i);
        return f.impl->kind(i);
      },
      py::arg("i"));
}

}  // namespace soaring::python
