// tristereo: the command-line tool (DESIGN.md, "The command-line tool").
//   tristereo match --left B.png --right R.png -d N [options] --output disp.pfm [--color disp.png
//   [--legend]] tristereo eval  --dataset DIR [match options] [--json FILE] [--baseline opencv]
//   tristereo scene --preset NAME --seed S --out DIR
//   tristereo demo  [--scene DIR] [--out DIR] [--threads N]
// `tristereo COMMAND --help` lists every option with its default and range.
// Errors: one line on stderr, exit status 2, and no output file.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <nlohmann/json.hpp>
#include <tristereo/io/file.hpp>
#include <tristereo/io/pfm.hpp>
#include <tristereo/tristereo.hpp>

#include "image_io.hpp"
#include "matcher.hpp"
#include "metrics.hpp"
#include "opencv_baseline.hpp"
#include "options.hpp"
#include "rig_io.hpp"
#include "scene.hpp"
#if TRISTEREO_WITH_RENDER
#include "scene_command.hpp"
#endif

#ifndef TRISTEREO_DEMO_SCENE
#define TRISTEREO_DEMO_SCENE "tests/data/middlebury/cones"
#endif
#ifndef TRISTEREO_DEMO_SCENE_INSTALLED
#define TRISTEREO_DEMO_SCENE_INSTALLED "/usr/local/share/tristereo/demo/cones"
#endif

namespace {

using namespace tristereo;
using namespace tristereo::tool;

constexpr int exit_usage = 2;

int fail(const std::string& message) {
  std::fprintf(stderr, "tristereo: %s\n", message.c_str());
  return exit_usage;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Output files are encoded first, then all created as temporaries, then all renamed: an error
// anywhere leaves none of them behind.
class outputs {
 public:
  void add(const std::string& path, std::string bytes) {
    files_.push_back({path, std::move(bytes)});
  }
  // On failure, error names the file: "cannot write 'x.png': cannot create output file".
  bool commit(std::string& error) {
    std::vector<std::unique_ptr<io::atomic_file>> open;
    for (const auto& f : files_) {
      open.push_back(std::make_unique<io::atomic_file>(f.path));
      if (f.bytes.empty() || !open.back()->is_open() ||
          !open.back()->write(f.bytes.data(), f.bytes.size())) {
        error = "cannot write '" + f.path +
                "': " + (f.bytes.empty() ? "cannot encode it" : "cannot create the file");
        return false;
      }
    }
    for (std::size_t i = 0; i < open.size(); ++i)
      if (status s = open[i]->commit(); !s) {
        error = "cannot write '" + files_[i].path + "': " + s.message();
        return false;
      }
    return true;
  }

 private:
  struct file {
    std::string path;
    std::string bytes;
  };
  std::vector<file> files_;
};

using json = nlohmann::ordered_json;  // keeps the keys in the order written

// A number for JSON rounded to `digits` decimals; null where there is none (NaN: an empty mask).
json json_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, digits);
  return std::round(v * scale) / scale;
}

// Text that is not UTF-8 (a folder's name) is written with U+FFFD, not thrown at.
std::string dump(const json& j, int indent = -1) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

void print_json_line(const json& j) {
  std::printf("%s\n", dump(j).c_str());
}

bool is_dir(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string absolute(const std::string& path) {
  char buffer[PATH_MAX];
  return ::realpath(path.c_str(), buffer) ? std::string(buffer) : path;
}

// mkdir -p; false (errno set) when a part cannot be made or is not a folder.
bool make_folders(const std::string& path) {
  for (std::size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string part = path.substr(0, slash);
    if (!part.empty() && !is_dir(part) && ::mkdir(part.c_str(), 0777) != 0 && errno != EEXIST)
      return false;
    if (slash == std::string::npos) return is_dir(path);
  }
}

// The colour PNG: colourise over [M, M+N-1], then the legend's rows under it when asked.
std::string colour_png(const image<float>& disparity, int disparities, bool legend,
                       int min_disparity = 0) {
  const int w = disparity.width(), h = disparity.height(), rows = h + (legend ? legend_rows : 0);
  const int last = min_disparity + std::max(1, disparities - 1);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * rows * 3);
  colourise(disparity.view(), static_cast<float>(min_disparity), static_cast<float>(last),
            rgb.data());
  if (legend)
    colour_legend(w, min_disparity, last, rgb.data() + static_cast<std::size_t>(w) * h * 3);
  return encode_png(rgb.data(), w, rows, 3);
}

std::string fmt(double v, int digits = 2) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void print_timing(int run, int width, int height, const match_config& c, const matcher_timing& t) {
  const double mde =
      static_cast<double>(width) * height * c.parameters.disparities / (t.total * 1e3);
  print_json_line({{"run", run},
                   {"width", width},
                   {"height", height},
                   {"disparities", c.parameters.disparities},
                   {"census", c.census},
                   {"paths", c.paths},
                   {"scales", c.scales},
                   {"threads", c.threads},
                   {"census_ms", json_number(t.census, 3)},
                   {"hierarchy_ms", json_number(t.hierarchy, 3)},
                   {"forward_ms", json_number(t.forward, 3)},
                   {"backward_ms", json_number(t.backward, 3)},
                   {"speckle_ms", json_number(t.speckle, 3)},
                   {"total_ms", json_number(t.total, 3)},
                   {"mde_per_s", json_number(mde, 1)}});
}

int usage() {
  std::printf(
      "tristereo: census + SGM stereo matching, with a third camera, a polarization camera and "
      "wires\n"
      "\n"
      "usage: tristereo COMMAND [OPTIONS]      (tristereo COMMAND --help lists the command's "
      "options)\n"
      "\n"
      "commands:\n"
      "  match   match one rectified pair (or triple) into a disparity PFM, optionally a colour "
      "PNG\n"
      "  eval    match every scene folder of a dataset, or one scene folder, and print bad-N "
      "metrics\n"
      "  rectify rectify a calibrated rig's raw images (two cameras or the L rig)\n"
#if TRISTEREO_WITH_RENDER
      "  scene   render a synthetic scene folder with exact ground truth\n"
#endif
      "  demo    match the built-in cones scene; its outputs go to --out (default "
      "./tristereo-demo)\n"
      "\n"
      "options:\n"
      "  -h, --help   this help\n"
      "  --version    the version and the SIMD architecture it was built for\n"
      "\n"
      "Errors: one line on stderr and exit status 2, with no output file; help exits 0.\n");
  return 0;
}

// The polarized pipeline's intensity image, copied out (the matcher reuses its own).
image<std::uint8_t> intensity_of(const any_polarized& matcher) {
  const image_view<const std::uint8_t> v = matcher.intensity();
  image<std::uint8_t> out(v.width, v.height);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) out(x, y) = v(x, y);
  return out;
}

