#pragma once
// Error reporting: every invalid runtime parameter throws
// soaring::invalid_argument naming the parameter, the offending value and the
// allowed range, e.g.
//   soaring: invalid WindParams.n = 2 (allowed: even integer in [4, 512])

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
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
[[noreturn]] void throw_invalid(std::string_view parameter, const T& value,
                                std::string_view allowed) {
  const std::string name(parameter);
  throw invalid_argument(name, "soaring: invalid " + name + " = " + to_text(value) +
                                   " (allowed: " + std::string(allowed) + ")");
}

// Throws unless `ok`; the message names the parameter, value and range. The
// strings are only built on failure, so checks cost nothing in hot paths
// (build a computed `allowed` text only inside `if (!ok)`).
template <class T>
void require(bool ok, std::string_view parameter, const T& value, std::string_view allowed) {
  if (!ok) [[unlikely]]
    throw_invalid(parameter, value, allowed);
}

inline void require_finite(double value, std::string_view parameter) {
  require(std::isfinite(value), parameter, value, "a finite number");
}

inline void require_positive(double value, std::string_view parameter) {
  require(std::isfinite(value) && value > 0.0, parameter, value, "a finite number > 0");
}

}  // namespace detail
}  // namespace soaring
