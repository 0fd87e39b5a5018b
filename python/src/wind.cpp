// Scales, WindParams and FourierWind (docs/wind.md, docs/python.md).

#include "helpers.hpp"
#include "bindings.hpp"

#include <cstdint>

namespace soaring::python {
namespace {

// f applied to a number (returns a float) or elementwise to an array (same shape).
template <class F>
py::object map_values(const py::handle& obj, const char* name, F f) {
  if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj))
    return py::float_(f(number_arg(obj, std::string("Scales.") + name + " x")));
  const Array a = as_array(obj, name);
  Array out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  const double* in = a.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < a.size(); ++i) o[i] = f(in[i]);
  return out;
}

}  // namespace

void bind_wind(py::module_& m) {
  // ---- Scales ----
  py::class_<Scales> scales(m, "Scales",
                            "Units (docs/model.md#units-and-scales): velocity v_c [m/s] and time "
                            "t_c [s]; l_c = v_c t_c, g = v_c / t_c. Conversions accept numbers "
                            "or arrays.");
  scales.def_readwrite("velocity", &Scales::velocity, "v_c [m/s]")
      .def_readwrite("time", &Scales::time, "t_c [s]");
  bind_params(scales, {"velocity", "time"}, [](const Scales& s) { s.validate(); });
  scales.def_property_readonly("length", &Scales::length, "l_c = v_c t_c [m]")
      .def_property_readonly("gravity", &Scales::gravity, "g = v_c / t_c [m/s^2]")
      .def_static("paper", &Scales::paper, "v_c = 10 m/s, t_c = 1 s (g = 10 m/s^2), the default")
      .def_static("standard", &Scales::standard, "g = 9.81 m/s^2, v_c = 10 m/s")
      .def_static("reference", &Scales::reference, "l_c = 10 m, g = 9.80665 m/s^2 (the authors' code)")
      // An operator: NotImplemented for another type (Scales() == 1 is False).
      .def(
          "__eq__",
          [](const Scales& a, const Scales& b) {
            return a.velocity == b.velocity && a.time == b.time;
          },
          py::is_operator());
  def_checked_static(scales, "from_gravity", &Scales::from_gravity, py::arg("g"),
                     py::arg("v_c") = 10.0);
  def_checked_static(scales, "from_length_and_gravity", &Scales::from_length_and_gravity,
                     py::arg("l_c"), py::arg("g"));
  const auto conv = [&](const char* name, double (Scales::*f)(double) const noexcept,
                        const char* doc) {
    scales.def(
        name,
        [f, name](const Scales& s, const py::handle& x) {
          return map_values(x, name, [&](double v) { return (s.*f)(v); });
        },
        py::arg("x"), doc);
  };
  conv("length_to_nd", &Scales::length_to_nd, "metres -> l_c");
  conv("time_to_nd", &Scales::time_to_nd, "seconds -> t_c");
  conv("velocity_to_nd", &Scales::velocity_to_nd, "m/s -> v_c");
  conv("length_to_si", &Scales::length_to_si, "l_c -> metres");
  conv("time_to_si", &Scales::time_to_si, "t_c -> seconds");
  conv("velocity_to_si", &Scales::velocity_to_si, "v_c -> m/s");

  // ---- WindParams ----
  py::class_<WindParams> wp(m, "WindParams",
                            "Parameters of the Fourier-mode wind (SI, docs/wind.md#parameters-windparams): "
                            "n (modes per axis, even, 4..512), box_size [m], sigma [m/s per "
                            "component], tau_c [s] (WindParams.frozen = inf for a frozen field), "
                            "seed, scales.");
  wp.def_readwrite("n", &WindParams::n)
      .def_readwrite("box_size", &WindParams::box_size)
      .def_readwrite("sigma", &WindParams::sigma)
      .def_readwrite("tau_c", &WindParams::tau_c)
      .def_readwrite("seed", &WindParams::seed)
      .def_readwrite("scales", &WindParams::scales);
  bind_params(wp, {"n", "box_size", "sigma", "tau_c", "seed", "scales"},
              [](const WindParams& p) { p.validate(); });
  wp.def_property_readonly("is_frozen", &WindParams::is_frozen);
  wp.attr("frozen") = WindParams::frozen;

  // ---- FourierWind ----
  py::class_<FourierWind> fw(m, "FourierWind",
                             "The kinematic turbulence (docs/wind.md): N^3 Fourier modes per "
                             "component, each an Ornstein-Uhlenbeck process. Positions, times and "
                             "winds are non-dimensional (l_c, t_c, v_c; see .scales).");
  def_checked_init(
      fw, [](const WindParams& params) { return FourierWind(params); }, py::arg("params"));
  fw.def(
          "velocity",
          [](const FourierWind& w, const py::handle& x) {
            const Vec3 p = as_vec3(x, "FourierWind.velocity x");
            Vec3 out;
            {
              py::gil_scoped_release release;
              out = w.velocity(p);
            }
            return to_array(out);
          },
          py::arg("x"), "Wind (3,) at one point (3,), v_c.")
      .def(
          "velocities",
          [](const FourierWind& w, const py::handle& points) {
            bool single = false;
            const std::vector<Vec3> pts = as_points(points, "FourierWind.velocities points", &single);
            std::vector<Vec3> out(pts.size());
            {
              py::gil_scoped_release release;
              w.velocities(pts, out);
            }
            return to_array(out, single);
          },
          py::arg("points"),
          "Winds (n, 3) at points (n, 3) (l_c -> v_c), one batch (FourierWind::velocities).")
      .def(
          "jets",
          [](const FourierWind& w, const py::handle& points) {
            bool single = false;
            const std::vector<Vec3> pts = as_points(points, "FourierWind.jets points", &single);
            std::vector<WindJet> out(pts.size());
            {
              py::gil_scoped_release release;
              w.jets(pts, out);
            }
            const auto n = static_cast<py::ssize_t>(pts.size());
            py::array_t<double> wind({n, py::ssize_t{3}});
            py::array_t<double> jac({n, py::ssize_t{3}, py::ssize_t{3}});
            double* wd = wind.mutable_data();
            double* jd = jac.mutable_data();
            for (std::size_t i = 0; i < pts.size(); ++i) {
              const WindJet& j = out[i];
              for (int c = 0; c < 3; ++c) {
                wd[3 * i + c] = j.wind[c];
                jd[9 * i + 3 * c + 0] = j.dx[c];
                jd[9 * i + 3 * c + 1] = j.dy[c];
                jd[9 * i + 3 * c + 2] = j.dz[c];
              }
            }
            if (single)
              return py::make_tuple(wind[py::int_(0)], jac[py::int_(0)]);
            return py::make_tuple(wind, jac);
          },
          py::arg("points"),
          "(wind (n, 3), jacobian (n, 3, 3)) with jacobian[i, c, a] = d w_c / d x_a at "
          "points[i] (v_c / l_c); FourierWind::jets.")
      .def_property_readonly("time", &FourierWind::time, "current time (t_c)")
      .def_property_readonly("steps", &FourierWind::steps, "advance() calls so far")
      .def_property_readonly("params", &FourierWind::params)
      .def_property_readonly("scales", &FourierWind::scales)
      .def_property_readonly("box_length", &FourierWind::box_length, "box edge B / l_c")
      .def_property_readonly("n", &FourierWind::n);
  def_checked(
      fw, "advance",
      [](FourierWind& w, double dt) {
        py::gil_scoped_release release;
        w.advance(dt);
      },
      py::arg("dt"), "Exact OU update of every mode over dt > 0 (t_c).");
  def_checked(
      fw, "lattice",
      [](const FourierWind& w, int oversample, const std::string& method) {
        LatticeMethod how = LatticeMethod::pruned;
        if (method == "full_plan")
          how = LatticeMethod::full_plan;
        else if (method != "pruned")
          throw soaring::invalid_argument("method", "soaring: invalid method = " + method +
                                                        " (allowed: 'pruned' or 'full_plan')");
        LatticeTransform transform(w.n(), oversample, how);
        const auto m = static_cast<py::ssize_t>(transform.grid_size());
        py::array_t<double> out({py::ssize_t{3}, m, m, m});
        double* d = out.mutable_data();
        {
          py::gil_scoped_release release;
          GridField g = transform.transform(w);
          for (int c = 0; c < 3; ++c) {
            const auto comp = g.component(c);
            std::copy(comp.begin(), comp.end(), d + c * comp.size());
          }
        }
        return out;
      },
      py::arg("oversample") = 1, py::arg("method") = "pruned",
      "The field on the (oversample N)^3 FFT lattice as an array [3, M, M, M] (v_c); "
      "point [c, i, j, k] is component c at (i, j, k) * box_length / M.");
  fw.def(
          "shell_spectrum",
          [](const FourierWind& w) {
            const ShellSpectrum s = shell_spectrum(w);
            py::dict out;
            out["k"] = to_array(std::span<const double>(s.k));
            out["energy"] = to_array(std::span<const double>(s.energy));
            py::array_t<std::int64_t> modes(static_cast<py::ssize_t>(s.modes.size()));
            for (std::size_t i = 0; i < s.modes.size(); ++i)
              modes.mutable_data()[i] = static_cast<std::int64_t>(s.modes[i]);
            out["modes"] = modes;
            return out;
          },
          "Shell energy spectrum (SI): dict of k [rad/m], energy E(k) [m^3/s^2], modes.")
      .def("copy", [](const FourierWind& w) { return FourierWind(w); })
      .def("__copy__", [](const FourierWind& w) { return FourierWind(w); })
      .def(
          "__deepcopy__", [](const FourierWind& w, const py::dict&) { return FourierWind(w); },
          py::arg("memo"))
      .def("__repr__", [](const FourierWind& w) {
        return "FourierWind(n=" + std::to_string(w.n()) +
               ", time=" + std::string(py::repr(py::float_(w.time()))) + ")";
      });
  def_checked(fw, "coefficient", &FourierWind::coefficient, py::arg("component"), py::arg("nx"),
              py::arg("ny"), py::arg("nz"), "Mode coefficient c_{i,n} (v_c).");
  def_checked(fw, "mode_variance", &FourierWind::mode_variance, py::arg("nx"), py::arg("ny"),
              py::arg("nz"));
  def_checked(fw, "mode_time_scale", &FourierWind::mode_time_scale, py::arg("nx"),
              py::arg("ny"), py::arg("nz"));
}

}  // namespace soaring::python
