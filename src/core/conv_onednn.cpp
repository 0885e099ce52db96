// conv2d's three passes on oneDNN in the geometry of conv_kernels.hpp: the forward, the input
// gradient (oneDNN's backward data) and the weight gradient with the bias's beside it (backward
// weights), in fp32 or bf16. Each pass's primitive is made once per geometry, precision and
// thread count and kept, with the reorders between the tensors' plain float layouts (NCHW, OIHW)
// and the blocked ones oneDNN chooses (format_tag::any; in bf16 the inputs' reorders round them
// to bfloat16, the outputs and the bias stay float32); the blocked copies live in the library's
// storage cache for one call, or, for the activations a caller's ConvCopies collects, as long as
// that lives. The passes on tensors leave their output in the primitive's layout, as the
// tensor's twin (layout_twin.hpp), and read an input's twin as it is where its layout is the
// one the primitive wants (converted from the twin, not from the plain layout, where not).
#include <omp.h>

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "conv_kernels.hpp"
#include "layout_twin.hpp"
#include "vqgrasp/core/allocator.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
using Buffer = std::vector<float, StorageAllocator<float>>;

// The copy in the layout `inner` of the activation at `user`: a tensor's plain buffer, or its
// twin's values (the twin then held here, so that its address stays its own while the copy lives,
// even if the tensor is read plain meanwhile and lets go of it).
struct ConvCopies::Copy {
  const float* user = nullptr;
  std::shared_ptr<const layout::Twin> twin;
  dnnl::memory::desc inner;
  Buffer data;
};

