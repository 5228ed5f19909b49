// compute() makes no heap allocation after construction (issue 9), on the serial executor and
// on a tristereo::thread_pool: this program replaces the global operator new and delete (every
// form) with counting ones, and counts, on every thread, only while a compute() runs.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0}, deallocations{0};

// (not inlined into the operators: GCC would then see free() on the result of operator new and
// warn, -Wmismatched-new-delete)
__attribute__((noinline)) void* allocate(std::size_t size, std::size_t alignment) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else {
    size = (size + alignment - 1) / alignment * alignment;
    p = std::aligned_alloc(alignment, size);
  }
  return p;
}
__attribute__((noinline)) void release(void* p) noexcept {
  if (p == nullptr) return;
  if (counting.load(std::memory_order_relaxed))
    deallocations.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}
}  // namespace

// The replaceable allocation functions ([new.delete]): plain, array, nothrow and aligned.
void* operator new(std::size_t n) {
  if (void* p = allocate(n, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n, 0)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = allocate(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = allocate(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}

using namespace tristereo;

namespace {

constexpr int width = 96, height = 64;

struct images {
  image<std::uint8_t> base{width, height}, right{width, height}, top{width, height};
  image<std::uint16_t> raw{width, height};
  image<float> out{width, height};
  image<std::int16_t> fixed{width, height};
  images() {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        auto texture = [](int u, int v) {
          return static_cast<std::uint8_t>((u * 37 + v * 91 + (u * u * v) % 61) % 251);
        };
        base(x, y) = texture(x, y);
        right(x, y) = texture(x + 6, y);
        top(x, y) = texture(x, y > 6 ? y - 6 : 0);
        raw(x, y) = static_cast<std::uint16_t>(base(x, y) * 15 + (x % 2) * 200);  // a 12-bit mosaic
      }
  }
};

// Allocations (and releases) made by the calls of f.
template <class F>
long heap_calls(F&& f) {
  allocations = 0;
  deallocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load() + deallocations.load();
}

matcher_parameters parameters() {
  matcher_parameters p;
  p.disparities = 24;
  p.lr_tolerance = 1;
  p.uniqueness = 0.05f;
  p.speckle_size = 20;  // and the speckle filter (in the polarized pipeline after its fill)
  return p;
}

template <class M, class Executor>
void check_binocular(images& im, Executor& executor) {
  M m(width, height, parameters());
  REQUIRE(m.state().ok());
  status s, t;
  const long calls = heap_calls([&] {
    s = m.compute(im.base.view(), im.right.view(), im.out.view(), executor);
    t = m.compute(im.base.view(), im.right.view(), im.fixed.view(), executor);
  });
  REQUIRE(s.ok());
  REQUIRE(t.ok());
  CHECK(calls == 0);
  // a failing compute() does not allocate either
  CHECK(heap_calls([&] {
          s = m.compute(im.base.view(), image_view<const std::uint8_t>{}, im.out.view(), executor);
        }) == 0);
  CHECK(s.code() == errc::empty_image);
}

template <class M, class Executor>
void check_trinocular(images& im, Executor& executor, float ratio) {
  matcher_parameters p = parameters();
  p.vertical_ratio = ratio;
  M m(width, height, p);
  REQUIRE(m.state().ok());
  status s, t;
  const long calls = heap_calls([&] {
    s = m.compute(im.base.view(), im.right.view(), im.top.view(), im.out.view(), executor);
    t = m.compute(im.base.view(), im.right.view(), im.top.view(), im.fixed.view(), executor);
  });
  REQUIRE(s.ok());
  REQUIRE(t.ok());
  CHECK(calls == 0);
}

template <class Dense, class Executor>
void check_polarized(images& im, Executor& executor) {
  polarized_parameters p;
  p.matcher = parameters();
  p.specular.min_area = 16;
  polarized<Dense> m(width, height, p);
  REQUIRE(m.state().ok());
  status s;
  const long calls = heap_calls([&] {
    if constexpr (Dense::cameras == 3)
      s = m.compute(im.raw.view(), im.right.view(), im.top.view(), im.out.view(), executor);
    else
      s = m.compute(im.raw.view(), im.right.view(), im.out.view(), executor);
  });
  REQUIRE(s.ok());
  CHECK(calls == 0);
}

template <class Executor>
void check_all(Executor& executor) {
  images im;
  check_binocular<binocular<census_9x7, sgm<8>, levels<1>>>(im, executor);
  check_binocular<binocular<census_5x5, sgm<4>, levels<3>>>(im, executor);
  check_binocular<binocular<census_7x7, sgm<8>, levels<2>>>(im, executor);
  check_trinocular<trinocular<census_9x7, sgm<8>, levels<1>>>(im, executor, 1.0f);
  check_trinocular<trinocular<census_7x7, sgm<4>, levels<3>>>(im, executor, 1.5f);
  check_polarized<binocular<census_9x7, sgm<8>, levels<1>>>(im, executor);
  check_polarized<trinocular<census_9x7, sgm<8>, levels<2>>>(im, executor);
}

}  // namespace

TEST_CASE("the counting operator new sees allocations", "[memory]") {
  // the test of the test: a std::vector inside the counted region is seen
  CHECK(heap_calls([] { std::vector<int> v(10); }) == 2);
  CHECK(heap_calls([] { aligned_buffer b(100); }) == 2);
}

TEST_CASE("compute() makes no heap allocation on the serial executor", "[memory]") {
  serial_executor serial;
  check_all(serial);
}

TEST_CASE("the speckle filter stage makes no heap allocation in compute()", "[memory]") {
  images im;
  speckle_filter f(width, height, {20, 1.0f});
  REQUIRE(f.state().ok());
  status s, t;
  CHECK(heap_calls([&] {
          s = f.compute(im.out.view());
          t = f.compute(im.fixed.view());
        }) == 0);
  CHECK(s.ok());
  CHECK(t.ok());
}

TEST_CASE("compute() makes no heap allocation on a thread pool", "[memory][threads]") {
  for (int threads : {2, 4}) {
    thread_pool pool(threads);  // its threads start here, outside the counted calls
    check_all(pool);
  }
}
