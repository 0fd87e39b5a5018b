#pragma once
// The study program's command line (docs/reproducing.md#the-driver): the
// experiment of the study (docs/model.md#the-experiment), one configuration or a sweep.
//
// A sweep is tau_c list x (random, partial information x memory list, full
// information), each configuration flown in F independent fields with G
// gliders each. The work is split into independent (configuration, field)
// tasks (soaring/study/tasks.hpp); each finished task is two files under
// <out>/tasks/, written atomically, so an interrupted sweep continues with
// --resume and never loses, corrupts or repeats a finished task. At the end
// the summary (<out>/summary.csv, gliders.csv) and the study's two tables
// (<out>/tables.md, also printed on stdout) are built from the task files in
// task order: the same bytes however the tasks were run.
//
//   study --preset reference --fields 2 --gliders 4 --out run1
//   study --config run.toml --resume
//   mpirun -n 4 study_mpi --config run.toml            (built when MPI is found)
//
// Exit codes: 0 done, 1 a task failed, 2 bad configuration (nothing was
// run), 3 stopped by --stop-after (continue with --resume).
//
// soaring::study::cli(argc, argv) is the whole program: apps/study/main.cpp
// calls it, and so can a program that registers glider kinds of its own
// first (soaring/study/catalogue.hpp; docs/concepts.md#the-catalogue).
// It is defined in apps/study/src/cli.cpp, compiled into each program: MPI
// is used when that program's target defines SOARING_HAVE_MPI (study_mpi).
// With `messages` given, the program's messages (configuration errors, a
// failed task; not the progress lines and tables) are appended to it, one
// line each, instead of going to stderr: the Python binding
// (soaring.study.run) raises them as its exceptions; the tables are then
// not printed (they are in <out>/tables.md), and a failed task returns exit
// code 1 instead of ending the process.

#include <optional>
#include <string>

#include "soaring/study/config.hpp"

namespace soaring::study {

// What the command line and its --config files give, read and checked as
// cli() reads and checks them, with nothing run and nothing written:
// `exit_code` is set if cli() would end there (0: --help printed; 2: a key
// refused, said as cli() says it, or appended to `messages`), else `config`
// is the configuration it would run. Flags that choose what to do (--resume,
// --status, --dry-run, --stop-after) are checked but not returned.
struct CommandLine {
  std::optional<int> exit_code;
  StudyConfig config;
};
[[nodiscard]] CommandLine read_command_line(int argc, char** argv,
                                            std::string* messages = nullptr);

// The study program: parses the command line and the config file, runs the
// tasks still to run (under MPI: spread over the ranks), writes the summary.
// Returns the exit code.
int cli(int argc, char** argv, std::string* messages = nullptr);

}  // namespace soaring::study
