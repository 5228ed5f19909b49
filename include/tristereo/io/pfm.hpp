// Portable Float Map (the Middlebury format): "Pf\n<width> <height>\n<scale>\n", then float32
// rows from the bottom row up; a negative scale means little-endian. tristereo writes
// little-endian with scale -1 and +inf for invalid pixels, as DESIGN.md specifies.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../core/image.hpp"
#include "file.hpp"

TRISTEREO_NAMESPACE_BEGIN
namespace io {

namespace detail {
inline bool host_little_endian() noexcept {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}
// Parses an unsigned decimal after optional whitespace; advances pos.
inline bool parse_int(const std::string& s, std::size_t& pos, long& value) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\n' || s[pos] == '\r'))
    ++pos;
  if (pos >= s.size() || s[pos] < '0' || s[pos] > '9') return false;
  value = 0;
  while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
    value = value * 10 + (s[pos] - '0');
    if (value > (1L << 20)) return false;
    ++pos;
  }
  return true;
}
}  // namespace detail

// The bytes of a PFM file holding img.
inline std::string encode_pfm(image_view<const float> img) {
  std::string out =
      "Pf\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n-1\n";
  const std::size_t header = out.size();
  const std::size_t row_bytes = static_cast<std::size_t>(img.width) * 4;
  out.resize(header + row_bytes * static_cast<std::size_t>(img.height));
  const bool swap = !detail::host_little_endian();
  for (int y = img.height - 1, i = 0; y >= 0; --y, ++i) {
    char* row = &out[header + row_bytes * static_cast<std::size_t>(i)];
    std::memcpy(row, img.row(y), row_bytes);
    if (swap)
      for (std::size_t b = 0; b < row_bytes; b += 4) {
        std::swap(row[b], row[b + 3]);
        std::swap(row[b + 1], row[b + 2]);
      }
  }
  return out;
}

inline status write_pfm(const std::string& path, image_view<const float> img) {
  if (img.empty()) return {errc::empty_image, "cannot write an empty PFM"};
  return write_file(path, encode_pfm(img));
}

// Reads a grey PFM ("Pf"); a colour one ("PF") keeps its first channel.
inline status read_pfm(const std::string& path, image<float>& out) {
  std::string s;
  if (status st = read_file(path, s); !st) return st;
  if (s.size() < 2 || s[0] != 'P' || (s[1] != 'f' && s[1] != 'F'))
    return {errc::bad_format, "not a PFM file"};
  const int channels = s[1] == 'F' ? 3 : 1;
  std::size_t pos = 2;
  long w = 0, h = 0;
  if (!detail::parse_int(s, pos, w) || !detail::parse_int(s, pos, h) || w <= 0 || h <= 0)
    return {errc::bad_format, "bad PFM size"};
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\n' || s[pos] == '\r' || s[pos] == '\t'))
    ++pos;
  const std::size_t scale_start = pos;
  while (pos < s.size() && s[pos] != '\n') ++pos;
  if (pos >= s.size()) return {errc::bad_format, "truncated PFM header"};
  const double scale = std::strtod(s.substr(scale_start, pos - scale_start).c_str(), nullptr);
  if (scale == 0.0) return {errc::bad_format, "bad PFM scale"};
  ++pos;  // the single whitespace byte after the scale
  const std::size_t need =
      static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4u * channels;
  if (s.size() - pos < need) return {errc::bad_format, "truncated PFM data"};
  if (status st = out.resize(static_cast<int>(w), static_cast<int>(h)); !st) return st;
  const bool swap = (scale < 0) != detail::host_little_endian();
  for (long y = 0; y < h; ++y) {
    const char* src = s.data() + pos + static_cast<std::size_t>((h - 1 - y) * w * channels) * 4u;
    float* dst = out.row(static_cast<int>(y));
    for (long x = 0; x < w; ++x) {
      char b[4];
      std::memcpy(b, src + x * channels * 4, 4);
      if (swap) {
        std::swap(b[0], b[3]);
        std::swap(b[1], b[2]);
      }
      std::memcpy(&dst[x], b, 4);
    }
  }
  return {};
}

}  // namespace io
TRISTEREO_NAMESPACE_END
