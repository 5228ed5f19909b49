// Tests of the synthetic scene renderer (examples/tool/render) and of `tristereo scene`.
// Scenes are rendered at reduced size into temporary folders through the command itself, then
// read back from disk as any user of the files would.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>
#include <tristereo/geometry/rectification.hpp>
#include <tristereo/io/pfm.hpp>

#include "image_io.hpp"
#include "render/presets.hpp"
#include "render/renderer.hpp"
#include "render/shading.hpp"
#include "scene_command.hpp"

namespace {

using namespace tristereo;

// A temporary folder removed (with the files the tests put in it) at the end of the test.
class temp_dir {
 public:
  temp_dir() {
    char pattern[] = "/tmp/tristereo_render_test_XXXXXX";
    const char* p = ::mkdtemp(pattern);
    path_ = p != nullptr ? p : "";
  }
  ~temp_dir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The number after "key": in text, searched from the first occurrence of `within` (or the start).
double json_number(const std::string& text, const std::string& key,
                   const std::string& within = "") {
  std::size_t from = 0;
  if (!within.empty()) {
    from = text.find("\"" + within + "\"");
    REQUIRE(from != std::string::npos);
  }
  const std::size_t k = text.find("\"" + key + "\"", from);
  REQUIRE(k != std::string::npos);
  const std::size_t colon = text.find(':', k);
  return std::strtod(text.c_str() + colon + 1, nullptr);
}

struct cli_result {
  int status = 0;
  std::string err;  // what the command wrote to stderr
};

// Runs `tristereo scene` in-process, capturing stderr.
cli_result run_scene(const std::vector<std::string>& args) {
  std::fflush(stderr);
  char name[] = "/tmp/tristereo_render_stderr_XXXXXX";
  const int fd = ::mkstemp(name);
  const int saved = ::dup(2);
  ::dup2(fd, 2);
  cli_result r;
  r.status = tool::cmd_scene(args);
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  r.err = read_text(name);
  ::unlink(name);
  return r;
}

// Lines of the captured stderr that are errors (the progress lines start "tristereo scene:").
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::stringstream ss(err);
  std::string line;
  while (std::getline(ss, line))
    if (line.rfind("tristereo scene:", 0) != 0) lines.push_back(line);
  return lines;
}

void render_to(const std::string& dir, const std::string& preset, int seed, int width = 320,
               int height = 240, const std::string& ratio = "") {
  std::vector<std::string> args = {"--preset", preset,
                                   "--seed",   std::to_string(seed),
                                   "--out",    dir,
                                   "--width",  std::to_string(width),
                                   "--height", std::to_string(height)};
  if (!ratio.empty()) args.insert(args.end(), {"--baseline-ratio", ratio});
  const cli_result r = run_scene(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
}

image<std::uint8_t> grey(const std::string& path) {
  tool::decoded d;
  REQUIRE(tool::load_image(path, d).ok());
  REQUIRE(d.bits == 8);
  image<std::uint8_t> out(d.grey.width(), d.grey.height());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) out(x, y) = static_cast<std::uint8_t>(d.grey(x, y));
  return out;
}

image<float> pfm(const std::string& path) {
  image<float> out;
  REQUIRE(io::read_pfm(path, out).ok());
  return out;
}

// Bilinear sample of the camera's ideal grey level (gain and offset undone); false outside.
bool sample(const image<std::uint8_t>& img, double gain, double offset, double x, double y,
            double& v) {
  if (x < 0 || y < 0 || x > img.width() - 1.001 || y > img.height() - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  double s = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int g = img(x0 + i, y0 + j);
      if (g <= 2 || g >= 253) return false;  // clipped: the linear model does not hold
      s += (i ? fx : 1 - fx) * (j ? fy : 1 - fy) * g;
    }
  v = (s - offset) / gain;
  return true;
}

double percentile(std::vector<double> v, double p) {
  REQUIRE(!v.empty());
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

struct warp_stats {
  double median = 0;    // of |base - warped other| over smooth and textured pixels
  double p90 = 0;       // over smooth pixels (interpolation is exact enough there)
  double textured = 0;  // median over pixels with a strong gradient along the baseline
  std::size_t pixels = 0;
};

// Warps `other` into the base with gt (shifted by `bias` px) and compares with the base on
// non-occluded, non-specular, non-wire pixels away from depth edges.
warp_stats warp_error(const std::string& dir, bool vertical, double bias) {
  const std::string json = read_text(dir + "/scene.json");
  const image<std::uint8_t> base = grey(dir + "/left.png");
  const image<std::uint8_t> other = grey(dir + (vertical ? "/top.png" : "/right.png"));
  const image<float> gt = pfm(dir + "/gt.pfm");
  const image<std::uint8_t> nonocc = grey(dir + "/nonocc.png"),
                            occluded_top = grey(dir + "/mask_occluded_top.png");
  const image<std::uint8_t> specular = grey(dir + "/mask_specular.png"),
                            wire = grey(dir + "/mask_wire.png");
  const double gb = json_number(json, "gain", "base"), ob = json_number(json, "offset", "base");
  const double go = json_number(json, "gain", vertical ? "top" : "right");
  const double oo = json_number(json, "offset", vertical ? "top" : "right");
  const double ratio = json_number(json, "baseline_ratio");
  std::vector<double> all, smooth, textured;
  for (int y = 2; y + 2 < gt.height(); ++y)
    for (int x = 2; x + 2 < gt.width(); ++x) {
      const float d = gt(x, y);
      if (!std::isfinite(d) || specular(x, y) || wire(x, y)) continue;
      if (vertical ? occluded_top(x, y) != 0 : nonocc(x, y) == 0) continue;
      // depth edges: a pixel's box mixes two surfaces there
      bool edge = false;
      int lo = 255, hi = 0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          const float n = gt(x + i, y + j);
          edge = edge || !std::isfinite(n) || std::fabs(n - d) > 0.5f || specular(x + i, y + j) ||
                 wire(x + i, y + j);
          lo = std::min(lo, static_cast<int>(base(x + i, y + j)));
          hi = std::max(hi, static_cast<int>(base(x + i, y + j)));
        }
      if (edge) continue;
      double vb, vo;
      if (!sample(base, gb, ob, x, y, vb)) continue;
      const double dd = d + bias;
      if (!sample(other, go, oo, vertical ? x : x - dd, vertical ? y + ratio * dd : y, vo))
        continue;
      const double e = std::fabs(vb - vo);
      all.push_back(e);
      if (hi - lo < 12) smooth.push_back(e);
      const int gradient = vertical ? std::abs(base(x, y + 2) - base(x, y - 2))
                                    : std::abs(base(x + 2, y) - base(x - 2, y));
      if (gradient > 24) textured.push_back(e);
    }
  warp_stats s;
  s.pixels = all.size();
  s.median = percentile(all, 0.5);
  s.p90 = percentile(smooth, 0.9);
  s.textured = percentile(textured, 0.5);
  return s;
}

}  // namespace

