// The communicator over Open MPI. world() initialises MPI only when a launcher started this
// process (mpirun sets OMPI_COMM_WORLD_SIZE or PMIX_RANK); a process started alone, a test or a
// tool run by hand, stays a single process without touching MPI.
#include <mpi.h>

#include <cstdlib>
#include <numeric>

#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

void check(int status, const char* operation) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw Error(std::string("MPI: ") + operation + " failed: " + std::string(text, length));
}

void finalize_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}
}  // namespace

Communicator& Communicator::world() {
  static Communicator everyone = [] {
    if (!launched_by_mpirun()) return Communicator(0, 1);
    int provided = 0;
    // The loader's threads never call MPI: only the main thread does.
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    // Errors come back as codes (turned into exceptions) instead of aborting silently.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    std::atexit(finalize_at_exit);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return Communicator(rank, size);
  }();
  return everyone;
}

Communicator& Communicator::self() {
  static Communicator alone(0, 1);
  return alone;
}

void Communicator::sum(float* values, std::size_t count) const {
  if (size_ == 1) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(count), MPI_FLOAT, MPI_SUM,
                      MPI_COMM_WORLD),
        "MPI_Allreduce");
}

void Communicator::sum(double* values, std::size_t count) const {
  if (size_ == 1) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(count), MPI_DOUBLE, MPI_SUM,
                      MPI_COMM_WORLD),
        "MPI_Allreduce");
}

std::vector<float> Communicator::gather_all(const std::vector<float>& local) const {
  if (size_ == 1) return local;
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size(), 0);
  const int mine = static_cast<int>(local.size());
  check(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<float> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  check(MPI_Allgatherv(local.data(), mine, MPI_FLOAT, all.data(), counts.data(), offsets.data(),
                       MPI_FLOAT, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  return all;
}

void Communicator::broadcast(std::vector<double>& values) const {
  if (size_ == 1) return;
  check(MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD),
        "MPI_Bcast");
}

std::vector<std::string> Communicator::gather_to_root(const std::string& text) const {
  if (size_ == 1) return {text};
  std::vector<int> lengths(static_cast<std::size_t>(size_)), offsets(lengths.size(), 0);
  const int mine = static_cast<int>(text.size());
  check(MPI_Gather(&mine, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::partial_sum(lengths.begin(), lengths.end() - 1, offsets.begin() + 1);
  std::string all(is_root() ? static_cast<std::size_t>(offsets.back() + lengths.back()) : 0, '\0');
  check(MPI_Gatherv(text.data(), mine, MPI_CHAR, all.data(), lengths.data(), offsets.data(),
                    MPI_CHAR, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  if (!is_root()) return {};
  std::vector<std::string> texts;
  for (std::size_t r = 0; r < lengths.size(); ++r)
    texts.push_back(
        all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lengths[r])));
  return texts;
}

void Communicator::barrier() const {
  if (size_ > 1) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

void Communicator::abort(int exit_code) const {
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

}  // namespace vqgrasp
