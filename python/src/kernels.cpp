// Covariance kernels and the Gaussian-process predictor (docs/kernels.md,
// docs/gaussian_process.md). Non-dimensional arguments, as in C++.

#include "helpers.hpp"
#include "bindings.hpp"

#include <cmath>
#include <memory>
#include <optional>

namespace soaring::python {

namespace {

// k(r, t) over NumPy-broadcast r and t (numbers give a number), with the GIL
// released and, above `parallel_from` values, OpenMP over the values (each
// value is computed alone, so the result does not depend on the threads).
template <class F>
py::object broadcast_eval(const py::handle& r, const py::handle& t, const std::string& name,
                          std::size_t parallel_from, F f) {
  const bool scalars = (py::isinstance<py::float_>(r) || py::isinstance<py::int_>(r)) &&
                       (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t));
  if (scalars) {
    const double rv = number_arg(r, name + " r"), tv = number_arg(t, name + " t");
    double out;
    {
      py::gil_scoped_release release;
      out = f(rv, tv);
    }
    return py::float_(out);
  }
  const Array ra = as_array(r, name + " r");
  const Array ta = as_array(t, name + " t");
  py::tuple both;
  try {
    both = py::module_::import("numpy").attr("broadcast_arrays")(ra, ta);
  } catch (const py::error_already_set&) {
    value_error(name + ": r of shape " + shape_text(ra) + " and t of shape " + shape_text(ta) +
                " do not broadcast");
  }
  const Array rb = Array::ensure(both[0]);
  const Array tb = Array::ensure(both[1]);
  Array out(std::vector<py::ssize_t>(rb.shape(), rb.shape() + rb.ndim()));
  const double* rd = rb.data();
  const double* td = tb.data();
  double* o = out.mutable_data();
  const auto n = static_cast<std::ptrdiff_t>(rb.size());
  {
    py::gil_scoped_release release;
    parallel_for(n, static_cast<std::ptrdiff_t>(parallel_from),
                 [&](std::ptrdiff_t i) { o[i] = f(rd[i], td[i]); });
  }
  return out;
}

template <class K>
py::array_t<double> grid(const K& k, const py::handle& rs, const py::handle& ts,
                         const std::string& name) {
  const std::vector<double> r = as_values(rs, name + " rs");
  const std::vector<double> t = as_values(ts, name + " ts");
  py::array_t<double> out({static_cast<py::ssize_t>(r.size()), static_cast<py::ssize_t>(t.size())});
  {
    py::gil_scoped_release release;
    k.evaluate_grid(r, t, std::span<double>(out.mutable_data(), r.size() * t.size()));
  }
  return out;
}

template <class K, class C>
void kernel_common(C& cls, const char* name, std::size_t parallel_from) {
  const std::string n = name;
  cls.def(
         "__call__",
         [n, parallel_from](const K& k, const py::handle& r, const py::handle& t) {
           return broadcast_eval(r, t, n, parallel_from,
                                 [&k](double rv, double tv) { return static_cast<double>(k(rv, tv)); });
         },
         py::arg("r"), py::arg("t"),
         "K(r, t), normalised correlation, over NumPy-broadcast r (l_c) and t (t_c).")
      .def_property_readonly("variance", [](const K& k) { return static_cast<double>(k.variance()); },
                             "sigma^2 per component (v_c^2)");
}

// ---- the Gaussian process over any of the kernels ----

struct AnyGp {
  virtual ~AnyGp() = default;
  virtual void observe(double t, const Vec3& x, const Vec3& w) = 0;
  virtual void predict(std::span<const double> t, std::span<const Vec3> x,
                       std::span<Vec3> out) const = 0;
  virtual void variance(std::span<const double> t, std::span<const Vec3> x,
                        std::span<double> out) const = 0;
  [[nodiscard]] virtual int size() const = 0;
  [[nodiscard]] virtual int capacity() const = 0;
  [[nodiscard]] virtual GpSample sample(int i) const = 0;
  [[nodiscard]] virtual int oldest_slot() const = 0;
  [[nodiscard]] virtual std::uint64_t refactorizations() const = 0;
  [[nodiscard]] virtual std::uint64_t updates() const = 0;
  [[nodiscard]] virtual double last_residual() const = 0;
  [[nodiscard]] virtual double prior_variance() const = 0;
  [[nodiscard]] virtual const GpParams& params() const = 0;
  virtual void clear() = 0;
  virtual void refactor() = 0;
  [[nodiscard]] virtual std::unique_ptr<AnyGp> clone() const = 0;
};

template <class K>
struct GpImpl final : AnyGp {
  GaussianProcess<K> gp;
  GpImpl(K k, const GpParams& p) : gp(std::move(k), p) {}
  explicit GpImpl(const GaussianProcess<K>& g) : gp(g) {}
  void observe(double t, const Vec3& x, const Vec3& w) override { gp.observe(t, x, w); }
  void predict(std::span<const double> t, std::span<const Vec3> x,
               std::span<Vec3> out) const override {
    parallel_for(static_cast<std::ptrdiff_t>(x.size()), 256,
                 [&](std::ptrdiff_t i) { out[i] = gp.predict(t[i], x[i]); });
  }
  void variance(std::span<const double> t, std::span<const Vec3> x,
                std::span<double> out) const override {
    parallel_for(static_cast<std::ptrdiff_t>(x.size()), 128,
                 [&](std::ptrdiff_t i) { out[i] = gp.variance(t[i], x[i]); });
  }
  [[nodiscard]] int size() const override { return gp.size(); }
  [[nodiscard]] int capacity() const override { return gp.capacity(); }
  [[nodiscard]] GpSample sample(int i) const override { return gp.sample(i); }
  [[nodiscard]] int oldest_slot() const override { return gp.oldest_slot(); }
  [[nodiscard]] std::uint64_t refactorizations() const override { return gp.refactorizations(); }
  [[nodiscard]] std::uint64_t updates() const override { return gp.updates(); }
  [[nodiscard]] double last_residual() const override { return gp.last_residual(); }
  [[nodiscard]] double prior_variance() const override { return gp.prior_variance(); }
  [[nodiscard]] const GpParams& params() const override { return gp.params(); }
  void clear() override { gp.clear(); }
  void refactor() override { gp.refactor(); }
  [[nodiscard]] std::unique_ptr<AnyGp> clone() const override {
    return std::make_unique<GpImpl<K>>(gp);
  }
};

struct PyGp {
  std::unique_ptr<AnyGp> impl;
  py::object kernel;  // the Python kernel object (kept alive, returned by .kernel)
};

std::unique_ptr<AnyGp> make_gp(const py::object& k, const GpParams& p) {
  if (py::isinstance<KolmogorovKernel>(k))
    return std::make_unique<GpImpl<KolmogorovKernel>>(k.cast<KolmogorovKernel>(), p);
  if (py::isinstance<LatticeKernel>(k))
    return std::make_unique<GpImpl<LatticeKernel>>(k.cast<LatticeKernel>(), p);
  if (py::isinstance<SquaredExponentialKernel>(k))
    return std::make_unique<GpImpl<SquaredExponentialKernel>>(k.cast<SquaredExponentialKernel>(),
                                                              p);
  if (py::isinstance<TabulatedKernel>(k))
    return std::make_unique<GpImpl<study::KernelTable>>(k.cast<const TabulatedKernel&>().table, p);
  value_error(
      "GaussianProcess kernel: expected a KolmogorovKernel, LatticeKernel, "
      "SquaredExponentialKernel or TabulatedKernel, got " +
      std::string(py::str(py::type::of(k).attr("__name__"))));
}

// t (a number or shape (n,)) and x ((n, 3) or (3,)) of a batch query.
struct Query {
  std::vector<double> t;
  std::vector<Vec3> x;
  bool single = false;
};
Query query(const py::handle& t, const py::handle& x, const std::string& name) {
  Query q;
  q.x = as_points(x, name + " x", &q.single);
  if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) {
    q.t.assign(q.x.size(), number_arg(t, name + " t"));
    return q;
  }
  const Array ta = as_array(t, name + " t");
  if (ta.ndim() == 0) {
    q.t.assign(q.x.size(), ta.data()[0]);
    return q;
  }
  if (q.single) {
    q.single = false;  // one point at many times
    if (ta.ndim() != 1)
      value_error(name + " t: expected a number or an array of shape (n,), got shape " +
                  shape_text(ta));
    q.x.assign(static_cast<std::size_t>(ta.shape(0)), q.x[0]);
  }
  if (ta.ndim() != 1 || static_cast<std::size_t>(ta.shape(0)) != q.x.size())
    value_error(name + " t: expected a number or an array of shape (" +
                std::to_string(q.x.size()) + ",) matching x, got shape " + shape_text(ta));
  q.t.assign(ta.data(), ta.data() + ta.size());
  return q;
}

}  // namespace