// Wire triangulation merged into disparity; adds its time to ms.
status run_wires(const match_config& c, image_view<const std::uint8_t> base,
                 image_view<const std::uint8_t> right, image_view<const std::uint8_t> top,
                 const image_view<const std::uint8_t> (&probabilities)[3],
                 image_view<float> disparity, long& wire_pixels, double& ms) {
  const auto start = std::chrono::steady_clock::now();
  const status s = apply_wires(c, base, right, top, probabilities, disparity, wire_pixels);
  ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return s;
}

// Sets error and returns false: the steps below report this way, and their command fail()s
// with the message.
bool refuse(std::string& error, const std::string& message) {
  error = message;
  return false;
}

// The options of match, in the order --help lists them.
void declare_match_options(arguments& a) {
  a.set_group("Files");
  a.add_text("--left", "FILE",
             "base image (PNG, PGM or PPM, 8 or 16 bit); required unless --polar-raw");
  a.add_text("--right", "FILE", "right image, the base's size; required");
  a.add_text("--top", "FILE", "top image, the base's size: trinocular matching");
  a.add_text("--output", "FILE.pfm", "disparity map, +inf where invalid; required");
  a.add_text("--color", "FILE.png",
             "the disparity in colour: Turbo from dark blue (M) to dark red (M+N-1), pure black = "
             "invalid");
  a.add_flag("--legend", "with --color: a colour bar labelled M ... M+N-1 in " +
                             std::to_string(legend_rows) +
                             " extra rows at the PNG's bottom (off by default)");
  a.add_text("--confidence", "FILE.pfm|FILE.png",
             "per-pixel confidence in [0, 1] (the aggregated cost's margin to the best "
             "non-adjacent disparity; 0 where invalid): float PFM, or 8-bit PNG (255 = 1)");
  a.add_text("--right-output", "FILE.pfm",
             "the right image's disparity from the same costs, +inf where invalid");
  a.set_group("Matching");
  add_match_options(a, true);
  a.set_group("Output");
  a.add_int("--repeat", 1, 100000, "runs of the matcher (for timing)", "1");
  a.add_flag("--timing",
             "one JSON object per run on stdout (stage and total ms); no summary line then");
  a.add_flag("--quiet", "no summary line");
  a.set_group("Polarization camera");
  a.add_text("--polar-raw", "FILE",
             "micropolarizer mosaic (8- or 16-bit PNG) as the base image, instead of --left");
  add_polar_options(a);
  a.add_text("--dolp", "FILE.png",
             "with --polar-raw: the degree of linear polarization as 8-bit grey");
  a.set_group("Calibrated rigs");
  a.add_text("--rig", "FILE",
             std::string("the rig's calibration: ") + rig_formats +
                 "; raw images of an unrectified rig are rectified first (as tristereo rectify "
                 "does; not with --polar-raw); gives the top camera's --vertical-ratio");
  a.add_text("--depth", "FILE.pfm|FILE.png",
             "with --rig: depth Z = f B / (d + doffs), metres as float PFM (+inf where none) or "
             "millimetres as 16-bit PNG (0 where none or beyond 65.535 m)");
  a.add_text("--ply", "FILE.ply",
             "with --rig: the valid pixels as points in the base camera's frame (metres, binary "
             "PLY with the base image's intensity)");
  a.set_group("Wires");
  a.add_flag("--wires", "merge semantic wire triangulation into the result");
  a.add_text("--wire-prob-left", "FILE",
             "with --wires: the base image's wire probability (8 bit, 255 = 1.0)");
  a.add_text("--wire-prob-right", "FILE", "with --wires: the right image's wire probability");
  a.add_text("--wire-prob-top", "FILE", "with --wires and --top: the top image's wire probability");
  a.set_footer(
      "On success, one summary line on stdout (size, N, density, time, output) unless --quiet or "
      "--timing\n"
      "(--timing keeps stdout pure JSON lines). Errors: one line on stderr, exit status 2, no "
      "output file.");
}

// Everything that can be refused before a file is read, in a fixed order so that the same
// mistake always gives the same message; c gets the matching and polarization settings.
bool check_match_options(const arguments& a, match_config& c, std::string& error) {
  if (!read_match_config(a, true, c, error)) return false;
  if (!a.has("--wires") &&
      (a.has("--wire-prob-left") || a.has("--wire-prob-right") || a.has("--wire-prob-top")))
    return refuse(error, "--wire-prob-left/-right/-top need --wires");
  if (a.has("--wire-prob-top") && !a.has("--top"))
    return refuse(error, "--wire-prob-top needs --top");
  const bool polar = a.has("--polar-raw");
  if (polar && a.has("--left"))
    return refuse(error, "--polar-raw replaces --left: give one of them");
  if (!polar && !a.has("--left"))
    return refuse(error, "missing --left B.png (or --polar-raw P.png)");
  if (!polar && (a.has("--dolp") || a.has("--polar-pattern") || a.has("--polar-bits") ||
                 a.has("--no-plane-fill")))
    return refuse(error,
                  "--dolp, --polar-pattern, --polar-bits and --no-plane-fill need --polar-raw");
  if (a.has("--dolp") && !ends_with(a.get("--dolp"), ".png"))
    return refuse(error, "--dolp must name a .png file, got '" + a.get("--dolp") + "'");
  if (polar && !read_polar_config(a, c, error)) return false;
  if (!a.has("--right")) return refuse(error, "missing --right R.png");
  if (!a.has("--output")) return refuse(error, "missing --output disp.pfm");
  const std::string output = a.get("--output"), colour = a.get("--color");
  if (!ends_with(output, ".pfm"))
    return refuse(error, "--output must name a .pfm file, got '" + output + "'");
  if (a.has("--color") && !ends_with(colour, ".png"))
    return refuse(error, "--color must name a .png file, got '" + colour + "'");
  if (a.has("--legend") && !a.has("--color"))
    return refuse(error, "--legend needs --color FILE.png");
  const std::string confidence = a.get("--confidence"), right_output = a.get("--right-output");
  if (a.has("--confidence") && !ends_with(confidence, ".pfm") && !ends_with(confidence, ".png"))
    return refuse(error, "--confidence must name a .pfm or .png file, got '" + confidence + "'");
  if (a.has("--right-output") && !ends_with(right_output, ".pfm"))
    return refuse(error, "--right-output must name a .pfm file, got '" + right_output + "'");
  if (polar && (a.has("--confidence") || a.has("--right-output")))
    return refuse(error, "--confidence and --right-output are not offered with --polar-raw");
  c.parameters.right_view = a.has("--right-output");
  const std::string depth = a.get("--depth"), ply = a.get("--ply");
  if ((a.has("--depth") || a.has("--ply")) && !a.has("--rig"))
    return refuse(error, "--depth and --ply need --rig FILE (the rig's calibration)");
  if (a.has("--depth") && !ends_with(depth, ".pfm") && !ends_with(depth, ".png"))
    return refuse(error, "--depth must name a .pfm or .png file, got '" + depth + "'");
  if (a.has("--ply") && !ends_with(ply, ".ply"))
    return refuse(error, "--ply must name a .ply file, got '" + ply + "'");
  if (a.has("--rig") && a.has("--vertical-ratio"))
    return refuse(error, "--rig gives the vertical ratio: drop --vertical-ratio");
  return true;
}

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// match's input images; width and height are the base's (the mosaic's with --polar-raw).
struct match_images {
  bool polar = false;
  image<std::uint8_t> left, right, top;  // left: empty with --polar-raw; top: without --top
  decoded raw;                           // the mosaic, with --polar-raw
  int width = 0, height = 0;
};

