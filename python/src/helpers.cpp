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
    out.model = &study::find_dynamics(dynamics.cast<std::string>());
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
