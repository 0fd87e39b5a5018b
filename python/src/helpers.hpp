#pragma once
// Shared helpers of the Python bindings (docs/python.md), compiled once
// (helpers.cpp): argument checks that raise ValueError naming the argument
// and the expected shape, the conversions between NumPy arrays and the
// library's Vec3 spans, flight rows and budgets as NumPy objects, the
// tabulated kernels' type and the parameter structs' bindings. Every
// binding file includes it; it includes none of theirs.
//
// soaring is included before pybind11 (and so before any Eigen include of
// pybind11's): the GP header suppresses GCC's false AVX-512 warnings only
// when it is the first to include Eigen (docs/gaussian_process.md).

#include <soaring/presets/gliders.hpp>
#include <soaring/soaring.hpp>
#include <soaring/study/catalogue.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <any>
#include <cstddef>
#include <cstring>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace soaring::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// "(2, 3)" for an array's shape.
std::string shape_text(const py::array& a);

// Raises ValueError with `what` (no parameter name of the library).
[[noreturn]] void value_error(const std::string& what);

// A float64 C-contiguous view of `obj` (copied if needed); ValueError naming
// `name` if it cannot be converted.
Array as_array(const py::handle& obj, const std::string& name);

// Points of shape (n, 3), or one point of shape (3,) (then `single` is set).
// ValueError naming `name` and the expected shape otherwise.
std::vector<Vec3> as_points(const py::handle& obj, const std::string& name, bool* single);
// One 3-vector (shape (3,)).
Vec3 as_vec3(const py::handle& obj, const std::string& name);
// Values of any shape, flattened.
std::vector<double> as_values(const py::handle& obj, const std::string& name);

// body(i) for i in [0, n), on OpenMP's threads when n >= parallel_from. No
// exception may leave an OpenMP region (the process would abort): the body's,
// of the lowest index, is raised after the loop.
template <class F>
void parallel_for(std::ptrdiff_t n, std::ptrdiff_t parallel_from, F body) {
  std::exception_ptr error;
  std::ptrdiff_t first = n;
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (n >= parallel_from)
#endif
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
#if defined(_OPENMP)
#pragma omp critical(soaring_python_parallel_for)
#endif
      if (i < first) {
        first = i;
        error = std::current_exception();
      }
    }
  }
  (void)parallel_from;
  if (error) std::rethrow_exception(error);
}

// (n, 3) array of `v` (or (3,) when `single`).
py::array_t<double> to_array(std::span<const Vec3> v, bool single = false);
py::array_t<double> to_array(const Vec3& v);
py::array_t<double> to_array(std::span<const double> v);

// InitialCondition from "paper" / "reference".
InitialCondition initial_condition(const std::string& kind);

// A dynamics argument: a Glider or a Sailplane object, or the name of a
// registered model (soaring.dynamics_names(); made from the paper preset's
// settings). ValueError naming `name` otherwise.
struct DynamicsArg {
  const study::DynamicsModel* model = nullptr;
  std::any value;  // the model's D
};
DynamicsArg dynamics_arg(const py::object& dynamics, const std::string& name);
// A model's state as its Python type (GliderState, SailplaneState); ValueError
// for a model whose state has no Python type.
py::object state_object(const std::any& state);
// A start argument: None (empty) or a GliderState / SailplaneState.
std::any state_arg(const py::object& start, const std::string& name);
// TreePolicyKind from "uct", "proportional", "proportional-flt-min", "reference".
study::TreePolicyKind tree_policy_arg(const std::string& name);

// The tables offered to Python (double storage) of any kernel: the
// catalogue's KernelTable (Tabulated<AnyKernel>).
struct TabulatedKernel {
  study::KernelTable table;
};

// Flight rows as a structured array of dtype FLIGHT_ROW_DTYPE (registered by
// bind_flight) and as a dict of column arrays; an energy budget as a dict.
py::array_t<FlightRow> rows_array(std::span<const FlightRow> rows);
py::dict rows_dict(std::span<const FlightRow> rows);
py::dict budget_dict(const EnergyBudget& b);

}  // namespace soaring::python

