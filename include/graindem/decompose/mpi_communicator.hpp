#pragma once
// The processes of a distributed run as a decomposition talks to them: an
// owned duplicate of an MPI communicator (its messages never meet the
// program's) and the collectives the simulation and the measurements use,
// with the serial decomposition's meaning over several processes (see
// decompose/serial.hpp): any, max, min, sum, element-wise sums, gather to
// process 0, gather to every process, and `together`, which makes a failure
// on one process stop all of them. The box layout and migration that use it
// are in decompose/mpi_slabs.hpp.
//
// MPI counts are ints: an exchange whose values, over all processes, pass
// that is refused on every process, so none is left waiting.
// the C interface only (OpenMPI's and MPICH's C++ bindings are deprecated)
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <graindem/core/error.hpp>

namespace graindem {

namespace detail {
// A duplicate of a communicator, owned. Copying duplicates again (a
// collective call, as the construction is); moving hands it over; it is
// freed on destruction unless MPI has been finalized by then.
class duplicated_communicator {
 public:
  explicit duplicated_communicator(MPI_Comm of) { MPI_Comm_dup(of, &comm_); }
  duplicated_communicator(const duplicated_communicator& o) { MPI_Comm_dup(o.comm_, &comm_); }
  duplicated_communicator(duplicated_communicator&& o) noexcept : comm_(std::exchange(o.comm_, MPI_COMM_NULL)) {}
  duplicated_communicator& operator=(duplicated_communicator o) noexcept {
    std::swap(comm_, o.comm_);
    return *this;
  }
  ~duplicated_communicator() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (comm_ != MPI_COMM_NULL && !finalized) MPI_Comm_free(&comm_);
  }
  operator MPI_Comm() const { return comm_; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
};
}  // namespace detail

class mpi_communicator {
 public:
  // Collective over `comm`.
  explicit mpi_communicator(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }

  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm communicator() const { return comm_; }

  // ---- reductions -------------------------------------------------------------
  bool any(bool local) const {
    int v = local ? 1 : 0, r = 0;
    MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_LOR, comm_);
    return r != 0;
  }
  double max(double local) const {
    double r = 0;
    MPI_Allreduce(&local, &r, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return r;
  }
  double min(double local) const {
    double r = 0;
    MPI_Allreduce(&local, &r, 1, MPI_DOUBLE, MPI_MIN, comm_);
    return r;
  }
  double sum(double local) const {
    double r = 0;
    MPI_Allreduce(&local, &r, 1, MPI_DOUBLE, MPI_SUM, comm_);
    return r;
  }
  std::uint64_t sum(std::uint64_t local) const {
    std::uint64_t r = 0;
    MPI_Allreduce(&local, &r, 1, MPI_UINT64_T, MPI_SUM, comm_);
    return r;
  }
  // Element-wise sums over the processes, in place.
  void sum_in_place(std::vector<double>& v) const {
    MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_SUM, comm_);
  }
  // Element-wise sums of counts over the processes, into `total`.
  void sum_counts(const std::vector<std::uint64_t>& local, std::vector<std::uint64_t>& total) const {
    total.resize(local.size());
    MPI_Allreduce(local.data(), total.data(), int(local.size()), MPI_UINT64_T, MPI_SUM, comm_);
  }

