// The raw mosaic of a micropolarizer camera (polarization.hpp, which documents the method): its
// filter pattern and bit depth, the two demosaicing modes and their output sizes, and the
// checks every demosaicing runs first.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <type_traits>

#include "../core/image.hpp"
#include "../core/status.hpp"

TRISTEREO_NAMESPACE_BEGIN

// The four polarizer angles in degrees, at (x % 2, y % 2) = (0, 0), (1, 0), (0, 1), (1, 1).
struct mosaic_pattern {
  int angles[4] = {90, 45, 135, 0};
};

struct mosaic_format {
  mosaic_pattern pattern;
  int bits = 12;  // significant bits per sample, 8..16 (8 for uint8 samples)
};

enum class demosaic_mode : std::uint8_t {
  bilinear,    // full resolution, every pixel gets all four intensities
  superpixel,  // half resolution, one pixel per 2x2 superpixel
};

constexpr int demosaiced_width(int raw_width, demosaic_mode mode) noexcept {
  return mode == demosaic_mode::superpixel ? raw_width / 2 : raw_width;
}
constexpr int demosaiced_height(int raw_height, demosaic_mode mode) noexcept {
  return mode == demosaic_mode::superpixel ? raw_height / 2 : raw_height;
}

// Checks a demosaic mode (errc::bad_parameter): a value outside the enumeration would size the
// outputs as one mode and fill them as the other.
inline status check_demosaic_mode(demosaic_mode mode) noexcept {
  if (mode != demosaic_mode::bilinear && mode != demosaic_mode::superpixel)
    return {errc::bad_parameter, "polarization: demosaic mode must be bilinear or superpixel"};
  return {};
}

// Checks a pattern and bit depth (errc::bad_parameter).
inline status check_mosaic_format(const mosaic_format& format) noexcept {
  bool seen[4] = {false, false, false, false};
  for (int a : format.pattern.angles) {
    if (a != 0 && a != 45 && a != 90 && a != 135)
      return {errc::bad_parameter, "polarization: pattern angles must be 0, 45, 90 or 135 degrees"};
    if (seen[a / 45])
      return {errc::bad_parameter, "polarization: pattern must hold each of 0, 45, 90, 135 once"};
    seen[a / 45] = true;
  }
  if (format.bits < 8 || format.bits > 16)
    return {errc::bad_parameter, "polarization: significant bits must be 8 to 16"};
  return {};
}

// Checks a raw mosaic against its format: view, even size, and every sample below 2^bits.
template <class T>
inline status check_mosaic(image_view<const T> raw, const mosaic_format& format) noexcept {
  static_assert(std::is_same<T, std::uint8_t>::value || std::is_same<T, std::uint16_t>::value,
                "mosaic samples are uint8 or uint16");
  if (status s = check_mosaic_format(format); !s) return s;
  if (std::is_same<T, std::uint8_t>::value && format.bits != 8)
    return {errc::bad_parameter,
            "polarization: an 8-bit mosaic has bits = 8 (widen it to uint16 otherwise)"};
  if (status s = check_view(raw, "polarization: empty mosaic",
                            "polarization: mosaic stride smaller than width");
      !s)
    return s;
  if (raw.width % 2 != 0 || raw.height % 2 != 0)
    return {errc::bad_format,
            "polarization: mosaic width and height must be even (whole 2x2 superpixels)"};
  if (format.bits < 16 && sizeof(T) > 1) {
    // OR of every sample: one pass the compiler vectorises, before anything is written
    unsigned all = 0;
    for (int y = 0; y < raw.height; ++y) {
      const T* r = raw.row(y);
      T m = 0;
      for (int x = 0; x < raw.width; ++x) m = static_cast<T>(m | r[x]);
      all |= m;
    }
    if ((all >> format.bits) != 0)
      return {errc::bad_format, "polarization: a sample exceeds the mosaic's bit depth"};
  }
  return {};
}

TRISTEREO_NAMESPACE_END
