// The study's summary and tables (soaring/study/summary.hpp).

#include "soaring/study/summary.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "soaring/core/arithmetic.hpp"
#include "soaring/core/errors.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/io/csv.hpp"
#include "soaring/study/files.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/text.hpp"

namespace soaring::study {

namespace {
// The efficiency's bounds.
constexpr std::string_view lower_bound_kind = "random";
constexpr std::string_view upper_bound_kind = "full";
}  // namespace

double glide_climb(const StudyConfig& c) {
  const DynamicsModel& m = find_dynamics(c.dynamics);
  return m.glide_climb(m.make(c));
}

double efficiency(double c, double c_min, double c_max) noexcept {
  if (std::isnan(c) || std::isnan(c_min) || std::isnan(c_max) || c_max == c_min)
    return std::numeric_limits<double>::quiet_NaN();
  return (c - c_min) / (c_max - c_min);
}
double efficiency_se(double c, double c_se, double c_min, double c_min_se, double c_max,
                     double c_max_se) noexcept {
  const double eta = efficiency(c, c_min, c_max);
  if (std::isnan(eta) || std::isnan(c_se) || std::isnan(c_min_se) || std::isnan(c_max_se))
    return std::numeric_limits<double>::quiet_NaN();
  // d eta / dc = 1 / D, d eta / d c_min = -(1 - eta) / D, d eta / d c_max = -eta / D.
  // The sum of squares with explicit fused steps, fma(e, e, fma(a, a, b b)):
  // what GCC 12's release and dev builds contract a a + b b + e e to on FMA
  // targets, now the same on every target and compiler (core/arithmetic.hpp).
  const double a = c_se, b = (1.0 - eta) * c_min_se, e = eta * c_max_se;
  return std::sqrt(std::fma(e, e, std::fma(a, a, b * b))) / std::abs(c_max - c_min);
}

std::vector<ConfigurationSummary> summarize(
    const StudyConfig& c, const std::vector<std::vector<GliderResult>>& per_task) {
  const std::vector<Task> all = tasks(c);
  detail::require(per_task.size() == all.size(), "summarize per_task.size()", per_task.size(),
                  "the number of tasks " + std::to_string(all.size()));
  std::vector<ConfigurationSummary> out;
  for (const StudyConfiguration& conf : configurations(c)) {
    ConfigurationSummary s;
    s.configuration = conf;
    std::vector<const GliderResult*> g;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i].configuration == conf)
        for (const GliderResult& r : per_task[i])
          g.push_back(&r);
    const double count = static_cast<double>(g.size());
    s.gliders = static_cast<int>(g.size());
    double climb = 0, gain = 0, drag = 0, up = 0, gust = 0;
    for (const GliderResult* r : g) {
      climb += r->climb;
      gain += r->energy_gain;
      drag += r->drag;
      up += r->updraft;
      gust += r->gust;
    }
    s.climb = climb / count;
    s.energy_gain = gain / count;
    s.drag = drag / count;
    s.updraft = up / count;
    s.gust = gust / count;
    // The squares rounded before they are summed (never fused into an FMA,
    // as in the release builds that wrote the committed summaries), whatever
    // the build: the same standard error everywhere (core/arithmetic.hpp).
    double ss = 0;
    for (const GliderResult* r : g) {
      const double d = r->climb - s.climb;
      ss += detail::rounded_product(d, d);
    }
    s.climb_se = g.size() >= 2 ? std::sqrt(ss / (count - 1.0)) / std::sqrt(count)
                               : std::numeric_limits<double>::quiet_NaN();
    out.push_back(s);
  }
  const auto bound_of = [&](double tau, std::string_view k) -> const ConfigurationSummary* {
    for (const ConfigurationSummary& s : out)
      if (s.configuration.tau_c == tau && s.configuration.kind == k)
        return &s;
    return nullptr;
  };
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const double glide = glide_climb(c);
  for (ConfigurationSummary& s : out) {
    const ConfigurationSummary* low = bound_of(s.configuration.tau_c, lower_bound_kind);
    const ConfigurationSummary* high = bound_of(s.configuration.tau_c, upper_bound_kind);
    const double lo = low ? low->climb : nan, lo_se = low ? low->climb_se : nan;
    const double hi = high ? high->climb : nan, hi_se = high ? high->climb_se : nan;
    s.efficiency = efficiency(s.climb, lo, hi);
    s.efficiency_glide = efficiency(s.climb, glide, hi);
    s.efficiency_glide_se = s.configuration.kind != upper_bound_kind
                                ? efficiency_se(s.climb, s.climb_se, glide, 0.0, hi, hi_se)
                                : nan;
    if (!std::isnan(s.efficiency_glide) && s.configuration.kind == upper_bound_kind)
      s.efficiency_glide = 1.0;
    const bool bound = s.configuration.kind == lower_bound_kind ||
                       s.configuration.kind == upper_bound_kind;
    s.efficiency_se = !bound ? efficiency_se(s.climb, s.climb_se, lo, lo_se, hi, hi_se) : nan;
    // By definition (the formula gives them up to rounding).
    if (!std::isnan(s.efficiency) && s.configuration.kind == lower_bound_kind)
      s.efficiency = 0.0;
    if (!std::isnan(s.efficiency) && s.configuration.kind == upper_bound_kind)
      s.efficiency = 1.0;
  }
  return out;
}

