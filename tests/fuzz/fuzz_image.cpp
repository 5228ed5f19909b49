// libFuzzer harness: the tool's image reader (tristereo::tool::load_image and load_grey8 in
// examples/tool/image_io.cpp, over stb_image) on any bytes. Each either reads an image or
// reports a status; load_grey8 reads what load_image reads, at the same size. Inputs whose
// header claims more than 4 million pixels (but no more than the reader's own limit) are
// skipped, so that runs stay fast; the tool's tests cover such files.
#include <stb/stb_image.h>

#include "fuzz_common.hpp"
#include "fuzz_file.hpp"
#include "image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(data, static_cast<int>(size), &w, &h, &channels) != 0) {
    const long long pixels = static_cast<long long>(w) * h;
    if (pixels > (1LL << 22) && pixels <= (1LL << 28)) return 0;
  }
  static const fuzz::temporary_file file("fuzz_image");
  if (!file.write(data, size)) return 0;
  tristereo::tool::decoded d;
  const tristereo::status s = tristereo::tool::load_image(file.path(), d);
  FUZZ_CHECK(s.message() != nullptr);
  tristereo::image<std::uint8_t> grey;
  const tristereo::status g = tristereo::tool::load_grey8(file.path(), grey);
  FUZZ_CHECK(g.ok() == s.ok());
  if (!s) return 0;
  FUZZ_CHECK(d.grey.width() > 0 && d.grey.height() > 0);
  FUZZ_CHECK(d.bits == 8 || d.bits == 16);
  FUZZ_CHECK(d.significant_bits >= 0 && d.significant_bits <= d.bits);
  FUZZ_CHECK(grey.width() == d.grey.width() && grey.height() == d.grey.height());
  return 0;
}