// The mosaic's checks; c.mosaic.bits gets its default from the file when not given.
bool load_polar_raw(const arguments& a, match_config& c, decoded& raw, std::string& error) {
  if (status s = load_image(a.get("--polar-raw"), raw); !s)
    return refuse(error, "cannot read '" + a.get("--polar-raw") + "': " + s.message());
  if (c.mosaic.bits == 0)
    c.mosaic.bits = raw.bits == 8 ? 8 : 12;  // 16-bit PNGs carry 12-bit sensors by default
  if (raw.significant_bits > c.mosaic.bits)
    return refuse(error, "--polar-raw has samples of " + std::to_string(raw.significant_bits) +
                             " bits but --polar-bits is " + std::to_string(c.mosaic.bits));
  if (raw.grey.width() % 2 != 0 || raw.grey.height() % 2 != 0)
    return refuse(error, "--polar-raw mosaic must have an even width and height, got " +
                             size_text(raw.grey.width(), raw.grey.height()));
  return true;
}

// One 8-bit image that must have the base's size; base_option names the base in the message.
bool load_same_size(const arguments& a, const std::string& option, const std::string& base_option,
                    int width, int height, image<std::uint8_t>& out, std::string& error) {
  if (status s = load_grey8(a.get(option), out); !s)
    return refuse(error, "cannot read '" + a.get(option) + "': " + s.message());
  if (out.width() != width || out.height() != height)
    return refuse(error, base_option + " is " + size_text(width, height) + " but " + option +
                             " is " + size_text(out.width(), out.height()));
  return true;
}

// Reads the base, right and top images; a top image makes c trinocular.
bool load_match_images(const arguments& a, match_config& c, match_images& in, std::string& error) {
  in.polar = a.has("--polar-raw");
  if (in.polar) {
    if (!load_polar_raw(a, c, in.raw, error)) return false;
  } else if (status s = load_grey8(a.get("--left"), in.left); !s) {
    return refuse(error, "cannot read '" + a.get("--left") + "': " + s.message());
  }
  in.width = in.polar ? in.raw.grey.width() : in.left.width();
  in.height = in.polar ? in.raw.grey.height() : in.left.height();
  const std::string base_option = in.polar ? "--polar-raw" : "--left";
  if (!load_same_size(a, "--right", base_option, in.width, in.height, in.right, error))
    return false;
  if (a.has("--top")) {
    if (!load_same_size(a, "--top", base_option, in.width, in.height, in.top, error)) return false;
    c.cameras = 3;
  }
  return true;
}

// What the matcher leaves for the wires and the output files.
struct match_result {
  image<float> disparity;
  image<float> confidence, right;       // with --confidence, --right-output
  double ms = 0;                        // the last run's
  image<std::uint8_t> polar_intensity;  // with --polar-raw: the base image the wires see
  std::string dolp_png;                 // with --dolp
  stereo_geometry geometry;             // with --rig
  bool rectified = false;               // --rig: the images were rectified here
  double to_base[9] = {};               // then: rectified base frame -> raw base frame
};

// Values in [0, 1] as an 8-bit grey PNG (255 = 1).
std::string unit_png(const image<float>& v) {
  const int w = v.width(), h = v.height();
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float u = v(x, y);
      grey[static_cast<std::size_t>(y) * w + x] =
          static_cast<std::uint8_t>(std::lround(255.0f * (u > 0 ? (u < 1 ? u : 1.0f) : 0.0f)));
    }
  return encode_png(grey.data(), w, h, 1);
}

// The polarized pipeline's degree of linear polarization as an 8-bit grey PNG.
std::string dolp_png(const any_polarized& matcher, int w, int h) {
  const image_view<const float> d = matcher.dolp();
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      grey[static_cast<std::size_t>(y) * w + x] =
          static_cast<std::uint8_t>(std::lround(255.0f * d(x, y)));
  return encode_png(grey.data(), w, h, 1);
}

// --rig: the rig's geometry, which must fit the images; it gives the trinocular pipeline its
// vertical ratio. A rig whose images need rectifying has them rectified here (r.to_base then
// turns the rectified base frame's points back into the raw base camera's frame).
bool load_match_rig(const arguments& a, match_config& c, match_images& in, match_result& r,
                    std::string& error) {
  const std::string path = a.get("--rig");
  camera_rig rig;
  if (!load_rig(path, rig, error, c.cameras == 3, in.width, in.height))
    return refuse(error, "cannot read '" + path + "': " + error);
  if (rig.base.width != in.width || rig.base.height != in.height)
    return refuse(error, "--rig is for " + size_text(rig.base.width, rig.base.height) +
                             " images but the images are " + size_text(in.width, in.height));
  if (c.cameras == 3 && !rig.has_top)
    return refuse(error, "--top needs a rig with a top camera, and '" + path + "' has none");
  if (status s = rectified_geometry(rig, r.geometry); !s) {
    if (in.polar)
      return refuse(error, "--polar-raw needs a rectified rig, and '" + path + "' is not (" +
                               s.message() + ")");
    rectification rect;
    if (status t = rectify_images(rig, c.cameras, {&in.left, &in.right, &in.top}, rect); !t)
      return refuse(error, "--rig '" + path + "': " + t.message());
    if (status t = rectified_geometry(rect.rectified, r.geometry); !t)
      return refuse(error, "--rig '" + path + "': " + t.message());
    r.rectified = true;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r.to_base[3 * i + k] = rect.rotation[0][3 * k + i];
  }
  if (c.cameras == 3) c.parameters.vertical_ratio = static_cast<float>(r.geometry.vertical_ratio());
  return true;
}

