#pragma once
// Shared helpers of the Python bindings (docs/python.md), compiled once
// (helpers.cpp): argument checks that raise ValueError naming the argument
// and the expected shape, the conversions between NumPy arrays and the
// library's Vec3 spans, flight rows and budgets as NumPy objects, the
// tabulated kernels' type, the parameter structs' bindings and the checked
// entry points (def_checked). Every binding file includes it; it includes
// none of theirs.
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
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace soaring::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// "(2, 3)" for an array's shape.
std::string shape_text(const py::array& a);

// Raises ValueError with `what` (no parameter name of the library).
[[noreturn]] void value_error(const std::string& what);

// repr(obj) on one line for messages: newlines and runs of spaces (a NumPy
// array's rows) as one space, at most `limit` characters ("..." after).
std::string one_line_repr(const py::handle& obj, std::size_t limit = 120);

// `text` on one line: control characters as escapes (\n, \t, \x00).
std::string one_line(const std::string& text);

// A str as UTF-8 text; soaring.InvalidArgument naming `name` for one that has
// no UTF-8 form (a lone surrogate).
std::string text_arg(const py::handle& obj, const std::string& name);

// A number (int, float, NumPy scalar; not a bool) as a double;
// soaring.InvalidArgument naming `name` otherwise (an int beyond the doubles).
double number_arg(const py::handle& obj, const std::string& name);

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
        const std::string s = text_arg(value, name + "." + key);
        if (!members.contains(s)) {
          std::string allowed;
          for (const auto& mem : members)
            allowed += (allowed.empty() ? "'" : ", '") + std::string(py::str(mem.first)) + "'";
          const std::string field = name + "." + key;
          throw soaring::invalid_argument(
              field, "soaring: invalid " + field + " = " + one_line(s) + " (allowed: " + allowed +
                         ")");
        }
        value = members[s.c_str()];
      }
      // A bool field takes True or False only (pybind11 would read 2 as True).
      if (py::isinstance<py::bool_>(o.attr(key.c_str())) && !py::isinstance<py::bool_>(value)) {
        const std::string field = name + "." + key;
        throw soaring::invalid_argument(field, "soaring: invalid " + field + " = " +
                                                   one_line_repr(value) +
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
            field, "soaring: invalid " + field + " = " + one_line_repr(value) +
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

// ---------------------------------------------------------------------------
// Checked entry points: def_checked (methods and module functions),
// def_checked_static and def_checked_init bind a typed function so that an
// argument its parameter's type does not take raises soaring.InvalidArgument
// with one line naming the parameter, the value and the allowed range:
//   soaring: invalid Flight.add seed = -1 (allowed: an integer in [0, 18446744073709551615])
// The typed function is a standalone pybind11 function with the given extras
// (py::arg, defaults, docstring, policies); the scope holds a wrapper taking
// (*args, **kwargs) that calls it and, when that call raises TypeError,
// places the arguments on the names of the py::arg extras and tries each with
// its parameter's C++ type. The first that does not convert is reported;
// when every given argument converts (an unknown keyword, a missing or an
// extra argument, a TypeError of the function's own) the TypeError is raised
// unchanged. The wrapper's __doc__ is the typed function's (its signature).
//
// Numbers are strict: a bool parameter takes True or False only; an integer
// parameter an int or an object with __index__ (a NumPy integer, a 0-d
// integer array) that is not a bool and is in the type's range; a
// floating-point parameter a real number (int, float, NumPy scalar) that is
// not a bool. Lists of numbers (std::vector) check their items alike.
// ---------------------------------------------------------------------------
namespace soaring::python {

// A number parameter as def_checked takes it (the caster is below).
template <class T>
struct strict {
  T value{};
};

// True for True, False and NumPy booleans.
bool is_bool_like(const py::handle& obj);

namespace checked {

template <class T>
inline constexpr bool is_number = std::is_arithmetic_v<T> && !std::is_same_v<T, char> &&
                                  !std::is_same_v<T, long double>;

template <class T>
struct is_vector : std::false_type {};
template <class E, class Alloc>
struct is_vector<std::vector<E, Alloc>> : std::true_type {};

template <class T>
struct is_strict : std::false_type {};
template <class T>
struct is_strict<strict<T>> : std::true_type {};

// The parameter type the checked function takes for a parameter A of the
// typed one, and the value handed on.
template <class A, class = void>
struct param {
  using type = A;
  static A&& get(std::remove_reference_t<A>& a) { return static_cast<A&&>(a); }
};
template <class A>
struct param<A, std::enable_if_t<is_number<std::remove_cvref_t<A>> &&
                                 (!std::is_lvalue_reference_v<A> ||
                                  std::is_const_v<std::remove_reference_t<A>>)>> {
  using value_type = std::remove_cvref_t<A>;
  using type = strict<value_type>;
  static value_type get(type& a) { return a.value; }
};
template <class A>
struct param<A, std::enable_if_t<is_vector<std::remove_cvref_t<A>>::value &&
                                 is_number<typename std::remove_cvref_t<A>::value_type> &&
                                 (!std::is_lvalue_reference_v<A> ||
                                  std::is_const_v<std::remove_reference_t<A>>)>> {
  using item = typename std::remove_cvref_t<A>::value_type;
  using type = std::vector<strict<item>>;
  static std::vector<item> get(type& a) {
    std::vector<item> out;
    out.reserve(a.size());
    for (const strict<item>& v : a) out.push_back(v.value);
    return out;
  }
};

template <class... A>
struct types {};

// Result and parameters of a callable: a function pointer, a member function
// pointer (the object first) or a function object (its call operator).
template <class F, class = void>
struct signature;
template <class R, class... A>
struct signature<R (*)(A...)> {
  using result = R;
  using params = types<A...>;
};
template <class R, class... A>
struct signature<R (*)(A...) noexcept> : signature<R (*)(A...)> {};
template <class R, class C, class... A>
struct signature<R (C::*)(A...)> {
  using result = R;
  using params = types<C&, A...>;
};
template <class R, class C, class... A>
struct signature<R (C::*)(A...) noexcept> : signature<R (C::*)(A...)> {};
template <class R, class C, class... A>
struct signature<R (C::*)(A...) const> {
  using result = R;
  using params = types<const C&, A...>;
};
template <class R, class C, class... A>
struct signature<R (C::*)(A...) const noexcept> : signature<R (C::*)(A...) const> {};

template <class Op>
struct call_operator;
template <class R, class C, class... A>
struct call_operator<R (C::*)(A...)> {
  using result = R;
  using params = types<A...>;
};
template <class R, class C, class... A>
struct call_operator<R (C::*)(A...) const> : call_operator<R (C::*)(A...)> {};
template <class R, class C, class... A>
struct call_operator<R (C::*)(A...) noexcept> : call_operator<R (C::*)(A...)> {};
template <class R, class C, class... A>
struct call_operator<R (C::*)(A...) const noexcept> : call_operator<R (C::*)(A...)> {};
template <class F>
struct signature<F, std::void_t<decltype(&F::operator())>>
    : call_operator<decltype(&F::operator())> {};

// f with each parameter replaced by param<A>::type.
template <class R, class F, class... A>
auto strict_function(F f, types<A...>) {
  return [f = std::move(f)](typename param<A>::type... a) -> R {
    return std::invoke(f, param<A>::get(a)...);
  };
}

// Whether `obj` converts to the parameter type P (as the call would take it:
// None is no object of a bound class).
template <class P>
bool converts(py::handle obj) {
  py::detail::make_caster<P> caster;
  if (!caster.load(obj, true)) return false;
  try {
    (void)py::detail::cast_op<P>(caster);
  } catch (const py::reference_cast_error&) {
    return false;
  }
  return true;
}

// The member names of the bound enum type `type`: 'a', 'b'.
std::string enum_members(const py::handle& type);
// The Python name of the bound type `type`.
std::string type_name(const py::handle& type);

// What the parameter type P takes, for messages.
template <class P>
std::string allowed() {
  using T = std::remove_cvref_t<P>;
  if constexpr (is_strict<T>::value) {
    using V = decltype(T::value);
    if constexpr (std::is_same_v<V, bool>)
      return "True or False";
    else if constexpr (std::is_integral_v<V>)
      return "an integer in [" + std::to_string(std::numeric_limits<V>::min()) + ", " +
             std::to_string(std::numeric_limits<V>::max()) + "]";
    else
      return "a number";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "a string";
  } else if constexpr (is_vector<T>::value) {
    return "a list, each item " + allowed<typename T::value_type>();
  } else if constexpr (std::is_base_of_v<py::handle, T>) {
    return "an object of type " + std::string(py::detail::make_caster<T>::name.text);
  } else if constexpr (std::is_enum_v<T>) {
    return enum_members(py::type::of<T>());
  } else {
    return "a " + type_name(py::type::of<T>());
  }
}

// What a checked function knows of its parameters, in order ("self" first
// for a method).
struct parameters {
  std::string qualified;           // "Flight.add", "set_num_threads", "Flight" (constructor)
  std::vector<std::string> names;  // from the py::arg extras ("arg0", ... without)
  std::size_t positional = 0;      // the leading names that may be given by position
  std::vector<bool (*)(py::handle)> converts;
  std::vector<std::string (*)()> allowed;
};

// Calls `typed` with the arguments; on TypeError raises InvalidArgument for
// the first argument its parameter does not take, or the TypeError.
py::object call(const py::object& typed, const parameters& p, const py::args& args,
                const py::kwargs& kwargs);

template <class Extra>
void add_name(parameters& p, const Extra& extra) {
  if constexpr (std::is_base_of_v<py::arg, Extra>)
    p.names.emplace_back(extra.name);
  else if constexpr (std::is_same_v<Extra, py::kw_only>)
    p.positional = p.names.size();
}

// The parameters of the typed function of `f` (its parameter types P...).
template <class... P, class... Extra>
std::shared_ptr<parameters> make_parameters(types<P...>, std::string qualified, bool method,
                                            const Extra&... extra) {
  auto p = std::make_shared<parameters>();
  p->qualified = std::move(qualified);
  p->positional = std::numeric_limits<std::size_t>::max();
  if (method) p->names.emplace_back("self");
  (add_name(*p, extra), ...);
  constexpr std::size_t n = sizeof...(P);
  for (std::size_t i = p->names.size(); i < n; ++i)
    p->names.push_back("arg" + std::to_string(method ? i - 1 : i));
  p->names.resize(n);
  p->positional = std::min(p->positional, n);
  p->converts = {&converts<P>...};
  p->allowed = {&allowed<P>...};
  return p;
}

template <class F>
using params_of = typename signature<std::decay_t<F>>::params;
template <class F>
using result_of = typename signature<std::decay_t<F>>::result;

template <class... A>
types<typename param<A>::type...> strict_params(types<A...>);

// Binds the wrapper `wrapper` as `name` of `scope` with `doc` as its whole
// docstring.
template <class Scope, class W, class... Extra>
void def_wrapper(Scope& scope, const char* name, W&& wrapper, const std::string& doc,
                 const Extra&... extra) {
  py::options options;
  options.disable_function_signatures();
  scope.def(name, std::forward<W>(wrapper), py::doc(doc.c_str()), extra...);
}

}  // namespace checked

// Binds `f` as method or function `name` of `scope` (a py::class_ or a
// py::module_), checked. `extra`: the py::arg / py::kw_only / docstring /
// policy extras of pybind11's def.
template <class Scope, class F, class... Extra>
void def_checked(Scope& scope, const char* name, F f, const Extra&... extra) {
  constexpr bool method = !std::is_same_v<Scope, py::module_>;
  using R = checked::result_of<F>;
  auto typed_f = checked::strict_function<R>(std::move(f), checked::params_of<F>{});
  using P = decltype(checked::strict_params(checked::params_of<F>{}));
  const std::string scope_name = method ? std::string(py::str(scope.attr("__name__"))) + "." : "";
  auto p = checked::make_parameters(P{}, scope_name + name, method, extra...);
  py::object typed;
  if constexpr (method)
    typed = py::cpp_function(std::move(typed_f), py::name(name), py::is_method(scope),
                             py::sibling(py::none()), extra...);
  else
    typed = py::cpp_function(std::move(typed_f), py::name(name), py::scope(scope),
                             py::sibling(py::none()), extra...);
  const std::string doc = py::str(typed.attr("__doc__"));
  checked::def_wrapper(
      scope, name,
      [typed, p](const py::args& args, const py::kwargs& kwargs) {
        return checked::call(typed, *p, args, kwargs);
      },
      doc);
}

// Binds `f` as static method `name` of the class `cls`, checked.
template <class Class, class F, class... Extra>
void def_checked_static(Class& cls, const char* name, F f, const Extra&... extra) {
  using R = checked::result_of<F>;
  auto typed_f = checked::strict_function<R>(std::move(f), checked::params_of<F>{});
  using P = decltype(checked::strict_params(checked::params_of<F>{}));
  auto p = checked::make_parameters(
      P{}, std::string(py::str(cls.attr("__name__"))) + "." + name, false, extra...);
  py::object typed = py::cpp_function(std::move(typed_f), py::name(name), py::scope(cls),
                                      py::sibling(py::none()), extra...);
  const std::string doc = py::str(typed.attr("__doc__"));
  py::options options;
  options.disable_function_signatures();
  cls.def_static(
      name,
      [typed, p](const py::args& args, const py::kwargs& kwargs) {
        return checked::call(typed, *p, args, kwargs);
      },
      py::doc(doc.c_str()));
}

// Binds the factory `f` (returning the class's C++ type by value) as the
// constructor of `cls`, checked; messages name the class ("Flight wind").
template <class Class, class F, class... Extra>
void def_checked_init(Class& cls, F f, const Extra&... extra) {
  using T = typename Class::type;
  using R = checked::result_of<F>;
  static_assert(std::is_same_v<std::remove_cvref_t<R>, T>, "def_checked_init: f returns the class");
  auto typed_f = checked::strict_function<R>(std::move(f), checked::params_of<F>{});
  using P = decltype(checked::strict_params(checked::params_of<F>{}));
  const std::string name = py::str(cls.attr("__name__"));
  auto p = checked::make_parameters(P{}, name, false, extra...);
  py::object typed = py::cpp_function(std::move(typed_f), py::name(name.c_str()), py::scope(cls),
                                      py::sibling(py::none()), extra...);
  const std::string doc = py::str(typed.attr("__doc__"));
  py::options options;
  options.disable_function_signatures();
  cls.def(py::init([typed, p](const py::args& args, const py::kwargs& kwargs) {
            py::object made = checked::call(typed, *p, args, kwargs);
            return T(std::move(made.cast<T&>()));
          }),
          py::doc(doc.c_str()));
}

}  // namespace soaring::python

namespace pybind11::detail {

// The strict numbers of def_checked (helpers.hpp).
template <class T>
struct type_caster<soaring::python::strict<T>> {
  using value_type = soaring::python::strict<T>;
  PYBIND11_TYPE_CASTER(value_type, make_caster<T>::name);

  bool load(handle src, bool /*convert*/) {
    if (!src) return false;
    if constexpr (std::is_same_v<T, bool>) {
      if (src.ptr() != Py_True && src.ptr() != Py_False) return false;
      value.value = src.ptr() == Py_True;
      return true;
    } else {
      if (soaring::python::is_bool_like(src)) return false;
      if constexpr (std::is_integral_v<T>) {
        if (PyFloat_Check(src.ptr()) || !PyIndex_Check(src.ptr())) return false;
        const object index = reinterpret_steal<object>(PyNumber_Index(src.ptr()));
        if (!index) {
          PyErr_Clear();
          return false;
        }
        make_caster<T> c;
        if (!c.load(index, false)) return false;
        value.value = cast_op<T>(c);
      } else {
        make_caster<T> c;
        if (!c.load(src, true)) return false;
        value.value = cast_op<T>(c);
      }
      return true;
    }
  }
  static handle cast(const value_type& v, return_value_policy policy, handle parent) {
    return make_caster<T>::cast(v.value, policy, parent);
  }
};

}  // namespace pybind11::detail
