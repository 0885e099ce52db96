// The storage block cache: exact-size free lists of large blocks, under a mutex, with a cap.
#include "vqgrasp/core/allocator.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

namespace vqgrasp {
namespace {
constexpr std::size_t kAlignment = 64;
constexpr std::size_t kSmallestCached = 64 * 1024;       // below this malloc is fast enough
constexpr std::size_t kCacheCap = std::size_t(4) << 30;  // at most 4 GiB kept for reuse

struct Cache {
  std::mutex mutex;
  std::multimap<std::size_t, void*> free_blocks;
  std::size_t bytes = 0;
  ~Cache() {
    for (auto& [size, block] : free_blocks) std::free(block);
  }
};

Cache& cache() {
  static Cache* instance = new Cache();  // never destroyed: tensors may outlive static objects
  return *instance;
}

std::size_t rounded(std::size_t bytes) {
  return (bytes + kAlignment - 1) / kAlignment * kAlignment;
}
}  // namespace

namespace detail {
void* allocate_storage(std::size_t bytes) {
  const std::size_t size = rounded(bytes == 0 ? 1 : bytes);
  if (size >= kSmallestCached) {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    auto it = c.free_blocks.find(size);
    if (it != c.free_blocks.end()) {
      void* block = it->second;
      c.free_blocks.erase(it);
      c.bytes -= size;
      return block;
    }
  }
  void* block = std::aligned_alloc(kAlignment, size);
  if (block == nullptr) throw std::bad_alloc();
  return block;
}

void free_storage(void* block, std::size_t bytes) noexcept {
  if (block == nullptr) return;
  const std::size_t size = rounded(bytes == 0 ? 1 : bytes);
  if (size >= kSmallestCached) {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.bytes + size <= kCacheCap) {
      c.free_blocks.emplace(size, block);
      c.bytes += size;
      return;
    }
  }
  std::free(block);
}
}  // namespace detail

std::size_t cached_storage_bytes() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.bytes;
}

void release_cached_storage() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  for (auto& [size, block] : c.free_blocks) std::free(block);
  c.free_blocks.clear();
  c.bytes = 0;
}

}  // namespace vqgrasp
