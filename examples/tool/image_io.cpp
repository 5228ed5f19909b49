#include "image_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <tristereo/io/file.hpp>

#define STB_IMAGE_IMPLEMENTATION
// Only the formats the tool documents: stb 2.27's other decoders are a needless risk on
// untrusted files (fuzz_image: an 18-byte GIF that claims 11521 x 17486 pixels made the GIF
// decoder allocate and clear 1.8 GB before it found the file was short).
#define STBI_ONLY_PNG
#define STBI_ONLY_PNM
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace tristereo {
namespace tool {

namespace {
// Checks made before stb_image 2.27 (Debian 12) sees a file; each found by tests/fuzz/fuzz_image.
//  - PGM/PPM: stb reads the header's three numbers into an int with no overflow check (a long
//    digit string is undefined behaviour), then allocates width x height x channels before it
//    reads a sample. A number past INT_MAX, or a header claiming more samples than the file
//    holds, is refused here. Same syntax as stb: after "P5" or "P6", whitespace and '#'
//    comments (to the end of the line) between the numbers.
//  - PNG: stb grows its buffer to a chunk's claimed length before it reads the chunk (a 160-byte
//    file made it allocate 2 GB); a chunk longer than the rest of the file is refused here.
enum class precheck { fine, overflow, too_large, truncated };

// The most pixels the tool reads (stb 2.27 refuses some larger images only after the header scan
// of every format has run, which leaves "unknown image type" as its reason).
constexpr long long max_pixels = 1LL << 28;

precheck check_pnm(const unsigned char* p, std::size_t n) {
  if (n < 2 || p[0] != 'P' || (p[1] != '5' && p[1] != '6')) return precheck::fine;
  auto space = [](unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
  };
  std::size_t i = 2;
  long long number[3] = {0, 0, 0};
  for (long long& value : number) {
    for (;;) {
      while (i < n && space(p[i])) ++i;
      if (i >= n || p[i] != '#') break;
      while (i < n && p[i] != '\n' && p[i] != '\r') ++i;
    }
    for (; i < n && p[i] >= '0' && p[i] <= '9'; ++i)
      if ((value = value * 10 + (p[i] - '0')) > 0x7fffffff) return precheck::overflow;
  }
  const long long channels = p[1] == '6' ? 3 : 1, bytes = number[2] > 255 ? 2 : 1;
  // (a product of two numbers below 2^31 and 6 fits 64 bits)
  if (number[0] * number[1] > max_pixels) return precheck::too_large;
  if (number[0] > 0 && number[1] > 0 &&
      number[0] * number[1] > static_cast<long long>(n) / (channels * bytes))
    return precheck::truncated;
  return precheck::fine;
}

precheck check_png(const unsigned char* p, std::size_t n) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (n < 8 || std::memcmp(p, signature, 8) != 0) return precheck::fine;
  for (std::size_t i = 8; i + 8 <= n;) {  // length, type, data, CRC
    const std::size_t length = static_cast<std::size_t>(p[i]) << 24 |
                               static_cast<std::size_t>(p[i + 1]) << 16 |
                               static_cast<std::size_t>(p[i + 2]) << 8 | p[i + 3];
    if (length > n - i - 8) return precheck::truncated;
    if (std::memcmp(p + i + 4, "IHDR", 4) == 0 && length >= 8) {
      auto be32 = [&](std::size_t at) {
        return static_cast<long long>(p[at]) << 24 | static_cast<long long>(p[at + 1]) << 16 |
               static_cast<long long>(p[at + 2]) << 8 | p[at + 3];
      };
      const long long w = be32(i + 8), h = be32(i + 12);  // each below 2^32: test them first
      if (w > max_pixels || h > max_pixels || w * h > max_pixels) return precheck::too_large;
    }
    if (std::memcmp(p + i + 4, "IEND", 4) == 0) break;
    i += 12 + length;
  }
  return precheck::fine;
}
}  // namespace

status load_image(const std::string& path, decoded& out) {
  std::string bytes;
  if (status s = io::read_file(path, bytes); !s) return s;
  if (bytes.size() > 0x7fffffff)
    return {errc::bad_format, "image file too large"};  // stb takes an int size
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  const precheck pnm = check_pnm(data, bytes.size()), png = check_png(data, bytes.size());
  if (pnm == precheck::overflow) return {errc::bad_format, "PGM/PPM header number out of range"};
  if (pnm == precheck::too_large || png == precheck::too_large)
    return {errc::bad_format, "image too large"};
  if (pnm == precheck::truncated || png == precheck::truncated)
    return {errc::bad_format, "corrupt or truncated image"};
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels))
    return {errc::bad_format, "not a readable image (PNG, PGM, PPM)"};
  if (w <= 0 || h <= 0) return {errc::empty_image, "image has no pixels"};
  if (static_cast<long long>(w) * h > max_pixels) return {errc::bad_format, "image too large"};
  const bool sixteen = stbi_is_16_bit_from_memory(data, size) != 0;
  int got = 0;
  std::vector<std::uint16_t> samples;
  if (sixteen) {
    stbi_us* p = stbi_load_16_from_memory(data, size, &w, &h, &got, 0);
    if (p == nullptr) return {errc::bad_format, "corrupt or truncated image"};
    samples.assign(p, p + static_cast<std::size_t>(w) * h * got);
    stbi_image_free(p);
  } else {
    stbi_uc* p = stbi_load_from_memory(data, size, &w, &h, &got, 0);
    if (p == nullptr) return {errc::bad_format, "corrupt or truncated image"};
    samples.assign(p, p + static_cast<std::size_t>(w) * h * got);
    stbi_image_free(p);
  }
  if (status s = out.grey.resize(w, h); !s) return s;
  out.bits = sixteen ? 16 : 8;
  const std::uint16_t* s = samples.data();
  for (int y = 0; y < h; ++y) {
    std::uint16_t* row = out.grey.row(y);
    for (int x = 0; x < w; ++x, s += got) {
      unsigned v;
      if (got >= 3)  // ITU-R BT.601 luma
        v = (77u * s[0] + 150u * s[1] + 29u * s[2] + 128u) >> 8;
      else
        v = s[0];  // grey, or grey + alpha
      row[x] = static_cast<std::uint16_t>(v);
    }
  }
  out.significant_bits = significant_bits(out.grey.view());
  return {};
}

