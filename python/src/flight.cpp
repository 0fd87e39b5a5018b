// Flights of one FourierWind with the study's three glider kinds
// (docs/flight.md): soaring::StudyFlightOf<Glider> or <Sailplane>, with the
// random, full-information and partial-information pilots.

#include "helpers.hpp"
#include "bindings.hpp"

#include <map>
#include <type_traits>
#include <memory>
#include <utility>

namespace soaring::python {

namespace {

struct AnyFlight {
  virtual ~AnyFlight() = default;
  virtual void run(double duration) = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual std::span<const FlightRow> track(std::size_t i) const = 0;
  [[nodiscard]] virtual py::object state(std::size_t i) const = 0;
  [[nodiscard]] virtual EnergyBudget budget(std::size_t i) const = 0;
  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual std::int64_t steps() const = 0;
  [[nodiscard]] virtual std::string kind(std::size_t i) const = 0;
  virtual std::size_t add(const std::string& kind, const py::object& start, std::uint64_t seed,
                          std::uint64_t glider, const MctsParams& planner, int memory_samples,
                          const py::object& kernel) = 0;
};

template <class D>
class FlightImpl final : public AnyFlight {
 public:
  FlightImpl(FourierWind& wind, const D& dynamics, const FlightParams& params)
      : wind_(&wind), dynamics_(dynamics), params_(params), flight_(wind, dynamics, params) {}

  void run(double duration) override { flight_.run(duration); }
  [[nodiscard]] std::size_t size() const override { return flight_.size(); }
  [[nodiscard]] std::span<const FlightRow> track(std::size_t i) const override {
    check(i);
    return flight_.track(i);
  }
  [[nodiscard]] py::object state(std::size_t i) const override {
    check(i);
    return py::cast(flight_.state(i));
  }
  [[nodiscard]] EnergyBudget budget(std::size_t i) const override {
    check(i);
    return flight_.budget(i);
  }
  [[nodiscard]] double time() const override { return flight_.time(); }
  [[nodiscard]] std::int64_t steps() const override { return flight_.steps(); }
  [[nodiscard]] std::string kind(std::size_t i) const override {
    check(i);
    return kinds_[i];
  }

  std::size_t add(const std::string& kind, const py::object& start, std::uint64_t seed,
                  std::uint64_t glider, const MctsParams& planner, int memory_samples,
                  const py::object& kernel) override {
    typename D::State s;
    try {
      s = start.cast<typename D::State>();
    } catch (const py::cast_error&) {
      value_error(std::string("Flight.add start: expected a ") +
                  (std::is_same_v<D, Sailplane> ? "SailplaneState" : "GliderState") +
                  " of the flight's dynamics");
    }
    planner.validate();
    std::size_t index = 0;
    if (kind == "random") {
      index = flight_.add(RandomPilot<D>(dynamics_, seed, glider), s);
    } else if (kind == "full") {
      if (!full_) {
        full_ = std::make_unique<FullPredictor>(
            *wind_, full_information_params(planning_horizon(planner, dynamics_.decision_interval())));
        full_depth_ = planner.depth;
        FullPredictor* full = full_.get();
        flight_.on_decision([full](const FourierWind& f) { full->update(f); });
      } else if (planner.depth > full_depth_) {
        throw soaring::invalid_argument(
            "planner.depth", "soaring: invalid planner.depth = " + std::to_string(planner.depth) +
                                 " (allowed: at most the depth of the flight's first full-"
                                 "information glider, " + std::to_string(full_depth_) +
                                 ", whose horizon the shared predictor covers)");
      }
      index = flight_.add(FullPilotOf<D>(*full_, dynamics_, planner, seed, glider), s);
    } else if (kind == "partial") {
      GpParams gp;
      gp.memory_samples = memory_samples;
      gp.validate();
      const PartialKernel table = kernel.is_none() ? default_table(planner, memory_samples)
                                                   : kernel_table(kernel);
      index = flight_.add(
          PartialPilotOf<D>(PartialPredictor(table, gp), dynamics_, planner, seed, glider), s);
    } else {
      throw soaring::invalid_argument("kind", "soaring: invalid kind = " + kind +
                                                  " (allowed: 'random', 'full' or 'partial')");
    }
    kinds_.push_back(kind);
    return index;
  }

 private:
  void check(std::size_t i) const {
    if (i >= flight_.size())
      throw py::index_error("Flight: glider " + std::to_string(i) + " of " +
                            std::to_string(flight_.size()));
  }
  PartialKernel default_table(const MctsParams& planner, int memory_samples) {
    const auto key = std::make_pair(planner.depth, memory_samples);
    auto it = tables_.find(key);
    if (it == tables_.end()) {
      py::gil_scoped_release release;
      it = tables_
               .emplace(key, partial_kernel_table(
                                 wind_->params(),
                                 planning_horizon(planner, dynamics_.decision_interval()),
                                 memory_samples, params_.sample_interval))
               .first;
    }
    return it->second;
  }
  static PartialKernel kernel_table(const py::object& kernel) {
    const auto& tab = kernel.cast<const TabulatedKernel&>();
    if (const auto* k = std::get_if<Tabulated<KolmogorovKernel>>(&tab.table)) return *k;
    value_error("Flight.add kernel: the partial-information pilot needs a TabulatedKernel of a "
                "KolmogorovKernel");
  }

