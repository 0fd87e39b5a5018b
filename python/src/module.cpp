// The extension module soaring._soaring (docs/python.md). The package
// soaring (python/soaring/__init__.py) re-exports everything. Here: the
// module's exception type and thread settings; its parts are the bind_*
// functions of bindings.hpp.

#include <soaring/core/errors.hpp>

#include "bindings.hpp"

#include <exception>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif

PYBIND11_MODULE(_soaring, m) {
  namespace py = pybind11;
  using namespace soaring::python;
  m.doc() =
      "soaring: gliders harvesting energy from turbulent wind (docs/python.md). Parameter "
      "objects are in SI units; methods of fields, kernels, predictors and dynamics take and "
      "return non-dimensional values, as in the C++ library (convert with Scales).";

  // soaring::invalid_argument -> soaring.InvalidArgument, a ValueError whose
  // message is the library's and whose `parameter` names the parameter.
  // Never destroyed: the interpreter may outlive the module's statics.
  static PyObject* invalid = nullptr;
  invalid = (new py::exception<soaring::invalid_argument>(m, "InvalidArgument",
                                                           PyExc_ValueError))
                ->ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const soaring::invalid_argument& e) {
      py::object error = py::handle(invalid)(e.what());
      error.attr("parameter") = e.parameter();
      PyErr_SetObject(invalid, error.ptr());
    }
  });

#if defined(SOARING_HAVE_OPENMP)
  m.attr("openmp") = true;
#else
  m.attr("openmp") = false;
#endif
  m.def(
      "set_num_threads",
      [](int n) {
        if (n < 1) throw py::value_error("set_num_threads n: expected an integer >= 1, got " + std::to_string(n));
#if defined(_OPENMP)
        omp_set_num_threads(n);
#endif
      },
      py::arg("n"),
      "OpenMP threads of later calls from this thread (as OMP_NUM_THREADS); results do not "
      "depend on it.");
  m.def("get_max_threads", [] {
#if defined(_OPENMP)
    return omp_get_max_threads();
#else
    return 1;
#endif
  });

  // Parameter types first: later parts use them as default arguments.
  bind_wind(m);
  bind_dynamics(m);
  bind_kernels(m);
  bind_flight(m);
  bind_env(m);
  bind_study(m);
}
