// The study's files (soaring/study/files.hpp).

#include "soaring/study/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "soaring/core/errors.hpp"
#include "soaring/io/csv.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

std::filesystem::path task_dir(const StudyConfig& c) {
  return c.out / "tasks";
}
std::filesystem::path task_file(const StudyConfig& c, const Task& t) {
  return task_dir(c) / (t.id() + ".csv");
}
std::filesystem::path series_file(const StudyConfig& c, const Task& t) {
  return task_dir(c) / (t.id() + ".series.csv");
}

void write_series(const StudyConfig& c, const Task& t,
                         const std::vector<std::vector<FlightRow>>& tracks) {
  CsvWriter w(series_file(c, t), std::string(series_header));
  using detail::study::series_number;
  for (std::size_t g = 0; g < tracks.size(); ++g)
    for (const FlightRow& r : tracks[g])
      w.row(g, series_number(r.t), series_number(r.x), series_number(r.y), series_number(r.z),
            series_number(r.energy), series_number(r.bank), series_number(r.drag),
            series_number(r.updraft), series_number(r.gust));
  w.commit();
}

void write_glider_results(const StudyConfig& c, const Task& t,
                                 const std::vector<GliderResult>& gliders) {
  CsvWriter w(task_file(c, t), std::string(glider_header));
  using detail::study::csv_number;
  for (const GliderResult& g : gliders)
    w.row(g.glider, csv_number(g.climb), csv_number(g.energy_gain), csv_number(g.drag),
          csv_number(g.updraft), csv_number(g.gust));
  w.commit();
}

void write_task(const StudyConfig& c, const TaskResult& r) {
  if (c.series)
    write_series(c, r.task, r.tracks);
  write_glider_results(c, r.task, r.gliders);
}

std::optional<std::vector<GliderResult>> read_task(const StudyConfig& c,
                                                                        const Task& t) {
  std::ifstream f(task_file(c, t));
  if (!f)
    return std::nullopt;
  std::string line;
  if (!std::getline(f, line) || detail::study::trim(line) != glider_header)
    return std::nullopt;
  std::vector<GliderResult> out;
  while (std::getline(f, line)) {
    if (detail::study::trim(line).empty())
      continue;
    const auto cells = detail::study::split(line, ',');
    if (cells.size() != 6)
      return std::nullopt;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      const auto x = detail::study::parse_double(cells[static_cast<std::size_t>(i)]);
      if (!x || !std::isfinite(*x))
        return std::nullopt;
      v[i] = *x;
    }
    if (v[0] != static_cast<double>(out.size()))
      return std::nullopt;
    out.push_back({static_cast<int>(out.size()), v[1], v[2], v[3], v[4], v[5]});
  }
  if (out.size() != static_cast<std::size_t>(c.gliders))
    return std::nullopt;
  return out;
}

bool task_finished(const StudyConfig& c, const Task& t) {
  std::error_code ec;
  return (!c.series || std::filesystem::is_regular_file(series_file(c, t), ec)) &&
         read_task(c, t).has_value();
}

std::string machine_name(const std::filesystem::path& cpuinfo) {
  std::ifstream f(cpuinfo);
  std::string line;
  while (std::getline(f, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || detail::study::trim(line.substr(0, colon)) != "model name")
      continue;
    std::string name;
    for (const char ch : line.substr(colon + 1)) {
      const auto u = static_cast<unsigned char>(ch);
      const bool space = ch == ' ' || ch == ',' || ch == '"' || u < 0x20 || u == 0x7f;
      if (!space)
        name += ch;
      else if (!name.empty() && name.back() != ' ')
        name += ' ';
    }
    name = detail::study::trim(name);
    if (!name.empty())
      return name;
  }
  return "unknown";
}

void append_run_log(const StudyConfig& c, const Task& t, int rank, double seconds) {
  static const std::string machine = machine_name();
  const std::string line = t.id() + "," + std::to_string(rank) + "," +
                           detail::study::series_number(seconds) + "," + machine + "\n";
  std::FILE* f = std::fopen((task_dir(c) / "runs.log").string().c_str(), "a");
  if (!f)
    throw std::runtime_error("soaring: cannot append to " + (task_dir(c) / "runs.log").string());
  std::fputs(line.c_str(), f);
  if (std::fclose(f) != 0)
    throw std::runtime_error("soaring: error while writing " + (task_dir(c) / "runs.log").string());
}