namespace onednn {
namespace {
using dnnl::memory;

dnnl::engine& cpu() {
  static dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

std::int64_t right_padding(const ConvGeometry& g, std::int64_t image, std::int64_t columns,
                           std::int64_t kernel) {
  return (columns - 1) * g.stride + g.dilation * (kernel - 1) + 1 - image - g.padding;
}

// oneDNN's view of a geometry. Its right padding is what makes the output exactly as large as
// the geometry says: smaller than the left one where the window's last stride leaves image rows
// unread, or by a transposed convolution's output_padding (and then possibly negative, which
// oneDNN allows down to 1 - stride: applies()).
struct Dims {
  memory::dims image, weight, columns, bias, strides, dilates, pad_left, pad_right;
};

Dims dims_of(const ConvGeometry& g) {
  const auto right = [&](std::int64_t image, std::int64_t columns, std::int64_t kernel) {
    return right_padding(g, image, columns, kernel);
  };
  return {{g.batch, g.image_channels, g.image_height, g.image_width},
          {g.column_channels, g.image_channels, g.kernel_height, g.kernel_width},
          {g.batch, g.column_channels, g.column_height, g.column_width},
          {g.column_channels},
          {g.stride, g.stride},
          {g.dilation - 1, g.dilation - 1},  // oneDNN counts the gaps between taps
          {g.padding, g.padding},
          {right(g.image_height, g.column_height, g.kernel_height),
           right(g.image_width, g.column_width, g.kernel_width)}};
}

memory::desc any(const memory::dims& d, memory::data_type type = memory::data_type::f32) {
  return {d, type, memory::format_tag::any};
}

memory::desc plain(const memory::dims& d) {
  return {d, memory::data_type::f32,
          d.size() == 4 ? memory::format_tag::nchw : memory::format_tag::a};
}

// The type of the passes' inputs (image, weights, column gradient) in `precision`; their
// outputs, and the bias, are float32 in both.
memory::data_type input_type(ConvPrecision precision) {
  return precision == ConvPrecision::bf16 ? memory::data_type::bf16 : memory::data_type::f32;
}

dnnl::convolution_forward::primitive_desc forward_desc(const Dims& d, bool bias,
                                                       memory::data_type in) {
  const auto kind = dnnl::prop_kind::forward_training;
  const auto direct = dnnl::algorithm::convolution_direct;
  if (bias)
    return {{kind, direct, any(d.image, in), any(d.weight, in), plain(d.bias), any(d.columns),
             d.strides, d.dilates, d.pad_left, d.pad_right},
            cpu()};
  return {{kind, direct, any(d.image, in), any(d.weight, in), any(d.columns), d.strides, d.dilates,
           d.pad_left, d.pad_right},
          cpu()};
}

// One argument of a primitive: the caller's plain buffer, and the layout the primitive wants with
// the reorder between the two (user to primitive for inputs, back for outputs) where they differ.
// An activation input's blocked copy may be shared with other passes (ConvCopies); the weights'
// may not, as an optimiser changes them in place between steps.
struct Operand {
  int argument = 0;
  bool output = false;
  bool shared = false;
  memory::desc user, inner;
  dnnl::reorder convert;

  Operand(int arg, bool is_output, const memory::desc& user_desc, const memory::desc& inner_desc)
      : argument(arg),
        output(is_output),
        shared(!is_output && (arg == DNNL_ARG_SRC || arg == DNNL_ARG_DIFF_DST)),
        user(user_desc),
        inner(inner_desc) {
    if (user != inner)
      convert = is_output ? dnnl::reorder(dnnl::reorder::primitive_desc(cpu(), inner, cpu(), user))
                          : dnnl::reorder(dnnl::reorder::primitive_desc(cpu(), user, cpu(), inner));
  }
};

struct Plan {
  dnnl::primitive primitive;
  std::vector<Operand> operands;
  std::mutex running;  // the plan's calls one at a time (one primitive object, shared)
};

enum class Pass : std::int64_t {
  forward,
  forward_bias,
  backward_image,
  backward_weight,
  backward_weight_bias
};

std::unique_ptr<Plan> make_plan(Pass pass, const ConvGeometry& g, ConvPrecision precision) {
  const bool bias = pass == Pass::forward_bias || pass == Pass::backward_weight_bias;
  const Dims d = dims_of(g);
  const memory::data_type in = input_type(precision);
  auto plan = std::make_unique<Plan>();
  auto& ops = plan->operands;
  const auto fwd = forward_desc(d, bias, in);
  switch (pass) {
    case Pass::forward:
    case Pass::forward_bias:
      plan->primitive = dnnl::convolution_forward(fwd);
      ops.emplace_back(DNNL_ARG_SRC, false, plain(d.image), fwd.src_desc());
      ops.emplace_back(DNNL_ARG_WEIGHTS, false, plain(d.weight), fwd.weights_desc());
      if (bias) ops.emplace_back(DNNL_ARG_BIAS, false, plain(d.bias), fwd.bias_desc());
      ops.emplace_back(DNNL_ARG_DST, true, plain(d.columns), fwd.dst_desc());
      break;
    case Pass::backward_image: {
      const dnnl::convolution_backward_data::primitive_desc bwd(
          {dnnl::algorithm::convolution_direct, any(d.image), any(d.weight, in), any(d.columns, in),
           d.strides, d.dilates, d.pad_left, d.pad_right},
          cpu(), fwd);
      plan->primitive = dnnl::convolution_backward_data(bwd);
      ops.emplace_back(DNNL_ARG_DIFF_DST, false, plain(d.columns), bwd.diff_dst_desc());
      ops.emplace_back(DNNL_ARG_WEIGHTS, false, plain(d.weight), bwd.weights_desc());
      ops.emplace_back(DNNL_ARG_DIFF_SRC, true, plain(d.image), bwd.diff_src_desc());
      break;
    }
    case Pass::backward_weight:
    case Pass::backward_weight_bias: {
      const auto direct = dnnl::algorithm::convolution_direct;
      const dnnl::convolution_backward_weights::primitive_desc bwd =
          bias ? dnnl::convolution_backward_weights::primitive_desc(
                     {direct, any(d.image, in), any(d.weight), plain(d.bias), any(d.columns, in),
                      d.strides, d.dilates, d.pad_left, d.pad_right},
                     cpu(), fwd)
               : dnnl::convolution_backward_weights::primitive_desc(
                     {direct, any(d.image, in), any(d.weight), any(d.columns, in), d.strides,
                      d.dilates, d.pad_left, d.pad_right},
                     cpu(), fwd);
      plan->primitive = dnnl::convolution_backward_weights(bwd);
      ops.emplace_back(DNNL_ARG_SRC, false, plain(d.image), bwd.src_desc());
      ops.emplace_back(DNNL_ARG_DIFF_DST, false, plain(d.columns), bwd.diff_dst_desc());
      ops.emplace_back(DNNL_ARG_DIFF_WEIGHTS, true, plain(d.weight), bwd.diff_weights_desc());
      if (bias) ops.emplace_back(DNNL_ARG_DIFF_BIAS, true, plain(d.bias), bwd.diff_bias_desc());
      break;
    }
  }
  return plan;
}

// The threads a call runs on: the library's count, or one inside another parallel region (where
// oneDNN runs sequentially). oneDNN reads the count from OpenMP, so it is set on this thread.
int call_threads() {
  if (omp_in_parallel()) return 1;
  if (omp_get_max_threads() != num_threads()) omp_set_num_threads(num_threads());
  return num_threads();
}

// The plan of (pass, geometry, precision, thread count), made on first use and kept for the
// process.
Plan& plan_for(Pass pass, const ConvGeometry& g, ConvPrecision precision) {
  using Key = std::array<std::int64_t, 15>;
  static std::mutex mutex;
  static std::map<Key, std::unique_ptr<Plan>> plans;
  const Key key{static_cast<std::int64_t>(pass),
                static_cast<std::int64_t>(precision),
                g.batch,
                g.image_channels,
                g.image_height,
                g.image_width,
                g.column_channels,
                g.column_height,
                g.column_width,
                g.kernel_height,
                g.kernel_width,
                g.stride,
                g.padding,
                g.dilation,
                call_threads()};
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<Plan>& plan = plans[key];
  if (!plan) plan = make_plan(pass, g, precision);
  return *plan;
}

// The reorder from `from` to `to`, made on first use and kept for the process.
const dnnl::reorder& reorder_between(const memory::desc& from, const memory::desc& to) {
  struct Known {
    memory::desc from, to;
    dnnl::reorder reorder;
  };
  static std::mutex mutex;
  static std::vector<std::unique_ptr<Known>> known;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& k : known)
    if (k->from == from && k->to == to) return k->reorder;
  known.push_back(std::make_unique<Known>(
      Known{from, to, dnnl::reorder(dnnl::reorder::primitive_desc(cpu(), from, cpu(), to))}));
  return known.back()->reorder;
}

std::size_t floats_of(const memory::desc& d) {
  return (d.get_size() + sizeof(float) - 1) / sizeof(float);
}

// The layouts that block channels (layout::Twin::channel_block), by their blocks' lanes.
const std::array<std::pair<std::int64_t, memory::format_tag>, 2> kChannelBlocks{
    {{16, memory::format_tag::nChw16c}, {8, memory::format_tag::nChw8c}}};

// A pass's output left in the layout its primitive chose (float32, oneDNN's zero padding
// included), as the twin of a tensor (layout_twin.hpp) for the next pass to read as it is.
class BlockedTwin final : public layout::Twin {
 public:
  BlockedTwin(const memory::desc& inner, const memory::desc& plain)
      : inner_(inner), plain_(plain), values_(floats_of(inner)) {}
  const float* values() const override { return values_.data(); }
  float* values() override { return values_.data(); }
  std::int64_t floats() const override { return static_cast<std::int64_t>(values_.size()); }
  bool same_layout(const layout::Twin& other) const override {
    const auto* blocked = dynamic_cast<const BlockedTwin*>(&other);
    return blocked != nullptr && blocked->inner_ == inner_;
  }
  std::int64_t channel_block() const override {
    const memory::dims d = inner_.dims();
    if (d.size() != 4) return 0;
    for (const auto& [lanes, tag] : kChannelBlocks)
      if (inner_ == memory::desc(d, memory::data_type::f32, tag)) return lanes;
    return 0;
  }
  std::shared_ptr<layout::Twin> like(const Shape& shape) const override {
    const memory::dims d(shape.begin(), shape.end());
    if (d == inner_.dims()) return std::make_shared<BlockedTwin>(inner_, plain_);
    const std::int64_t lanes = channel_block();
    for (const auto& [block, tag] : kChannelBlocks)
      if (block == lanes)
        return std::make_shared<BlockedTwin>(memory::desc(d, memory::data_type::f32, tag),
                                             plain(d));
    throw std::logic_error("BlockedTwin::like: another shape of a layout that blocks no channels");
  }
  void write_plain(float* out) const override {
    call_threads();
    dnnl::stream stream(cpu());
    memory from(inner_, cpu(), const_cast<float*>(values()));
    memory to(plain_, cpu(), out);
    reorder_between(inner_, plain_).execute(stream, from, to);
    stream.wait();
  }
  const memory::desc& desc() const { return inner_; }

