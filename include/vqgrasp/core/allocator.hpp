// The allocator of tensor storage. Two things make training fast that std::allocator does not:
// elements are left uninitialised (every op writes its whole output, so zeroing first is a wasted
// pass over memory), and large blocks are cached for reuse instead of being returned to the
// system, because a training step allocates the same sizes every time and a fresh block from the
// system costs a page fault per 4 KiB on first touch (tens of milliseconds for one activation).
#pragma once

#include <cstddef>
#include <new>

namespace vqgrasp {

namespace detail {
/// A block of at least `bytes`, 64-byte aligned; from the cache when one of that size is free.
void* allocate_storage(std::size_t bytes);
/// Returns a block to the cache (large blocks, up to a total cap) or to the system.
void free_storage(void* block, std::size_t bytes) noexcept;
}  // namespace detail

/// Bytes of freed blocks the cache currently holds.
std::size_t cached_storage_bytes();
/// Gives every cached block back to the system.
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
