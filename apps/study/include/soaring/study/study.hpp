#pragma once
// The study application's library (target soaring::study, docs/reproducing.md):
// a sweep over the flow's correlation time tau_c, the glider kind and the
// partial-information glider's memory t_m, in F independent fields with G
// gliders each.
//
//   config.hpp   StudyConfig: every setting (SI), presets, validate();
//   catalogue.hpp  the glider kinds, dynamics models and kernels, registered
//                once (builtin_kinds.hpp: the built-in kinds);
//   tasks.hpp    configurations and tasks, with stable ids and seeds;
//   run.hpp      run_task (one field, G gliders), project_run (--dry-run);
//   files.hpp    the task files, config.toml, the resume logic;
//   summary.hpp  climb rates, efficiencies, summary.csv, gliders.csv, tables.md;
//   text.hpp     the config-file check and the number formats.
//
// Nothing here prints; errors are soaring::invalid_argument naming the key
// (the name of the command-line flag without "--" and of the config-file key).

#include "soaring/study/config.hpp"
#include "soaring/study/files.hpp"
#include "soaring/study/catalogue.hpp"
#include "soaring/study/run.hpp"
#include "soaring/study/summary.hpp"
#include "soaring/study/tasks.hpp"
#include "soaring/study/text.hpp"
