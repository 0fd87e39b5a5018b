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
#include <string>
#include <system_error>

#include "soaring/core/errors.hpp"

namespace soaring {

class CsvWriter {
 public:
  // `header` is the first line, naming every column with its unit, e.g.
  // "n,time_s,k_rad_per_m,energy_m3_per_s2".
  CsvWriter(std::filesystem::path path, const std::string& header)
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
    out_.precision(17);
    out_ << header << '\n';
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Appends one row of values.
  template <class... T>
  void row(const T&... values) {
    bool first = true;
    ((out_ << (first ? "" : ",") << values, first = false), ...);
    out_ << '\n';
  }
  // Makes the rows so far durable in the .partial file.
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

}  // namespace soaring