// --repeat runs of the polarized pipeline, each with a JSON line under --timing.
bool run_polarized(const arguments& a, const match_config& c, const match_images& in,
                   match_result& r, std::string& error) {
  const long repeat = a.get_int("--repeat", 1);
  status st;
  auto matcher = make_polarized(c, in.width, in.height, st);
  if (!matcher) return refuse(error, st.message());
  for (long run = 1; run <= repeat; ++run) {
    if (status s = matcher->compute(in.raw.grey.view(), in.right.view(), in.top.view(),
                                    r.disparity.view());
        !s)
      return refuse(error, s.message());
    const polarized_timing& t = matcher->timing();
    r.ms = t.total;
    if (a.has("--timing"))
      print_json_line({{"run", run},
                       {"width", in.width},
                       {"height", in.height},
                       {"disparities", c.parameters.disparities},
                       {"cameras", c.cameras},
                       {"demosaic_ms", json_number(t.demosaic, 3)},
                       {"match_ms", json_number(t.match, 3)},
                       {"plane_fill_ms", json_number(t.fill, 3)},
                       {"speckle_ms", json_number(t.speckle, 3)},
                       {"total_ms", json_number(t.total, 3)},
                       {"specular_regions", matcher->regions()},
                       {"filled_regions", matcher->filled_regions()}});
  }
  r.polar_intensity = intensity_of(*matcher);
  if (a.has("--dolp")) r.dolp_png = dolp_png(*matcher, in.width, in.height);
  return true;
}

// --repeat runs of the dense matcher, each with a JSON line under --timing.
bool run_dense(const arguments& a, const match_config& c, const match_images& in, match_result& r,
               std::string& error) {
  const long repeat = a.get_int("--repeat", 1);
  status st;
  auto matcher = make_matcher(c, in.width, in.height, st);
  if (!matcher) return refuse(error, st.message());
  if (a.has("--confidence")) r.confidence = image<float>(in.width, in.height);
  if (a.has("--right-output")) r.right = image<float>(in.width, in.height);
  const matcher_outputs more{r.confidence.view(), r.right.view()};
  for (long run = 1; run <= repeat; ++run) {
    if (status s = matcher->compute(in.left.view(), in.right.view(), in.top.view(),
                                    r.disparity.view(), more);
        !s)
      return refuse(error, s.message());
    r.ms = matcher->timing().total;
    if (a.has("--timing"))
      print_timing(static_cast<int>(run), in.width, in.height, c, matcher->timing());
  }
  return true;
}

// --wires: the given probability maps (each the images' size), then the triangulation merged
// into the disparity; its time counts in r.ms.
bool match_wires(const arguments& a, const match_config& c, const match_images& in, match_result& r,
                 std::string& error) {
  image<std::uint8_t> maps[3];
  image_view<const std::uint8_t> probabilities[3];
  const char* names[3] = {"--wire-prob-left", "--wire-prob-right", "--wire-prob-top"};
  for (int k = 0; k < 3; ++k) {
    if (!a.has(names[k])) continue;
    if (status s = load_grey8(a.get(names[k]), maps[k]); !s)
      return refuse(error, "cannot read '" + a.get(names[k]) + "': " + s.message());
    if (maps[k].width() != in.width || maps[k].height() != in.height)
      return refuse(error, std::string(names[k]) + " is " +
                               size_text(maps[k].width(), maps[k].height()) +
                               " but the images are " + size_text(in.width, in.height));
    probabilities[k] = maps[k].view();
  }
  long wire_pixels = 0;
  const image_view<const std::uint8_t> base = in.polar ? r.polar_intensity.view() : in.left.view();
  if (status s = run_wires(c, base, in.right.view(), in.top.view(), probabilities,
                           r.disparity.view(), wire_pixels, r.ms);
      !s)
    return refuse(error, std::string("wires: ") + s.message());
  if (a.has("--timing")) print_json_line({{"wire_pixels", wire_pixels}});
  return true;
}

// The PFM, the colour PNG and the DoLP PNG together (all or none), then the summary line.
bool write_match_outputs(const arguments& a, const match_config& c, const match_images& in,
                         const match_result& r, std::string& error) {
  const std::string output = a.get("--output"), colour = a.get("--color");
  outputs out;
  out.add(output, io::encode_pfm(r.disparity.view()));
  if (a.has("--color"))
    out.add(colour, colour_png(r.disparity, c.parameters.disparities, a.has("--legend"),
                               c.parameters.min_disparity));
  if (a.has("--dolp")) out.add(a.get("--dolp"), r.dolp_png);
  const std::string confidence = a.get("--confidence"), right_output = a.get("--right-output");
  if (a.has("--confidence"))
    out.add(confidence, ends_with(confidence, ".pfm") ? io::encode_pfm(r.confidence.view())
                                                      : unit_png(r.confidence));
  if (a.has("--right-output")) out.add(right_output, io::encode_pfm(r.right.view()));
  const std::string depth = a.get("--depth"), ply = a.get("--ply");
  if (a.has("--depth") && ends_with(depth, ".pfm")) {
    image<float> z(in.width, in.height);
    if (status s = depth_from_disparity(r.disparity.view(), r.geometry, z.view()); !s)
      return refuse(error, std::string("--depth: ") + s.message());
    out.add(depth, io::encode_pfm(z.view()));
  } else if (a.has("--depth")) {
    out.add(depth, depth_png_mm(r.disparity.view(), r.geometry));
  }
  if (a.has("--ply"))
    out.add(ply, point_cloud_ply(r.disparity.view(),
                                 in.polar ? r.polar_intensity.view() : in.left.view(), r.geometry,
                                 r.rectified ? r.to_base : nullptr));
  if (!out.commit(error)) return false;
  if (!a.has("--timing") && !a.has("--quiet")) {
    const std::string wrote = output + (a.has("--color") ? " and " + colour : "") +
                              (a.has("--dolp") ? " and " + a.get("--dolp") : "") +
                              (a.has("--confidence") ? " and " + confidence : "") +
                              (a.has("--right-output") ? " and " + right_output : "") +
                              (a.has("--depth") ? " and " + depth : "") +
                              (a.has("--ply") ? " and " + ply : "");
    std::printf("tristereo match: %dx%d, N=%d, density %.1f %%, %.1f ms, wrote %s\n", in.width,
                in.height, c.parameters.disparities, density(r.disparity.view()), r.ms,
                wrote.c_str());
  }
  return true;
}

int cmd_match(const std::vector<std::string>& args) {
  arguments a(
      "match",
      "Match a rectified base and right image (and optionally a top image) into a disparity map.");
  declare_match_options(a);
  std::string error;
  int rc = 0;
  if (!a.parse(args, rc, error)) return rc ? fail(error) : rc;
  match_config c;
  if (!check_match_options(a, c, error)) return fail(error);
  match_images in;
  if (!load_match_images(a, c, in, error)) return fail(error);
  match_result r;
  if (a.has("--rig") && !load_match_rig(a, c, in, r, error)) return fail(error);
  if (!check_match_config(c, in.width, error)) return fail(error);
  r.disparity = image<float>(in.width, in.height);
  if (!(in.polar ? run_polarized(a, c, in, r, error) : run_dense(a, c, in, r, error)))
    return fail(error);
  if (a.has("--wires") && !match_wires(a, c, in, r, error)) return fail(error);
  if (!write_match_outputs(a, c, in, r, error)) return fail(error);
  return 0;
}

