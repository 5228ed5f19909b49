// libFuzzer harness: the tool's image reader (tristereo::tool::load_image and load_grey8 in
// examples/tool/image_io.cpp, over stb_image) on any bytes. Each either reads an image or
// reports a status; load_grey8 reads what load_image reads, at the same size. PNG files whose
// header claims more than 4 million pixels (but no more than the reader's own limit) are skipped,
// so that runs stay fast (a small file can inflate to that); the tool's tests cover such files.
#include "fuzz_common.hpp"
#include "fuzz_file.hpp"
#include "image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;
  if (size >= 24 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0 &&
      std::memcmp(data + 12, "IHDR", 4) == 0) {
    auto be32 = [&](std::size_t at) {
      return static_cast<unsigned long long>(data[at]) << 24 |
             static_cast<unsigned long long>(data[at + 1]) << 16 |
             static_cast<unsigned long long>(data[at + 2]) << 8 | data[at + 3];
    };
    const unsigned long long pixels = be32(16) * be32(20);
    if (pixels > (1ull << 22) && pixels <= (1ull << 28)) return 0;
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
