// The processes of one launch and the collective operations training needs across them. Built
// with VQG_WITH_MPI and started by mpirun, `world()` spans every rank of the launch (Open MPI's
// MPI_COMM_WORLD); otherwise, and always for `self()`, it is this process alone and every
// operation is the identity. Every rank must call the same operations in the same order.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace vqgrasp {

class Communicator {
 public:
  /// Every process of the launch (MPI is initialised on the first call, finalised at exit).
  static Communicator& world();
  /// This process alone.
  static Communicator& self();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  /// Replaces values[0..count) by their sum over the ranks, the same on every rank.
  void sum(float* values, std::size_t count) const;
  void sum(double* values, std::size_t count) const;
  /// Every rank's `local` rows (of equal width), concatenated in rank order, on every rank.
  std::vector<float> gather_all(const std::vector<float>& local) const;
  /// The root's `values` on every rank (their count must be the same everywhere).
  void broadcast(std::vector<double>& values) const;
  /// Rank 0: every rank's `text` in rank order; the other ranks: nothing.
  std::vector<std::string> gather_to_root(const std::string& text) const;
  void barrier() const;
  /// Ends every rank of the launch with `exit_code` (a rank that cannot go on must not leave the
  /// others waiting in a collective); for a single process, std::exit.
  [[noreturn]] void abort(int exit_code) const;

 private:
  Communicator(int rank, int size) : rank_(rank), size_(size) {}
  int rank_;
  int size_;
};

}  // namespace vqgrasp