// The rectified images and rig of a calibrated rig's raw images, into --out.
int cmd_rectify(const std::vector<std::string>& args) {
  arguments a(
      "rectify",
      "Rectify a calibrated rig's raw images (two cameras, or the L-shaped three) and write "
      "them, with the\nrectified rig, into --out: left.png, right.png (top.png) and "
      "rig.json.");
  a.add_text("--rig", "FILE", std::string("the rig's calibration: ") + rig_formats + "; required");
  a.add_text("--base", "FILE",
             "the base camera's raw image (8- or 16-bit PNG, PGM, PPM); required");
  a.add_text("--right", "FILE", "the right camera's raw image; required");
  a.add_text("--top", "FILE", "the top camera's raw image (an L rig)");
  a.add_text("--out", "DIR", "folder for the outputs, created if missing; required");
  a.add_number("--alpha", -1, 1,
               "zoom: 0 keeps only pixels that see the scene, 1 every raw pixel (OpenCV's alpha); "
               "-1: no zoom",
               "-1");
  a.add_number("--max-residual", 0, 10,
               "largest angle in degrees of the top baseline from perpendicular to the right one",
               "0.5");
  a.set_footer(
      "The images keep their sample depth; pixels that see nothing are 0. The summary line "
      "gives the rectified\nfocal length, the baselines and the top camera's residual angle.");
  std::string error;
  int rc = 0;
  if (!a.parse(args, rc, error)) return rc ? fail(error) : rc;
  for (const char* required : {"--rig", "--base", "--right", "--out"})
    if (!a.has(required)) return fail(std::string("missing ") + required);
  const bool top = a.has("--top");
  const char* options[3] = {"--base", "--right", "--top"};
  decoded raw[3];
  for (int k = 0; k < (top ? 3 : 2); ++k)
    if (status s = load_image(a.get(options[k]), raw[k]); !s)
      return fail("cannot read '" + a.get(options[k]) + "': " + s.message());
  camera_rig rig;
  if (!load_rig(a.get("--rig"), rig, error, top, raw[0].grey.width(), raw[0].grey.height()))
    return fail("cannot read '" + a.get("--rig") + "': " + error);
  if (top && !rig.has_top)
    return fail("--top needs a rig with a top camera, and '" + a.get("--rig") + "' has none");
  rectification_parameters p;
  p.alpha = a.get_double("--alpha", -1);
  p.max_residual_degrees = a.get_double("--max-residual", 0.5);
  rectification r;
  if (status s = rectify(rig, p, r); !s)
    return fail("--rig '" + a.get("--rig") + "': " + s.message());
  const std::string out_dir = a.get("--out");
  const char* names[3] = {"left.png", "right.png", "top.png"};
  outputs out;
  std::string wrote;
  for (int k = 0; k < (top ? 3 : 2); ++k) {
    const std::string path = out_dir + "/" + names[k];
    if (raw[k].bits == 16) {
      image<std::uint16_t> rectified;
      if (status s = rectify_image(rig, r, k, raw[k].grey.view(), rectified); !s)
        return fail(std::string(options[k]) + ": " + s.message());
      out.add(path, encode_png16(rectified.view()));
    } else {
      image<std::uint8_t> grey(raw[k].grey.width(), raw[k].grey.height()), rectified;
      for (int y = 0; y < grey.height(); ++y)
        for (int x = 0; x < grey.width(); ++x)
          grey(x, y) = static_cast<std::uint8_t>(raw[k].grey(x, y));
      if (status s = rectify_image(rig, r, k, grey.view(), rectified); !s)
        return fail(std::string(options[k]) + ": " + s.message());
      std::vector<std::uint8_t> rows;  // encode_png takes packed rows
      for (int y = 0; y < rectified.height(); ++y)
        rows.insert(rows.end(), rectified.view().row(y),
                    rectified.view().row(y) + rectified.width());
      out.add(path, encode_png(rows.data(), rectified.width(), rectified.height(), 1));
    }
    wrote += (k ? ", " : "") + path;
  }
  out.add(out_dir + "/rig.json", rig_json(r.rectified));
  if (!make_folders(out_dir))
    return fail("cannot create the folder '" + out_dir + "': " + std::strerror(errno));
  if (!out.commit(error)) return fail(error);
  const camera_model& b = r.rectified.base;
  char line[256];
  std::snprintf(line, sizeof line, "f %.2f px, principal point (%.2f, %.2f), baseline %.4f m", b.fx,
                b.cx, b.cy, -r.rectified.right.translation[0]);
  std::string summary = line;
  if (top) {
    std::snprintf(line, sizeof line, ", vertical %.4f m (residual %.3f degrees)",
                  r.rectified.top.translation[1], r.residual_degrees);
    summary += line;
  }
  std::printf("tristereo rectify: %dx%d, %s; wrote %s and %s/rig.json\n", b.width, b.height,
              summary.c_str(), wrote.c_str(), out_dir.c_str());
  return 0;
}

struct scene_row {
  std::string name;
  std::string method = "tristereo";
  int disparities = 0;
  // where the scene gives its geometry: the median of |Z - Z_truth| / Z_truth (%) and of
  // |Z - Z_truth| (m) over the pixels with a disparity and a true one, Z = f B / (d + doffs)
  double depth_relative = NAN, depth_absolute = NAN;
  accuracy all;
  std::vector<std::pair<std::string, accuracy>> masks;
  double density = 0;
  double ms = 0;
};

