// The extension module soaring._soaring (docs/python.md). The package
// soaring (python/soaring/__init__.py) re-exports everything. Here: the
// module's exception type and thread settings; its parts are the bind_*
// functions of bindings.hpp.

#include "helpers.hpp"
#include "bindings.hpp"

#include <soaring/study/config.hpp>

#include <exception>

#if !defined(SOARING_PYTHON_BUILT_FOR)
#define SOARING_PYTHON_BUILT_FOR "the interpreter it was configured with"
#endif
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

  // NumPy first: without it every array and dtype below fails, and Python
  // would say only "initialization failed".
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set& e) {
    const std::string python = py::str(py::module_::import("sys").attr("executable"));
    throw py::import_error("soaring needs NumPy, which " + python +
                           " cannot import (" + std::string(py::str(e.value())) +
                           "); the module was built for " SOARING_PYTHON_BUILT_FOR
                           ": install NumPy for this interpreter (Debian: python3-numpy) or use "
                           "that one");
  }

  // soaring::invalid_argument -> soaring.InvalidArgument, a ValueError whose
  // message is the library's and whose `parameter` names the parameter. The
  // message is one line: a control character of a value given as text is
  // escaped (\n), and bytes that are no UTF-8 are backslash escapes.
  // Never destroyed: the interpreter may outlive the module's statics.
  static PyObject* invalid = nullptr;
  invalid = (new py::exception<soaring::invalid_argument>(m, "InvalidArgument",
                                                           PyExc_ValueError))
                ->ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const soaring::invalid_argument& e) {
      const std::string line = one_line(e.what());
      const py::object text = py::reinterpret_steal<py::object>(PyUnicode_DecodeUTF8(
          line.data(), static_cast<Py_ssize_t>(line.size()), "backslashreplace"));
      if (!text) throw py::error_already_set();
      py::object error = py::handle(invalid)(text);
      error.attr("parameter") = e.parameter();
      PyErr_SetObject(invalid, error.ptr());
    }
  });

#if defined(SOARING_HAVE_OPENMP)
  m.attr("openmp") = true;
#else
  m.attr("openmp") = false;
#endif
  def_checked(
      m, "set_num_threads",
      [](int n) {
        // As the study's key threads: libgomp fails at tens of thousands.
        if (n < 1 || n > soaring::study::StudyConfig::max_threads)
          throw soaring::invalid_argument(
              "n", "soaring: invalid n = " + std::to_string(n) + " (allowed: an integer in [1, " +
                       std::to_string(soaring::study::StudyConfig::max_threads) + "])");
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
