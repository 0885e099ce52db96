// The communicator of a build without MPI: one process, every collective the identity.
#include <cstdlib>

#include "vqgrasp/support/communicator.hpp"

namespace vqgrasp {

Communicator& Communicator::world() {
  return self();
}

Communicator& Communicator::self() {
  static Communicator alone(0, 1);
  return alone;
}

void Communicator::sum(float*, std::size_t) const {}
void Communicator::sum(double*, std::size_t) const {}

std::vector<float> Communicator::gather_all(const std::vector<float>& local) const {
  return local;
}

void Communicator::broadcast(std::vector<double>&) const {}

std::vector<std::string> Communicator::gather_to_root(const std::string& text) const {
  return {text};
}

void Communicator::barrier() const {}

void Communicator::abort(int exit_code) const {
  std::exit(exit_code);
}

}  // namespace vqgrasp
