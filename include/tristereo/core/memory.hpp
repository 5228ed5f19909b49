// Aligned allocation without exceptions, and the arithmetic of padded layouts.
#pragma once

#include "config.hpp"

#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>

TRISTEREO_NAMESPACE_BEGIN

// Every buffer the library allocates starts on a cache line and is padded to one, so that a
// full vector of the widest arch (64 bytes, AVX-512) may be loaded at any row's end.
inline constexpr std::size_t cache_line = 64;

constexpr std::size_t round_up(std::size_t n, std::size_t m) noexcept { return (n + m - 1) / m * m; }

// An owning, aligned, move-only block of bytes. Allocation failure leaves it empty.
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
    data_ = static_cast<std::byte*>(
        ::operator new(rounded, std::align_val_t{cache_line}, std::nothrow));
    if (data_ == nullptr) return false;
    size_ = rounded;
    return true;
  }
  void release() noexcept {
    if (data_ != nullptr) ::operator delete(data_, std::align_val_t{cache_line});
    data_ = nullptr;
    size_ = 0;
  }

  std::byte* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return data_ == nullptr; }

 private:
  std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

TRISTEREO_NAMESPACE_END