void print_table(const std::vector<scene_row>& rows, const std::vector<std::string>& labels) {
  std::printf("| scene | N | bad-1 | bad-2 | bad-4 |");
  for (const auto& l : labels)
    std::printf(" %s bad-1 | %s bad-2 | %s bad-4 |", l.c_str(), l.c_str(), l.c_str());
  const bool wires = std::find(labels.begin(), labels.end(), "wire") != labels.end();
  std::printf("%s density | ms |\n|---|---:|---:|---:|---:|", wires ? " wire recall |" : "");
  for (std::size_t i = 0; i < labels.size(); ++i) std::printf("---:|---:|---:|");
  std::printf("%s---:|---:|\n", wires ? "---:|" : "");
  // columns: bad-1/2/4, then per mask bad-1/2/4, then wire recall, density, ms
  std::vector<double> sum(3 + 3 * labels.size() + 3, 0.0);
  std::vector<int> count(sum.size(), 0);
  auto cell = [&](std::size_t column, double v, int digits = 2) {
    if (!std::isnan(v)) {
      sum[column] += v;
      ++count[column];
    }
    std::printf(" %s |", fmt(v, digits).c_str());
  };
  for (const auto& r : rows) {
    std::printf("| %s | %d |", r.name.c_str(), r.disparities);
    for (int i = 0; i < 3; ++i) cell(static_cast<std::size_t>(i), r.all.bad_percent(i));
    for (std::size_t l = 0; l < labels.size(); ++l) {
      const accuracy* m = nullptr;
      for (const auto& p : r.masks)
        if (p.first == labels[l]) m = &p.second;
      for (int i = 0; i < 3; ++i)
        cell(3 + 3 * l + static_cast<std::size_t>(i), m ? m->bad_percent(i) : NAN);
    }
    if (wires) {
      // wire recall: wire pixels valid and within 2 px of the wire's own disparity
      double recall = NAN;
      for (const auto& p : r.masks)
        if (p.first == "wire" && p.second.pixels > 0) recall = 100.0 - p.second.bad2();
      cell(sum.size() - 3, recall);
    }
    cell(sum.size() - 2, r.density);
    cell(sum.size() - 1, r.ms, 1);
    std::printf("\n");
  }
  std::printf("| **mean** | |");
  for (std::size_t i = 0; i < sum.size(); ++i) {
    if (i == sum.size() - 3 && !wires) continue;
    std::printf(" %s |",
                count[i] ? fmt(sum[i] / count[i], i + 1 == sum.size() ? 1 : 2).c_str() : "-");
  }
  std::printf("\n");
}

std::string json_rows(const std::vector<scene_row>& rows) {
  auto acc = [](const accuracy& a) {
    return json{{"pixels", a.pixels},
                {"bad1", json_number(a.bad1(), 4)},
                {"bad2", json_number(a.bad2(), 4)},
                {"bad4", json_number(a.bad4(), 4)}};
  };
  json all = json::array();
  for (const auto& r : rows) {
    json row = {{"scene", r.name},
                {"method", r.method},
                {"disparities", r.disparities},
                {"all", acc(r.all)}};
    for (const auto& m : r.masks) row[m.first] = acc(m.second);
    if (!std::isnan(r.depth_relative))
      row["depth"] = {{"median_relative_percent", json_number(r.depth_relative, 4)},
                      {"median_absolute_m", json_number(r.depth_absolute, 5)}};
    row["density"] = json_number(r.density, 4);
    row["ms"] = json_number(r.ms, 3);
    all.push_back(row);
  }
  return dump(all, 2) + "\n";
}

// The options of eval, in the order --help lists them.
void declare_eval_options(arguments& a) {
  a.set_group("Dataset");
  a.add_text(
      "--dataset", "DIR",
      "a scene folder (left.png, right.png, gt.pfm, ...) or a folder of scene folders; required");
  a.add_choice("--cameras", {"2", "3"}, "2: binocular, 3: trinocular (every scene needs a top.png)",
               "2");
  a.add_flag("--polarized", "match each scene's polar_raw.png as the base (polarization pipeline)");
  a.add_flag("--wires", "merge semantic wire triangulation into each result");
  a.add_text("--json", "FILE", "also write the rows as JSON (metrics without pixels are null)");
  a.add_choice("--baseline", {"opencv"},
               "also run OpenCV's StereoSGBM on each scene (builds with OpenCV)", "none");
  a.set_group("Matching");
  add_match_options(a, false);
  a.set_group("Polarization (with --polarized)");
  add_polar_options(a);
  a.set_footer("The table goes to stdout, one progress line per scene to stderr.");
}

// What eval does to every scene, read once from its options.
struct eval_options {
  match_config base;
  bool polar = false, wires = false, opencv = false;
  bool given_ratio = false, given_disparities = false;  // else each scene's own is used
};

// The rows so far: ours and, with --baseline, OpenCV's; labels: every scene's masks, in order.
struct eval_rows {
  std::vector<scene_row> ours, theirs;
  std::vector<std::string> labels;
};

// The scene's checks against the options, and its configuration: the scene's vertical
// baseline ratio and disparities unless given.
bool scene_config(const eval_options& o, const scene& s, const std::string& folder, match_config& c,
                  std::string& error) {
  if (s.truth.empty()) return refuse(error, "scene '" + folder + "' has no gt.pfm");
  if (o.base.cameras == 3 && s.top.empty())
    return refuse(error, "scene '" + folder + "' has no top.png (needed by --cameras 3)");
  if (o.polar && s.polar_raw.empty())
    return refuse(error, "scene '" + folder + "' has no polar_raw.png (needed by --polarized)");
  c = o.base;
  if (!o.given_ratio) c.parameters.vertical_ratio = static_cast<float>(s.baseline_ratio);
  if (!o.given_disparities) {
    if (s.disparities == 0)
      return refuse(error, "scene '" + folder + "' gives no num_disparities; pass -d N");
    c.parameters.disparities = match_config::default_parameters(s.disparities).disparities;
  }
  if (!check_match_config(c, s.left.width(), error))
    return refuse(error, "scene '" + s.name + "': " + error);
  return true;
}

// One run of the dense or the polarized matcher, then the wires; elapsed: their time in ms.
// Errors are the bare messages (the caller names the scene).
bool match_scene(const eval_options& o, match_config& c, const scene& s, image<float>& disparity,
                 double& elapsed, std::string& error) {
  status st;
  image<std::uint8_t> intensity;  // the polarized pipeline's base image, for the wires
  if (o.polar) {
    if (s.polar_bits != 0) c.mosaic.bits = s.polar_bits;
    for (int i = 0; i < 4; ++i) c.mosaic.pattern.angles[i] = s.polar_pattern[i];
    auto matcher = make_polarized(c, s.left.width(), s.left.height(), st);
    if (!matcher) return refuse(error, st.message());
    if (status r =
            matcher->compute(s.polar_raw.view(), s.right.view(), s.top.view(), disparity.view());
        !r)
      return refuse(error, r.message());
    elapsed = matcher->timing().total;
    if (o.wires) intensity = intensity_of(*matcher);
  } else {
    auto matcher = make_matcher(c, s.left.width(), s.left.height(), st);
    if (!matcher) return refuse(error, st.message());
    if (status r = matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view());
        !r)
      return refuse(error, r.message());
    elapsed = matcher->timing().total;
  }
  if (!o.wires) return true;
  const image_view<const std::uint8_t> none[3] = {};
  long n = 0;
  if (status r = run_wires(c, o.polar ? intensity.view() : s.left.view(), s.right.view(),
                           c.cameras == 3 ? s.top.view() : image_view<const std::uint8_t>{}, none,
                           disparity.view(), n, elapsed);
      !r)
    return refuse(error, std::string("wires: ") + r.message());
  return true;
}