TEST_CASE("ground truth warps the right and top images onto the base image", "[render]") {
  temp_dir tmp;
  for (const char* preset : {"facade_brick", "wires_power", "slats"}) {
    const std::string dir = tmp.path() + "/" + preset;
    // one with a longer vertical baseline: top(x, y + ratio d)
    const std::string ratio = std::string(preset) == "wires_power" ? "1.5" : "";
    // the louvres are near the Nyquist limit at 320 x 240, beyond what bilinear warping follows
    const bool fine = std::string(preset) == "slats";
    render_to(dir, preset, 3, fine ? 480 : 320, fine ? 360 : 240, ratio);
    if (!ratio.empty())
      REQUIRE(json_number(read_text(dir + "/scene.json"), "baseline_ratio") == 1.5);
    const std::string json = read_text(dir + "/scene.json");
    for (bool vertical : {false, true}) {
      // the two cameras' noise, in ideal grey levels
      const char* other = vertical ? "top" : "right";
      const double noise =
          std::hypot(json_number(json, "noise_sigma", "base") / json_number(json, "gain", "base"),
                     json_number(json, "noise_sigma", other) / json_number(json, "gain", other));
      const warp_stats exact = warp_error(dir, vertical, 0.0);
      const warp_stats off = warp_error(dir, vertical, 1.0);
      INFO(preset << (vertical ? " top" : " right") << ": " << exact.pixels
                  << " pixels, median |error| " << exact.median << ", 90 % on smooth pixels "
                  << exact.p90 << ", median on textured pixels " << exact.textured
                  << ", noise sigma " << noise << "; with gt + 1 px: " << off.median << " and "
                  << off.textured);
      CHECK(exact.pixels > 20000);
      // |N(0, s^2)| has median 0.67 s and 90 % point 1.65 s; a little more for the pixel's box
      CHECK(exact.median < 0.67 * noise + 0.8);
      CHECK(exact.p90 < 1.65 * noise + 1.5);
      // on texture, too (where a wrong disparity shows), the error stays near the noise ...
      CHECK(exact.textured < 0.67 * noise + 1.2);
      // ... and the check can tell: one pixel of error in the ground truth shows there
      CHECK(off.textured > 2.0 * exact.textured);
      CHECK(off.textured > exact.textured + 1.5);
    }
  }
}

