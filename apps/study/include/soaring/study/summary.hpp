#pragma once
// The study's results: per configuration the mean climb rate, its standard
// error over the gliders, the efficiency and the energy components
// (summarize), written as <out>/summary.csv, <out>/gliders.csv and the
// study's two Markdown tables (<out>/tables.md). Built from the task files
// in task order, so the bytes are the same however the tasks were run (one
// process, several MPI ranks, interrupted and resumed).

#include <string>
#include <string_view>
#include <vector>

#include "soaring/study/config.hpp"
#include "soaring/study/run.hpp"
#include "soaring/study/tasks.hpp"

namespace soaring::study {

// eta = (c - c_min) / (c_max - c_min): c_min the random glider's and c_max
// the full-information glider's climb rate at the same tau_c. NaN if either
// is missing (NaN) or they are equal.
[[nodiscard]] double efficiency(double c, double c_min, double c_max) noexcept;
// The climb rate of the study's aircraft in a steady straight glide in still
// air (m/s, negative): -0.6645 m/s for the paper's glider (c_L = 1,
// c_D = 1/15, v_c = 10 m/s); for the sailplane, at its start c_L.
[[nodiscard]] double glide_climb(const StudyConfig& c);
// Its standard error, propagated to first order from the standard errors of
// the three means, taken as independent (they are means over different
// gliders; that those of one field share it is not accounted for):
//   se^2 = (c_se^2 + (1 - eta)^2 c_min_se^2 + eta^2 c_max_se^2) / (c_max - c_min)^2.
// An exact bound (the steady glide) has c_min_se = 0. NaN if any input is
// NaN or c_max = c_min.
[[nodiscard]] double efficiency_se(double c, double c_se, double c_min, double c_min_se,
                                   double c_max, double c_max_se) noexcept;

struct ConfigurationSummary {
  StudyConfiguration configuration;
  int gliders = 0;          // over all fields
  double climb = 0.0;       // mean climb rate, m/s
  double climb_se = 0.0;    // SD over the gliders / sqrt(count) (NaN for one glider)
  double efficiency = 0.0;  // fraction; NaN if random or full is missing
  // Propagated from the SEs of c, c_random and c_full (efficiency_se); NaN
  // for random and full (0 and 1 by definition).
  double efficiency_se = 0.0;
  // The second definition, with c_min the steady straight glide
  // (glide_climb): (c - c_glide) / (c_full - c_glide); its SE propagated
  // from climb_se and c_full's (c_glide is exact; NaN for full, 1 by
  // definition).
  double efficiency_glide = 0.0;
  double efficiency_glide_se = 0.0;
  double energy_gain = 0.0;                      // mean energy-height gain rate, m/s
  double drag = 0.0, updraft = 0.0, gust = 0.0;  // mean component rates, m/s
};

// Per configuration, from the per-task results aligned with tasks(c); sums
// run in task order (fields, then gliders), so the numbers do not depend on
// how the tasks were run. The efficiency's bounds are the kinds "random"
// and "full" of the same tau_c.
[[nodiscard]] std::vector<ConfigurationSummary> summarize(
    const StudyConfig& c, const std::vector<std::vector<GliderResult>>& per_task);

inline constexpr std::string_view summary_header =
    "tau_c_s,kind,t_m_s,memory,gliders,climb_mps,climb_se_mps,efficiency,efficiency_se,"
    "energy_gain_mps,drag_mps,updraft_mps,gust_mps,efficiency_glide,efficiency_glide_se";
inline constexpr std::string_view all_gliders_header =
    "tau_c_s,kind,t_m_s,memory,field,glider,climb_mps,energy_gain_mps,drag_mps,updraft_mps,"
    "gust_mps";

// <out>/summary.csv (one row per configuration; tau_c_s "inf" for frozen;
// empty fields are missing values) and <out>/gliders.csv (every glider of
// every task, with its configuration: one file to plot distributions from).
void write_summary(const StudyConfig& c, const std::vector<ConfigurationSummary>& summary,
                   const std::vector<std::vector<GliderResult>>& per_task);

// The study's tables as Markdown (climb rate, efficiency, and the
// efficiency with c_min the steady straight glide): rows tau_c in config order with frozen
// last; columns: random first, then every other kind in config order (a kind
// with memory once per t_m), full information last. Climb rates "c ± SE" in
// m/s with 3 decimals; efficiencies in % (random 0 and full 100 by
// definition), the other columns "eta ± SE" with 1 decimal; "n/a" where a
// configuration is missing.
[[nodiscard]] std::string markdown_tables(const StudyConfig& c,
                                          const std::vector<ConfigurationSummary>& summary);

// Builds the summary from the finished task files and writes summary.csv,
// gliders.csv and tables.md; returns the tables.
std::string write_results(const StudyConfig& c);

}  // namespace soaring::study
