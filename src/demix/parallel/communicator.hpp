#pragma once
// The processes of a run (MPI, when demix is built with it and started by
// mpirun; else one). Everything here is collective: every process calls
// it, in the same order. Sums of doubles go through exact sums only, so a
// result never depends on the order the network delivers the parts in.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "demix/core/exact_sum.hpp"

namespace demix {

class Communicator {
 public:
  /// Every process of the run (one without MPI).
  static Communicator& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool several() const { return size_ > 1; }

  /// Each sum becomes the merge of every process's, exactly.
  void sum(ExactSum* sums, std::size_t n) const;
  /// `bytes` from each process, in rank order, to every process, into `out`
  /// (kept by the caller: no allocation once it is large enough).
  void allGather(const void* data, std::size_t bytes, std::vector<char>& out) const;
  /// Each process's bytes (of any length) to every process; `offsets` gets
  /// where each process's part starts (size() + 1 entries).
  std::vector<char> allGatherV(const std::vector<char>& mine, std::vector<std::size_t>& offsets) const;
  /// The same into `out`, kept by the caller (a step's gathers allocate nothing).
  void allGatherV(const void* data, std::size_t bytes, std::vector<char>& out, std::vector<std::size_t>& offsets) const;
  /// Each process's records, concatenated in rank order, into `all`.
  template <class T>
  void allGatherRecords(const std::vector<T>& mine, std::vector<T>& all) const {
    allGatherV(mine.data(), mine.size() * sizeof(T), bytes_, offsets_);
    all.resize(bytes_.size() / sizeof(T));
    if (!bytes_.empty()) std::memcpy(static_cast<void*>(all.data()), bytes_.data(), bytes_.size());
  }
  /// Each entry becomes its largest over the processes (exact: no rounding, no order).
  void max(double* values, std::size_t n) const;
  /// To each process r, send[r]; returns what each sent here (any lengths).
  std::vector<std::vector<char>> allToAll(const std::vector<std::vector<char>>& send) const;
  /// With a few neighbours whose message lengths are known both ways (the halo).
  void exchange(const std::vector<int>& with, const std::vector<std::vector<double>>& send,
                std::vector<std::vector<double>>& receive) const;
  /// Ends every process of the run (a process that cannot go on).
  [[noreturn]] void abort(int code) const;

 private:
  Communicator(int rank, int size) : rank_(rank), size_(size) {}
  int rank_ = 0, size_ = 1;
  // What the collectives of every step use, kept: a step allocates nothing.
  mutable std::vector<std::int64_t> limbs_;
  mutable std::vector<double> special_;
  mutable std::vector<char> requests_;
  mutable std::vector<long> lengths_;
  mutable std::vector<int> counts_, displs_;
  mutable std::vector<char> bytes_;
  mutable std::vector<std::size_t> offsets_;  // MPI_Request, whose type only the .cpp knows
};

/// MPI starts when mpirun (or srun) started this process and demix was
/// built with it; else the run is one process, as without MPI.
void startProcesses(int& argc, char**& argv);
void stopProcesses();
/// Whether this build can run on several processes.
bool builtWithMpi();

}  // namespace demix