 private:
  memory::desc inner_, plain_;
  Buffer values_;
};

// One operand's tensor for run(), in the plan's order. An input: its plain values, or its twin
// (plain then null). An output: its plain buffer, or, with `made` set, the twin run() makes for
// it where the primitive's layout is not the plain one (the plain buffer then unused).
struct Argument {
  const float* plain = nullptr;
  std::shared_ptr<const BlockedTwin> twin;
  std::shared_ptr<BlockedTwin>* made = nullptr;
  Argument(const float* values) : plain(values) {}  // NOLINT(google-explicit-constructor)
  Argument() = default;
};

// An activation input: its twin where it has one of this engine's, else its plain values.
Argument input(const Tensor& t) {
  Argument a;
  a.twin = std::dynamic_pointer_cast<const BlockedTwin>(layout::twin_of(t));
  if (a.twin == nullptr) a.plain = t.data();
  return a;
}

// The copy of the values at `source` in `inner` that `copies` holds, or null.
const Buffer* find_copy(const ConvCopies* copies, const float* source, const memory::desc& inner) {
  if (copies == nullptr) return nullptr;
  for (const auto& copy : copies->copies)
    if (copy->user == source && copy->inner == inner) return &copy->data;
  return nullptr;
}

// Runs a plan on the caller's tensors (one per operand, in the plan's order), reading the shared
// inputs' converted copies from `copies` where it holds them and adding the ones it makes.
void run(Plan& plan, const std::vector<Argument>& args, ConvCopies* copies) {
  const std::lock_guard<std::mutex> lock(plan.running);
  dnnl::stream stream(cpu());
  std::vector<Buffer> blocked;
  blocked.reserve(plan.operands.size());
  struct Conversion {
    const dnnl::reorder* reorder;
    memory from, to;
  };
  std::vector<Conversion> outputs;  // from the primitive's layout to the user's
  std::unordered_map<int, memory> arguments;
  for (std::size_t k = 0; k < plan.operands.size(); ++k) {
    const Operand& op = plan.operands[k];
    const Argument& arg = args[k];
    const float* source = arg.twin ? arg.twin->values() : arg.plain;
    const memory::desc& layout = arg.twin ? arg.twin->desc() : op.user;
    if (layout == op.inner && !(op.output && arg.made != nullptr)) {
      arguments.emplace(op.argument, memory(op.inner, cpu(), const_cast<float*>(source)));
      continue;
    }
    if (const Buffer* kept = op.shared ? find_copy(copies, source, op.inner) : nullptr) {
      arguments.emplace(op.argument, memory(op.inner, cpu(), const_cast<float*>(kept->data())));
      continue;
    }
    float* data = nullptr;
    if (op.output && arg.made != nullptr) {
      auto twin = std::make_shared<BlockedTwin>(op.inner, op.user);
      data = twin->values();
      *arg.made = std::move(twin);
    } else if (op.shared && copies != nullptr) {
      auto copy = std::make_shared<ConvCopies::Copy>();
      copy->user = source;
      copy->twin = arg.twin;
      copy->inner = op.inner;
      copy->data.resize(floats_of(op.inner));
      data = copy->data.data();
      copies->copies.push_back(std::move(copy));
    } else {
      blocked.emplace_back(floats_of(op.inner));
      data = blocked.back().data();
    }
    memory inner(op.inner, cpu(), data);
    if (op.output) {
      if (arg.made == nullptr)
        outputs.push_back({&op.convert, inner, memory(op.user, cpu(), const_cast<float*>(source))});
    } else {
      memory from(layout, cpu(), const_cast<float*>(source));
      (arg.twin ? reorder_between(layout, op.inner) : op.convert).execute(stream, from, inner);
    }
    arguments.emplace(op.argument, inner);
  }
  plan.primitive.execute(stream, arguments);
  for (Conversion& c : outputs) c.reorder->execute(stream, c.from, c.to);
  stream.wait();
}

// Runs a plan whose last operand is its one output, a 4-d tensor of `shape`: left in the
// primitive's layout as its twin where that is not the plain one, `bias` (where not null) added
// per channel.
Tensor run_to_tensor(Plan& plan, std::vector<Argument> args, const Shape& shape, const float* bias,
                     ConvCopies* copies) {
  const Operand& out = plan.operands.back();
  const std::int64_t plane = shape[2] * shape[3];
  std::shared_ptr<BlockedTwin> twin;
  if (out.user != out.inner) {
    args.back().made = &twin;
    run(plan, args, copies);
    if (bias == nullptr) return layout::deferred(shape, std::move(twin));
    if (const std::int64_t lanes = twin->channel_block(); lanes > 0) {
      add_channel_bias(shape[0], shape[1], plane, lanes, bias, twin->values());
      return layout::deferred(shape, std::move(twin));
    }
  }
  Tensor t = Tensor::empty(shape);
  if (twin != nullptr) {
    twin->write_plain(t.data());
  } else {
    args.back() = Argument(t.data());
    run(plan, args, copies);
  }
  if (bias != nullptr) add_channel_bias(shape[0], shape[1], plane, 1, bias, t.data());
  return t;
}
}  // namespace

bool applies(const ConvGeometry& g) {
  return right_padding(g, g.image_height, g.column_height, g.kernel_height) + g.stride > 0 &&
         right_padding(g, g.image_width, g.column_width, g.kernel_width) + g.stride > 0;
}

bool bf16_available() {
  const auto isa = static_cast<unsigned>(dnnl::get_effective_cpu_isa());
  const auto bf16 = static_cast<unsigned>(dnnl::cpu_isa::avx512_core_bf16);
  return (isa & bf16) == bf16;  // the ISAs are nested bit sets
}

void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns, ConvPrecision precision, ConvCopies* copies) {
  if (bias == nullptr) {
    run(plan_for(Pass::forward, g, precision), {image, weight, columns}, copies);
  } else {
    run(plan_for(Pass::forward_bias, g, precision), {image, weight, bias, columns}, copies);
  }
}

