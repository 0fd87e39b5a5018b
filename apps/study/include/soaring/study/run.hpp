#pragma once
// Flying the study's tasks: run_task flies one field with the task's G
// gliders (added by the task's glider kind, soaring/study/catalogue.hpp) and
// reduces each glider's track to its climb rate and energy components;
// project_run estimates what a whole run would take on this machine.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "soaring/sim/flight.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/config.hpp"
#include "soaring/study/tasks.hpp"

namespace soaring::study {

// Per-glider result of one task (m/s).
struct GliderResult {
  int glider = 0;
  double climb = 0.0;        // least-squares slope of z over [t0, t1]
  double energy_gain = 0.0;  // the same for the energy height V^2 / 2g + z
  double drag = 0.0;         // (component(t1) - component(t0)) / (t1 - t0)
  double updraft = 0.0;
  double gust = 0.0;
  friend bool operator==(const GliderResult&, const GliderResult&) = default;
};

struct TaskResult {
  Task task;
  std::vector<GliderResult> gliders;
  std::vector<std::vector<FlightRow>> tracks;  // per glider, rows every record interval
  double seconds = 0.0;                        // wall time of the flight
};

// The statistics of one glider's rows: fits over the rows with nominal times
// in [t0, t1] (rows lie on a grid of `record_interval`; the window is widened
// by half an interval so rounding of the row times never drops an end row),
// component rates from the rows nearest t0 and t1.
[[nodiscard]] GliderResult glider_result(std::span<const FlightRow> rows, double t0, double t1,
                                         double record_interval, int glider);

// The settings of glider g of a task: its seeds (field_seed(seed, field);
// planner-seed's, if set), the planner keys, the memory of the task's
// configuration and the key kernel.
[[nodiscard]] GliderSpec glider_spec(const StudyConfig& config, const Task& task,
                                     std::uint64_t g);

// Flies one task: one field (seed field_seed(config.seed, task.field)) with
// the task's G gliders of one kind, all of the configured dynamics model.
[[nodiscard]] TaskResult run_task(const StudyConfig& config, const Task& task);

// What a run would take (the study program's --dry-run), from a short
// calibration flight of every configuration of the first tau_c on this
// machine: per configuration, min(gliders, 4) gliders fly
// calibration_seconds (whole record intervals, at most the duration), and
// their process CPU time (std::clock: all threads) per glider-second of
// flight, times the gliders and the duration of every task, is the
// projection. The field's own cost (its OU update, the full-information
// predictor's lattice, shared by a task's gliders) is spread over the
// calibration's few gliders, so the projection is an upper estimate for
// tasks with more gliders. The disk is that of the calibration's own files
// (written to a temporary directory, then removed), scaled by rows.
struct RunProjection {
  struct Calibration {
    std::string configuration;     // id without tau_c, e.g. "partial_tm10"
    double cpu_per_glider_second;  // CPU s per glider and second of flight
  };
  std::size_t tasks = 0;
  std::vector<Calibration> calibration;
  double cpu_seconds = 0.0;  // all tasks, on this machine
  double disk_bytes = 0.0;   // task files, series included
};

[[nodiscard]] RunProjection project_run(const StudyConfig& config,
                                        double calibration_seconds = 10.0);

}  // namespace soaring::study
