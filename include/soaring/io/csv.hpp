#pragma once
// CSV output that never leaves a half-written result file.
//
// Rows go to "<path>.partial", flushed after every row group; commit()
// renames it to <path> atomically (same directory, so rename(2) is atomic).
// If the program is interrupted, <path> is either absent or a previous
// complete file, and the .partial file holds every row finished so far.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "soaring/core/errors.hpp"

namespace soaring {

// A file that appears complete or not at all: written to "<path>.partial"
// (parent directories created), renamed to <path> by commit(). Any failed
// write, or a failure to close, makes commit() throw and leaves <path>
// untouched. Used by CsvWriter, write_file_atomically and the study's files.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path)
      : path_(std::move(path)), partial_(path_.string() + ".partial") {
    if (path_.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(path_.parent_path(), ec);
    }
    out_.open(partial_, std::ios::out | std::ios::trunc);
    if (!out_) {
      throw invalid_argument("output path", "soaring: cannot write " + partial_.string() +
                                                " (allowed: a path in a writable directory)");
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  [[nodiscard]] std::ostream& stream() noexcept { return out_; }
  // Makes what was written so far durable in the .partial file.
  void flush() { out_.flush(); }
  // Closes the file and renames it into place.
  void commit() {
    out_.close();
    if (!out_) throw std::runtime_error("soaring: error while writing " + partial_.string());
    std::filesystem::rename(partial_, path_);
    committed_ = true;
  }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] bool committed() const noexcept { return committed_; }

 private:
  std::filesystem::path path_, partial_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `text` to `path` through an AtomicFile.
inline void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

class CsvWriter {
 public:
  // `header` is the first line, naming every column with its unit, e.g.
  // "n,time_s,k_rad_per_m,energy_m3_per_s2".
  CsvWriter(std::filesystem::path path, const std::string& header) : file_(std::move(path)) {
    file_.stream().precision(17);
    file_.stream() << header << '\n';
  }

  // Appends one row of values.
  template <class... T>
  void row(const T&... values) {
    std::ostream& out = file_.stream();
    bool first = true;
    ((out << (first ? "" : ",") << values, first = false), ...);
    out << '\n';
  }
  // Makes the rows so far durable in the .partial file.
  void flush() { file_.flush(); }
  // Closes the file and renames it into place.
  void commit() { file_.commit(); }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return file_.path(); }
  [[nodiscard]] bool committed() const noexcept { return file_.committed(); }

 private:
  AtomicFile file_;
};

}  // namespace soaring