void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad, ConvPrecision precision, ConvCopies* copies) {
  run(plan_for(Pass::backward_image, g, precision), {column_grad, weight, image_grad}, copies);
}

void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad, float* bias_grad, ConvPrecision precision,
                     ConvCopies* copies) {
  if (bias_grad == nullptr) {
    run(plan_for(Pass::backward_weight, g, precision), {image, column_grad, weight_grad}, copies);
  } else {
    run(plan_for(Pass::backward_weight_bias, g, precision),
        {image, column_grad, weight_grad, bias_grad}, copies);
  }
}

Tensor forward(const ConvGeometry& g, const Tensor& image, const float* weight, const float* bias,
               ConvPrecision precision, ConvCopies* copies) {
  const Shape shape{g.batch, g.column_channels, g.column_height, g.column_width};
  if (bias == nullptr)
    return run_to_tensor(plan_for(Pass::forward, g, precision), {input(image), weight, {}}, shape,
                         nullptr, copies);
  return run_to_tensor(plan_for(Pass::forward_bias, g, precision), {input(image), weight, bias, {}},
                       shape, nullptr, copies);
}

Tensor backward_image(const ConvGeometry& g, const Tensor& column_grad, const float* weight,
                      const float* bias, ConvPrecision precision, ConvCopies* copies) {
  return run_to_tensor(plan_for(Pass::backward_image, g, precision),
                       {input(column_grad), weight, {}},
                       {g.batch, g.image_channels, g.image_height, g.image_width}, bias, copies);
}

void backward_weight(const ConvGeometry& g, const Tensor& image, const Tensor& column_grad,
                     float* weight_grad, float* bias_grad, ConvPrecision precision,
                     ConvCopies* copies) {
  if (bias_grad == nullptr) {
    run(plan_for(Pass::backward_weight, g, precision),
        {input(image), input(column_grad), weight_grad}, copies);
  } else {
    run(plan_for(Pass::backward_weight_bias, g, precision),
        {input(image), input(column_grad), weight_grad, bias_grad}, copies);
  }
}

}  // namespace onednn
}  // namespace vqgrasp::kernels