void write_summary(const StudyConfig& c, const std::vector<ConfigurationSummary>& summary,
                          const std::vector<std::vector<GliderResult>>& per_task) {
  using detail::study::csv_number;
  {
    CsvWriter w(c.out / "summary.csv", std::string(summary_header));
    for (const ConfigurationSummary& s : summary) {
      const StudyConfiguration& k = s.configuration;
      w.row(csv_number(k.tau_c), k.kind, csv_number(k.t_m), k.memory_samples, s.gliders,
            csv_number(s.climb), csv_number(s.climb_se), csv_number(s.efficiency),
            csv_number(s.efficiency_se), csv_number(s.energy_gain), csv_number(s.drag),
            csv_number(s.updraft), csv_number(s.gust), csv_number(s.efficiency_glide),
            csv_number(s.efficiency_glide_se));
    }
    w.commit();
  }
  const std::vector<Task> all = tasks(c);
  CsvWriter w(c.out / "gliders.csv", std::string(all_gliders_header));
  for (std::size_t i = 0; i < all.size() && i < per_task.size(); ++i) {
    const StudyConfiguration& k = all[i].configuration;
    for (const GliderResult& g : per_task[i])
      w.row(csv_number(k.tau_c), k.kind, csv_number(k.t_m), k.memory_samples, all[i].field,
            g.glider, csv_number(g.climb), csv_number(g.energy_gain), csv_number(g.drag),
            csv_number(g.updraft), csv_number(g.gust));
  }
  w.commit();
}