std::vector<RunRecord> read_run_log(const StudyConfig& c) {
  std::vector<RunRecord> records;
  std::ifstream f(task_dir(c) / "runs.log");
  std::string line;
  while (std::getline(f, line)) {
    // task,rank,wall_s[,machine]: three fields in lines written before the
    // machine column existed.
    const auto cells = detail::study::split(line, ',');
    if (cells.size() != 3 && cells.size() != 4)
      continue;
    RunRecord r;
    r.task = cells[0];
    const std::string& rank = cells[1];
    const std::string& wall = cells[2];
    if (cells.size() == 4)
      r.machine = detail::study::trim(cells[3]);
    char* end = nullptr;
    r.rank = static_cast<int>(std::strtol(rank.c_str(), &end, 10));
    if (rank.empty() || *end != '\0')
      continue;  // the header, or a line that does not parse
    r.wall_s = std::strtod(wall.c_str(), &end);
    if (wall.empty() || *end != '\0' || !std::isfinite(r.wall_s))
      continue;
    records.push_back(std::move(r));
  }
  return records;
}

std::string to_toml(const StudyConfig& c) {
  std::ostringstream s;
  const auto list = [](const std::vector<double>& v, bool quote_inf) {
    std::vector<std::string> items;
    for (double x : v)
      items.push_back(quote_inf && std::isinf(x) ? "\"inf\"" : detail::study::shortest(x));
    std::string text = "[";  // (appended: GCC 12 warns wrongly on "[" + std::string)
    text += detail::study::join(items, ", ");
    text += "]";
    return text;
  };
  std::vector<std::string> kinds;
  for (const std::string& k : c.kinds)
    kinds.push_back("\"" + k + "\"");
  // The dynamics keys only for the sailplane: a glider run's file is the
  // same as before the key existed, so earlier runs still --resume.
  // The planner's approximations only when one is on (the same reason).
  std::string planner_keys;
  if (c.segment_map)
    planner_keys += "segment-map = true\n";
  if (c.planner.batch != 1)
    planner_keys += "batch = " + std::to_string(c.planner.batch) + "\n";
  if (c.planner.wind_grid.spacing != 0.0)
    planner_keys += "wind-grid = " + detail::study::shortest(c.planner.wind_grid.spacing) + "\n";
  if (c.planner.choice != MctsChoice::best_mean)
    planner_keys += "choice = \"" + std::string(choice_name(c.planner.choice)) + "\"\n";
  if (c.tree_policy != TreePolicyKind::uct)
    planner_keys += "tree-policy = \"" + std::string(tree_policy_name(c.tree_policy)) + "\"\n";
  if (c.planner.reuse_subtree)
    planner_keys += "reuse-subtree = true\n";
  if (!c.series)
    planner_keys += "series = false\n";
  if (c.planner_seed)
    planner_keys += "planner-seed = " + std::to_string(*c.planner_seed) + "\n";
  // The wind's update and box, the decision interval, only when not the
  // default (the same reason).
  std::string wind_keys;
  if (c.field_update != FieldUpdate::exact)
    wind_keys = "field-update = \"" + std::string(field_update_name(c.field_update)) + "\"\n";
  if (c.box != StudyConfig{}.box)
    wind_keys += "box = " + detail::study::shortest(c.box) + "\n";
  if (c.glider.decision_interval != StudyConfig::from_preset(c.preset).glider.decision_interval)
    wind_keys += "decision-interval = " + detail::study::shortest(c.glider.decision_interval) + "\n";
  // The dynamics model and its keys only when not the glider, the kernel
  // only when not Kolmogorov's (the same reason).
  std::string dynamics_keys;
  if (c.dynamics != "glider")
    dynamics_keys = "dynamics = \"" + c.dynamics + "\"\n" + find_dynamics(c.dynamics).config_keys(c);
  if (c.kernel != "kolmogorov")
    planner_keys += "kernel = \"" + c.kernel + "\"\n";
  s << "# soaring study: the effective configuration of this run (SI units).\n"
    << "# Rerun or extend it with: study --config config.toml --out <dir>\n"
    << "preset = \"" << c.preset << "\"\n"
    << "tau-c = " << list(c.tau_c, true) << "\n"
    << "memory = " << list(c.memory_s, false) << "\n"
    << "kinds = [" << detail::study::join(kinds, ", ") << "]\n"
    << "fields = " << c.fields << "\n"
    << "gliders = " << c.gliders << "\n"
    << "duration = " << detail::study::shortest(c.duration) << "\n"
    << "t0 = " << detail::study::shortest(c.t0) << "\n"
    << "t1 = " << detail::study::shortest(c.t1) << "\n"
    << "n = " << c.n << "\n"
    << "sigma = " << detail::study::shortest(c.sigma) << "\n"
    << "playouts = " << c.planner.playouts << "\n"
    << "depth = " << c.planner.depth << "\n"
    << "seed = " << c.seed << "\n"
    << "record-interval = " << detail::study::shortest(c.flight.record_interval) << "\n"
    << planner_keys << wind_keys << dynamics_keys
    << "# from the preset: decision interval "
    << detail::study::shortest(c.glider.decision_interval) << " s, dt "
    << detail::study::shortest(c.glider.dt) << " s, sample interval "
    << detail::study::shortest(c.flight.sample_interval) << " s, initial state "
    << (c.initial == InitialCondition::paper ? "paper" : "reference") << ", v_c "
    << detail::study::shortest(c.glider.scales.velocity) << " m/s, t_c "
    << detail::study::shortest(c.glider.scales.time) << " s\n"
    << "# run settings (they do not change the results): threads = " << c.threads << ", out = \""
    << c.out.string() << "\"\n";
  return s.str();
}

