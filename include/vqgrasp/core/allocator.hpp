// The allocator of tensor storage. Two things make training fast that std::allocator does not:
// elements are left uninitialised (every op writes its whole output, so zeroing first is a wasted
// pass over memory), and large blocks are cached for reuse instead of being returned to the
// system, because a training step allocates the same sizes every time and a fresh block from the
// system costs a page fault per 4 KiB on first touch (tens of milliseconds for one activation).
// A freed block serves any later request it fits (the rest split off, free neighbours merged),
// so the cache holds little beyond the most the tensors ever needed at once.
#pragma once

#include <cstddef>
#include <new>

namespace vqgrasp {

namespace detail {
/// A block of at least `bytes`, 64-byte aligned; from the cache when a free block fits.
void* allocate_storage(std::size_t bytes);
/// Returns a block to the cache (large blocks, up to a total cap) or to the system.
void free_storage(void* block, std::size_t bytes) noexcept;
}  // namespace detail

/// Bytes the cache currently holds free.
std::size_t cached_storage_bytes();

/// Bytes of the large blocks (those the cache takes, 64 KiB and up: every activation and
/// gradient of a real input), counted since the program started or the last reset of the peaks.
struct StorageStatistics {
  std::size_t live_bytes = 0;       ///< in tensors now
  std::size_t peak_live_bytes = 0;  ///< the most ever in tensors at once
  std::size_t cached_bytes = 0;     ///< freed and kept for reuse now
  std::size_t peak_held_bytes = 0;  ///< the most ever in tensors or the cache at once
};
StorageStatistics storage_statistics();
/// Sets the peaks to the present figures.
void reset_peak_storage_statistics();
/// Gives back to the system every chunk of the cache that holds no tensor's storage.
void release_cached_storage();

/// std::allocator-compatible; default construction leaves elements uninitialised.
template <typename T>
struct StorageAllocator {
  using value_type = T;
  StorageAllocator() = default;
  template <typename U>
  StorageAllocator(const StorageAllocator<U>&) {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) { return static_cast<T*>(detail::allocate_storage(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { detail::free_storage(p, n * sizeof(T)); }

  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zeroing
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
  }

  template <typename U>
  bool operator==(const StorageAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const StorageAllocator<U>&) const {
    return false;
  }
};

}  // namespace vqgrasp
