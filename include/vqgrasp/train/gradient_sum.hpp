// Data-parallel training's one collective per step: the gradients of the trainable parameters
// and the step's figures (its loss and their parts), each rank's computed on its shard of the
// batch and weighted by the shard's share of it, summed over the ranks in one MPI_Allreduce of
// one flat buffer, so every rank steps its optimiser with the gradient of the whole batch.
#pragma once

#include <vector>

#include "vqgrasp/nn/module.hpp"
#include "vqgrasp/support/communicator.hpp"

namespace vqgrasp::train {

/// Replaces the gradient of each of `parameters` by the sum over `ranks` of theirs (a rank with
/// none adds zeros; a parameter no rank has a gradient for keeps none) and `figures` by their
/// sums. Does nothing for a single process. Returns the seconds the exchange took.
double sum_gradients(const nn::NamedTensors& parameters, std::vector<float>& figures,
                     const Communicator& ranks);

}  // namespace vqgrasp::train