std::string markdown_tables(const StudyConfig& c,
                                                 const std::vector<ConfigurationSummary>& summary) {
  std::vector<double> rows;
  for (double t : c.tau_c)
    if (!std::isinf(t))
      rows.push_back(t);
  for (double t : c.tau_c)
    if (std::isinf(t))
      rows.push_back(t);
  struct Column {
    std::string kind;
    double t_m;
    std::string label;
  };
  // random first, full information last, the other kinds in config order.
  std::vector<std::string> order;
  if (c.has(lower_bound_kind))
    order.emplace_back(lower_bound_kind);
  for (const std::string& k : c.kinds)
    if (k != lower_bound_kind && k != upper_bound_kind)
      order.push_back(k);
  if (c.has(upper_bound_kind))
    order.emplace_back(upper_bound_kind);
  std::vector<Column> cols;
  for (const std::string& k : order) {
    const GliderKind& kind = find_glider_kind(k);
    if (kind.uses_memory)
      for (double tm : c.memory_s)
        cols.push_back({k, tm, kind.column + "t_m = " + detail::study::shortest(tm) + " s"});
    else
      cols.push_back({k, 0.0, kind.column});
  }
  const auto find = [&](double tau, const Column& col) -> const ConfigurationSummary* {
    for (const ConfigurationSummary& s : summary)
      if (s.configuration.tau_c == tau && s.configuration.kind == col.kind &&
          (s.configuration.memory_samples == 0 || s.configuration.t_m == col.t_m))
        return &s;
    return nullptr;
  };
  const auto fmt = [](const char* f, double a, double b = 0.0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, f, a, b);
    return std::string(buf);
  };
  const auto header = [&](std::ostringstream& s) {
    s << "| tau_c |";
    for (const Column& col : cols)
      s << ' ' << col.label << " |";
    s << "\n| --- |";
    for (std::size_t i = 0; i < cols.size(); ++i)
      s << " ---: |";
    s << "\n";
  };
  const auto row_label = [](double tau) {
    return std::isinf(tau) ? std::string("frozen") : detail::study::shortest(tau) + " s";
  };
  std::ostringstream s;
  const long total = static_cast<long>(c.fields) * c.gliders;
  s << "Climb rate c [m/s]: least-squares slope of altitude over " << detail::study::shortest(c.t0)
    << "-" << detail::study::shortest(c.t1) << " s, mean ± standard error over " << total
    << " gliders (" << c.fields << (c.fields == 1 ? " field" : " fields") << " x " << c.gliders
    << ").\n\n";
  header(s);
  for (double tau : rows) {
    s << "| " << row_label(tau) << " |";
    for (const Column& col : cols) {
      const ConfigurationSummary* x = find(tau, col);
      std::string cell = "n/a";
      if (x)
        cell = std::isnan(x->climb_se) ? fmt("%.3f", x->climb)
                                       : fmt("%.3f ± %.3f", x->climb, x->climb_se);
      s << ' ' << cell << " |";
    }
    s << "\n";
  }
  // An efficiency table: `glide` false: eta (bounds random and full), true:
  // eta_glide (c_min the steady straight glide).
  const auto efficiency_table = [&](bool glide) {
    header(s);
    for (double tau : rows) {
      s << "| " << row_label(tau) << " |";
      for (const Column& col : cols) {
        const ConfigurationSummary* x = find(tau, col);
        const double eta = x ? (glide ? x->efficiency_glide : x->efficiency) : 0.0;
        const double se = x ? (glide ? x->efficiency_glide_se : x->efficiency_se) : 0.0;
        std::string cell = "n/a";
        if (x && !std::isnan(eta)) {
          if (col.kind == lower_bound_kind && !glide)
            cell = "0";
          else if (col.kind == upper_bound_kind)
            cell = "100";
          else if (std::isnan(se))
            cell = fmt("%.1f", 100.0 * eta);
          else
            cell = fmt("%.1f ± %.1f", 100.0 * eta, 100.0 * se);
        }
        s << ' ' << cell << " |";
      }
      s << "\n";
    }
  };
  s << "\nEfficiency eta = (c - c_random) / (c_full - c_random) [%] at the same tau_c "
       "(± propagated from the standard errors of c, c_random and c_full).\n\n";
  efficiency_table(false);
  s << "\nEfficiency with c_min fixed at the steady straight glide, eta_glide = (c - c_glide) / "
       "(c_full - c_glide) [%], c_glide = "
    << fmt("%.4f", glide_climb(c))
    << " m/s (± propagated from the standard errors of c and c_full).\n\n";
  efficiency_table(true);
  return s.str();
}

std::string write_results(const StudyConfig& c) {
  const auto per_task = read_all_tasks(c);
  const auto summary = summarize(c, per_task);
  write_summary(c, summary, per_task);
  const std::string tables = markdown_tables(c, summary);
  write_file_atomically(c.out / "tables.md", tables);
  return tables;
}

}  // namespace soaring::study