TEST_CASE("DoLP and AoP demosaiced from the micropolariser mosaic match the rendered ones",
          "[render]") {
  temp_dir tmp;
  const std::string dir = tmp.path() + "/office";
  render_to(dir, "facade_office", 2, 320, 240);
  const std::string json = read_text(dir + "/scene.json");
  // the default pattern, row-major 90, 45 / 135, 0 degrees
  REQUIRE(nlohmann::json::parse(json)["polarization"]["pattern"] ==
          nlohmann::json({90, 45, 135, 0}));
  REQUIRE(json_number(json, "bits", "polarization") == 12);
  tool::decoded raw;
  REQUIRE(tool::load_image(dir + "/polar_raw.png", raw).ok());
  REQUIRE(raw.bits == 16);
  const image<float> dolp = pfm(dir + "/dolp_truth.pfm"), aop = pfm(dir + "/aop_truth.pfm");
  const image<std::uint8_t> specular = grey(dir + "/mask_specular.png");
  // the noise-free intensity, from the renderer itself (the same seed renders the same scene)
  render::scene_setup setup;
  std::string error;
  REQUIRE(render::make_preset("facade_office", 2, 320, 240, setup, error));
  render::render_output truth;
  render::render_scene(setup, {}, truth);
  int max_dn = 0, file_mismatch = 0;
  std::vector<double> dolp_error, aop_error, glass_dolp, diffuse_dolp;
  for (int y = 0; y + 1 < raw.grey.height(); y += 2)
    for (int x = 0; x + 1 < raw.grey.width(); x += 2) {
      const double i90 = raw.grey(x, y), i45 = raw.grey(x + 1, y), i135 = raw.grey(x, y + 1),
                   i0 = raw.grey(x + 1, y + 1);
      max_dn = std::max({max_dn, static_cast<int>(i90), static_cast<int>(i45),
                         static_cast<int>(i135), static_cast<int>(i0)});
      const double s0 = 0.5 * (i0 + i45 + i90 + i135), s1 = i0 - i90, s2 = i45 - i135;
      // compare where the truth is uniform over the superpixel: demosaicing mixes four pixels,
      // and intensity texture between them reads as polarisation
      double dlo = 1, dhi = 0, dmean = 0, ilo = 1e9, ihi = 0;
      int glass = 0;
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          const double d = dolp(x + i, y + j), intensity = truth.s0(x + i, y + j);
          file_mismatch += std::fabs(d - truth.dolp(x + i, y + j)) > 1e-6;
          dlo = std::min(dlo, d), dhi = std::max(dhi, d), dmean += 0.25 * d;
          ilo = std::min(ilo, intensity), ihi = std::max(ihi, intensity);
          glass += specular(x + i, y + j) != 0;
        }
      if (s0 < 1000 || dhi - dlo > 0.03 || ihi - ilo > 0.03 * ihi)
        continue;  // bright enough: shot noise
      const double measured = std::sqrt(s1 * s1 + s2 * s2) / s0;
      dolp_error.push_back(std::fabs(measured - dmean));
      if (glass == 4) glass_dolp.push_back(dmean);
      if (glass == 0) diffuse_dolp.push_back(dmean);
      if (dmean > 0.15) {  // angle of polarisation, modulo 180 degrees
        double e = std::fmod(std::fabs(0.5 * std::atan2(s2, s1) - aop(x, y)), 3.14159265358979);
        aop_error.push_back(std::min(e, 3.14159265358979 - e));
      }
    }
  REQUIRE(dolp_error.size() > 1500);
  REQUIRE(glass_dolp.size() > 500);
  REQUIRE(diffuse_dolp.size() > 100);
  REQUIRE(aop_error.size() > 500);
  INFO(dolp_error.size() << " superpixels; median DoLP error " << percentile(dolp_error, 0.5)
                         << ", 90 % " << percentile(dolp_error, 0.9) << "; median glass DoLP "
                         << percentile(glass_dolp, 0.5) << ", diffuse "
                         << percentile(diffuse_dolp, 0.5) << "; " << aop_error.size()
                         << " AoP samples, median error " << percentile(aop_error, 0.5)
                         << "; max DN " << max_dn);
  CHECK(file_mismatch == 0);  // dolp_truth.pfm is what the renderer computed
  CHECK(max_dn <= 4095);      // 12 bits
  CHECK(max_dn > 2048);
  // shot noise at ~2000 DN gives each normalised Stokes component sigma ~0.013
  CHECK(percentile(dolp_error, 0.5) < 0.015);
  CHECK(percentile(dolp_error, 0.9) < 0.035);
  // glass polarises (Fresnel), diffuse surfaces only weakly
  CHECK(percentile(glass_dolp, 0.5) > 0.15);
  CHECK(percentile(diffuse_dolp, 0.5) < 0.5 * percentile(glass_dolp, 0.5));
  CHECK(percentile(aop_error, 0.5) < 0.05);
}

