// The shared helpers of the Python bindings (helpers.hpp).

#include "helpers.hpp"

#include <soaring/study/text.hpp>

#include <typeindex>

#include <sstream>

namespace soaring::python {

std::string shape_text(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) s << ", ";
    s << a.shape(i);
  }
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

void value_error(const std::string& what) { throw py::value_error(what); }

std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    else
      out += c;
  }
  return out;
}

std::string one_line_repr(const py::handle& obj, std::size_t limit) {
  std::string text;
  try {
    text = py::repr(obj);
  } catch (const py::error_already_set&) {
    text = "<" + std::string(Py_TYPE(obj.ptr())->tp_name) + " object>";
  }
  std::string out;
  out.reserve(std::min(text.size(), limit + 3));
  bool space = false;
  for (const char c : text) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += c;
    if (out.size() >= limit) {
      // Not inside a UTF-8 sequence: its continuation bytes and lead byte go.
      const auto byte = [&] { return static_cast<unsigned char>(out.back()); };
      while (!out.empty() && (byte() & 0xc0) == 0x80) out.pop_back();
      if (!out.empty() && byte() >= 0xc0) out.pop_back();
      out += "...";
      break;
    }
  }
  return one_line(out);
}

bool is_bool_like(const py::handle& obj) {
  if (PyBool_Check(obj.ptr())) return true;
  const char* name = Py_TYPE(obj.ptr())->tp_name;
  return std::strcmp(name, "numpy.bool_") == 0 || std::strcmp(name, "numpy.bool") == 0;
}

namespace checked {

std::string enum_members(const py::handle& type) {
  std::string out;
  for (const auto& member : py::dict(type.attr("__members__")))
    out += (out.empty() ? "'" : ", '") + std::string(py::str(member.first)) + "'";
  return out;
}

std::string type_name(const py::handle& type) { return py::str(type.attr("__name__")); }

namespace {

// Raises InvalidArgument for the first given argument that its parameter
// does not take; returns when the arguments do not fit the parameters (too
// many, a keyword of none, one given twice) or every one converts.
void diagnose(const parameters& p, const py::args& args, const py::kwargs& kwargs) {
  const std::size_t n = p.names.size();
  if (args.size() > p.positional) return;
  std::vector<py::handle> given(n);
  for (std::size_t i = 0; i < args.size(); ++i) given[i] = args[i];
  for (const auto& item : kwargs) {
    Py_ssize_t size = 0;
    const char* text = PyUnicode_AsUTF8AndSize(item.first.ptr(), &size);
    if (text == nullptr) {  // no str, or no UTF-8 form
      PyErr_Clear();
      return;
    }
    const std::string key(text, static_cast<std::size_t>(size));
    const auto at = std::find(p.names.begin(), p.names.end(), key);
    if (at == p.names.end()) return;
    const auto i = static_cast<std::size_t>(at - p.names.begin());
    if (given[i]) return;
    given[i] = item.second;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!given[i] || p.converts[i](given[i])) continue;
    throw soaring::invalid_argument(p.names[i], "soaring: invalid " + p.qualified + " " +
                                                    p.names[i] + " = " + one_line_repr(given[i]) +
                                                    " (allowed: " + p.allowed[i]() + ")");
  }
}

}  // namespace

py::object call(const py::object& typed, const parameters& p, const py::args& args,
                const py::kwargs& kwargs) {
  PyObject* result = PyObject_Call(typed.ptr(), args.ptr(), kwargs.ptr());
  if (result != nullptr) return py::reinterpret_steal<py::object>(result);
  py::error_already_set error;
  if (error.matches(PyExc_TypeError)) diagnose(p, args, kwargs);
  throw error;
}

}  // namespace checked

std::string text_arg(const py::handle& obj, const std::string& name) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(obj.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    throw soaring::invalid_argument(name, "soaring: invalid " + name + " = " + one_line_repr(obj) +
                                              " (allowed: text encodable as UTF-8)");
  }
  return std::string(data, static_cast<std::size_t>(size));
}

double number_arg(const py::handle& obj, const std::string& name) {
  py::detail::make_caster<strict<double>> caster;
  if (!caster.load(obj, true))
    throw soaring::invalid_argument(name, "soaring: invalid " + name + " = " + one_line_repr(obj) +
                                              " (allowed: a number or an array of numbers)");
  return py::detail::cast_op<strict<double>&>(caster).value;
}

Array as_array(const py::handle& obj, const std::string& name) {
  if (obj.is_none()) value_error(name + ": expected an array of numbers, got None");
  // Complex and object arrays are refused rather than silently cast.
  py::array any;
  try {
    any = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
    any = py::array();
  }
  if (!any || any.dtype().kind() == 'c' || any.dtype().kind() == 'O' ||
      any.dtype().kind() == 'U' || any.dtype().kind() == 'S')
    value_error(name + ": expected an array of real numbers");
  Array a = Array::ensure(any);
  if (!a) value_error(name + ": expected an array of real numbers");
  return a;
}

