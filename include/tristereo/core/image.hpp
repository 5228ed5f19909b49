// image_view: a non-owning 2-D view (data, width, height, stride in elements).
// image: an owning image whose rows start on a cache line and are padded to one.
#pragma once

#include "config.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "memory.hpp"
#include "status.hpp"

TRISTEREO_NAMESPACE_BEGIN

template <class T>
struct image_view {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  // elements between the starts of two rows

  constexpr image_view() noexcept = default;
  constexpr image_view(T* data_, int width_, int height_, std::ptrdiff_t stride_) noexcept
      : data(data_), width(width_), height(height_), stride(stride_) {}
  constexpr image_view(T* data_, int width_, int height_) noexcept
      : image_view(data_, width_, height_, width_) {}
  // A view of T converts to a view of const T.
  template <class U, class = std::enable_if_t<std::is_same<const U, T>::value>>
  constexpr image_view(const image_view<U>& other) noexcept
      : data(other.data), width(other.width), height(other.height), stride(other.stride) {}

  T* row(int y) const noexcept { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  T& operator()(int x, int y) const noexcept { return row(y)[x]; }
  bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
  bool same_size(int w, int h) const noexcept { return width == w && height == h; }
  template <class U>
  bool same_size(const image_view<U>& other) const noexcept {
    return width == other.width && height == other.height;
  }
};

// The checks every stage entry point makes on a view it is given.
template <class T>
status check_view(const image_view<T>& view, const char* what_empty,
                  const char* what_stride) noexcept {
  if (view.empty()) return {errc::empty_image, what_empty};
  if (view.stride < view.width) return {errc::bad_stride, what_stride};
  return {};
}

// Rows padded to a whole cache line plus one spare line: a full vector load starting at
// any pixel of a row stays inside the row's allocation.
template <class T>
constexpr std::ptrdiff_t padded_stride(int width) noexcept {
  static_assert(cache_line % sizeof(T) == 0, "element size must divide a cache line");
  return static_cast<std::ptrdiff_t>(
             round_up(static_cast<std::size_t>(width) * sizeof(T), cache_line) + cache_line) /
         static_cast<std::ptrdiff_t>(sizeof(T));
}

template <class T>
class image {
  static_assert(std::is_trivially_copyable<T>::value, "image holds plain pixels");

 public:
  image() noexcept = default;
  image(int width, int height) noexcept { (void)resize(width, height); }
  image(const image&) = delete;
  image& operator=(const image&) = delete;
  image(image&&) noexcept = default;
  image& operator=(image&&) noexcept = default;

  // Allocates zeroed, padded rows. Fails (and holds nothing) on a bad size or no memory.
  status resize(int width, int height) noexcept {
    buffer_.release();
    width_ = height_ = 0;
    stride_ = 0;
    if (width <= 0 || height <= 0) return {errc::empty_image, "image size must be positive"};
    const std::ptrdiff_t stride = padded_stride<T>(width);
    const std::size_t bytes =
        static_cast<std::size_t>(stride) * static_cast<std::size_t>(height) * sizeof(T);
    if (!buffer_.reset(bytes)) return {errc::out_of_memory, "cannot allocate image"};
    width_ = width;
    height_ = height;
    stride_ = stride;
    return {};
  }

  image_view<T> view() noexcept { return {data(), width_, height_, stride_}; }
  image_view<const T> view() const noexcept { return {data(), width_, height_, stride_}; }
  operator image_view<T>() noexcept { return view(); }
  operator image_view<const T>() const noexcept { return view(); }

  T* data() noexcept { return reinterpret_cast<T*>(buffer_.data()); }
  const T* data() const noexcept { return reinterpret_cast<const T*>(buffer_.data()); }
  T* row(int y) noexcept { return data() + static_cast<std::ptrdiff_t>(y) * stride_; }
  const T* row(int y) const noexcept { return data() + static_cast<std::ptrdiff_t>(y) * stride_; }
  T& operator()(int x, int y) noexcept { return row(y)[x]; }
  const T& operator()(int x, int y) const noexcept { return row(y)[x]; }

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  std::ptrdiff_t stride() const noexcept { return stride_; }
  bool empty() const noexcept { return buffer_.empty(); }

 private:
  aligned_buffer buffer_;
  int width_ = 0;
  int height_ = 0;
  std::ptrdiff_t stride_ = 0;
};

TRISTEREO_NAMESPACE_END