void bind_kernels(py::module_& m) {
  // ---- KolmogorovKernel ----
  py::class_<KolmogorovKernel> kol(m, "KolmogorovKernel",
                                   "The paper's continuum kernel (docs/kernels.md#kolmogorovkernel-soaringkernelkolmogorovhpp); "
                                   "r in l_c, t in t_c.");
  def_checked_init(
      kol, [](const WindParams& params) { return KolmogorovKernel(params); }, py::arg("params"));
  kernel_common<KolmogorovKernel>(kol, "KolmogorovKernel", 16);
  kol.def(
         "quadrature",
         [](const KolmogorovKernel& k, const py::handle& r, const py::handle& t) {
           return broadcast_eval(r, t, "KolmogorovKernel.quadrature", 16,
                                 [&k](double rv, double tv) { return k.quadrature(rv, tv); });
         },
         py::arg("r"), py::arg("t"), "Adaptive Gauss-Kronrod reference value.")
      .def(
          "time_decay",
          [](const KolmogorovKernel& k, const py::handle& t) {
            return broadcast_eval(py::float_(0.0), t, "KolmogorovKernel.time_decay", 1 << 20,
                                  [&k](double, double tv) { return k.time_decay(tv); });
          },
          py::arg("t"), "K(0, t) in closed form.")
      .def(
          "evaluate_grid",
          [](const KolmogorovKernel& k, const py::handle& rs, const py::handle& ts) {
            return grid(k, rs, ts, "KolmogorovKernel.evaluate_grid");
          },
          py::arg("rs"), py::arg("ts"), "out[i, j] = K(rs[i], ts[j]) (the spectral rule).")
      .def_property_readonly("kmin", &KolmogorovKernel::kmin)
      .def_property_readonly("kmax", &KolmogorovKernel::kmax)
      .def_property_readonly("max_separation", &KolmogorovKernel::max_separation,
                             "the largest |r| of quadrature() and evaluate_grid() (l_c)")
      .def_property_readonly("tau_c", &KolmogorovKernel::tau_c)
      .def_property_readonly("normalisation", &KolmogorovKernel::normalisation)
      .def_property_readonly("box_length", &KolmogorovKernel::box_length)
      .def_property_readonly("params", &KolmogorovKernel::params);
  def_checked(kol, "time_scale", &KolmogorovKernel::time_scale, py::arg("k"));

  // ---- LatticeKernel ----
  py::class_<LatticeKernel> lat(m, "LatticeKernel",
                                "The simulated field's own covariance (docs/kernels.md#latticekernel-soaringkernellattice_kernelhpp).");
  def_checked_init(
      lat, [](const WindParams& params) { return LatticeKernel(params); }, py::arg("params"));
  kernel_common<LatticeKernel>(lat, "LatticeKernel", 16);
  lat.def(
         "time_decay",
         [](const LatticeKernel& k, const py::handle& t) {
           return broadcast_eval(py::float_(0.0), t, "LatticeKernel.time_decay", 16,
                                 [&k](double, double tv) { return k.time_decay(tv); });
         },
         py::arg("t"))
      .def(
          "evaluate_grid",
          [](const LatticeKernel& k, const py::handle& rs, const py::handle& ts) {
            return grid(k, rs, ts, "LatticeKernel.evaluate_grid");
          },
          py::arg("rs"), py::arg("ts"))
      .def_property_readonly("shells", &LatticeKernel::shells)
      .def_property_readonly("params", &LatticeKernel::params);

  // ---- SquaredExponentialKernel ----
  py::class_<SquaredExponentialKernel> se(m, "SquaredExponentialKernel",
                                          "exp(-r^2/(2 l^2) - t^2/(2 T^2)), variance sigma2 (tests).");
  se.def_readwrite("length", &SquaredExponentialKernel::length)
      .def_readwrite("time", &SquaredExponentialKernel::time)
      .def_readwrite("sigma2", &SquaredExponentialKernel::sigma2);
  bind_params(se, {"length", "time", "sigma2"},
              [](const SquaredExponentialKernel& k) { k.validate(); });
  kernel_common<SquaredExponentialKernel>(se, "SquaredExponentialKernel", 1 << 20);

  // ---- TabulatedKernel ----
  py::class_<TabulatedKernel> tab(m, "TabulatedKernel",
                                  "Tabulated<AnyKernel> of a KolmogorovKernel, LatticeKernel or SquaredExponentialKernel, or of a registered kernel (kernel_table; docs/kernels.md#tabulatedk-real-soaringkerneltabulatedhpp): "
                                  "bicubic table over r <= r_max (l_c), |t| <= t_max (t_c), its "
                                  "error measured on construction.");
  def_checked_init(
      tab,
      [](const py::object& kernel, double r_max, double t_max, int r_cells, int t_cells,
         int random_checks, std::uint64_t seed) {
        TableOptions o;
        o.r_cells = r_cells;
        o.t_cells = t_cells;
        o.random_checks = random_checks;
        o.seed = seed;
        std::optional<AnyKernel> k;
        if (py::isinstance<KolmogorovKernel>(kernel))
          k.emplace(kernel.cast<KolmogorovKernel>());
        else if (py::isinstance<LatticeKernel>(kernel))
          k.emplace(kernel.cast<LatticeKernel>());
        else if (py::isinstance<SquaredExponentialKernel>(kernel))
          k.emplace(kernel.cast<SquaredExponentialKernel>());
        else
          value_error("TabulatedKernel kernel: expected a KolmogorovKernel, LatticeKernel or "
                      "SquaredExponentialKernel (a registered kernel by name: "
                      "soaring.kernel_table)");
        py::gil_scoped_release release;
        return TabulatedKernel{study::KernelTable(*k, r_max, t_max, o)};
      },
      py::arg("kernel"), py::arg("r_max"), py::arg("t_max"), py::kw_only(),
      py::arg("r_cells") = 128, py::arg("t_cells") = 16, py::arg("random_checks") = 2048,
      py::arg("seed") = 1);
  tab.def(
         "__call__",
         [](const TabulatedKernel& k, const py::handle& r, const py::handle& t) {
           const study::KernelTable& table = k.table;
           return broadcast_eval(r, t, "TabulatedKernel", 1 << 16,
                                 [&table](double rv, double tv) { return table(rv, tv); });
         },
         py::arg("r"), py::arg("t"))
      .def_property_readonly("variance", [](const TabulatedKernel& k) { return k.table.variance(); })
      .def_property_readonly("max_error",
                             [](const TabulatedKernel& k) { return k.table.max_error(); })
      .def_property_readonly("fallbacks",
                             [](const TabulatedKernel& k) { return k.table.fallbacks(); })
      .def_property_readonly("r_max", [](const TabulatedKernel& k) { return k.table.r_max(); })
      .def_property_readonly("t_max", [](const TabulatedKernel& k) { return k.table.t_max(); })
      .def_property_readonly(
          "kernel",
          [](const TabulatedKernel& k) -> py::object {
            const AnyKernel& any = k.table.kernel();
            if (const auto* a = any.target<KolmogorovKernel>()) return py::cast(*a);
            if (const auto* a = any.target<LatticeKernel>()) return py::cast(*a);
            if (const auto* a = any.target<SquaredExponentialKernel>()) return py::cast(*a);
            return py::none();
          },
          "the tabulated kernel (None for a registered kernel without Python bindings)");

  const auto table_of = [](const std::string& name, const WindParams& wind, int memory_samples,
                           const MctsParams& planner, double decision_interval,
                           double sample_interval) {
    wind.validate();
    planner.validate();
    GpParams gp;
    gp.memory_samples = memory_samples;
    gp.validate();
    detail::require(std::isfinite(decision_interval) && decision_interval > 0.0 &&
                        decision_interval <= 3600.0,
                    "decision_interval", decision_interval, "a number of seconds in (0, 3600]");
    detail::require(std::isfinite(sample_interval) && sample_interval > 0.0 &&
                        sample_interval <= 3600.0,
                    "sample_interval", sample_interval, "a number of seconds in (0, 3600]");
    (void)study::find_kernel(name);
    py::gil_scoped_release release;
    return TabulatedKernel{study::kernel_table(
        name, wind, planning_horizon(planner, decision_interval), memory_samples,
        sample_interval)};
  };
  def_checked(
      m, "partial_kernel_table",
      [table_of](const WindParams& wind, int memory_samples, const MctsParams& planner,
                 double decision_interval, double sample_interval) {
        return table_of("kolmogorov", wind, memory_samples, planner, decision_interval,
                        sample_interval);
      },
      py::arg("wind"), py::arg("memory_samples"), py::arg("planner") = MctsParams{},
      py::arg("decision_interval") = 0.5, py::arg("sample_interval") = 0.5,
      "The partial-information glider's kernel table (soaring::partial_kernel_table): the "
      "Kolmogorov kernel over the distances and lags its planner meets.");
  def_checked(m, "kernel_table", table_of, py::arg("kernel"), py::arg("wind"),
              py::arg("memory_samples"), py::arg("planner") = MctsParams{},
              py::arg("decision_interval") = 0.5, py::arg("sample_interval") = 0.5,
              "The registered kernel `kernel` (soaring.kernel_names()) of the field `wind`, "
              "tabulated as partial_kernel_table tabulates the Kolmogorov kernel.");

  // ---- GpParams ----
  py::class_<GpParams> gpp(m, "GpParams", "Gaussian-process parameters (no units; docs/gaussian_process.md).");
  gpp.def_readwrite("memory_samples", &GpParams::memory_samples)
      .def_readwrite("nugget", &GpParams::nugget)
      .def_readwrite("refactor_every", &GpParams::refactor_every)
      .def_readwrite("min_pivot", &GpParams::min_pivot)
      .def_readwrite("max_residual", &GpParams::max_residual);
  bind_params(gpp, {"memory_samples", "nugget", "refactor_every", "min_pivot", "max_residual"},
              [](const GpParams& p) { p.validate(); });

  // ---- GaussianProcess ----
  py::class_<PyGp> gpc(m, "GaussianProcess",
                       "GaussianProcess<Kernel> over a sliding window of samples (docs/gaussian_process.md); "
                       "times t_c, positions l_c, winds v_c.");
  def_checked_init(
      gpc,
      [](const py::object& kernel, const GpParams& params) {
        return PyGp{make_gp(kernel, params), kernel};
      },
      py::arg("kernel"), py::arg("params") = GpParams{});
  def_checked(
      gpc, "observe",
      [](PyGp& g, double t, const py::handle& x, const py::handle& w) {
        const Vec3 xv = as_vec3(x, "GaussianProcess.observe x");
        const Vec3 wv = as_vec3(w, "GaussianProcess.observe w");
        py::gil_scoped_release release;
        g.impl->observe(t, xv, wv);
      },
      py::arg("t"), py::arg("x"), py::arg("w"), "One sample: wind w (3,) at (t, x (3,)).");
  gpc.def(
          "observe_many",
          [](PyGp& g, const py::handle& t, const py::handle& x, const py::handle& w) {
            const std::vector<double> tv = as_values(t, "GaussianProcess.observe_many t");
            const std::vector<Vec3> xv = as_points(x, "GaussianProcess.observe_many x", nullptr);
            const std::vector<Vec3> wv = as_points(w, "GaussianProcess.observe_many w", nullptr);
            if (xv.size() != tv.size() || wv.size() != tv.size())
              value_error("GaussianProcess.observe_many: t (" + std::to_string(tv.size()) +
                          "), x (" + std::to_string(xv.size()) + ") and w (" +
                          std::to_string(wv.size()) + ") must have the same number of samples");
            py::gil_scoped_release release;
            for (std::size_t i = 0; i < tv.size(); ++i) g.impl->observe(tv[i], xv[i], wv[i]);
          },
          py::arg("t"), py::arg("x"), py::arg("w"),
          "Samples in order: t (n,), x (n, 3), w (n, 3) (observe() for each).")
      .def(
          "predict",
          [](const PyGp& g, const py::handle& t, const py::handle& x) {
            const Query q = query(t, x, "GaussianProcess.predict");
            std::vector<Vec3> out(q.x.size());
            {
              py::gil_scoped_release release;
              g.impl->predict(q.t, q.x, out);
            }
            return to_array(out, q.single);
          },
          py::arg("t"), py::arg("x"),
          "Posterior mean (n, 3) at times t (a number or (n,)) and points x (n, 3) (or (3,)).")
      .def(
          "variance",
          [](const PyGp& g, const py::handle& t, const py::handle& x) -> py::object {
            const Query q = query(t, x, "GaussianProcess.variance");
            std::vector<double> out(q.x.size());
            {
              py::gil_scoped_release release;
              g.impl->variance(q.t, q.x, out);
            }
            if (q.single) return py::float_(out[0]);
            return to_array(std::span<const double>(out));
          },
          py::arg("t"), py::arg("x"), "Posterior variance of one component (n,), v_c^2.")
      .def(
          "samples",
          [](const PyGp& g) {
            const int n = g.impl->size();
            std::vector<double> t(static_cast<std::size_t>(n));
            std::vector<Vec3> x(t.size()), w(t.size());
            // Oldest first.
            const int first = g.impl->oldest_slot();
            for (int i = 0; i < n; ++i) {
              const GpSample s = g.impl->sample((first + i) % n);
              t[static_cast<std::size_t>(i)] = s.t;
              x[static_cast<std::size_t>(i)] = s.x;
              w[static_cast<std::size_t>(i)] = s.w;
            }
            py::dict d;
            d["t"] = to_array(std::span<const double>(t));
            d["x"] = to_array(std::span<const Vec3>(x));
            d["w"] = to_array(std::span<const Vec3>(w));
            return d;
          },
          "The window, oldest first: dict of t (n,), x (n, 3), w (n, 3).")
      .def_property_readonly("size", [](const PyGp& g) { return g.impl->size(); })
      .def_property_readonly("capacity", [](const PyGp& g) { return g.impl->capacity(); })
      .def_property_readonly("refactorizations",
                             [](const PyGp& g) { return g.impl->refactorizations(); })
      .def_property_readonly("updates", [](const PyGp& g) { return g.impl->updates(); })
      .def_property_readonly("last_residual", [](const PyGp& g) { return g.impl->last_residual(); })
      .def_property_readonly("prior_variance",
                             [](const PyGp& g) { return g.impl->prior_variance(); })
      .def_property_readonly("params", [](const PyGp& g) { return g.impl->params(); })
      .def_property_readonly("kernel", [](const PyGp& g) { return g.kernel; })
      .def("clear", [](PyGp& g) { g.impl->clear(); })
      .def("refactor", [](PyGp& g) { g.impl->refactor(); })
      .def("__len__", [](const PyGp& g) { return g.impl->size(); })
      .def("copy", [](const PyGp& g) { return PyGp{g.impl->clone(), g.kernel}; })
      .def("__copy__", [](const PyGp& g) { return PyGp{g.impl->clone(), g.kernel}; })
      .def(
          "__deepcopy__",
          [](const PyGp& g, const py::dict&) { return PyGp{g.impl->clone(), g.kernel}; },
          py::arg("memo"));
}

}  // namespace soaring::python