// A row of the table: d against the scene's truth, on all known pixels and on each mask.
scene_row score(const scene& s, const match_config& c, const image<float>& d, double ms) {
  scene_row row;
  row.name = s.name;
  row.disparities = c.parameters.disparities;
  row.all = evaluate(d.view(), s.truth.view());
  for (const auto& m : s.masks)
    row.masks.emplace_back(m.first, evaluate(d.view(), s.truth.view(), m.second.view()));
  row.density = density(d.view());
  row.ms = ms;
  if (s.has_geometry) {
    std::vector<double> relative, absolute;
    const stereo_geometry& g = s.geometry;
    for (int y = 0; y < d.height(); ++y)
      for (int x = 0; x < d.width(); ++x) {
        const double t = s.truth(x, y) + g.doffs, e = d(x, y) + g.doffs;
        if (!std::isfinite(t) || !std::isfinite(e) || t <= 0 || e <= 0) continue;
        const double z_true = g.focal * g.baseline / t, z = g.focal * g.baseline / e;
        relative.push_back(100.0 * std::fabs(z - z_true) / z_true);
        absolute.push_back(std::fabs(z - z_true));
      }
    auto median = [](std::vector<double>& v) {
      if (v.empty()) return static_cast<double>(NAN);
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    row.depth_relative = median(relative);
    row.depth_absolute = median(absolute);
  }
  return row;
}

// One scene folder: its rows (ours, then OpenCV's) and a progress line for each on stderr.
bool eval_scene(const eval_options& o, const std::string& folder, eval_rows& rows,
                std::string& error) {
  scene s;
  if (!load_scene(folder, s, error)) return false;
  match_config c;
  if (!scene_config(o, s, folder, c, error)) return false;
  for (const auto& m : s.masks)
    if (std::find(rows.labels.begin(), rows.labels.end(), m.first) == rows.labels.end())
      rows.labels.push_back(m.first);
  image<float> disparity(s.left.width(), s.left.height());
  double elapsed = 0;
  if (!match_scene(o, c, s, disparity, elapsed, error))
    return refuse(error, "scene '" + s.name + "': " + error);
  rows.ours.push_back(score(s, c, disparity, elapsed));
  std::fprintf(stderr, "tristereo eval: %s  %dx%d N=%d  bad-2 %.2f %%  %.1f ms\n", s.name.c_str(),
               s.left.width(), s.left.height(), c.parameters.disparities,
               rows.ours.back().all.bad2(), rows.ours.back().ms);
  if (o.opencv) {
    opencv_result r;
    opencv_sgbm(s.left.view(), s.right.view(), c.parameters.disparities, disparity.view(), r,
                sgbm_mode::sgbm, c.threads, c.parameters.min_disparity);
    rows.theirs.push_back(score(s, c, disparity, r.milliseconds));
    rows.theirs.back().method = "opencv-sgbm";
    std::fprintf(stderr, "tristereo eval: %s  OpenCV SGBM bad-2 %.2f %%  %.1f ms\n", s.name.c_str(),
                 rows.theirs.back().all.bad2(), r.milliseconds);
  }
  return true;
}

// The table (then OpenCV's under it); returns the rows for --json, each of ours followed by
// OpenCV's on the same scene.
// Depth errors, for the scenes that give their geometry (scene.json's rig).
void print_depth_table(const std::vector<scene_row>& rows) {
  bool any = false;
  for (const auto& r : rows) any = any || !std::isnan(r.depth_relative);
  if (!any) return;
  std::printf(
      "\nDepth Z = f B / (d + doffs) against the truth's, medians over the pixels with both "
      "(dZ / Z = dd / (d + doffs) to first order):\n\n| scene | |dZ| / Z %% | |dZ| m |\n"
      "|---|---:|---:|\n");
  for (const auto& r : rows)
    if (!std::isnan(r.depth_relative))
      std::printf("| %s | %s | %s |\n", r.name.c_str(), fmt(r.depth_relative, 2).c_str(),
                  fmt(r.depth_absolute, 3).c_str());
}

std::vector<scene_row> print_eval_tables(const eval_rows& rows, bool opencv) {
  print_table(rows.ours, rows.labels);
  print_depth_table(rows.ours);
  if (!opencv) return rows.ours;
  std::printf("\nOpenCV %s StereoSGBM (MODE_SGBM, blockSize 7, P1 8*49, P2 32*49):\n\n",
              opencv_version().c_str());
  print_table(rows.theirs, rows.labels);
  std::vector<scene_row> merged;
  for (std::size_t i = 0; i < rows.ours.size(); ++i) {
    merged.push_back(rows.ours[i]);
    merged.push_back(rows.theirs[i]);
  }
  return merged;
}

int cmd_eval(const std::vector<std::string>& args) {
  arguments a("eval",
              "Match every scene folder under --dataset (or the one scene folder it names) and "
              "print a table of\n"
              "bad-1/2/4 on all known pixels and on each mask, wire recall, density and time.");
  declare_eval_options(a);
  std::string error;
  int rc = 0;
  if (!a.parse(args, rc, error)) return rc ? fail(error) : rc;
  if (!a.has("--dataset")) return fail("missing --dataset DIR");
  eval_options o;
  if (!read_match_config(a, false, o.base, error)) return fail(error);
  o.base.cameras = static_cast<int>(a.get_int("--cameras", 2));
  o.polar = a.has("--polarized");
  o.wires = a.has("--wires");
  if (o.polar && !read_polar_config(a, o.base, error)) return fail(error);
  o.opencv = a.has("--baseline");
  if (o.opencv && !opencv_available())
    return fail("--baseline opencv: this tristereo was built without OpenCV");
  o.given_ratio = a.has("--vertical-ratio");
  o.given_disparities = a.has("-d");
  const auto folders = list_scenes(a.get("--dataset"));
  if (folders.empty())
    return fail("no scene folders (with a left.png) under '" + a.get("--dataset") + "'");
  eval_rows rows;
  for (const auto& folder : folders)
    if (!eval_scene(o, folder, rows, error)) return fail(error);
  const std::vector<scene_row> all = print_eval_tables(rows, o.opencv);
  if (a.has("--json")) {
    if (status s = io::write_file(a.get("--json"), json_rows(all)); !s)
      return fail("cannot write '" + a.get("--json") + "': " + s.message());
  }
  return 0;
}

// The demo's scene: the source tree's cones when present, else the installed copy.
std::string default_demo_scene() {
  for (const char* folder : {TRISTEREO_DEMO_SCENE, TRISTEREO_DEMO_SCENE_INSTALLED})
    if (is_dir(folder)) return folder;
  return std::string();
}

// The scene folder and the output folder (no trailing slash), which must differ.
bool demo_folders(const arguments& a, std::string& folder, std::string& out_dir,
                  std::string& error) {
  folder = a.has("--scene") ? a.get("--scene") : default_demo_scene();
  if (folder.empty())
    return refuse(error, "no demo scene: neither " TRISTEREO_DEMO_SCENE
                         " nor " TRISTEREO_DEMO_SCENE_INSTALLED " exists; pass --scene DIR");
  out_dir = a.get("--out", "tristereo-demo");
  while (out_dir.size() > 1 && out_dir.back() == '/') out_dir.pop_back();
  if (is_dir(out_dir) && absolute(out_dir) == absolute(folder))
    return refuse(
        error,
        "--out " + out_dir +
            " is the scene folder; the demo writes its outputs elsewhere (pick another --out)");
  return true;
}

// The scene's default configuration, matched five times; best: the fastest run's ms.
bool run_demo(const scene& s, int threads, match_config& c, image<float>& disparity, double& best,
              std::string& error) {
  c.parameters = match_config::default_parameters(s.disparities);
  c.threads = threads;
  if (!check_match_config(c, s.left.width(), error)) return false;
  status st;
  auto matcher = make_matcher(c, s.left.width(), s.left.height(), st);
  if (!matcher) return refuse(error, st.message());
  if (status r = matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view());
      !r)
    return refuse(error, r.message());
  best = matcher->timing().total;
  for (int i = 0; i < 4; ++i) {  // the first run warms caches; report the best of five
    matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view());
    best = std::min(best, matcher->timing().total);
  }
  return true;
}

