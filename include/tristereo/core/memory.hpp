// Aligned allocation without exceptions, and the arithmetic of padded layouts.
#pragma once

#include "config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

TRISTEREO_NAMESPACE_BEGIN

// Every buffer the library allocates starts on a cache line and is padded to one, so that a
// full vector of the widest arch (64 bytes, AVX-512) may be loaded at any row's end.
inline constexpr std::size_t cache_line = 64;

constexpr std::size_t round_up(std::size_t n, std::size_t m) noexcept {
  return (n + m - 1) / m * m;
}

// Blocks of 4 MiB and more (a pipeline's workspace) start on a 2 MiB boundary and, on Linux, ask
// for transparent huge pages (madvise: the default THP mode). The sweeps stream S_f, tens of
// megabytes, out and back in: with 4 KiB pages that is a page walk every 4 KiB, and on a busy
// host the walks miss the caches (README, "Speed"). A hint: where the kernel says no, nothing
// else changes. Every block comes zeroed: for the huge ones that is also the touch that takes
// the page faults (and the kernel's zeroing of each 2 MiB page) here rather than in the first
// frame's compute().
inline constexpr std::size_t huge_page = std::size_t{2} << 20;
inline constexpr std::size_t huge_block = std::size_t{4} << 20;

// An owning, aligned, zeroed, move-only block of bytes. Allocation failure leaves it empty.
class aligned_buffer {
 public:
  aligned_buffer() noexcept = default;
  explicit aligned_buffer(std::size_t bytes) noexcept { reset(bytes); }
  aligned_buffer(const aligned_buffer&) = delete;
  aligned_buffer& operator=(const aligned_buffer&) = delete;
  aligned_buffer(aligned_buffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  aligned_buffer& operator=(aligned_buffer&& other) noexcept {
    if (this != &other) {
      release();
      data_ = std::exchange(other.data_, nullptr);
      size_ = std::exchange(other.size_, 0);
    }
    return *this;
  }
  ~aligned_buffer() { release(); }

  // Returns false (and holds nothing) when the allocation fails.
  bool reset(std::size_t bytes) noexcept {
    release();
    if (bytes == 0) return true;
    const std::size_t rounded = round_up(bytes, cache_line);
    const std::size_t align = alignment(rounded);
    const std::size_t allocated = round_up(rounded, align);
    data_ =
        static_cast<std::byte*>(::operator new (allocated, std::align_val_t{align}, std::nothrow));
    if (data_ == nullptr) return false;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (align == huge_page) (void)madvise(data_, allocated, MADV_HUGEPAGE);
#endif
    std::memset(data_, 0, allocated);
    size_ = rounded;
    return true;
  }
  void release() noexcept {
    if (data_ != nullptr) ::operator delete (data_, std::align_val_t{alignment(size_)});
    data_ = nullptr;
    size_ = 0;
  }

  std::byte* data() const noexcept {
    return data_;
  }
  std::size_t size() const noexcept {
    return size_;
  }
  bool empty() const noexcept {
    return data_ == nullptr;
  }

 private:
  std::byte* data_ = nullptr;
  std::size_t size_ = 0;

  static constexpr std::size_t alignment(std::size_t rounded) noexcept {
    return rounded >= huge_block ? huge_page : cache_line;
  }
};

TRISTEREO_NAMESPACE_END