  // ---- gathers --------------------------------------------------------------------
  // Process 0 receives every process's `mine`, in process order; the
  // others receive nothing.
  std::vector<double> gather(const std::vector<double>& mine) const {
    fits_in_a_message(mine.size());
    const int count = int(mine.size());
    std::vector<int> counts(std::size_t(size_), 0), displs;
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    const std::size_t total = displacements(counts, displs);
    std::vector<double> all(rank_ == 0 ? total : 0);
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm_);
    return all;
  }
  // Every process's `mine`, in process order, on every process.
  std::vector<double> allgather(const std::vector<double>& mine) const {
    fits_in_a_message(mine.size());
    const int count = int(mine.size());
    std::vector<int> counts(std::size_t(size_), 0), displs;
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
    std::vector<double> all(displacements(counts, displs));
    MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm_);
    return all;
  }

  // Runs f on every process; if it fails on any, every process throws (the
  // failing one its own error, the others one naming it), so no process is
  // left waiting in a collective call.
  template <class F>
  void together(F&& f, std::int64_t step) const {
    std::string why;
    bool instability = false;
    try {
      std::forward<F>(f)();
    } catch (const instability_error& e) {
      why = e.what();
      instability = true;
    } catch (const error& e) {
      why = e.what();
    }
    if (!any(!why.empty())) return;
    const bool unstable = any(instability);
    if (why.empty()) why = message("another process stopped the run at step ", step, " (its message says why)");
    if (unstable) throw instability_error(why);
    throw configuration_error(why);
  }

  // ---- exchanges between processes ------------------------------------------------
  // Sends out[q] to process q and returns what every process sent here, in
  // process order (valid until the next exchange); counts the bytes sent
  // (to others) into `bytes`. recv_count(q) is then what came from q.
  const std::vector<double>& alltoallv(const std::vector<std::vector<double>>& out, std::uint64_t& bytes) {
    const std::size_t P = std::size_t(size_);
    send_counts_.assign(P, 0);
    recv_counts_.assign(P, 0);
    send_displs_.assign(P, 0);
    recv_displs_.assign(P, 0);
    std::size_t total_out = 0;
    for (const std::vector<double>& o : out) total_out += o.size();
    fits_in_a_message(total_out);  // what any process sends or receives is at most the sum
    for (std::size_t q = 0; q < P; ++q) {
      send_counts_[q] = int(out[q].size());
      if (int(q) != rank_) bytes += 8 * out[q].size();
    }
    flat_out_.resize(total_out);
    for (std::size_t q = 0, at = 0; q < P; ++q) {
      send_displs_[q] = int(at);
      std::copy(out[q].begin(), out[q].end(), flat_out_.begin() + std::ptrdiff_t(at));
      at += out[q].size();
    }
    MPI_Alltoall(send_counts_.data(), 1, MPI_INT, recv_counts_.data(), 1, MPI_INT, comm_);
    flat_in_.resize(displacements(recv_counts_, recv_displs_));
    MPI_Alltoallv(flat_out_.data(), send_counts_.data(), send_displs_.data(), MPI_DOUBLE, flat_in_.data(),
                  recv_counts_.data(), recv_displs_.data(), MPI_DOUBLE, comm_);
    return flat_in_;
  }
  int recv_count(int q) const { return recv_counts_[std::size_t(q)]; }

  // Refuses, on every process, an exchange of more values over all
  // processes than an MPI count holds (collective; every count and
  // displacement of the call is then below the limit).
  void fits_in_a_message(std::size_t mine) const {
    const std::uint64_t all = sum(std::uint64_t(mine));
    if (all > std::uint64_t(std::numeric_limits<int>::max()))
      throw error(message("mpi_slabs: ", all, " values in one exchange, more than MPI's ",
                                  std::numeric_limits<int>::max(), " (messages are not split yet)"));
  }

 private:
  // Where each process's values start when `counts` are laid end to end;
  // returns the total.
  static std::size_t displacements(const std::vector<int>& counts, std::vector<int>& displs) {
    displs.assign(counts.size(), 0);
    std::size_t total = 0;
    for (std::size_t q = 0; q < counts.size(); ++q) {
      displs[q] = int(total);
      total += std::size_t(counts[q]);
    }
    return total;
  }

  detail::duplicated_communicator comm_;
  int rank_ = 0, size_ = 1;
  std::vector<double> flat_out_, flat_in_;
  std::vector<int> send_counts_, recv_counts_, send_displs_, recv_displs_;
};

}  // namespace graindem
