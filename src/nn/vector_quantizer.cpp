// VectorQuantizer: nearest-code lookup, straight-through gradient, VQ-VAE loss, EMA updates and
// usage statistics.
#include "vqgrasp/nn/vector_quantizer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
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

void VectorQuantizer::share_batches_with(const Communicator& ranks) {
  communicator_ = &ranks;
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
  const bool tracing = op_trace::active();
  VectorQuantizerOutput out;
  {
    // An ONNX trace gets the quantizer's own nodes (trace_onnx), not those of its steps.
    op_trace::Suspend own_nodes_only;
    out = quantize(z);
  }
  if (tracing) trace_onnx(z, out);
  trace_output(*this, out.quantized);
  return out;
}

VectorQuantizerOutput VectorQuantizer::quantize(const Tensor& z) {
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

  // Per code, how many vectors chose it and (for an EMA update) their sum, over the whole batch:
  // every rank sharing it adds its shard's.
  const std::int64_t m = indices.numel(), k = options_.num_codes;
  const bool ema_update = options_.ema && updates_buffers();
  std::vector<float> usage(static_cast<std::size_t>(ema_update ? k + k * d : k), 0.0f);
  const float* x = flat.data();
  for (std::int64_t i = 0; i < m; ++i) {
    const auto code = static_cast<std::int64_t>(indices.data()[i]);
    usage[static_cast<std::size_t>(code)] += 1.0f;
    if (ema_update)
      for (std::int64_t j = 0; j < d; ++j) usage[k + code * d + j] += x[i * d + j];
  }
  communicator_->sum(usage.data(), usage.size());
  double batch_vectors = 0.0;
  for (std::int64_t c = 0; c < k; ++c) batch_vectors += usage[c];
  double entropy = 0.0;
  std::int64_t used = 0;
  for (std::int64_t c = 0; c < k; ++c) {
    const double p = usage[c] / batch_vectors;
    entropy -= p * std::log(p + 1e-10);
    used += usage[c] > 0;
  }
  out.perplexity = static_cast<float>(std::exp(entropy));
  out.codes_used = static_cast<float>(used) / static_cast<float>(k);

  if (updates_buffers()) {
    if (options_.ema) update_ema(usage);
    if (options_.restart_after > 0) out.restarted = restart_idle_codes(flat, usage);
  }
  return out;
}

// In ONNX the nearest code is found by ops OpenCV's DNN runs (it has no Gather of computed
// indices and no broadcasting Equal): a 1x1 conv scores each code, |e|^2 - 2 z.e (the nearest
// has the lowest); the lowest score, copied to every code's channel by a 1x1 conv of ones, is
// subtracted, and the sign of that gap is 0 at the nearest code and 1 elsewhere; a batch norm
// of scale -1 and shift 1 turns it into the one-hot mask, and a 1x1 conv with the codebook as
// its weights turns the mask into the code's vector. Every step is exact in float, so the
// vector is the code's own (two codes at exactly the same distance would be summed). The
// indices are the ArgMin of the scores.
void VectorQuantizer::trace_onnx(const Tensor& z, const VectorQuantizerOutput& out) const {
  using op_trace::Attribute;
  using op_trace::Input;
  const std::int64_t k = options_.num_codes, d = options_.code_dim;
  Tensor weight = Tensor::empty({k, d, 1, 1}), bias = Tensor::zeros({k});
  Tensor codes = Tensor::empty({d, k, 1, 1});  // the codebook transposed
  const float* e = codebook_.data();
  for (std::int64_t c = 0; c < k; ++c)
    for (std::int64_t j = 0; j < d; ++j) {
      const float v = e[c * d + j];
      weight.data()[c * d + j] = -2.0f * v;
      bias.data()[c] += v * v;
      codes.data()[j * k + c] = v;
    }
  // Each intermediate value is a fresh tensor: the trace names values by tensor.
  const auto value = [] { return Tensor::empty({1}); };
  const Tensor scores = value(), lowest = value(), lowest_everywhere = value(), gap = value();
  const Tensor far = value(), mask = value(), argmin = value();
  const Attribute one_by_one = Attribute::of_ints("kernel_shape", {1, 1});
  op_trace::record(
      {"Conv", {{z}, Input::floats(weight), Input::floats(bias)}, scores, {one_by_one}});
  op_trace::record({"ReduceMin",
                    {{scores}},
                    lowest,
                    {Attribute::of_ints("axes", {1}), Attribute::of_int("keepdims", 1)}});
  op_trace::record({"Conv",
                    {{lowest}, Input::floats(Tensor::ones({k, 1, 1, 1}))},
                    lowest_everywhere,
                    {one_by_one}});
  op_trace::record({"Sub", {{scores}, {lowest_everywhere}}, gap, {}});
  op_trace::record({"Sign", {{gap}}, far, {}});
  op_trace::record({"BatchNormalization",
                    {{far},
                     Input::floats(Tensor::full({k}, -1.0f)),
                     Input::floats(Tensor::ones({k})),
                     Input::floats(Tensor::zeros({k})),
                     Input::floats(Tensor::ones({k}))},
                    mask,
                    {Attribute::of_float("epsilon", 0.0f)}});
  op_trace::record({"Conv", {{mask}, Input::floats(codes)}, out.quantized, {one_by_one}});
  op_trace::record({"ArgMin",
                    {{scores}},
                    argmin,
                    {Attribute::of_int("axis", 1), Attribute::of_int("keepdims", 0)}});
  op_trace::record({"Cast", {{argmin}}, out.indices, {Attribute::of_int("to", 1)}});  // FLOAT
}

void VectorQuantizer::update_ema(const std::vector<float>& usage) {
  const std::int64_t k = options_.num_codes, d = options_.code_dim;
  const float decay = options_.decay, keep = 1.0f - options_.decay;
  const float* counts = usage.data();
  const float* sums = usage.data() + k;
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
                                                 const std::vector<float>& usage) {
  const std::int64_t k = options_.num_codes, d = options_.code_dim;
  // The idle counts come first, so every rank knows before gathering whether any code restarts.
  std::vector<std::int64_t> due;
  for (std::int64_t c = 0; c < k; ++c) {
    std::int64_t& idle = idle_batches_[static_cast<std::size_t>(c)];
    idle = usage[static_cast<std::size_t>(c)] > 0 ? 0 : idle + 1;
    if (idle >= options_.restart_after) due.push_back(c);
  }
  if (due.empty()) return 0;
  const std::vector<float> batch = communicator_->gather_all(flat.to_vector());  // rank order
  const auto m = static_cast<std::int64_t>(batch.size()) / d;
  for (const std::int64_t c : due) {
    const float* x = batch.data() + static_cast<std::int64_t>(restart_rng_.uniform_int(m)) * d;
    std::copy(x, x + d, codebook_.data() + c * d);
    if (options_.ema) {  // as if the code had been chosen once, by that vector
      std::copy(x, x + d, ema_weight_.data() + c * d);
      ema_cluster_size_.data()[c] = 1.0f;
    }
    idle_batches_[static_cast<std::size_t>(c)] = 0;
  }
  return static_cast<std::int64_t>(due.size());
}

}  // namespace vqgrasp::nn
