// The study driver from Python (soaring.study.run, docs/python.md): the C++
// program soaring::study::cli itself, called with an argument list, so a run
// from Python writes the same files as the `study` program, and the study's
// field seeds.

#include "helpers.hpp"
#include "bindings.hpp"

#include <soaring/study/cli.hpp>
#include <soaring/study/tasks.hpp>

namespace soaring::python {

void bind_study(py::module_& m) {
  def_checked(
      m, "field_seed",
      [](std::uint64_t seed, std::uint64_t field) { return soaring::study::field_seed(seed, field); },
      py::arg("seed"), py::arg("field"),
      "The wind seed of field `field` of a study seeded `seed` (the study program's).");

  def_checked(
      m, "study_cli",
      [](const std::vector<std::string>& args) {
        // A NUL byte would end the argument early (argv is C strings).
        for (const std::string& a : args)
          if (a.find('\0') != std::string::npos)
            throw soaring::invalid_argument(
                "args", "soaring: invalid study_cli args item = " + one_line(a) +
                            " (allowed: text without NUL characters)");
        std::vector<std::string> argv_text;
        argv_text.reserve(args.size() + 1);
        argv_text.emplace_back("study");
        argv_text.insert(argv_text.end(), args.begin(), args.end());
        std::vector<char*> argv;
        argv.reserve(argv_text.size() + 1);
        for (std::string& a : argv_text) argv.push_back(a.data());
        argv.push_back(nullptr);
        std::string messages;
        int code = 0;
        {
          py::gil_scoped_release release;
          code = soaring::study::cli(static_cast<int>(argv_text.size()), argv.data(), &messages);
        }
        return py::make_tuple(code, messages);
      },
      py::arg("args"),
      "Runs the study program with these arguments (without the program name); returns "
      "(exit code, messages). soaring.study.run is the interface.");
}

}  // namespace soaring::python
