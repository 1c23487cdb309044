#include "demix/parallel/communicator.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#ifdef DEMIX_WITH_MPI
#include <mpi.h>
#endif

namespace demix {

namespace {
bool started = false;

// What the launchers set in the environment of the processes they start.
bool startedByLauncher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_NTASKS"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

bool builtWithMpi() {
#ifdef DEMIX_WITH_MPI
  return true;
#else
  return false;
#endif
}

void startProcesses(int& argc, char**& argv) {
#ifdef DEMIX_WITH_MPI
  if (!startedByLauncher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // OpenMP threads never call MPI
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
  started = true;
#else
  (void)argc, (void)argv;
#endif
}

void stopProcesses() {
#ifdef DEMIX_WITH_MPI
  if (started) MPI_Finalize();
  started = false;
#endif
}

Communicator& Communicator::world() {
  static Communicator w = [] {
    int rank = 0, size = 1;
#ifdef DEMIX_WITH_MPI
    if (started) {
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
#endif
    return Communicator(rank, size);
  }();
  return w;
}

void Communicator::sum(ExactSum* sums, std::size_t n) const {
  if (!several() || n == 0) return;
#ifdef DEMIX_WITH_MPI
  // Normalised limbs are below 2^32: their integer sum over the processes
  // is exact and needs no order.
  std::vector<std::int64_t>& limbs = limbs_;
  std::vector<double>& special = special_;
  limbs.resize(n * ExactSum::kLimbs);
  special.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sums[k].normalise();
    std::memcpy(&limbs[k * ExactSum::kLimbs], sums[k].limbs().data(), sizeof(ExactSum::Limbs));
    special[k] = sums[k].special();
  }
  MPI_Allreduce(MPI_IN_PLACE, limbs.data(), int(limbs.size()), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  // Non-zero only with an inf or a NaN, whose sum is the same in any order.
  MPI_Allreduce(MPI_IN_PLACE, special.data(), int(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (std::size_t k = 0; k < n; ++k) {
    std::memcpy(sums[k].limbs().data(), &limbs[k * ExactSum::kLimbs], sizeof(ExactSum::Limbs));
    sums[k].special() = special[k];
    sums[k].normalise();
  }
#endif
}

void Communicator::allGather(const void* data, std::size_t bytes, std::vector<char>& out) const {
  out.resize(bytes * std::size_t(size_));
#ifdef DEMIX_WITH_MPI
  if (several()) {
    MPI_Allgather(data, int(bytes), MPI_BYTE, out.data(), int(bytes), MPI_BYTE, MPI_COMM_WORLD);
    return;
  }
#endif
  if (bytes) std::memcpy(out.data(), data, bytes);
}

std::vector<char> Communicator::allGatherV(const std::vector<char>& mine, std::vector<std::size_t>& offsets) const {
  std::vector<char> out;
  allGatherV(mine.data(), mine.size(), out, offsets);
  return out;
}

void Communicator::allGatherV(const void* data, std::size_t bytes, std::vector<char>& out,
                              std::vector<std::size_t>& offsets) const {
  offsets.assign(std::size_t(size_) + 1, 0);
  if (!several()) {
    offsets[1] = bytes;
    out.resize(bytes);
    if (bytes) std::memcpy(out.data(), data, bytes);
    return;
  }
#ifdef DEMIX_WITH_MPI
  const long n = long(bytes);
  lengths_.resize(std::size_t(size_));
  MPI_Allgather(&n, 1, MPI_LONG, lengths_.data(), 1, MPI_LONG, MPI_COMM_WORLD);
  for (int r = 0; r < size_; ++r) offsets[r + 1] = offsets[r] + std::size_t(lengths_[r]);
  if (offsets.back() > std::size_t(1) << 31)
    throw std::runtime_error("a gather of " + std::to_string(offsets.back()) + " bytes is beyond MPI's int counts");
  counts_.resize(std::size_t(size_)), displs_.resize(std::size_t(size_));
  for (int r = 0; r < size_; ++r) counts_[r] = int(lengths_[r]), displs_[r] = int(offsets[r]);
  out.resize(offsets.back());
  MPI_Allgatherv(data, int(n), MPI_BYTE, out.data(), counts_.data(), displs_.data(), MPI_BYTE, MPI_COMM_WORLD);
#endif
}

void Communicator::max(double* values, std::size_t n) const {
  if (!several() || n == 0) return;
#ifdef DEMIX_WITH_MPI
  MPI_Allreduce(MPI_IN_PLACE, values, int(n), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
#endif
}

std::vector<std::vector<char>> Communicator::allToAll(const std::vector<std::vector<char>>& send) const {
  std::vector<std::vector<char>> received(static_cast<std::size_t>(size_));
  if (!several()) {
    received[0] = send[0];
    return received;
  }
#ifdef DEMIX_WITH_MPI
  std::vector<long> out(static_cast<std::size_t>(size_)), in(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) out[r] = long(send[r].size());
  MPI_Alltoall(out.data(), 1, MPI_LONG, in.data(), 1, MPI_LONG, MPI_COMM_WORLD);
  std::vector<MPI_Request> requests;
  requests.reserve(2 * std::size_t(size_));
  for (int r = 0; r < size_; ++r) {
    received[r].resize(std::size_t(in[r]));
    if (in[r]) {
      requests.emplace_back();
      MPI_Irecv(received[r].data(), int(in[r]), MPI_BYTE, r, 7, MPI_COMM_WORLD, &requests.back());
    }
  }
  for (int r = 0; r < size_; ++r)
    if (out[r]) {
      requests.emplace_back();
      MPI_Isend(send[r].data(), int(out[r]), MPI_BYTE, r, 7, MPI_COMM_WORLD, &requests.back());
    }
  MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
#endif
  return received;
}

void Communicator::exchange(const std::vector<int>& with, const std::vector<std::vector<double>>& send,
                            std::vector<std::vector<double>>& receive) const {
#ifdef DEMIX_WITH_MPI
  requests_.resize(2 * with.size() * sizeof(MPI_Request));
  auto* requests = reinterpret_cast<MPI_Request*>(requests_.data());
  int n = 0;
  for (std::size_t k = 0; k < with.size(); ++k)
    if (!receive[k].empty())
      MPI_Irecv(receive[k].data(), int(receive[k].size()), MPI_DOUBLE, with[k], 3, MPI_COMM_WORLD, &requests[n++]);
  for (std::size_t k = 0; k < with.size(); ++k)
    if (!send[k].empty())
      MPI_Isend(send[k].data(), int(send[k].size()), MPI_DOUBLE, with[k], 3, MPI_COMM_WORLD, &requests[n++]);
  MPI_Waitall(n, requests, MPI_STATUSES_IGNORE);
#else
  (void)with, (void)send, (void)receive;
#endif
}

void Communicator::abort(int code) const {
#ifdef DEMIX_WITH_MPI
  if (started) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace demix
