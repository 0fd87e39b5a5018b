// Flying the study's tasks (soaring/study/run.hpp).

#include "soaring/study/run.hpp"

#include <algorithm>
#include <any>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/study/files.hpp"
#include "soaring/wind/fourier_wind.hpp"

namespace soaring::study {

GliderResult glider_result(std::span<const FlightRow> rows, double t0, double t1,
                           double record_interval, int glider) {
  const double h = 0.5 * record_interval;
  std::vector<double> t, z, e;
  t.reserve(rows.size());
  z.reserve(rows.size());
  e.reserve(rows.size());
  for (const FlightRow& r : rows) {
    t.push_back(r.t);
    z.push_back(r.z);
    e.push_back(r.energy);
  }
  const auto at = [&](double time, const char* name) -> const FlightRow& {
    for (const FlightRow& r : rows)
      if (std::abs(r.t - time) < h)
        return r;
    detail::throw_invalid(name, time, "the time of a recorded row");
  };
  const FlightRow& a = at(t0, "t0");
  const FlightRow& b = at(t1, "t1");
  const double span = t1 - t0;
  GliderResult g;
  g.glider = glider;
  g.climb = climb_rate(t, z, t0 - h, t1 + h);
  g.energy_gain = climb_rate(t, e, t0 - h, t1 + h);
  g.drag = (b.drag - a.drag) / span;
  g.updraft = (b.updraft - a.updraft) / span;
  g.gust = (b.gust - a.gust) / span;
  return g;
}

GliderSpec glider_spec(const StudyConfig& config, const Task& task, std::uint64_t g) {
  GliderSpec spec;
  spec.glider = g;
  spec.field_seed = field_seed(config.seed, static_cast<std::uint64_t>(task.field));
  spec.planner_seed = config.planner_seed
                          ? field_seed(*config.planner_seed, static_cast<std::uint64_t>(task.field))
                          : spec.field_seed;
  spec.planner = config.planner;
  spec.tree_policy = config.tree_policy;
  spec.segment_map = config.segment_map;
  spec.memory_samples = task.configuration.memory_samples;
  spec.kernel = config.kernel;
  spec.sample_interval = config.flight.sample_interval;
  return spec;
}

TaskResult run_task(const StudyConfig& config, const Task& task) {
  const auto started = std::chrono::steady_clock::now();
  const StudyConfiguration& conf = task.configuration;
  const GliderKind& kind = find_glider_kind(conf.kind);
  const DynamicsModel& model = find_dynamics(config.dynamics);
  const std::uint64_t fs = field_seed(config.seed, static_cast<std::uint64_t>(task.field));
  FourierWind wind(config.wind(conf.tau_c, fs));
  const std::unique_ptr<AnyFlight> flight = model.flight(wind, model.make(config), config.flight);
  for (int g = 0; g < config.gliders; ++g)
    flight->add(kind, glider_spec(config, task, static_cast<std::uint64_t>(g)), std::any{},
                config.initial);
  flight->run(config.duration);
  TaskResult r;
  r.task = task;
  for (std::size_t i = 0; i < flight->size(); ++i) {
    const auto rows = flight->track(i);
    r.tracks.emplace_back(rows.begin(), rows.end());
    r.gliders.push_back(glider_result(rows, config.t0, config.t1, config.flight.record_interval,
                                      static_cast<int>(i)));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

RunProjection project_run(const StudyConfig& config, double calibration_seconds) {
  config.validate();
  detail::require_positive(calibration_seconds, "project_run calibration_seconds");
  StudyConfig cal = config;
  const double ri = config.flight.record_interval;
  cal.duration = std::min(config.duration, ri * std::ceil(calibration_seconds / ri - 1e-9));
  cal.t0 = 0.0;
  cal.t1 = cal.duration;
  cal.gliders = std::min(config.gliders, 4);
  cal.fields = 1;
  cal.tau_c = {config.tau_c.front()};
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("soaring_dry_run_" + std::to_string(std::chrono::steady_clock::now()
                                                            .time_since_epoch()
                                                            .count()));
  cal.out = tmp;
  std::filesystem::create_directories(task_dir(cal));
  RunProjection p;
  const std::vector<Task> all = tasks(config);
  p.tasks = all.size();
  const double rows_full = std::floor(config.duration / ri + 1e-9) + 1.0;
  const double rows_cal = std::floor(cal.duration / ri + 1e-9) + 1.0;
  try {
    for (const Task& t : tasks(cal)) {
      const std::clock_t c0 = std::clock();
      const TaskResult r = run_task(cal, t);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      write_task(cal, r);
      const double series =
          config.series ? static_cast<double>(std::filesystem::file_size(series_file(cal, t)))
                        : 0.0;
      const double glider_file = static_cast<double>(std::filesystem::file_size(task_file(cal, t)));
      const double rate = cpu / (cal.gliders * cal.duration);
      std::string id = t.configuration.id();
      id = id.substr(id.find('_') + 1);
      p.calibration.push_back({id, rate});
      // Every task of this kind (and memory): its gliders, its duration.
      for (const Task& u : all) {
        if (u.configuration.kind != t.configuration.kind ||
            u.configuration.memory_samples != t.configuration.memory_samples)
          continue;
        p.cpu_seconds += rate * config.gliders * config.duration;
        p.disk_bytes += (series * rows_full / rows_cal + glider_file) *
                        (static_cast<double>(config.gliders) / cal.gliders);
      }
    }
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  return p;
}

}  // namespace soaring::study
