// A minimal embedding: a textured plane at disparity 6, matched in a static block of memory.
#include <cmath>
#include <cstdio>

#include <tristereo/tristereo.hpp>

namespace {
constexpr int width = 96, height = 48, shift = 6;
alignas(64) std::byte memory[1 << 21];
std::uint8_t left[height][width], right[height][width];
float disparity[height][width];
}  // namespace

int main() {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      auto texture = [&](int u) {
        return static_cast<std::uint8_t>((u * 37 + y * 91 + (u * u * y) % 61) % 251);
      };
      left[y][x] = texture(x);
      right[y][x] = texture(x + shift);
    }
  tristereo::matcher_parameters p;
  p.disparities = 16;
  const std::size_t need = tristereo::binocular<>::required_bytes(width, height, p);
  if (need > sizeof memory) return std::printf("needs %zu bytes\n", need), 1;
  tristereo::binocular<> matcher(width, height, p, memory, sizeof memory);
  if (!matcher.state()) return std::printf("%s\n", matcher.state().message()), 1;
  const tristereo::status s =
      matcher.compute(tristereo::image_view<const std::uint8_t>(&left[0][0], width, height),
                      tristereo::image_view<const std::uint8_t>(&right[0][0], width, height),
                      tristereo::image_view<float>(&disparity[0][0], width, height));
  if (!s) return std::printf("%s\n", s.message()), 1;
  int right_answers = 0;
  for (int y = 5; y < height - 5; ++y)
    for (int x = 20; x < width - 5; ++x) right_answers += std::fabs(disparity[y][x] - shift) < 0.5f;
  std::printf("consumer: %d of %d pixels at disparity %d\n", right_answers,
              (height - 10) * (width - 25), shift);
  return right_answers > (height - 10) * (width - 25) * 9 / 10 ? 0 : 1;
}
