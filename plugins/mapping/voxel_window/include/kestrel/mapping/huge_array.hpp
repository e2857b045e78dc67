#pragma once
// A fixed-size array of trivially copyable cells backed, where the kernel
// allows, by 2 MiB pages. The ray tracer touches the local map's ~40 MiB of
// cells at random: with 4 KiB pages nearly every fresh voxel also costs a TLB
// miss, with huge pages almost none do.
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace kestrel {
namespace mapping {

template <class T>
class HugeArray {
  static_assert(std::is_trivially_copyable<T>::value, "cells are copied as bytes");

 public:
  static constexpr size_t kHugePage = size_t(2) << 20;

  /// n cells, value-initialised, plus at least 64 readable bytes past the last
  /// (for vector loads that read a few bytes beyond the cell they want).
  explicit HugeArray(size_t n) : size_(n) {
    const size_t bytes = (n * sizeof(T) + 64 + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, bytes);
    if (!p) throw std::bad_alloc();
    // Advice only: without transparent huge pages this is a plain allocation.
    madvise(p, bytes, MADV_HUGEPAGE);
    data_.reset(static_cast<T*>(p));
    bytes_ = bytes;
    for (size_t i = 0; i < n; ++i) new (&data_[i]) T();
    std::memset(reinterpret_cast<char*>(p) + n * sizeof(T), 0, bytes - n * sizeof(T));
  }

  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  size_t size() const { return size_; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  /// Bytes reserved (rounded up to whole huge pages).
  size_t bytes() const { return bytes_; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> data_;
  size_t size_ = 0;
  size_t bytes_ = 0;
};

}  // namespace mapping
}  // namespace kestrel