TEST_CASE("a seed gives the same files, another seed other files", "[render]") {
  temp_dir tmp;
  render_to(tmp.path() + "/a", "mixed", 5, 200, 150);
  const cli_result threaded =
      run_scene({"--preset", "mixed", "--seed", "5", "--out", tmp.path() + "/b", "--width", "200",
                 "--height", "150", "--threads", "2"});
  REQUIRE(threaded.status == 0);
  render_to(tmp.path() + "/c", "mixed", 6, 200, 150);
  const char* files[] = {"left.png",
                         "right.png",
                         "top.png",
                         "polar_raw.png",
                         "gt.pfm",
                         "nonocc.png",
                         "mask_wire.png",
                         "mask_specular.png",
                         "mask_occluded.png",
                         "mask_occluded_top.png",
                         "dolp_truth.pfm",
                         "aop_truth.pfm",
                         "scene.json"};
  int differ = 0;
  for (const char* f : files) {
    INFO(f);
    const std::string a = read_text(tmp.path() + "/a/" + f);
    REQUIRE(!a.empty());
    CHECK(a == read_text(tmp.path() + "/b/" + f));  // same seed, another thread count
    differ += a != read_text(tmp.path() + "/c/" + f);
  }
  CHECK(differ >= 10);
  CHECK(read_text(tmp.path() + "/a/left.png") != read_text(tmp.path() + "/c/left.png"));
  CHECK(read_text(tmp.path() + "/a/gt.pfm") != read_text(tmp.path() + "/c/gt.pfm"));
}

TEST_CASE("scene folders hold consistent ground truth, masks and metadata", "[render]") {
  temp_dir tmp;
  const std::string dir = tmp.path() + "/wires";
  render_to(dir, "wires_yard", 1);
  const std::string json = read_text(dir + "/scene.json");
  const image<float> gt = pfm(dir + "/gt.pfm");
  REQUIRE(gt.width() == 320);
  REQUIRE(gt.height() == 240);
  const image<std::uint8_t> wire = grey(dir + "/mask_wire.png"), nonocc = grey(dir + "/nonocc.png");
  const image<std::uint8_t> occluded = grey(dir + "/mask_occluded.png");
  float max_d = 0;
  long known = 0, wires = 0, sky = 0, bad_mask = 0, unknown_wire = 0, bad_nonocc = 0;
  for (int y = 0; y < gt.height(); ++y)
    for (int x = 0; x < gt.width(); ++x) {
      const float d = gt(x, y);
      const bool finite = std::isfinite(d);
      if (finite) max_d = std::max(max_d, d), ++known;
      sky += !finite;
      bad_mask += wire(x, y) != 0 && wire(x, y) != 255;
      wires += wire(x, y) != 0;
      unknown_wire += wire(x, y) != 0 && !finite;  // a wire pixel carries the wire's own disparity
      bad_nonocc += (nonocc(x, y) == 255) != (finite && occluded(x, y) == 0);
    }
  CHECK(bad_mask == 0);
  CHECK(unknown_wire == 0);
  CHECK(bad_nonocc == 0);
  const int n = static_cast<int>(json_number(json, "num_disparities"));
  CHECK(n % 16 == 0);
  CHECK(n > max_d + 1);
  CHECK(n <= max_d + 18);
  CHECK(json_number(json, "max_disparity") == Approx(max_d).epsilon(1e-4));
  CHECK(wires > 300);
  CHECK(sky > 1000);  // the sky is unknown
  CHECK(known > 40000);
  CHECK(json_number(json, "width") == 320);
  CHECK(json_number(json, "focal_px") == Approx(280.0));  // 560 at 640 pixels, scaled
  CHECK(json_number(json, "baseline_vertical_m") == Approx(json_number(json, "baseline_m")));
  CHECK(json.find("\"preset\": \"wires_yard\"") != std::string::npos);
  CHECK(json_number(json, "seed") == 1);
  // a window scene has glass, and glass carries the depth of the pane
  const std::string fdir = tmp.path() + "/shop";
  render_to(fdir, "facade_shop", 1, 160, 120);
  const image<std::uint8_t> specular = grey(fdir + "/mask_specular.png");
  const image<float> fgt = pfm(fdir + "/gt.pfm");
  long glass = 0, unknown_glass = 0;
  for (int y = 0; y < specular.height(); ++y)
    for (int x = 0; x < specular.width(); ++x)
      if (specular(x, y)) {
        ++glass;
        unknown_glass += !std::isfinite(fgt(x, y));
      }
  CHECK(glass > 500);
  CHECK(unknown_glass == 0);
}