std::vector<Vec3> as_points(const py::handle& obj, const std::string& name, bool* single) {
  const Array a = as_array(obj, name);
  if (single != nullptr) *single = false;
  if (a.ndim() == 1 && a.shape(0) == 3 && single != nullptr) {
    *single = true;
    const double* d = a.data();
    return {Vec3{d[0], d[1], d[2]}};
  }
  if (a.ndim() != 2 || a.shape(1) != 3)
    value_error(name + ": expected an array of shape (n, 3)" +
                std::string(single != nullptr ? " or (3,)" : "") + ", got shape " +
                shape_text(a));
  const auto n = static_cast<std::size_t>(a.shape(0));
  std::vector<Vec3> out(n);
  const double* d = a.data();
  for (std::size_t i = 0; i < n; ++i) out[i] = Vec3{d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return out;
}

Vec3 as_vec3(const py::handle& obj, const std::string& name) {
  const Array a = as_array(obj, name);
  if (a.ndim() != 1 || a.shape(0) != 3)
    value_error(name + ": expected an array of shape (3,), got shape " + shape_text(a));
  const double* d = a.data();
  return {d[0], d[1], d[2]};
}

std::vector<double> as_values(const py::handle& obj, const std::string& name) {
  const Array a = as_array(obj, name);
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::array_t<double> to_array(std::span<const Vec3> v, bool single) {
  if (single) return to_array(v[0]);
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  double* d = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) {
    d[3 * i] = v[i].x;
    d[3 * i + 1] = v[i].y;
    d[3 * i + 2] = v[i].z;
  }
  return out;
}

py::array_t<double> to_array(const Vec3& v) {
  py::array_t<double> out(py::ssize_t{3});
  double* d = out.mutable_data();
  d[0] = v.x;
  d[1] = v.y;
  d[2] = v.z;
  return out;
}

py::array_t<double> to_array(std::span<const double> v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

InitialCondition initial_condition(const std::string& kind) {
  if (kind == "paper") return InitialCondition::paper;
  if (kind == "reference") return InitialCondition::reference;
  throw soaring::invalid_argument("initial", "soaring: invalid initial = " + kind +
                                                 " (allowed: 'paper' or 'reference')");
}

DynamicsArg dynamics_arg(const py::object& dynamics, const std::string& name) {
  DynamicsArg out;
  if (py::isinstance<py::str>(dynamics)) {
    out.model = &study::find_dynamics(text_arg(dynamics, name));
    out.value = out.model->make(study::StudyConfig::paper());
    return out;
  }
  if (py::isinstance<Glider>(dynamics))
    out.value = dynamics.cast<Glider>();
  else if (py::isinstance<Sailplane>(dynamics))
    out.value = dynamics.cast<Sailplane>();
  else
    value_error(name + ": expected a Glider, a Sailplane or the name of a registered model (" +
                detail::study::join(study::dynamics_names(), ", ") + ")");
  out.model = study::find_dynamics(std::type_index(out.value.type()));
  return out;
}

py::object state_object(const std::any& state) {
  if (const auto* g = std::any_cast<GliderState>(&state)) return py::cast(*g);
  if (const auto* s = std::any_cast<SailplaneState>(&state)) return py::cast(*s);
  value_error("state: this dynamics model's state has no Python type");
}

std::any state_arg(const py::object& start, const std::string& name) {
  if (start.is_none()) return {};
  if (py::isinstance<GliderState>(start)) return start.cast<GliderState>();
  if (py::isinstance<SailplaneState>(start)) return start.cast<SailplaneState>();
  value_error(name + ": expected None, a GliderState or a SailplaneState");
}

study::TreePolicyKind tree_policy_arg(const std::string& name) {
  return study::parse_tree_policy(name);
}

py::array_t<FlightRow> rows_array(std::span<const FlightRow> rows) {
  py::array_t<FlightRow> out(static_cast<py::ssize_t>(rows.size()));
  if (!rows.empty()) std::memcpy(out.mutable_data(), rows.data(), rows.size() * sizeof(FlightRow));
  return out;
}

py::dict rows_dict(std::span<const FlightRow> rows) {
  static const char* names[] = {"t",      "x",    "y",       "z",    "bank", "energy", "drag",
                                "updraft", "gust", "wx",      "wy",   "wz",   "lift"};
  constexpr std::size_t fields = sizeof(names) / sizeof(names[0]);
  static_assert(sizeof(FlightRow) == fields * sizeof(double), "FlightRow: doubles only");
  std::vector<py::array_t<double>> cols;
  for (std::size_t f = 0; f < fields; ++f)
    cols.emplace_back(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double v[fields];
    std::memcpy(v, &rows[i], sizeof(FlightRow));
    for (std::size_t f = 0; f < fields; ++f) cols[f].mutable_data()[i] = v[f];
  }
  py::dict d;
  for (std::size_t f = 0; f < fields; ++f) d[names[f]] = cols[f];
  return d;
}

py::dict budget_dict(const EnergyBudget& b) {
  py::dict d;
  d["drag"] = b.drag;
  d["updraft"] = b.updraft;
  d["gust"] = b.gust;
  return d;
}

}  // namespace soaring::python
