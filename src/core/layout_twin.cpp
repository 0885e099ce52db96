// The table of the tensors whose values a twin holds (layout_twin.hpp).
#include "layout_twin.hpp"

#include <atomic>
#include <mutex>
#include <unordered_map>

namespace vqgrasp::layout {
namespace {
struct Table {
  std::mutex mutex;
  std::unordered_map<const Storage*, std::shared_ptr<const Twin>> twins;
  std::atomic<std::size_t> size{0};  // twins.size(), read without the mutex
};

Table& table() {
  static Table* instance = new Table();  // never destroyed: storages may outlive static objects
  return *instance;
}

// Takes out the twin of a storage about to be freed (the deleter of a deferred tensor's storage).
void forget(const Storage* storage) {
  Table& t = table();
  std::shared_ptr<const Twin> dropped;  // freed after the mutex is let go
  const std::lock_guard<std::mutex> lock(t.mutex);
  const auto it = t.twins.find(storage);
  if (it == t.twins.end()) return;
  dropped = std::move(it->second);
  t.twins.erase(it);
  t.size.store(t.twins.size(), std::memory_order_release);
}
}  // namespace

Tensor deferred(const Shape& shape, std::shared_ptr<const Twin> twin) {
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = shape;
  impl->storage = std::shared_ptr<Storage>(new Storage(), [](Storage* storage) {
    forget(storage);
    delete storage;
  });
  Table& t = table();
  const std::lock_guard<std::mutex> lock(t.mutex);
  t.twins.emplace(impl->storage.get(), std::move(twin));
  t.size.store(t.twins.size(), std::memory_order_release);
  return Tensor(std::move(impl));
}

std::shared_ptr<const Twin> twin_of(const Tensor& x) {
  Table& t = table();
  if (!x.defined() || t.size.load(std::memory_order_acquire) == 0) return nullptr;
  const std::lock_guard<std::mutex> lock(t.mutex);
  const auto it = t.twins.find(x.impl()->storage.get());
  return it == t.twins.end() ? nullptr : it->second;
}

void materialise(const TensorImpl& impl) {
  Table& t = table();
  if (t.size.load(std::memory_order_acquire) == 0) return;
  std::shared_ptr<const Twin> written;  // freed after the mutex is let go
  const std::lock_guard<std::mutex> lock(t.mutex);
  const auto it = t.twins.find(impl.storage.get());
  if (it == t.twins.end()) return;
  impl.storage->resize(static_cast<std::size_t>(shape_numel(impl.shape)));
  it->second->write_plain(impl.storage->data());
  written = std::move(it->second);
  t.twins.erase(it);
  t.size.store(t.twins.size(), std::memory_order_release);
}

}  // namespace vqgrasp::layout
