#pragma once
// Flight rows and budgets as NumPy objects (shared by flight.cpp and env.cpp).

#include "common.hpp"

#include <span>

namespace soaring::python {

// Rows as a structured array of dtype FLIGHT_ROW_DTYPE (registered by
// register_flight) and as a dict of column arrays.
py::array_t<FlightRow> rows_array(std::span<const FlightRow> rows);
py::dict rows_dict(std::span<const FlightRow> rows);
py::dict budget_dict(const EnergyBudget& b);

}  // namespace soaring::python