status grey8_of(image_view<const std::uint16_t> samples, int bits, image<std::uint8_t>& out) {
  const int shift = bits <= 8 ? 0 : bits - 8;
  if (status s = out.resize(samples.width, samples.height); !s) return s;
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      out(x, y) = static_cast<std::uint8_t>(samples(x, y) >> shift);
  return {};
}

int significant_bits(image_view<const std::uint16_t> samples) {
  unsigned largest = 0;
  for (int y = 0; y < samples.height; ++y)
    for (int x = 0; x < samples.width; ++x) largest = std::max<unsigned>(largest, samples(x, y));
  int bits = 0;
  while ((largest >> bits) != 0) ++bits;
  return bits;
}

status load_grey8(const std::string& path, image<std::uint8_t>& out) {
  decoded d;
  if (status s = load_image(path, d); !s) return s;
  return grey8_of(d.grey.view(), d.significant_bits, out);
}

namespace {
void append(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<std::size_t>(size));
}
}  // namespace

std::string encode_png(const std::uint8_t* pixels, int width, int height, int channels) {
  std::string bytes;
  if (!stbi_write_png_to_func(append, &bytes, width, height, channels, pixels, width * channels))
    bytes.clear();
  return bytes;
}

status save_png(const std::string& path, const std::uint8_t* pixels, int width, int height,
                int channels) {
  const std::string bytes = encode_png(pixels, width, height, channels);
  if (bytes.empty()) return {errc::io_error, "cannot encode PNG"};
  return io::write_file(path, bytes);
}

status save_png16(const std::string& path, image_view<const std::uint16_t> img) {
  const std::string bytes = encode_png16(img);
  if (bytes.empty()) return {errc::io_error, "cannot encode PNG"};
  return io::write_file(path, bytes);
}

