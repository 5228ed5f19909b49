// libFuzzer harness: tristereo::io::read_pgm on any bytes: an image whose size the file covers
// and a max value in [1, 65535], or a status.
#include <tristereo/io/pgm.hpp>

#include "fuzz_common.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::temporary_file file("fuzz_pgm");
  if (!file.write(data, size)) return 0;
  tristereo::image<std::uint16_t> img;
  int max_value = -1;
  const tristereo::status s = tristereo::io::read_pgm(file.path(), img, max_value);
  FUZZ_CHECK(s.message() != nullptr);
  if (!s) return 0;
  FUZZ_CHECK(img.width() > 0 && img.height() > 0);
  FUZZ_CHECK(max_value >= 1 && max_value <= 65535);
  const std::size_t bytes = max_value > 255 ? 2 : 1;
  FUZZ_CHECK(static_cast<std::size_t>(img.width()) * static_cast<std::size_t>(img.height()) *
                 bytes <=
             size);
  if (bytes == 1)
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) FUZZ_CHECK(img(x, y) <= 255);
  return 0;
}
