// The autodiff tape: recording nodes and walking them backwards.
#include "vqgrasp/core/autograd.hpp"

#include <unordered_map>
#include <unordered_set>

#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::autograd {
namespace {
thread_local bool g_grad_enabled = true;

void accumulate(std::shared_ptr<TensorImpl>& slot, const Tensor& grad) {
  if (slot == nullptr)
    slot = grad.clone().impl();
  else
    add_(Tensor(slot), grad);
}

// Nodes reachable from `root`, each after every node that consumes its output. The order owns
// them, so that nodes can let go of their inputs while the pass runs.
std::vector<std::shared_ptr<Node>> reverse_topological(const std::shared_ptr<Node>& root) {
  std::vector<std::shared_ptr<Node>> order;
  std::unordered_set<Node*> visited;
  std::vector<std::pair<std::shared_ptr<Node>, std::size_t>> stack{{root, 0}};
  visited.insert(root.get());
  while (!stack.empty()) {
    auto& [node, next_input] = stack.back();
    if (next_input < node->inputs.size()) {
      const auto& input = node->inputs[next_input++];
      if (input && input->grad_fn && visited.insert(input->grad_fn.get()).second)
        stack.emplace_back(input->grad_fn, 0);
    } else {
      order.push_back(std::move(node));
      stack.pop_back();
    }
  }
  return {order.rbegin(), order.rend()};
}
}  // namespace

bool grad_enabled() {
  return g_grad_enabled;
}

NoGradGuard::NoGradGuard() : previous_(g_grad_enabled) {
  g_grad_enabled = false;
}
NoGradGuard::~NoGradGuard() {
  g_grad_enabled = previous_;
}

bool any_requires_grad(const std::vector<Tensor>& inputs) {
  if (!g_grad_enabled) return false;
  for (const Tensor& t : inputs)
    if (t.defined() && t.requires_grad()) return true;
  return false;
}

Tensor record(Tensor output, std::string op, const std::vector<Tensor>& inputs,
              BackwardFn backward) {
  if (!any_requires_grad(inputs)) return output;
  auto node = std::make_shared<Node>();
  node->op = std::move(op);
  node->part = profiler::current_part();
  for (const Tensor& t : inputs) node->inputs.push_back(t.defined() ? t.impl() : nullptr);
  node->backward = std::move(backward);
  output.impl()->grad_fn = std::move(node);
  output.impl()->requires_grad = true;
  return output;
}

void run_backward(const Tensor& root, const Tensor& grad_root) {
  if (!root.requires_grad())
    throw Error("backward: the tensor does not require grad (no tracked op produced it)");
  if (grad_root.shape() != root.shape())
    throw ShapeError("backward: gradient shape " + shape_string(grad_root.shape()) +
                     " differs from the tensor's " + shape_string(root.shape()));
  NoGradGuard no_grad;
  if (root.is_leaf()) {
    accumulate(root.impl()->grad, grad_root);
    return;
  }
  std::unordered_map<Node*, Tensor> pending;
  const std::shared_ptr<Node>& root_node = root.impl()->grad_fn;
  pending[root_node.get()] = grad_root;
  for (std::shared_ptr<Node>& owned : reverse_topological(root_node)) {
    Node* node = owned.get();
    auto found = pending.find(node);
    if (found == pending.end()) continue;
    const Tensor grad_output = std::move(found->second);
    pending.erase(found);
    if (node->walked)
      throw Error("backward: op '" + node->op +
                  "' was already walked by an earlier backward, which freed what it saved; run "
                  "the forward again");
    if (!node->backward) throw Error("backward: op '" + node->op + "' has no backward");
    std::vector<bool> needed;
    for (const auto& input : node->inputs) needed.push_back(input && input->requires_grad);
    std::vector<Tensor> grads;
    {
      const profiler::Part part(node->part, true);
      profiler::Scope scope(profiler::enabled() ? node->op + " backward" : std::string());
      grads = node->backward(grad_output, needed);
    }
    for (std::size_t i = 0; i < node->inputs.size(); ++i) {
      if (!needed[i]) continue;
      TensorImpl& input = *node->inputs[i];
      if (i >= grads.size() || !grads[i].defined())
        throw Error("backward of op '" + node->op + "' gave no gradient for input " +
                    std::to_string(i));
      if (grads[i].shape() != input.shape)
        throw ShapeError("backward of op '" + node->op + "': gradient of input " +
                         std::to_string(i) + " has shape " + shape_string(grads[i].shape()) +
                         ", the input " + shape_string(input.shape));
      if (input.grad_fn) {
        Tensor& slot = pending[input.grad_fn.get()];
        if (!slot.defined())
          slot = grads[i];
        else
          slot = add(slot, grads[i]);
      } else {
        accumulate(input.grad, grads[i]);
      }
    }
    node->walked = true;
    node->backward = nullptr;
    node->inputs.clear();
    owned.reset();
  }
}

}  // namespace vqgrasp::autograd
