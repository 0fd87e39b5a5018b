#pragma once
// The study's units of work. A configuration is one (tau_c, glider kind,
// memory) entry of the tables; a task is one field of one configuration,
// flown by the task's G gliders. Both have stable ids, used in file names.
//
// Seeds: field k's wind seed is field_seed(seed, k), the same for every
// tau_c, kind and memory, so every glider kind flies the same flows (and the
// initial modes are the same for every tau_c). Glider g of field k starts from
// initial_state(dynamics, box, field_seed, g, initial) whatever its kind; its
// policy or planner is keyed by (planner seed, g): the field's seed, or with
// the key planner-seed P, field_seed(P, k).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "soaring/study/config.hpp"

namespace soaring::study {

// Field k's wind seed: a fixed mix of (seed, k) through Philox (distinct
// seeds give unrelated streams; the same for every kind, memory and tau_c).
[[nodiscard]] std::uint64_t field_seed(std::uint64_t seed, std::uint64_t field) noexcept;

// One configuration of the study: a column entry of its tables.
struct StudyConfiguration {
  double tau_c = 0.0;      // s (infinity: frozen)
  std::string kind;        // a registered glider kind
  double t_m = 0.0;        // s, 0 for a kind without memory
  int memory_samples = 0;  // M, 0 for a kind without memory
  // "tau64_partial_tm10", "frozen_random".
  [[nodiscard]] std::string id() const;
  friend bool operator==(const StudyConfiguration&, const StudyConfiguration&) = default;
};

// One independent unit of work: one field of one configuration.
struct Task {
  std::size_t index = 0;  // position in tasks(config)
  StudyConfiguration configuration;
  int field = 0;
  // Stable, used in file names: "tau64_partial_tm10_f0", "frozen_random_f3".
  [[nodiscard]] std::string id() const;
};

// Configurations in a fixed order: tau_c as given; for each, the kinds as
// given, a kind with memory expanded over the memories as given.
[[nodiscard]] std::vector<StudyConfiguration> configurations(const StudyConfig& c);

// Tasks: each configuration's fields 0..F-1, configurations in order.
[[nodiscard]] std::vector<Task> tasks(const StudyConfig& c);

}  // namespace soaring::study