// OpenCV's StereoSGBM on the same scene, best of 3; its bad-2 where the scene has a truth.
void print_demo_opencv(const scene& s, const match_config& c) {
  image<float> theirs(s.left.width(), s.left.height());
  opencv_result r;
  double their_best = 1e30;
  for (int i = 0; i < 3; ++i) {
    opencv_sgbm(s.left.view(), s.right.view(), s.disparities, theirs.view(), r, sgbm_mode::sgbm,
                c.threads);
    their_best = std::min(their_best, r.milliseconds);
  }
  if (!s.truth.empty())
    std::printf("  OpenCV %s StereoSGBM: bad-2 %.2f %%, %.1f ms (best of 3)\n",
                opencv_version().c_str(), evaluate(theirs.view(), s.truth.view()).bad2(),
                their_best);
}

// The report: the scene and configuration, bad-2 where there is a truth, speed, files.
void print_demo_report(const scene& s, const match_config& c, const image<float>& disparity,
                       double best, const std::string& png, const std::string& pfm) {
  std::printf(
      "tristereo demo: scene %s, %dx%d, %d disparities, census %s, %d paths, %d pyramid levels\n",
      s.name.c_str(), s.left.width(), s.left.height(), s.disparities, c.census.c_str(), c.paths,
      c.scales);
  if (!s.truth.empty()) {
    const accuracy all = evaluate(disparity.view(), s.truth.view());
    std::printf("  bad-2 (all known pixels): %.2f %%\n", all.bad2());
    for (const auto& m : s.masks)
      std::printf("  bad-2 (%s): %.2f %%\n", m.first.c_str(),
                  evaluate(disparity.view(), s.truth.view(), m.second.view()).bad2());
  }
  std::printf(
      "  time: %.1f ms (best of 5, %d thread%s), %.0f million disparity evaluations per second\n",
      best, c.threads, c.threads == 1 ? "" : "s",
      static_cast<double>(s.left.width()) * s.left.height() * s.disparities / (best * 1e3));
  if (opencv_available()) print_demo_opencv(s, c);
  std::printf("  wrote %s and %s\n", png.c_str(), pfm.c_str());
}

int cmd_demo(const std::vector<std::string>& args) {
  arguments a("demo",
              "Match the built-in cones scene (Middlebury 2003), print its accuracy and speed, and "
              "write the\n"
              "disparity (PFM) and its colour picture with a legend (PNG) into --out.");
  a.add_text("--scene", "DIR", "the scene folder to match",
             "the source tree's cones (" TRISTEREO_DEMO_SCENE
             "), else the installed copy (" TRISTEREO_DEMO_SCENE_INSTALLED ")");
  a.add_text("--out", "DIR", "folder for the outputs, created if missing; never the scene folder",
             "./tristereo-demo");
  a.add_int("--threads", 1, 256, "worker threads", "1");
  std::string error, folder, out_dir;
  int rc = 0;
  if (!a.parse(args, rc, error)) return rc ? fail(error) : rc;
  if (!demo_folders(a, folder, out_dir, error)) return fail(error);
  scene s;
  if (!load_scene(folder, s, error)) return fail(error);
  if (s.disparities == 0) return fail("scene '" + folder + "' gives no num_disparities");
  match_config c;
  image<float> disparity(s.left.width(), s.left.height());
  double best = 0;
  if (!run_demo(s, static_cast<int>(a.get_int("--threads", 1)), c, disparity, best, error))
    return fail(error);
  if (!make_folders(out_dir))
    return fail("cannot create the folder '" + out_dir + "': " + std::strerror(errno));
  const std::string png = absolute(out_dir) + "/tristereo_disparity.png",
                    pfm = absolute(out_dir) + "/tristereo_disparity.pfm";
  outputs out;
  out.add(pfm, io::encode_pfm(disparity.view()));
  out.add(png, colour_png(disparity, s.disparities, true));
  if (!out.commit(error)) return fail(error);
  print_demo_report(s, c, disparity, best, png, pfm);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return fail("missing command: match, eval, scene or demo (try tristereo --help)");
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "match") return cmd_match(args);
  if (command == "eval") return cmd_eval(args);
  if (command == "rectify") return cmd_rectify(args);
  if (command == "demo") return cmd_demo(args);
#if TRISTEREO_WITH_RENDER
  if (command == "scene") return tristereo::tool::cmd_scene(args);
#endif
  if (command == "--help" || command == "-h" || command == "help") return usage();
  if (command == "--version") {
    std::printf("tristereo %d.%d.%d (%s)\n", TRISTEREO_VERSION_MAJOR, TRISTEREO_VERSION_MINOR,
                TRISTEREO_VERSION_PATCH, tristereo::simd::default_arch::name());
    return 0;
  }
  std::string near;
  for (const char* known : {"match", "eval", "rectify", "scene", "demo", "--help", "--version"})
    if (edit_distance(command, known) <= 2) near = known;
  return fail(
      "unknown command '" + command + "': use match, eval, rectify, scene or demo" +
      (near.empty() ? std::string(" (try tristereo --help)") : " (did you mean " + near + "?)"));
}
