#pragma once
// Error reporting: every invalid runtime parameter throws
// soaring::invalid_argument naming the parameter, the offending value and the
// allowed range, e.g.
//   soaring: invalid WindParams.n = 2 (allowed: even integer in [4, 512])

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace soaring {

class invalid_argument : public std::invalid_argument {
 public:
  invalid_argument(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}

  // The fully qualified parameter name, e.g. "WindParams.n".
  [[nodiscard]] const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

namespace detail {

template <class T>
std::string to_text(const T& value) {
  std::ostringstream s;
  s.precision(17);
  s << value;
  return s.str();
}

template <class T>
[[noreturn]] void throw_invalid(const std::string& parameter, const T& value,
                                const std::string& allowed) {
  throw invalid_argument(parameter, "soaring: invalid " + parameter + " = " + to_text(value) +
                                        " (allowed: " + allowed + ")");
}

// Throws unless `ok`; the message names the parameter, value and range.
template <class T>
void require(bool ok, const std::string& parameter, const T& value, const std::string& allowed) {
  if (!ok) throw_invalid(parameter, value, allowed);
}

inline void require_finite(double value, const std::string& parameter) {
  require(std::isfinite(value), parameter, value, "a finite number");
}

inline void require_positive(double value, const std::string& parameter) {
  require(std::isfinite(value) && value > 0.0, parameter, value, "a finite number > 0");
}

}  // namespace detail
}  // namespace soaring