TEST_CASE("bad arguments and unwritable outputs give one-line errors and no output", "[render]") {
  temp_dir tmp;
  auto one_line_error = [](const cli_result& r) {
    INFO(r.err);
    CHECK(r.status == 2);
    const auto lines = error_lines(r.err);
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].rfind("tristereo: ", 0) == 0);
  };
  const std::string out = tmp.path() + "/x";
  one_line_error(run_scene({"--preset", "no_such_preset", "--out", out}));
  CHECK(!exists(out));
  CHECK(!exists(out + ".partial"));
  one_line_error(run_scene({"--preset", "mixed", "--out", "/proc/tristereo_cannot_write_here",
                            "--width", "64", "--height", "48"}));
  one_line_error(run_scene({"--preset", "mixed", "--out", tmp.path() + "/missing/parent/dir",
                            "--width", "64", "--height", "48"}));
  CHECK(!exists(tmp.path() + "/missing"));
  one_line_error(run_scene({"--preset", "mixed"}));
  one_line_error(run_scene({"--preset", "mixed", "--seed", "x", "--out", out}));
  one_line_error(run_scene({"--all", "--preset", "mixed", "--out", out}));
  one_line_error(run_scene({"--preset", "mixed", "--out", out, "--bogus"}));
  CHECK(!exists(out));
  // a folder that is not a scene folder is never replaced
  const std::string mine = tmp.path() + "/mine";
  ::mkdir(mine.c_str(), 0777);
  { std::ofstream(mine + "/notes.txt") << "keep me"; }
  one_line_error(
      run_scene({"--preset", "mixed", "--out", mine, "--width", "64", "--height", "48"}));
  CHECK(read_text(mine + "/notes.txt") == "keep me");
  // a scene folder is replaced whole
  render_to(out, "mixed", 1, 64, 48);
  render_to(out, "slats", 2, 64, 48);
  CHECK(read_text(out + "/scene.json").find("\"preset\": \"slats\"") != std::string::npos);
  CHECK(!exists(out + ".partial"));
  CHECK(!exists(out + ".old"));
}

TEST_CASE("the preset list and the standard set", "[render]") {
  const auto& list = render::presets();
  CHECK(list.size() >= 10);
  int windows = 0, wires = 0;
  for (const auto& p : list) {
    const std::string name = p.name;
    windows += name.rfind("facade_", 0) == 0;
    wires += name.rfind("wires_", 0) == 0;
  }
  CHECK(windows >= 3);
  CHECK(wires >= 5);
  const auto set = render::standard_set();
  CHECK(set.size() >= 10);
  CHECK(set.size() <= 16);
  for (const auto& s : set) {
    render::scene_setup setup;
    std::string error;
    CHECK(render::make_preset(s.first, s.second, 64, 48, setup, error));
  }
  const cli_result r = run_scene({"--list"});
  CHECK(r.status == 0);
}