// ---------------------------------------------------------------------------
// Parameter structs: keyword-only constructors that set the named fields of a
// default-constructed struct and validate it (the library's messages, raised
// as soaring.InvalidArgument, a ValueError), repr, copy and replace(**kw).
// ---------------------------------------------------------------------------
namespace soaring::python {

template <class T, class Validate>
void bind_params(py::class_<T>& cls, std::vector<std::string> fields, Validate validate) {
  const std::string name = py::str(cls.attr("__name__"));
  const auto set = [name, fields](T& p, const py::kwargs& kw) {
    py::object o = py::cast(&p, py::return_value_policy::reference);
    for (const auto& item : kw) {
      const std::string key = py::str(item.first);
      if (std::find(fields.begin(), fields.end(), key) == fields.end())
        throw py::type_error(name + "() got an unexpected keyword argument '" + key + "'");
      py::object value = py::reinterpret_borrow<py::object>(item.second);
      // An enum field also takes the name of a member ("best_mean").
      const py::object type = py::type::of(o.attr(key.c_str()));
      if (py::isinstance<py::str>(value) && py::hasattr(type, "__members__")) {
        const py::dict members = type.attr("__members__");
        const std::string s = py::str(value);
        if (!members.contains(s)) {
          std::string allowed;
          for (const auto& mem : members)
            allowed += (allowed.empty() ? "'" : ", '") + std::string(py::str(mem.first)) + "'";
          const std::string field = name + "." + key;
          throw soaring::invalid_argument(
              field, "soaring: invalid " + field + " = " + s + " (allowed: " + allowed + ")");
        }
        value = members[s.c_str()];
      }
      // A bool field takes True or False only (pybind11 would read 2 as True).
      if (py::isinstance<py::bool_>(o.attr(key.c_str())) && !py::isinstance<py::bool_>(value)) {
        const std::string field = name + "." + key;
        throw soaring::invalid_argument(field, "soaring: invalid " + field + " = " +
                                                   std::string(py::repr(value)) +
                                                   " (allowed: True or False)");
      }
      try {
        o.attr(key.c_str()) = value;
      } catch (py::error_already_set& e) {
        // pybind11's setter refuses a value of another type ("incompatible
        // function arguments"): said as the library says a bad value.
        if (!e.matches(PyExc_TypeError)) throw;
        const std::string field = name + "." + key;
        const std::string type_name = py::str(type.attr("__name__"));
        throw soaring::invalid_argument(
            field, "soaring: invalid " + field + " = " + std::string(py::repr(value)) +
                       " (allowed: a value of type " + type_name +
                       (type_name == "int" ? " in the field's range" : "") + ")");
      }
    }
  };
  cls.def(py::init([set, validate](const py::kwargs& kw) {
            T p{};
            set(p, kw);
            validate(p);
            return p;
          }),
          ("Keyword arguments: the fields (" + [&] {
            std::string s;
            for (const auto& f : fields) s += (s.empty() ? "" : ", ") + f;
            return s;
          }() + "); validated like the C++ struct (ValueError naming the field).")
              .c_str());
  cls.def("__repr__", [name, fields](const T& p) {
    py::object o = py::cast(p);
    std::string s = name + "(";
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) s += ", ";
      s += fields[i] + "=" + std::string(py::repr(o.attr(fields[i].c_str())));
    }
    return s + ")";
  });
  cls.def("copy", [](const T& p) { return p; });
  cls.def("__copy__", [](const T& p) { return p; });
  cls.def("__deepcopy__", [](const T& p, const py::dict&) { return p; }, py::arg("memo"));
  cls.def(
      "replace",
      [set, validate](const T& p, const py::kwargs& kw) {
        T q = p;
        set(q, kw);
        validate(q);
        return q;
      },
      "A copy with the given fields changed (validated).");
  cls.def("validate", [validate](const T& p) { validate(p); });
  cls.def_property_readonly_static("fields", [fields](const py::object&) { return fields; });
}

}  // namespace soaring::python
