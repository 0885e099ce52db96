// All ops of the tensor core in one include.
#pragma once

#include "vqgrasp/core/batch_norm.hpp"
#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/core/dropout.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/index.hpp"
#include "vqgrasp/core/loss.hpp"
#include "vqgrasp/core/matmul.hpp"
#include "vqgrasp/core/pool.hpp"
#include "vqgrasp/core/reduce.hpp"
#include "vqgrasp/core/resize.hpp"
#include "vqgrasp/core/shape_ops.hpp"
#include "vqgrasp/core/tensor.hpp"