std::string encode_png16(image_view<const std::uint16_t> img) {
  // stb writes 8-bit PNG only; 16-bit grey PNG is written here: stored (uncompressed) deflate.
  std::string raw;
  raw.reserve(static_cast<std::size_t>(img.height) * (1 + 2 * img.width));
  for (int y = 0; y < img.height; ++y) {
    raw.push_back('\0');  // filter: none
    for (int x = 0; x < img.width; ++x) {
      raw.push_back(static_cast<char>(img(x, y) >> 8));
      raw.push_back(static_cast<char>(img(x, y) & 0xff));
    }
  }
  int zlen = 0;
  unsigned char* z = stbi_zlib_compress(reinterpret_cast<unsigned char*>(&raw[0]),
                                        static_cast<int>(raw.size()), &zlen, 6);
  if (z == nullptr) return std::string();
  auto be32 = [](std::string& s, std::uint32_t v) {
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  auto crc = [](const std::string& s, std::size_t from) {
    std::uint32_t c = 0xffffffffu;
    for (std::size_t i = from; i < s.size(); ++i) {
      c ^= static_cast<unsigned char>(s[i]);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
  };
  auto chunk = [&](std::string& out, const char* type, const std::string& data) {
    be32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.append(type, 4);
    out += data;
    be32(out, crc(out, start));
  };
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  be32(ihdr, static_cast<std::uint32_t>(img.width));
  be32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr +=
      std::string("\x10\x00\x00\x00\x00", 5);  // 16 bit, grey, deflate, no filter set, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", std::string(reinterpret_cast<char*>(z), static_cast<std::size_t>(zlen)));
  STBIW_FREE(z);
  chunk(png, "IEND", std::string());
  return png;
}

namespace {

// Google's Turbo colour map, as a polynomial fit (A. Mikhailov, 2019), from t = 0.05: below that
// it is nearly black, which would read as invalid.
void turbo(double t, std::uint8_t* c) {
  t = 0.05 + 0.95 * (t < 0 ? 0 : (t > 1 ? 1 : t));
  const double r =
      0.13572138 +
      t * (4.61539260 +
           t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g =
      0.09140261 +
      t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b =
      0.10667330 +
      t * (12.64194608 +
           t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto q = [](double v) {
    return static_cast<std::uint8_t>(std::lround((v < 0 ? 0 : (v > 1 ? 1 : v)) * 255.0));
  };
  c[0] = q(r);
  c[1] = q(g);
  c[2] = q(b);
}

// Digits 0-9 and a minus sign in a 3x5 font: one row per entry, bit 2 the left column.
constexpr std::uint8_t digits[11][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7},
                                        {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7},
                                        {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7},
                                        {7, 5, 7, 1, 7}, {0, 0, 7, 0, 0}};
constexpr int font_scale = 2;  // each font pixel is 2x2 image pixels
constexpr int glyph_width = 3 * font_scale, glyph_gap = font_scale;
constexpr int bar_top = 2, bar_rows = 12, tick_rows = 3,
              text_top = bar_top + bar_rows + tick_rows + 2;
static_assert(text_top + 5 * font_scale + 1 <= legend_rows, "the legend's text must fit its rows");

int text_width(const std::string& text) {
  return static_cast<int>(text.size()) * (glyph_width + glyph_gap) - glyph_gap;
}

void draw_text(const std::string& text, int left, int width, std::uint8_t* rgb) {
  for (std::size_t i = 0; i < text.size(); ++i)
    for (int row = 0; row < 5 * font_scale; ++row)
      for (int col = 0; col < glyph_width; ++col) {
        const int x = left + static_cast<int>(i) * (glyph_width + glyph_gap) + col;
        if (x < 0 || x >= width ||
            !(digits[text[i] == '-' ? 10 : text[i] - '0'][row / font_scale] &
              (4 >> (col / font_scale))))
          continue;
        std::uint8_t* c = rgb + 3 * (static_cast<std::size_t>(text_top + row) * width + x);
        c[0] = c[1] = c[2] = 255;
      }
}

}  // namespace

void colourise(image_view<const float> disparity, float min_disparity, float max_disparity,
               std::uint8_t* rgb) {
  const float span = max_disparity - min_disparity;
  const float scale = span > 0 ? 1.0f / span : 1.0f;
  for (int y = 0; y < disparity.height; ++y)
    for (int x = 0; x < disparity.width; ++x) {
      std::uint8_t* c = rgb + 3 * (static_cast<std::size_t>(y) * disparity.width + x);
      const float d = disparity(x, y);
      if (!std::isfinite(d)) {
        c[0] = c[1] = c[2] = 0;
      } else {
        turbo((d - min_disparity) * scale, c);
      }
    }
}

void colour_legend(int width, int min_disparity, int max_disparity, std::uint8_t* rgb) {
  std::fill(rgb, rgb + static_cast<std::size_t>(width) * legend_rows * 3, std::uint8_t{0});
  if (width < 1) return;
  const double span = std::max(1, max_disparity - min_disparity);
  auto x_of = [&](double d) {
    return width == 1 ? 0 : static_cast<int>(std::lround((d - min_disparity) / span * (width - 1)));
  };
  for (int x = 0; x < width; ++x) {
    std::uint8_t c[3];
    turbo(width == 1 ? 0.0 : static_cast<double>(x) / (width - 1), c);
    for (int y = bar_top; y < bar_top + bar_rows; ++y)
      std::copy(c, c + 3, rgb + 3 * (static_cast<std::size_t>(y) * width + x));
  }
  // A labelled tick at both ends, and at the multiples of a round step (1, 2 or 5 times a power
  // of ten) between them far enough apart for their numbers.
  const int label_room = std::max(text_width(std::to_string(max_disparity)),
                                  text_width(std::to_string(min_disparity))) +
                         3 * glyph_width;
  int step = 1;
  for (int k = 0; step < span && step * static_cast<double>(width) / span < label_room; ++k)
    step = k % 3 == 1 ? step * 5 / 2 : step * 2;  // 1, 2, 5, 10, 20, 50, ...
  std::vector<int> ticks = {min_disparity};
  // the first multiple of step above the start (floor division: the start may be negative)
  const int start = min_disparity >= 0 ? min_disparity / step : -((-min_disparity) / step);
  for (int d = (start + 1) * step; d < max_disparity; d += step)
    if (x_of(d) - x_of(min_disparity) >= label_room && x_of(max_disparity) - x_of(d) >= label_room)
      ticks.push_back(d);
  if (max_disparity > min_disparity) ticks.push_back(max_disparity);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const int x = x_of(ticks[i]);
    for (int y = bar_top + bar_rows; y < bar_top + bar_rows + tick_rows; ++y) {
      std::uint8_t* c = rgb + 3 * (static_cast<std::size_t>(y) * width + x);
      c[0] = c[1] = c[2] = 255;
    }
    const std::string label = std::to_string(ticks[i]);
    // the first label starts at its tick, the last ends at it, the others are centred
    const int w = text_width(label);
    const int left = i == 0 ? x : (i + 1 == ticks.size() ? x - w + 1 : x - w / 2);
    draw_text(label, std::max(0, std::min(left, width - w)), width, rgb);
  }
}

}  // namespace tool
}  // namespace tristereo
