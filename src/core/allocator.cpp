// The storage block cache: large blocks are cut from chunks taken from the system and, once
// freed, serve any later request they fit (best fit, the rest split off, free neighbours merged),
// so a training step's activations and gradients of many sizes share one pool; under a mutex,
// with a cap on what is kept free.
#include "vqgrasp/core/allocator.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <utility>

#if defined(__SANITIZE_ADDRESS__)
#define VQG_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VQG_ADDRESS_SANITIZER 1
#endif
#endif
#ifdef VQG_ADDRESS_SANITIZER
#include <sanitizer/asan_interface.h>
#endif

namespace vqgrasp {
namespace {
constexpr std::size_t kAlignment = 64;
constexpr std::size_t kSmallestCached = 64 * 1024;       // below this malloc is fast enough
constexpr std::size_t kSmallestChunk = 2 << 20;          // smaller blocks share chunks this big
constexpr std::size_t kCacheCap = std::size_t(4) << 30;  // at most 4 GiB kept free for reuse

// Under AddressSanitizer the free parts of chunks are poisoned, so a use after free is caught
// although the memory stays with the cache.
void mark_free(char* address, std::size_t size) {
#ifdef VQG_ADDRESS_SANITIZER
  ASAN_POISON_MEMORY_REGION(address, size);
#else
  (void)address, (void)size;
#endif
}
void mark_in_use(char* address, std::size_t size) {
#ifdef VQG_ADDRESS_SANITIZER
  ASAN_UNPOISON_MEMORY_REGION(address, size);
#else
  (void)address, (void)size;
#endif
}

struct Block {
  std::size_t size;
  char* chunk;  // the base of the chunk it was cut from
  bool free;
};

struct Cache {
  std::mutex mutex;
  std::map<char*, Block> blocks;                        // every block of every chunk, by address
  std::set<std::pair<std::size_t, char*>> free_blocks;  // by size, then address
  std::map<char*, std::size_t> chunks;                  // base -> size
  std::size_t bytes = 0;                                // free in chunks
  std::size_t chunk_bytes = 0;                          // of all chunks: in use or free
  std::size_t peak_live_bytes = 0;
  std::size_t peak_held_bytes = 0;

  std::size_t live_bytes() const { return chunk_bytes - bytes; }
  void update_peaks() {
    peak_live_bytes = std::max(peak_live_bytes, live_bytes());
    peak_held_bytes = std::max(peak_held_bytes, chunk_bytes);
  }
  void add_free(char* address, std::size_t size) {
    free_blocks.emplace(size, address);
    bytes += size;
  }
  void remove_free(char* address, std::size_t size) {
    free_blocks.erase({size, address});
    bytes -= size;
  }
  // Hands back `base`'s chunk when its one block is free.
  void release_if_free(char* base) {
    const auto block = blocks.find(base);
    const std::size_t size = chunks.at(base);
    if (!block->second.free || block->second.size != size) return;
    remove_free(base, size);
    blocks.erase(block);
    chunks.erase(base);
    chunk_bytes -= size;
    mark_in_use(base, size);
    std::free(base);
  }
};

Cache& cache() {
  static Cache* instance = new Cache();  // never destroyed: tensors may outlive static objects
  return *instance;
}

std::size_t rounded(std::size_t bytes) {
  return (bytes + kAlignment - 1) / kAlignment * kAlignment;
}

// A block of `size` (a multiple of kAlignment) from the smallest free block it fits, or from a
// new chunk. Called under the mutex.
char* take_block(Cache& c, std::size_t size) {
  const auto fit = c.free_blocks.lower_bound({size, nullptr});
  char* address = nullptr;
  if (fit != c.free_blocks.end()) {
    address = fit->second;
    Block& block = c.blocks.at(address);
    c.remove_free(address, block.size);
    if (block.size - size >= kSmallestCached) {  // the rest stays free
      c.blocks.emplace(address + size, Block{block.size - size, block.chunk, true});
      c.add_free(address + size, block.size - size);
      block.size = size;
    }
    block.free = false;
    mark_in_use(address, block.size);
  } else {
    const std::size_t chunk_size = std::max(size, kSmallestChunk);
    address = static_cast<char*>(std::aligned_alloc(kAlignment, chunk_size));
    if (address == nullptr) throw std::bad_alloc();
    c.chunks.emplace(address, chunk_size);
    c.chunk_bytes += chunk_size;
    c.blocks.emplace(address, Block{size, address, false});
    if (chunk_size > size) {
      c.blocks.emplace(address + size, Block{chunk_size - size, address, true});
      c.add_free(address + size, chunk_size - size);
      mark_free(address + size, chunk_size - size);
    }
  }
  c.update_peaks();
  return address;
}

// Frees the block at `address`, merged with its free neighbours in the same chunk. Called under
// the mutex.
void give_back(Cache& c, char* address) {
  auto it = c.blocks.find(address);
  it->second.free = true;
  mark_free(address, it->second.size);
  const auto next = std::next(it);
  if (next != c.blocks.end() && next->second.free && next->second.chunk == it->second.chunk) {
    c.remove_free(next->first, next->second.size);
    it->second.size += next->second.size;
    c.blocks.erase(next);
  }
  if (it != c.blocks.begin()) {
    const auto previous = std::prev(it);
    if (previous->second.free && previous->second.chunk == it->second.chunk) {
      c.remove_free(previous->first, previous->second.size);
      previous->second.size += it->second.size;
      c.blocks.erase(it);
      it = previous;
    }
  }
  c.add_free(it->first, it->second.size);
  if (c.bytes > kCacheCap) c.release_if_free(it->second.chunk);
}
}  // namespace

namespace detail {
void* allocate_storage(std::size_t bytes) {
  const std::size_t size = rounded(bytes == 0 ? 1 : bytes);
  if (size >= kSmallestCached) {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    return take_block(c, size);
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
    give_back(c, static_cast<char*>(block));
    return;
  }
  std::free(block);
}
}  // namespace detail

std::size_t cached_storage_bytes() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.bytes;
}

StorageStatistics storage_statistics() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return {c.live_bytes(), c.peak_live_bytes, c.bytes, c.peak_held_bytes};
}

void reset_peak_storage_statistics() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.peak_live_bytes = c.live_bytes();
  c.peak_held_bytes = c.chunk_bytes;
}

void release_cached_storage() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  for (auto it = c.chunks.begin(); it != c.chunks.end();) {
    char* base = (it++)->first;  // the next one first: releasing erases this one
    c.release_if_free(base);
  }
}

}  // namespace vqgrasp