  FourierWind* wind_;
  D dynamics_;
  FlightParams params_;
  std::unique_ptr<FullPredictor> full_;  // before flight_: the pilots point to it
  int full_depth_ = 0;
  std::map<std::pair<int, int>, PartialKernel> tables_;
  StudyFlightOf<D> flight_;
  std::vector<std::string> kinds_;
};

struct PyFlight {
  std::unique_ptr<AnyFlight> impl;
  py::object wind;      // kept alive: the flight advances it
  py::object dynamics;  // the Glider or Sailplane flown
};

}  // namespace

void bind_flight(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(FlightRow, t, x, y, z, bank, energy, drag, updraft, gust, wx, wy, wz, lift);
  m.attr("FLIGHT_ROW_DTYPE") = py::dtype::of<FlightRow>();

  py::class_<PyFlight>(m, "Flight",
                       "One FourierWind and its gliders (soaring::StudyFlightOf<D>, "
                       "docs/flight.md): random, full- and partial-information pilots. The "
                       "flight advances the wind it flies in. Rows (tracks) are SI.")
      .def(py::init([](const py::object& wind, const py::object& dynamics,
                       const FlightParams& params) {
             if (!py::isinstance<FourierWind>(wind)) value_error("Flight wind: expected a FourierWind");
             auto& w = wind.cast<FourierWind&>();
             PyFlight f;
             f.wind = wind;
             f.dynamics = dynamics;
             if (py::isinstance<Sailplane>(dynamics))
               f.impl = std::make_unique<FlightImpl<Sailplane>>(w, dynamics.cast<const Sailplane&>(),
                                                                params);
             else if (py::isinstance<Glider>(dynamics))
               f.impl =
                   std::make_unique<FlightImpl<Glider>>(w, dynamics.cast<const Glider&>(), params);
             else
               value_error("Flight dynamics: expected a Glider or a Sailplane");
             return f;
           }),
           py::arg("wind"), py::arg("dynamics"), py::arg("params") = FlightParams{})
      .def(
          "add",
          [](PyFlight& f, const std::string& kind, const py::object& start, std::uint64_t seed,
             std::uint64_t glider, const MctsParams& planner, int memory_samples,
             const py::object& kernel) {
            return f.impl->add(kind, start, seed, glider, planner, memory_samples, kernel);
          },
          py::arg("kind"), py::arg("start"), py::arg("seed"), py::arg("glider"), py::kw_only(),
          py::arg("planner") = MctsParams{}, py::arg("memory_samples") = 40,
          py::arg("kernel") = py::none(),
          "Adds a glider: kind 'random', 'full' or 'partial', from state `start`, its policy "
          "keyed by (seed, glider) as in the study. 'partial' uses a GP of `memory_samples` "
          "samples over `kernel` (default partial_kernel_table(wind.params, memory_samples, "
          "planner)). Returns its index. Only before the first run().")
      .def(
          "run",
          [](PyFlight& f, double duration) {
            py::gil_scoped_release release;
            f.impl->run(duration);
          },
          py::arg("duration"), "Flies every glider for `duration` seconds (a multiple of dt).")
      .def("__len__", [](const PyFlight& f) { return f.impl->size(); })
      .def_property_readonly("size", [](const PyFlight& f) { return f.impl->size(); })
      .def_property_readonly("time", [](const PyFlight& f) { return f.impl->time(); },
                             "seconds since the start")
      .def_property_readonly("steps", [](const PyFlight& f) { return f.impl->steps(); })
      .def_property_readonly("wind", [](const PyFlight& f) { return f.wind; })
      .def_property_readonly("dynamics", [](const PyFlight& f) { return f.dynamics; })
      .def(
          "track", [](const PyFlight& f, std::size_t i) { return rows_array(f.impl->track(i)); },
          py::arg("i"),
          "Glider i's rows as a structured array (FLIGHT_ROW_DTYPE: t [s], x, y, z [m], bank "
          "[deg], energy, drag, updraft, gust [m], wx, wy, wz [m/s], lift).")
      .def(
          "track_dict", [](const PyFlight& f, std::size_t i) { return rows_dict(f.impl->track(i)); },
          py::arg("i"), "Glider i's rows as a dict of arrays.")
      .def("state", [](const PyFlight& f, std::size_t i) { return f.impl->state(i); },
           py::arg("i"))
      .def(
          "budget", [](const PyFlight& f, std::size_t i) { return budget_dict(f.impl->budget(i)); },
          py::arg("i"), "integrated drag, updraft, gust (v_c^2)")
      .def("kind", [](const PyFlight& f, std::size_t i) { return f.impl->kind(i); },
           py::arg("i"));
}

}  // namespace soaring::python
