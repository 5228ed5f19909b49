// libFuzzer harness: tristereo::io::read_pfm on any bytes. It either reads an image whose size
// the file's bytes cover, or reports a status; writing that image and reading it back gives the
// same pixels.
#include <cstring>

#include <tristereo/io/pfm.hpp>

#include "fuzz_common.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::temporary_file file("fuzz_pfm");
  if (!file.write(data, size)) return 0;
  tristereo::image<float> img;
  const tristereo::status s = tristereo::io::read_pfm(file.path(), img);
  FUZZ_CHECK(s.message() != nullptr);
  if (!s) {
    FUZZ_CHECK(img.empty() || s.code() != tristereo::errc::ok);
    return 0;
  }
  FUZZ_CHECK(img.width() > 0 && img.height() > 0);
  FUZZ_CHECK(static_cast<std::size_t>(img.width()) * static_cast<std::size_t>(img.height()) * 4 <=
             size);
  // a round trip keeps every bit (NaN payloads included)
  const std::string bytes = tristereo::io::encode_pfm(img.view());
  static const fuzz::temporary_file again("fuzz_pfm_again");
  if (!again.write(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())) return 0;
  tristereo::image<float> back;
  FUZZ_CHECK(tristereo::io::read_pfm(again.path(), back).ok());
  FUZZ_CHECK(fuzz::same_pixels<float>(img.view(), back.view()));
  return 0;
}
