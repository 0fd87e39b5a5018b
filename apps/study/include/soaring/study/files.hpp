#pragma once
// The study's files under <out>:
//   tasks/<id>.series.csv  one task's time series (unless series = false);
//   tasks/<id>.csv         one row per glider of the task, written last: a
//                          task is finished iff it exists (and parses with G
//                          rows);
//   tasks/runs.log         one line per task run (id, rank, wall time, CPU
//                          model);
//   config.toml            the effective configuration (readable by --config).
// Every file is written to a ".partial" file and renamed (AtomicFile), so an
// interrupted run leaves finished tasks and nothing half-written.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soaring/sim/flight.hpp"
#include "soaring/study/config.hpp"
#include "soaring/study/run.hpp"
#include "soaring/study/tasks.hpp"

namespace soaring::study {

inline constexpr std::string_view glider_header =
    "glider,climb_mps,energy_gain_mps,drag_mps,updraft_mps,gust_mps";
inline constexpr std::string_view series_header =
    "glider,t_s,x_m,y_m,z_m,energy_m,bank_deg,drag_m,updraft_m,gust_m";
// The header of a new runs.log. A log started before the machine column
// existed keeps its header "task,rank,wall_s" and three-field lines; runs
// appended to it have four fields, and readers take both.
inline constexpr std::string_view runs_header = "task,rank,wall_s,machine";

[[nodiscard]] std::filesystem::path task_dir(const StudyConfig& c);
[[nodiscard]] std::filesystem::path task_file(const StudyConfig& c, const Task& t);
[[nodiscard]] std::filesystem::path series_file(const StudyConfig& c, const Task& t);

void write_series(const StudyConfig& c, const Task& t,
                  const std::vector<std::vector<FlightRow>>& tracks);
void write_glider_results(const StudyConfig& c, const Task& t,
                          const std::vector<GliderResult>& gliders);
// The series first (unless series = false), the per-glider file last: it
// marks the task finished.
void write_task(const StudyConfig& c, const TaskResult& r);

// The task's per-glider results, or nullopt if the file is absent or not a
// complete result (wrong header, not G rows in glider order, a field that is
// not a finite number).
[[nodiscard]] std::optional<std::vector<GliderResult>> read_task(const StudyConfig& c,
                                                                 const Task& t);
// Finished: the per-glider file parses with G rows and the series exists
// (when series are written).
[[nodiscard]] bool task_finished(const StudyConfig& c, const Task& t);

// The machine a run log line names: the first "model name" of `cpuinfo`
// (Linux's /proc/cpuinfo), made one CSV field (commas, quotes and control
// characters turned into spaces, runs of spaces into one, trimmed), or
// "unknown" if there is none.
[[nodiscard]] std::string machine_name(const std::filesystem::path& cpuinfo = "/proc/cpuinfo");

// One line "task,rank,wall_s,machine" per task actually run, machine_name()
// of this process (one write of a short line to a file opened for
// appending: lines of concurrent ranks do not mix).
void append_run_log(const StudyConfig& c, const Task& t, int rank, double seconds);

// The lines of <out>/tasks/runs.log: task id, rank, wall time [s] and the
// machine ("" on a three-field line, written before the column existed);
// the header and lines that do not parse are skipped; none if there is no
// log.
struct RunRecord {
  std::string task;
  int rank = 0;
  double wall_s = 0.0;
  std::string machine;
};
[[nodiscard]] std::vector<RunRecord> read_run_log(const StudyConfig& c);

// The effective configuration as TOML-style keys (readable by --config).
// Lines that are not comments determine the results; run settings that do
// not (threads, out) are comments.
[[nodiscard]] std::string to_toml(const StudyConfig& c);

// Throws soaring::invalid_argument naming "resume" if <out>/config.toml
// exists and records a configuration whose keys (the lines that determine
// the results) differ from c's; reads only.
void check_recorded_config(const StudyConfig& c);

// Everything about the output directory, before any task runs:
//   - creates <out>/tasks and writes (and removes) a probe file in both
//     directories (an unwritable --out is a configuration error);
//   - without `resume`, refuses a directory that already holds finished task
//     files; with it, refuses one whose config.toml records a different
//     configuration (results of two configurations would be mixed);
//   - writes <out>/config.toml and starts <out>/tasks/runs.log;
// and returns the tasks still to run, in task order (with `resume`, a task
// whose per-glider file is missing, partial or corrupt is run again).
// Throws soaring::invalid_argument naming "out" (or "resume").
[[nodiscard]] std::vector<Task> prepare_output(const StudyConfig& c, bool resume);

// The exclusive use of an output directory by one running study: an flock
// on the directory itself (no file is added to it), released when the
// object is destroyed or its process dies (kill -9 included), so a crashed
// run never blocks the next.
class OutLock {
 public:
  OutLock() = default;
  OutLock(OutLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  OutLock& operator=(OutLock&& o) noexcept;
  OutLock(const OutLock&) = delete;
  OutLock& operator=(const OutLock&) = delete;
  ~OutLock();

 private:
  friend OutLock lock_output(const StudyConfig& c);
  int fd_ = -1;
};
// Takes <out>'s lock (creating <out>); throws naming "out" if another
// process (or another run in this one) holds it.
[[nodiscard]] OutLock lock_output(const StudyConfig& c);

// Reads every task file (throws naming "out" if a task is not finished).
[[nodiscard]] std::vector<std::vector<GliderResult>> read_all_tasks(const StudyConfig& c);

}  // namespace soaring::study
