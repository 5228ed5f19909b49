// What the pipeline harnesses share: a reader that turns fuzz bytes into sizes, strides,
// parameters and pixels (running out of bytes reads zeros), images in buffers of exactly the
// size their views cover (so AddressSanitizer sees any read past a view), the executors, and
// the checks every result must pass. A violated check calls fuzz_fail(), which aborts: libFuzzer
// (and the replay program) report it like any crash.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

namespace fuzz {

[[noreturn]] inline void fail(const char* what, int line) {
  std::fprintf(stderr, "fuzz check failed (line %d): %s\n", line, what);
  std::abort();
}
#define FUZZ_CHECK(condition) ((condition) ? (void)0 : ::fuzz::fail(#condition, __LINE__))

// FUZZ_VERBOSE=1 in the environment: one line per input with what became of it.
inline void note(const char* what, const tristereo::status& s) {
  static const bool verbose = std::getenv("FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  %s: %s\n", what, s.message());
}

class input {
 public:
  input(const std::uint8_t* data, std::size_t size) noexcept : p_(data), n_(size) {}

  std::uint8_t byte() noexcept {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }
  std::uint32_t u32() noexcept {
    return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::uint64_t u64() noexcept {
    return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32);
  }
  bool flag() noexcept { return (byte() & 1) != 0; }
  // an integer in [lo, hi]
  int range(int lo, int hi) noexcept {
    const std::uint32_t span = static_cast<std::uint32_t>(hi - lo) + 1;
    return lo + static_cast<int>(u16() % span);
  }
  // one of the given values, or (last choice) any bit pattern
  float any_float(std::initializer_list<float> specials) noexcept {
    const int k = range(0, static_cast<int>(specials.size()));
    if (k < static_cast<int>(specials.size())) return specials.begin()[k];
    const std::uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  // a fraction in [lo, hi), or a special value
  float fraction(float lo, float hi) noexcept {
    return lo + (hi - lo) * static_cast<float>(u16()) / 65536.0f;
  }
  std::size_t left() const noexcept { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

inline constexpr float nan = std::numeric_limits<float>::quiet_NaN();
inline constexpr float inf = std::numeric_limits<float>::infinity();

// splitmix64, for pixels that need more bytes than the input has
class rng {
 public:
  explicit rng(std::uint64_t seed) noexcept : s_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t s_;
};

// An image whose buffer holds exactly (h - 1) * stride + w elements: the last row ends where
// the buffer does. Views with a bad stride or size, or no data, are made on purpose.
template <class T>
struct buffer_image {
  std::unique_ptr<T[]> data;
  std::size_t size = 0;
  tristereo::image_view<T> view{};
  bool valid = false;  // a view compute() must accept (non-empty, stride >= width)

  void make(int w, int h, std::ptrdiff_t stride, bool null_data) {
    valid = !null_data && w > 0 && h > 0 && stride >= w;
    size = w > 0 && h > 0 ? static_cast<std::size_t>(h - 1) *
                                    static_cast<std::size_t>(stride > w ? stride : w) +
                                static_cast<std::size_t>(w)
                          : 1;
    data.reset(new T[size]);
    std::memset(data.get(), 0, size * sizeof(T));
    view = tristereo::image_view<T>(null_data ? nullptr : data.get(), w, h, stride);
  }
  tristereo::image_view<const T> cview() const { return view; }
};

// The stride of an image of width w: usually a valid one; sometimes too small, zero or negative.
inline std::ptrdiff_t pick_stride(input& in, int w) {
  switch (in.byte() % 32) {
    case 0:
    case 1:
    case 2:
    case 3:
      return w + 1 + in.range(0, 70);
    case 4:
      return w + 64;
    case 5:
      return w - 1;  // invalid
    case 6:
      return 0;  // invalid unless w <= 0
    case 7:
      return -w;  // invalid
    default:
      return w;
  }
}

// Pixels: a pattern chosen by the input, or the input's own bytes.
template <class T>
void fill_pixels(input& in, buffer_image<T>& img, unsigned max_value) {
  const auto& v = img.view;
  if (img.view.width <= 0 || img.view.height <= 0 || img.view.stride < img.view.width) return;
  T* base = img.data.get();
  const int mode = in.byte() % 6;
  rng r(in.u64());
  const unsigned constant = in.u16() % (max_value + 1);
  for (int y = 0; y < v.height; ++y) {
    T* row = base + static_cast<std::ptrdiff_t>(y) * v.stride;
    for (int x = 0; x < v.width; ++x) {
      unsigned value;
      switch (mode) {
        case 0:
          value = constant;
          break;
        case 1:
          value = static_cast<unsigned>(r.next() % (max_value + 1));
          break;
        case 2:
          value = (x + y) % 2 ? max_value : 0;
          break;  // checkerboard: every census bit differs
        case 3:
          value = static_cast<unsigned>((x * 37 + y * 91 + (x * x * y) % 61) % (max_value + 1));
          break;
        case 4:
          value = static_cast<unsigned>(r.next() % 4) * max_value / 3;
          break;  // few levels: many ties
        default:
          value = in.left() > 0 ? in.byte() : static_cast<unsigned>(r.next() % (max_value + 1));
          break;
      }
      row[x] = static_cast<T>(value);
    }
  }
}

// A partner image: the base shifted by a few pixels (so there is something to match), or new
// pixels.
template <class T>
void fill_partner(input& in, buffer_image<T>& img, const buffer_image<T>& base, unsigned max_value,
                  bool vertical) {
  const auto& v = img.view;
  const auto& b = base.view;
  if (!img.valid || !base.valid || in.byte() % 3 == 0 || v.width != b.width ||
      v.height != b.height) {
    fill_pixels(in, img, max_value);
    return;
  }
  const int shift = in.range(0, 12);
  T* out = img.data.get();
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const int sx = vertical ? x : (x + shift < v.width ? x + shift : v.width - 1);
      const int sy = vertical ? (y - shift >= 0 ? y - shift : 0) : y;
      out[static_cast<std::ptrdiff_t>(y) * v.stride + x] =
          base.data[static_cast<std::ptrdiff_t>(sy) * b.stride + sx];
    }
}

// An image of about the matcher's size: usually the same, sometimes another.
template <class T>
void make_image(input& in, buffer_image<T>& img, int w, int h) {
  int iw = w, ih = h;
  if (in.byte() % 48 == 0) {
    iw = w + in.range(-2, 2);
    ih = h + in.range(-2, 2);
  }
  const bool null_data = in.byte() % 96 == 0;
  img.make(iw, ih, pick_stride(in, iw), null_data);
}

// census_bits: the census window's bits; levels: the pyramid levels of the matcher.
inline tristereo::matcher_parameters make_parameters(input& in, int width, int paths,
                                                     int census_bits, int levels) {
  tristereo::matcher_parameters p;
  // level weights: usually ones whose sum fits a byte, sometimes any
  if (in.byte() % 2) {
    const int most = 255 / census_bits;  // the largest sum of the used weights
    int left = most - (levels - 1);
    for (int l = 0; l < 3; ++l) {
      const int w = l < levels ? in.range(1, left > 1 ? left : 1) : in.range(0, 9);
      p.level_weights[l] = static_cast<std::uint8_t>(w);
      if (l < levels) left -= w - 1;
    }
  }
  if (in.byte() % 16 == 0)
    for (auto& w : p.level_weights) w = in.byte();
  const int max_level_cost = [&] {
    int sum = 0;
    for (int l = 0; l < levels; ++l) sum += p.level_weights[l];
    return sum * census_bits;
  }();
  switch (in.byte() % 16) {
    case 0:
      p.disparities = in.range(-2, width + 2);
      break;
    case 1:
      p.disparities = width;
      break;
    case 2:
      p.disparities = in.range(1, 4);
      break;
    default:
      p.disparities = in.range(1, width > 48 ? 48 : (width > 1 ? width : 1));
      break;
  }
  switch (in.byte() % 12) {
    case 0:  // anything
      p.penalties.p1 = in.u16();
      p.penalties.p2 = in.u16();
      break;
    case 1: {  // the overflow bound of configure(), give or take
      const int bound = 0xFFFF / paths - max_level_cost;
      p.penalties.p1 = static_cast<std::uint16_t>(in.range(0, 30));
      const int p2 = bound + in.range(-3, 1);
      p.penalties.p2 = static_cast<std::uint16_t>(p2 < 0 ? 0 : p2);
      break;
    }
    case 2: {  // the byte-path edge: max cost + P2 around 255
      p.penalties.p1 = static_cast<std::uint16_t>(in.range(0, 8));
      const int p2 = 255 - max_level_cost + in.range(-3, 3);
      p.penalties.p2 = static_cast<std::uint16_t>(p2 < 0 ? 0 : p2);
      break;
    }
    default:
      p.penalties.p1 = static_cast<std::uint16_t>(in.range(0, 60));
      p.penalties.p2 = static_cast<std::uint16_t>(p.penalties.p1 + in.range(-2, 400));
      break;
  }
  p.penalties.adaptive_scale =
      in.byte() % 4 == 0 ? in.u16() : static_cast<std::uint16_t>(in.range(0, 64));
  switch (in.byte() % 8) {
    case 0:
      p.uniqueness = in.any_float({0.0f, 0.05f, 0.3f, 0.999f, 1.0f, -0.1f, nan, inf, 1e-30f});
      break;
    case 1:
    case 2:
      p.uniqueness = in.fraction(0.0f, 0.5f);
      break;
    default:
      p.uniqueness = 0.0f;
      break;
  }
  p.lr_tolerance = in.range(-2, 4);
  p.subpixel = in.byte() % 4 != 0;
  p.upsample.disparity = static_cast<tristereo::disparity_interpolation>(in.byte() % 3);
  p.upsample.spatial = static_cast<tristereo::spatial_interpolation>(in.byte() % 3);
  p.weighting = static_cast<tristereo::trinocular_weighting>(in.byte() % 3);
  p.vertical_ratio = in.byte() % 2 ? 1.0f
                                   : in.any_float({1.0f, 0.5f, 1.5f, 2.0f, 0.125f, 8.0f, 0.1f, 9.0f,
                                                   0.7f, nan, inf, 0.0f, -1.0f});
  p.weight_regularization = in.byte() % 8 == 0 ? in.u16() : 256;
  p.max_threads = in.byte() % 16 == 0 ? in.range(-2, 70) : in.range(1, 4);
  p.exact_sums = in.byte() % 4 == 0;
  return p;
}

// The executors a compute() runs on; results must not depend on them.
inline tristereo::thread_pool& pool(int threads) {
  static tristereo::thread_pool two(2), four(4);
  return threads <= 2 ? two : four;
}

// Every output pixel of a dense matcher: +inf, or a disparity in [-0.5, N - 0.5] (the
// sub-pixel fit moves at most half a pixel; without it, integers in [0, N)).
inline void check_disparities(tristereo::image_view<const float> out, int n, bool subpixel) {
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const float d = out(x, y);
      if (d == inf) continue;
      FUZZ_CHECK(std::isfinite(d));
      FUZZ_CHECK(d >= -0.5f && d <= static_cast<float>(n) - 0.5f);
      if (!subpixel) FUZZ_CHECK(d == std::floor(d) && d >= 0.0f && d < static_cast<float>(n));
    }
}

// The fixed-point output agrees with the float one.
inline void check_fixed(tristereo::image_view<const float> f,
                        tristereo::image_view<const std::int16_t> q) {
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const float d = f(x, y);
      const std::int16_t want = std::isfinite(d) ? static_cast<std::int16_t>(std::lround(d * 16.0f))
                                                 : tristereo::invalid_fixed_disparity;
      FUZZ_CHECK(q(x, y) == want);
    }
}

template <class T>
bool same_pixels(tristereo::image_view<const T> a, tristereo::image_view<const T> b) {
  if (a.width != b.width || a.height != b.height) return false;
  for (int y = 0; y < a.height; ++y)
    if (std::memcmp(a.row(y), b.row(y), sizeof(T) * static_cast<std::size_t>(a.width)) != 0)
      return false;
  return true;
}

// Whether compute() must accept these images (given a matcher of size w x h that was built).
template <class T>
bool fits(const buffer_image<T>& img, int w, int h) {
  return img.valid && img.view.width == w && img.view.height == h;
}

// Memory for the caller-memory constructors: exactly `bytes` from a 64-byte boundary (so a
// write past them is a heap overflow), or shifted off the boundary on purpose.
struct block {
  struct release {
    void operator()(std::byte* p) const noexcept { ::operator delete (p, std::align_val_t{64}); }
  };
  std::unique_ptr<std::byte, release> storage;
  std::byte* data = nullptr;
  void make(std::size_t bytes, std::size_t misalign) {
    const std::size_t total = bytes + misalign > 0 ? bytes + misalign : 1;
    storage.reset(static_cast<std::byte*>(::operator new (total, std::align_val_t{64})));
    data = storage.get() + misalign;
  }
};

}  // namespace fuzz