TEST_CASE("Fresnel reflection, diffuse polarisation and Stokes rotation", "[render]") {
  using namespace tristereo::render;
  // normal incidence on n = 1.5: R = 0.04 for both polarisations
  fresnel_terms f = fresnel(1.0, 1.5);
  CHECK(f.rs == Approx(0.04));
  CHECK(f.rp == Approx(0.04));
  // Brewster's angle: p is not reflected, so the reflection is fully polarised
  f = fresnel(std::cos(std::atan(1.5)), 1.5);
  CHECK(f.rp == Approx(0.0).margin(1e-12));
  CHECK((f.rs - f.rp) / (f.rs + f.rp) == Approx(1.0));
  // a pane (two interfaces, incoherent): 2R / (1 + R)
  glass_parameters g;
  g.interfaces = 2;
  CHECK(pane_reflectance(1.0, g).rs == Approx(0.08 / 1.04));
  // diffuse light: unpolarised head-on, weakly polarised obliquely, more at grazing angles
  CHECK(diffuse_dolp(1.0, 1.5) == Approx(0.0).margin(1e-12));
  CHECK(diffuse_dolp(std::cos(0.8), 1.5) > 0.01);
  CHECK(diffuse_dolp(std::cos(0.8), 1.5) < 0.1);
  CHECK(diffuse_dolp(std::cos(1.4), 1.5) > diffuse_dolp(std::cos(0.8), 1.5));
  // light polarised along x, described relative to an axis at 30 degrees: AoP -30 degrees
  stokes s;
  s.s0 = 1;
  s.s1 = 0.5;
  s.axis = {1, 0, 0};
  const vec3 dir{0, 0, 1};
  const stokes r = rotate_reference(s, dir, {std::cos(pi / 6), std::sin(pi / 6), 0});
  CHECK(std::hypot(r.s1, r.s2) == Approx(0.5));
  CHECK(0.5 * std::atan2(r.s2, r.s1) == Approx(-pi / 6));
}

TEST_CASE("an unrectified rig: the library's rectification undoes the renderer's lenses",
          "[render][rectification]") {
  // The renderer's raw cameras (its own distortion and rotations) and the rectified cameras of
  // geometry/rectification.hpp: a point's rectified pixels share the row (base, right) and the
  // column (base, top), and the rectification map takes them to where the renderer's raw
  // camera sees the point.
  render::scene_setup setup;
  std::string error;
  REQUIRE(render::make_preset("facade_shop", 5, 320, 240, setup, error));
  render::make_unrectified(setup.cameras, 7, -0.25);
  const render::rig& rg = setup.cameras;
  const camera_rig raw = render::calibration(rg);
  rectification r;
  REQUIRE(rectify(raw, rectification_parameters{}, r).ok());
  const render::view views[3] = {render::view::base, render::view::right, render::view::top};
  const camera_model* raws[3] = {&raw.base, &raw.right, &raw.top};
  const camera_model* rects[3] = {&r.rectified.base, &r.rectified.right, &r.rectified.top};
  render::camera raw_cam[3], rect_cam[3];
  for (int k = 0; k < 3; ++k) {
    raw_cam[k] = render::make_camera(rg, views[k]);
    rect_cam[k] = render::make_camera(rg, views[k], *rects[k], r.rotation[0]);
  }
  double map_error = 0, row_error = 0, column_error = 0;
  int points = 0;
  for (int i = 0; i < 400; ++i) {
    const double u = 20 + (i * 37) % 280, v = 20 + (i * 53) % 200, t = 3 + (i * 29) % 27;
    const render::vec3 p = rect_cam[0].center + rect_cam[0].direction(u, v) * t;
    double ru[3], rv[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      double x, y, mx, my;
      inside = inside && rect_cam[k].project(p, ru[k], rv[k]) && raw_cam[k].project(p, x, y);
      if (!inside) break;
      REQUIRE(raw_position(*raws[k], r.rotation[k], *rects[k], ru[k], rv[k], mx, my));
      map_error += (mx - x) * (mx - x) + (my - y) * (my - y);
    }
    if (!inside) continue;
    ++points;
    row_error += (rv[1] - rv[0]) * (rv[1] - rv[0]);
    column_error += (ru[2] - ru[0]) * (ru[2] - ru[0]);
  }
  REQUIRE(points > 300);
  const double maps = std::sqrt(map_error / (3.0 * points)), rows = std::sqrt(row_error / points),
               columns = std::sqrt(column_error / points);
  INFO(points << " points: maps " << maps << " px RMS, rows " << rows << " px, columns " << columns
              << " px");
  CHECK(maps < 0.01);
  CHECK(rows < 0.01);
  CHECK(columns < 0.01);
}
