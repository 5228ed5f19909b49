// Image files for the tool, tests and benchmarks: PNG, PGM, PPM (binary), 8 or 16 bit, colour
// converted to grey. Output PNGs are written whole or not at all.
#pragma once

#include <cstdint>
#include <string>

#include <tristereo/core/image.hpp>
#include <tristereo/core/status.hpp>

namespace tristereo {
namespace tool {

// A decoded image with its sample depth (8 or 16) and channel count.
struct decoded {
  image<std::uint16_t> grey;  // luma, in the file's own range
  int bits = 8;               // 8 or 16
  int significant_bits = 8;   // bit length of the largest sample
};

// Reads any supported file into grey samples. The status message is static; the caller adds the
// path.
status load_image(const std::string& path, decoded& out);

// Reads a file as 8-bit grey for matching. 16-bit samples are shifted down so that the largest
// sample keeps its top 8 bits (census only needs the order of intensities).
status load_grey8(const std::string& path, image<std::uint8_t>& out);
// That rule for samples in memory (the Python module's uint16 arrays): bits, the bit length of
// the largest sample.
status grey8_of(image_view<const std::uint16_t> samples, int bits, image<std::uint8_t>& out);
// The bit length of the largest sample.
int significant_bits(image_view<const std::uint16_t> samples);

// PNG files: 8-bit grey (channels = 1) or RGB (channels = 3), and 16-bit grey. The encoders
// return the file's bytes (empty on failure); the save functions write them atomically.
std::string encode_png(const std::uint8_t* pixels, int width, int height, int channels);
std::string encode_png16(image_view<const std::uint16_t> img);
status save_png(const std::string& path, const std::uint8_t* pixels, int width, int height,
                int channels);
status save_png16(const std::string& path, image_view<const std::uint16_t> img);

// Disparity to colour: the Turbo colour map over [min_disparity, max_disparity], started at a
// clearly visible dark blue (Turbo's own near-black low end is cut off) so that pure black means
// only invalid
// (+inf).
void colourise(image_view<const float> disparity, float min_disparity, float max_disparity,
               std::uint8_t* rgb);

// The rows colour_legend draws under a colourised image.
constexpr int legend_rows = 30;
// A legend for colourise over [min_disparity, max_disparity]: a colour bar the image's width,
// ticks, and the numbers (both ends and round steps between) in a built-in 3x5 bitmap font, white
// on black. rgb: width x legend_rows pixels, 3 bytes each.
void colour_legend(int width, int min_disparity, int max_disparity, std::uint8_t* rgb);

}  // namespace tool
}  // namespace tristereo
