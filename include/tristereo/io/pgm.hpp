// Binary PGM ("P5"), 8- or 16-bit (16-bit samples are big-endian, as Netpbm specifies).
// Dependency-free, for embedders; the command-line tool reads PNG and friends through stb.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <string>

#include "../core/image.hpp"
#include "file.hpp"
#include "pfm.hpp"

TRISTEREO_NAMESPACE_BEGIN
namespace io {

namespace detail {
inline bool skip_pnm_space(const std::string& s, std::size_t& pos) {
  for (;;) {
    while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\n' || s[pos] == '\r'))
      ++pos;
    if (pos < s.size() && s[pos] == '#') {
      while (pos < s.size() && s[pos] != '\n') ++pos;
      continue;
    }
    return pos < s.size();
  }
}
}  // namespace detail

// Reads an 8-bit or 16-bit P5 file into 16-bit samples; max_value receives the header's maxval.
inline status read_pgm(const std::string& path, image<std::uint16_t>& out, int& max_value) {
  std::string s;
  if (status st = read_file(path, s); !st) return st;
  if (s.size() < 2 || s[0] != 'P' || s[1] != '5')
    return {errc::bad_format, "not a binary PGM (P5) file"};
  std::size_t pos = 2;
  long v[3];
  for (long& e : v)
    if (!detail::skip_pnm_space(s, pos) || !detail::parse_int(s, pos, e))
      return {errc::bad_format, "bad PGM header"};
  if (v[0] <= 0 || v[1] <= 0 || v[2] <= 0 || v[2] > 65535)
    return {errc::bad_format, "bad PGM header"};
  ++pos;
  const int bytes = v[2] > 255 ? 2 : 1;
  const std::size_t need = static_cast<std::size_t>(v[0]) * static_cast<std::size_t>(v[1]) * bytes;
  if (pos > s.size() || s.size() - pos < need) return {errc::bad_format, "truncated PGM data"};
  if (status st = out.resize(static_cast<int>(v[0]), static_cast<int>(v[1])); !st) return st;
  const auto* p = reinterpret_cast<const unsigned char*>(s.data() + pos);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x, p += bytes)
      out(x, y) = static_cast<std::uint16_t>(bytes == 2 ? (p[0] << 8) | p[1] : p[0]);
  max_value = static_cast<int>(v[2]);
  return {};
}

inline status write_pgm(const std::string& path, image_view<const std::uint8_t> img) {
  if (img.empty()) return {errc::empty_image, "cannot write an empty PGM"};
  std::string bytes =
      "P5\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n255\n";
  for (int y = 0; y < img.height; ++y)
    bytes.append(reinterpret_cast<const char*>(img.row(y)), static_cast<std::size_t>(img.width));
  return write_file(path, bytes);
}

}  // namespace io
TRISTEREO_NAMESPACE_END
