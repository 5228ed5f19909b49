// The dependency-free file helpers: PFM and PGM round trips, orientation, and bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <tristereo/io/pfm.hpp>
#include <tristereo/io/pgm.hpp>

using namespace tristereo;

namespace {
std::string temp_path(const std::string& name) {
  return std::string(TRISTEREO_TEST_BINARY_DIR) + "/io_" + name;
}
bool exists(const std::string& p) {
  std::ifstream f(p);
  return f.good();
}
void write_raw(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}
}  // namespace

TEST_CASE("PFM round trip keeps values, +inf and orientation", "[io]") {
  image<float> img(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) img(x, y) = static_cast<float>(10 * y + x) + 0.25f;
  img(2, 1) = std::numeric_limits<float>::infinity();
  const std::string path = temp_path("round.pfm");
  REQUIRE(io::write_pfm(path, img.view()).ok());
  // Middlebury layout: header, then the bottom row first, little-endian
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.rfind("Pf\n5 3\n-1\n", 0) == 0);
  float first;
  std::memcpy(&first, bytes.data() + 10, 4);
  CHECK(first == 20.25f);  // pixel (0, 2): the bottom row comes first
  image<float> back;
  REQUIRE(io::read_pfm(path, back).ok());
  REQUIRE(back.width() == 5);
  REQUIRE(back.height() == 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      if (x == 2 && y == 1)
        CHECK(std::isinf(back(x, y)));
      else
        CHECK(back(x, y) == img(x, y));
    }
  CHECK_FALSE(exists(path + ".partial"));
}

TEST_CASE("bad PFM and PGM files give errors", "[io][errors]") {
  image<float> f;
  CHECK(io::read_pfm(temp_path("missing.pfm"), f).code() == errc::io_error);
  write_raw(temp_path("empty.pfm"), "");
  CHECK(io::read_pfm(temp_path("empty.pfm"), f).code() == errc::bad_format);
  write_raw(temp_path("junk.pfm"), "P6\n1 1\n255\nabc");
  CHECK(io::read_pfm(temp_path("junk.pfm"), f).code() == errc::bad_format);
  write_raw(temp_path("short.pfm"), std::string("Pf\n4 4\n-1\n") + std::string(20, '\0'));
  CHECK(io::read_pfm(temp_path("short.pfm"), f).code() == errc::bad_format);
  write_raw(temp_path("zero.pfm"), "Pf\n0 4\n-1\n");
  CHECK(io::read_pfm(temp_path("zero.pfm"), f).code() == errc::bad_format);
  write_raw(temp_path("huge.pfm"), "Pf\n99999999 99999999\n-1\n");
  CHECK(io::read_pfm(temp_path("huge.pfm"), f).code() == errc::bad_format);
  image<std::uint16_t> g;
  int maxval = 0;
  write_raw(temp_path("short.pgm"), std::string("P5\n4 4\n255\n") + std::string(3, 'x'));
  CHECK(io::read_pgm(temp_path("short.pgm"), g, maxval).code() == errc::bad_format);
  write_raw(temp_path("text.pgm"), "P2\n1 1\n255\n7\n");
  CHECK(io::read_pgm(temp_path("text.pgm"), g, maxval).code() == errc::bad_format);
}

TEST_CASE("PGM reads 8- and 16-bit samples", "[io]") {
  write_raw(temp_path("8.pgm"), std::string("P5\n# comment\n2 2\n255\n") + "\x01\x02\x03\xff");
  image<std::uint16_t> g;
  int maxval = 0;
  REQUIRE(io::read_pgm(temp_path("8.pgm"), g, maxval).ok());
  CHECK(maxval == 255);
  CHECK(g(1, 1) == 255);
  CHECK(g(0, 1) == 3);
  write_raw(temp_path("16.pgm"), std::string("P5 2 1 4095\n") + std::string("\x0f\xff\x01\x02", 4));
  REQUIRE(io::read_pgm(temp_path("16.pgm"), g, maxval).ok());
  CHECK(maxval == 4095);
  CHECK(g(0, 0) == 4095);
  CHECK(g(1, 0) == 0x0102);
}

TEST_CASE("writes into a missing folder fail and leave nothing", "[io][errors]") {
  image<float> img(2, 2);
  const std::string path = temp_path("no/such/folder/out.pfm");
  CHECK(io::write_pfm(path, img.view()).code() == errc::io_error);
  CHECK_FALSE(exists(path));
  CHECK(io::write_pfm(temp_path("empty_out.pfm"), image_view<const float>{}).code() ==
        errc::empty_image);
}
