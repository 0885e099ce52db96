// VectorQuantizer: nearest-code lookup, straight-through gradient, VQ-VAE loss, EMA updates and
// usage statistics.
#include "vqgrasp/nn/vector_quantizer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/nn/init.hpp"
#include "vqgrasp/nn/trace.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {

VectorQuantizer::VectorQuantizer(const VectorQuantizerOptions& options, Generator& gen)
    : Module("VectorQuantizer"),
      options_(options),
      idle_batches_(static_cast<std::size_t>(std::max<std::int64_t>(options.num_codes, 0)), 0),
      restart_rng_(gen.next_u64()) {
  const std::int64_t k = options.num_codes, d = options.code_dim;
  if (k <= 0 || d <= 0) throw ValueError("VectorQuantizer: num_codes and code_dim must be > 0");
  if (options.restart_after < 0)
    throw ValueError("VectorQuantizer: restart_after must be >= 0 (0: never restart codes)");
  if (options.ema && !(options.decay > 0.0f && options.decay < 1.0f))
    throw ValueError("VectorQuantizer: EMA decay must be in (0, 1)");
  if (options.ema) {
    codebook_ = register_buffer("codebook", Tensor::zeros({k, d}));
    ema_cluster_size_ = register_buffer("ema_cluster_size", Tensor::zeros({k}));
    ema_weight_ = register_buffer("ema_weight", Tensor::zeros({k, d}));
  } else {
    codebook_ = register_parameter("codebook", Tensor::zeros({k, d}));
  }
  reset_own_parameters(gen);
}

VectorQuantizerRestartState VectorQuantizer::restart_state() const {
  return {idle_batches_, restart_rng_.state()};
}

void VectorQuantizer::set_restart_state(const VectorQuantizerRestartState& state) {
  if (state.idle_batches.size() != idle_batches_.size())
    throw ValueError("VectorQuantizer: a restart state of " +
                     std::to_string(state.idle_batches.size()) + " codes for a codebook of " +
                     std::to_string(idle_batches_.size()));
  idle_batches_ = state.idle_batches;
  restart_rng_.set_state(state.generator);
}

void VectorQuantizer::reset_own_parameters(Generator& gen) {
  if (options_.ema) {
    init::normal(codebook_, 0.0f, 1.0f, gen);
    init::zeros(ema_cluster_size_);
    init::normal(ema_weight_, 0.0f, 1.0f, gen);
  } else {
    const float bound = 1.0f / static_cast<float>(options_.num_codes);
    init::uniform(codebook_, -bound, bound, gen);
  }
}

VectorQuantizerOutput VectorQuantizer::forward(const Tensor& z) {
  const std::int64_t d = options_.code_dim;
  if (z.dim() != 4 || z.size(1) != d)
    throw ShapeError("VectorQuantizer: input must be [N, " + std::to_string(d) + ", H, W], not " +
                     shape_string(z.shape()));
  const std::int64_t n = z.size(0), h = z.size(2), w = z.size(3);
  const Tensor flat = reshape(permute(z, {0, 2, 3, 1}), {-1, d});  // [M, D]

  Tensor indices;
  {
    autograd::NoGradGuard no_grad;
    const Tensor x = flat.detach(), e = codebook_.detach();
    const Tensor distances = sum(square(x), {1}, true) + sum(square(e), {1}) -
                             mul(matmul(x, transpose(e)), 2.0f);  // [M, K]
    indices = argmin(distances, 1);
  }
  const Tensor q = index_select(codebook_, 0, indices);  // [M, D]

  const Tensor commitment = mse_loss(q.detach(), flat);
  Tensor loss = mul(commitment, options_.commitment_cost);
  if (!options_.ema) loss = mse_loss(q, flat.detach()) + loss;

  Tensor difference;
  {
    autograd::NoGradGuard no_grad;
    difference = sub(q.detach(), flat.detach());
  }
  const Tensor straight_through = permute(reshape(flat + difference, {n, h, w, d}), {0, 3, 1, 2});

  VectorQuantizerOutput out;
  out.quantized = straight_through;
  out.loss = loss;
  out.indices = reshape(indices, {n, h, w});

  const std::int64_t m = indices.numel(), k = options_.num_codes;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(k), 0);
  for (std::int64_t i = 0; i < m; ++i) ++counts[static_cast<std::size_t>(indices.data()[i])];
  double entropy = 0.0;
  std::int64_t used = 0;
  for (std::int64_t c : counts) {
    const double p = static_cast<double>(c) / static_cast<double>(m);
    entropy -= p * std::log(p + 1e-10);
    used += c > 0;
  }
  out.perplexity = static_cast<float>(std::exp(entropy));
  out.codes_used = static_cast<float>(used) / static_cast<float>(k);

  if (updates_buffers()) {
    if (options_.ema) update_ema(flat, indices);
    if (options_.restart_after > 0) out.restarted = restart_idle_codes(flat, counts);
  }
  trace_output(*this, out.quantized);
  return out;
}

void VectorQuantizer::update_ema(const Tensor& flat, const Tensor& indices) {
  const std::int64_t k = options_.num_codes, d = options_.code_dim, m = indices.numel();
  const float decay = options_.decay, keep = 1.0f - options_.decay;
  std::vector<float> counts(static_cast<std::size_t>(k), 0.0f);
  std::vector<float> sums(static_cast<std::size_t>(k * d), 0.0f);
  const float* x = flat.data();
  for (std::int64_t i = 0; i < m; ++i) {
    const auto code = static_cast<std::int64_t>(indices.data()[i]);
    counts[code] += 1.0f;
    for (std::int64_t j = 0; j < d; ++j) sums[code * d + j] += x[i * d + j];
  }
  float* size = ema_cluster_size_.data();
  float total = 0.0f;
  for (std::int64_t c = 0; c < k; ++c) {
    size[c] = size[c] * decay + keep * counts[c];
    total += size[c];
  }
  const float eps = options_.epsilon;
  for (std::int64_t c = 0; c < k; ++c)
    size[c] = (size[c] + eps) / (total + static_cast<float>(k) * eps) * total;
  float* ema_w = ema_weight_.data();
  float* e = codebook_.data();
  for (std::int64_t c = 0; c < k; ++c)
    for (std::int64_t j = 0; j < d; ++j) {
      float& v = ema_w[c * d + j];
      v = v * decay + keep * sums[c * d + j];
      e[c * d + j] = v / size[c];
    }
}

std::int64_t VectorQuantizer::restart_idle_codes(const Tensor& flat,
                                                 const std::vector<std::int64_t>& counts) {
  const std::int64_t k = options_.num_codes, d = options_.code_dim, m = flat.size(0);
  std::int64_t restarted = 0;
  for (std::int64_t c = 0; c < k; ++c) {
    std::int64_t& idle = idle_batches_[static_cast<std::size_t>(c)];
    idle = counts[static_cast<std::size_t>(c)] > 0 ? 0 : idle + 1;
    if (idle < options_.restart_after) continue;
    const float* x = flat.data() + static_cast<std::int64_t>(restart_rng_.uniform_int(m)) * d;
    std::copy(x, x + d, codebook_.data() + c * d);
    if (options_.ema) {  // as if the code had been chosen once, by that vector
      std::copy(x, x + d, ema_weight_.data() + c * d);
      ema_cluster_size_.data()[c] = 1.0f;
    }
    idle = 0;
    ++restarted;
  }
  return restarted;
}

}  // namespace vqgrasp::nn
