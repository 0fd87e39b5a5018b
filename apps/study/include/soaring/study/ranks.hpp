#pragma once
// The processes of a study run (apps/study/src/cli.cpp): MPI ranks when the
// including translation unit defines SOARING_HAVE_MPI (the study_mpi
// target), else this process alone; and the counters by which the ranks
// share out the tasks.

#include <cstdint>
#include <cstdlib>
#include <vector>

#if defined(SOARING_HAVE_MPI)
// The C API only (the deprecated C++ bindings do not compile warning-free).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace soaring::study::cli_detail {

// The processes of a run: MPI ranks, or this process alone.
class Ranks {
 public:
  Ranks(int& argc, char**& argv) {
#if defined(SOARING_HAVE_MPI)
    int provided = 0;
    // OpenMP threads run inside tasks; only the main thread calls MPI.
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
    (void)argc;
    (void)argv;
#endif
  }
  ~Ranks() {
#if defined(SOARING_HAVE_MPI)
    MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  [[nodiscard]] int rank() const noexcept {
    return rank_;
  }
  [[nodiscard]] int size() const noexcept {
    return size_;
  }
  [[nodiscard]] bool root() const noexcept {
    return rank_ == 0;
  }

  void barrier() const {
#if defined(SOARING_HAVE_MPI)
    MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  // Rank 0's values, on every rank.
  void broadcast(std::vector<std::int64_t>& v) const {
#if defined(SOARING_HAVE_MPI)
    std::int64_t n = static_cast<std::int64_t>(v.size());
    MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
    v.resize(static_cast<std::size_t>(n));
    if (n > 0)
      MPI_Bcast(v.data(), static_cast<int>(n), MPI_INT64_T, 0, MPI_COMM_WORLD);
#else
    (void)v;
#endif
  }
  // True on every rank if it is true on any.
  [[nodiscard]] bool any(bool flag) const {
#if defined(SOARING_HAVE_MPI)
    int in = flag ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out != 0;
#else
    return flag;
#endif
  }
  [[noreturn]] void abort(int code) const {
#if defined(SOARING_HAVE_MPI)
    if (size_ > 1)
      MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }

 private:
  int rank_ = 0, size_ = 1;
};

// Counters shared by all ranks, without a coordinator process: [0] the next
// task to claim, [1] the tasks finished. Under MPI they live in a one-sided
// window on rank 0 and are incremented with MPI_Fetch_and_op (atomic), so
// every rank takes the next unclaimed task when it is free (dynamic load
// balancing: tasks of different kinds take very different times).
class Counters {
 public:
  explicit Counters(const Ranks& ranks) {
#if defined(SOARING_HAVE_MPI)
    const MPI_Aint bytes = ranks.root() ? static_cast<MPI_Aint>(sizeof values_) : 0;
    MPI_Win_create(values_, bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &win_);
    MPI_Win_lock_all(0, win_);
#else
    (void)ranks;
#endif
  }
  ~Counters() {
#if defined(SOARING_HAVE_MPI)
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
#endif
  }
  Counters(const Counters&) = delete;
  Counters& operator=(const Counters&) = delete;

  // Adds one to counter `which`; returns its previous value.
  std::int64_t fetch_increment(int which) {
#if defined(SOARING_HAVE_MPI)
    const std::int64_t one = 1;
    std::int64_t previous = 0;
    MPI_Fetch_and_op(&one, &previous, MPI_INT64_T, 0, which, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return previous;
#else
    return values_[which]++;
#endif
  }

 private:
  std::int64_t values_[2] = {0, 0};
#if defined(SOARING_HAVE_MPI)
  MPI_Win win_{};
#endif
};

}  // namespace soaring::study::cli_detail