namespace {
std::vector<std::string> key_lines(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& l : detail::study::split(text, '\n')) {
    const std::string t = detail::study::trim(l);
    if (!t.empty() && t[0] != '#')
      out.push_back(t);
  }
  return out;
}
}  // namespace

void check_recorded_config(const StudyConfig& c) {
  namespace fs = std::filesystem;
  const std::string out = c.out.string();
  const fs::path recorded = c.out / "config.toml";
  if (!fs::exists(recorded))
    return;
  std::ifstream f(recorded);
  std::stringstream text;
  text << f.rdbuf();
  const auto was = key_lines(text.str()), is = key_lines(to_toml(c));
  if (was == is)
    return;
  std::string what = "a different number of keys";
  for (std::size_t i = 0; i < std::min(was.size(), is.size()); ++i)
    if (was[i] != is[i]) {
      what = "recorded '" + was[i] + "', now '" + is[i] + "'";
      break;
    }
  detail::throw_invalid("resume", out,
                        "an output directory of the same configuration (" + what +
                            "): use the recorded configuration (--config " + recorded.string() +
                            ") or another --out");
}

std::vector<Task> prepare_output(const StudyConfig& c, bool resume) {
  namespace fs = std::filesystem;
  const std::string out = c.out.string();
  std::error_code ec;
  fs::create_directories(task_dir(c), ec);
  if (ec)
    detail::throw_invalid("out", out,
                          "a directory that can be created and written (" + ec.message() + ")");
  for (const fs::path& dir : {c.out, task_dir(c)}) {
    const fs::path probe = dir / ".soaring_write_probe";
    std::ofstream f(probe, std::ios::out | std::ios::trunc);
    f << "probe\n";
    f.close();
    const bool ok = static_cast<bool>(f);
    fs::remove(probe, ec);
    if (!ok)
      detail::throw_invalid("out", out,
                            "a writable directory (cannot write " + probe.string() + ")");
  }
  bool any_finished = false;
  for (const auto& entry : fs::directory_iterator(task_dir(c), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.ends_with(".csv"))
      any_finished = true;
  }
  if (any_finished && !resume)
    detail::throw_invalid("out", out,
                          "a directory without finished tasks: it holds results already; use "
                          "--resume to continue that run, or another --out");
  if (resume)
    check_recorded_config(c);
  write_file_atomically(c.out / "config.toml", to_toml(c));
  const fs::path log = task_dir(c) / "runs.log";
  if (!fs::exists(log))
    write_file_atomically(log, std::string(runs_header) + "\n");
  std::vector<Task> pending;
  for (const Task& t : tasks(c))
    if (!resume || !task_finished(c, t))
      pending.push_back(t);
  return pending;
}

OutLock& OutLock::operator=(OutLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0)
      ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

OutLock::~OutLock() {
  if (fd_ >= 0)
    ::close(fd_);  // releases the flock
}

OutLock lock_output(const StudyConfig& c) {
  namespace fs = std::filesystem;
  const std::string out = c.out.string();
  std::error_code ec;
  fs::create_directories(c.out, ec);
  if (ec)
    detail::throw_invalid("out", out,
                          "a directory that can be created and written (" + ec.message() + ")");
  // The directory itself is locked: no file of its own in --out.
  const int fd = ::open(out.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    detail::throw_invalid("out", out, "a directory that can be opened");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    detail::throw_invalid("out", out + " (in use by another running study)",
                          "a directory no other running study writes to: wait for that run "
                          "to end, or use another --out");
  }
  OutLock lock;
  lock.fd_ = fd;
  return lock;
}

std::vector<std::vector<GliderResult>> read_all_tasks(const StudyConfig& c) {
  std::vector<std::vector<GliderResult>> per_task;
  for (const Task& t : tasks(c)) {
    auto r = read_task(c, t);
    if (!r)
      detail::throw_invalid("out", c.out.string(),
                            "a directory with every task finished (" + task_file(c, t).string() +
                                " is missing or incomplete: run with --resume)");
    per_task.push_back(std::move(*r));
  }
  return per_task;
}

}  // namespace soaring::study
