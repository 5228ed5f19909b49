// tristereo: the command-line tool (DESIGN.md, "The command-line tool").
//   tristereo match --left B.png --right R.png -d N [options] --output disp.pfm [--color disp.png] [--timing]
//   tristereo eval  --dataset DIR [match options] [--json FILE] [--baseline opencv]
//   tristereo demo  [--scene DIR]
// Errors: one line on stderr, exit status 2, and no output file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <tristereo/io/file.hpp>
#include <tristereo/io/pfm.hpp>
#include <tristereo/tristereo.hpp>

#include "image_io.hpp"
#include "matcher.hpp"
#include "metrics.hpp"
#include "opencv_baseline.hpp"
#include "options.hpp"
#include "scene.hpp"
#if TRISTEREO_WITH_RENDER
#include "scene_command.hpp"
#endif

#ifndef TRISTEREO_DEMO_SCENE
#define TRISTEREO_DEMO_SCENE "tests/data/middlebury/cones"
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
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Output files are encoded first, then all created as temporaries, then all renamed: an error
// anywhere leaves none of them behind.
class outputs {
 public:
  void add(const std::string& path, std::string bytes) { files_.push_back({path, std::move(bytes)}); }
  // On failure, error names the file: "cannot write 'x.png': cannot create output file".
  bool commit(std::string& error) {
    std::vector<std::unique_ptr<io::atomic_file>> open;
    for (const auto& f : files_) {
      open.push_back(std::make_unique<io::atomic_file>(f.path));
      if (f.bytes.empty() || !open.back()->is_open() || !open.back()->write(f.bytes.data(), f.bytes.size())) {
        error = "cannot write '" + f.path + "': " + (f.bytes.empty() ? "cannot encode it" : "cannot create the file");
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

std::string colour_png(const image<float>& disparity, int disparities) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(disparity.width()) * disparity.height() * 3);
  colourise(disparity.view(), static_cast<float>(disparities), rgb.data());
  return encode_png(rgb.data(), disparity.width(), disparity.height(), 3);
}

std::string fmt(double v, int digits = 2) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void print_timing(int run, int width, int height, const match_config& c, const matcher_timing& t) {
  const double mde = static_cast<double>(width) * height * c.parameters.disparities / (t.total * 1e3);
  std::printf(
      "{\"run\": %d, \"width\": %d, \"height\": %d, \"disparities\": %d, \"census\": \"%s\", \"paths\": %d, "
      "\"scales\": %d, \"threads\": %d, \"census_ms\": %.3f, \"hierarchy_ms\": %.3f, \"forward_ms\": %.3f, "
      "\"backward_ms\": %.3f, \"total_ms\": %.3f, \"mde_per_s\": %.1f}\n",
      run, width, height, c.parameters.disparities, c.census.c_str(), c.paths, c.scales, c.threads, t.census,
      t.hierarchy, t.forward, t.backward, t.total, mde);
}

int usage() {
  std::printf(
               "usage:\n"
               "  tristereo match --left B.png --right R.png -d N --output disp.pfm [--color disp.png]\n"
               "                  [--census 5x5|7x7|9x7] [--scales 1|2|3] [--paths 4|8] [--p1 N] [--p2 N]\n"
               "                  [--upsample unbiased|paper] [--spatial nearest|bilinear] [--level-weights W0,W1,W2]\n"
               "                  [--adaptive-p2 S] [--uniqueness R] [--lr-check N] [--no-subpixel]\n"
               "                  [--exact-sums] [--threads N] [--repeat N] [--timing]\n"
               "                  [--top T.png [--weighting structure|sum] [--vertical-ratio R]]\n"
               "                  [--polar-raw P.png (instead of --left) [--polar-pattern A,B,C,D] [--polar-bits N]\n"
               "                   [--dolp dolp.png] [--dolp-threshold T] [--specular-cleanup R] [--span-gap N]\n"
               "                   [--reflection-reach N] [--no-plane-fill]]\n"
               "                  [--wires [--wire-prob-left L.png] [--wire-prob-right R.png] [--wire-prob-top T.png]]\n"
               "  tristereo eval  --dataset DIR [-d N] [--cameras 2|3] [--polarized] [--wires] [match options] [--json FILE]\n"
               "                  [--baseline opencv]\n"
               "  tristereo scene --preset NAME --seed S --out DIR | --all --out DIR | --list\n"
               "  tristereo demo  [--scene DIR]\n");
  return 0;
}

int cmd_match(const std::vector<std::string>& args) {
  std::set<std::string> valued = match_valued_options();
  valued.insert({"--left", "--right", "--top", "--polar-raw", "--output", "--color", "--repeat", "--dolp",
                 "--polar-pattern", "--polar-bits", "--wire-prob-left", "--wire-prob-right", "--wire-prob-top"});
  valued.insert(polar_valued_options().begin(), polar_valued_options().end());
  std::set<std::string> flags = match_flag_options();
  flags.insert({"--timing", "--wires", "--no-plane-fill"});
  arguments a;
  std::string error;
  if (!a.parse(args, valued, flags, error)) return fail(error);
  match_config c;
  if (!read_match_config(a, true, c, error)) return fail(error);
  const bool wires = a.has("--wires");
  if (!wires && (a.has("--wire-prob-left") || a.has("--wire-prob-right") || a.has("--wire-prob-top")))
    return fail("--wire-prob-left/-right/-top need --wires");
  if (a.has("--wire-prob-top") && !a.has("--top")) return fail("--wire-prob-top needs --top");
  const bool polar = a.has("--polar-raw");
  if (polar && a.has("--left")) return fail("--polar-raw replaces --left: give one of them");
  if (!polar && !a.has("--left")) return fail("missing --left B.png (or --polar-raw P.png)");
  if (!polar && (a.has("--dolp") || a.has("--polar-pattern") || a.has("--polar-bits") || a.has("--no-plane-fill")))
    return fail("--dolp, --polar-pattern, --polar-bits and --no-plane-fill need --polar-raw");
  if (a.has("--dolp") && !ends_with(a.get("--dolp"), ".png")) return fail("--dolp must name a .png file, got '" + a.get("--dolp") + "'");
  if (polar && !read_polar_config(a, c, error)) return fail(error);
  if (!a.has("--right")) return fail("missing --right R.png");
  if (!a.has("--output")) return fail("missing --output disp.pfm");
  const std::string output = a.get("--output"), colour = a.get("--color");
  if (!ends_with(output, ".pfm")) return fail("--output must name a .pfm file, got '" + output + "'");
  if (a.has("--color") && !ends_with(colour, ".png")) return fail("--color must name a .png file, got '" + colour + "'");
  long repeat = 1;
  if (!a.get_int("--repeat", 1, 100000, repeat, error)) return fail(error);

  image<std::uint8_t> left, right;
  decoded raw;
  const std::string base_option = polar ? "--polar-raw" : "--left";
  if (polar) {
    if (status s = load_image(a.get("--polar-raw"), raw); !s)
      return fail("cannot read '" + a.get("--polar-raw") + "': " + s.message());
    if (c.mosaic.bits == 0) c.mosaic.bits = raw.bits == 8 ? 8 : 12;  // 16-bit PNGs carry 12-bit sensors by default
    if (raw.significant_bits > c.mosaic.bits)
      return fail("--polar-raw has samples of " + std::to_string(raw.significant_bits) + " bits but --polar-bits is " +
                  std::to_string(c.mosaic.bits));
    if (raw.grey.width() % 2 != 0 || raw.grey.height() % 2 != 0)
      return fail("--polar-raw mosaic must have an even width and height, got " + std::to_string(raw.grey.width()) + "x" +
                  std::to_string(raw.grey.height()));
  } else if (status s = load_grey8(a.get("--left"), left); !s) {
    return fail("cannot read '" + a.get("--left") + "': " + s.message());
  }
  const int bw = polar ? raw.grey.width() : left.width(), bh = polar ? raw.grey.height() : left.height();
  if (status s = load_grey8(a.get("--right"), right); !s)
    return fail("cannot read '" + a.get("--right") + "': " + s.message());
  auto size_text = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (right.width() != bw || right.height() != bh)
    return fail(base_option + " is " + size_text(bw, bh) + " but --right is " + size_text(right.width(), right.height()));
  image<std::uint8_t> top;
  if (a.has("--top")) {
    if (status s = load_grey8(a.get("--top"), top); !s) return fail("cannot read '" + a.get("--top") + "': " + s.message());
    if (top.width() != bw || top.height() != bh)
      return fail(base_option + " is " + size_text(bw, bh) + " but --top is " + size_text(top.width(), top.height()));
    c.cameras = 3;
  }
  status st;
  image<float> disparity(bw, bh);
  std::string dolp_png;
  image<std::uint8_t> polar_intensity;
  if (polar) {
    auto matcher = make_polarized(c, bw, bh, st);
    if (!matcher) return fail(st.message());
    for (long run = 1; run <= repeat; ++run) {
      if (status s = matcher->compute(raw.grey.view(), right.view(), top.view(), disparity.view()); !s) return fail(s.message());
      if (a.has("--timing")) {
        const polarized_timing& t = matcher->timing();
        std::printf("{\"run\": %ld, \"width\": %d, \"height\": %d, \"disparities\": %d, \"cameras\": %d, "
                    "\"demosaic_ms\": %.3f, \"match_ms\": %.3f, \"plane_fill_ms\": %.3f, \"total_ms\": %.3f, "
                    "\"specular_regions\": %d, \"filled_regions\": %d}\n",
                    run, bw, bh, c.parameters.disparities, c.cameras, t.demosaic, t.match, t.fill, t.total,
                    matcher->regions(), matcher->filled_regions());
      }
    }
    polar_intensity.resize(bw, bh);
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x) polar_intensity(x, y) = matcher->intensity()(x, y);
    if (a.has("--dolp")) {
      const image_view<const float> d = matcher->dolp();
      std::vector<std::uint8_t> grey(static_cast<std::size_t>(bw) * bh);
      for (int y = 0; y < bh; ++y)
        for (int x = 0; x < bw; ++x) grey[static_cast<std::size_t>(y) * bw + x] = static_cast<std::uint8_t>(std::lround(255.0f * d(x, y)));
      dolp_png = encode_png(grey.data(), bw, bh, 1);
    }
  } else {
    auto matcher = make_matcher(c, bw, bh, st);
    if (!matcher) return fail(st.message());
    for (long run = 1; run <= repeat; ++run) {
      if (status s = matcher->compute(left.view(), right.view(), top.view(), disparity.view()); !s) return fail(s.message());
      if (a.has("--timing")) print_timing(static_cast<int>(run), bw, bh, c, matcher->timing());
    }
  }
  if (wires) {
    image<std::uint8_t> maps[3];
    image_view<const std::uint8_t> probabilities[3];
    const char* names[3] = {"--wire-prob-left", "--wire-prob-right", "--wire-prob-top"};
    for (int k = 0; k < 3; ++k) {
      if (!a.has(names[k])) continue;
      if (status s = load_grey8(a.get(names[k]), maps[k]); !s) return fail("cannot read '" + a.get(names[k]) + "': " + s.message());
      if (maps[k].width() != bw || maps[k].height() != bh)
        return fail(std::string(names[k]) + " is " + size_text(maps[k].width(), maps[k].height()) + " but the images are " +
                    size_text(bw, bh));
      probabilities[k] = maps[k].view();
    }
    long wire_pixels = 0;
    const image_view<const std::uint8_t> base = polar ? polar_intensity.view() : left.view();
    if (status s = apply_wires(c, base, right.view(), top.view(), probabilities, disparity.view(), wire_pixels); !s)
      return fail(std::string("wires: ") + s.message());
    if (a.has("--timing")) std::printf("{\"wire_pixels\": %ld}\n", wire_pixels);
  }
  outputs out;
  out.add(output, io::encode_pfm(disparity.view()));
  if (a.has("--color")) out.add(colour, colour_png(disparity, c.parameters.disparities));
  if (a.has("--dolp")) out.add(a.get("--dolp"), dolp_png);
  if (!out.commit(error)) return fail(error);
  return 0;
}

struct scene_row {
  std::string name;
  std::string method = "tristereo";
  int disparities = 0;
  accuracy all;
  std::vector<std::pair<std::string, accuracy>> masks;
  double density = 0;
  double ms = 0;
};

void print_table(const std::vector<scene_row>& rows, const std::vector<std::string>& labels) {
  std::printf("| scene | N | bad-1 | bad-2 | bad-4 |");
  for (const auto& l : labels) std::printf(" %s bad-1 | %s bad-2 | %s bad-4 |", l.c_str(), l.c_str(), l.c_str());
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
      for (int i = 0; i < 3; ++i) cell(3 + 3 * l + static_cast<std::size_t>(i), m ? m->bad_percent(i) : NAN);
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
    std::printf(" %s |", count[i] ? fmt(sum[i] / count[i], i + 1 == sum.size() ? 1 : 2).c_str() : "-");
  }
  std::printf("\n");
}

std::string json_rows(const std::vector<scene_row>& rows) {
  auto acc = [](const accuracy& a) {
    return "{\"pixels\": " + std::to_string(a.pixels) + ", \"bad1\": " + fmt(a.bad1(), 4) + ", \"bad2\": " + fmt(a.bad2(), 4) +
           ", \"bad4\": " + fmt(a.bad4(), 4) + "}";
  };
  std::string s = "[\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    s += "  {\"scene\": \"" + r.name + "\", \"method\": \"" + r.method + "\", \"disparities\": " +
         std::to_string(r.disparities) + ", \"all\": " + acc(r.all);
    for (const auto& m : r.masks) s += ", \"" + m.first + "\": " + acc(m.second);
    s += ", \"density\": " + fmt(r.density, 4) + ", \"ms\": " + fmt(r.ms, 3) + "}";
    s += i + 1 < rows.size() ? ",\n" : "\n";
  }
  return s + "]\n";
}

int cmd_eval(const std::vector<std::string>& args) {
  std::set<std::string> valued = match_valued_options();
  valued.insert({"--dataset", "--json", "--baseline", "--cameras"});
  valued.insert(polar_valued_options().begin(), polar_valued_options().end());
  std::set<std::string> flags = match_flag_options();
  flags.insert({"--polarized", "--no-plane-fill", "--wires"});
  arguments a;
  std::string error;
  if (!a.parse(args, valued, flags, error)) return fail(error);
  if (!a.has("--dataset")) return fail("missing --dataset DIR");
  match_config base;
  if (!read_match_config(a, false, base, error)) return fail(error);
  long cameras = 2;
  if (!a.get_int("--cameras", 2, 3, cameras, error)) return fail(error);
  base.cameras = static_cast<int>(cameras);
  const bool polar = a.has("--polarized");
  if (polar && !read_polar_config(a, base, error)) return fail(error);
  const bool opencv = a.has("--baseline");
  if (opencv && a.get("--baseline") != "opencv") return fail("--baseline must be 'opencv'");
  if (opencv && !opencv_available()) return fail("--baseline opencv: this tristereo was built without OpenCV");
  const auto folders = list_scenes(a.get("--dataset"));
  if (folders.empty()) return fail("no scene folders (with a left.png) under '" + a.get("--dataset") + "'");

  std::vector<scene_row> ours, theirs;
  std::vector<std::string> labels;
  for (const auto& folder : folders) {
    scene s;
    if (!load_scene(folder, s, error)) return fail(error);
    if (s.truth.empty()) return fail("scene '" + folder + "' has no gt.pfm");
    if (base.cameras == 3 && s.top.empty()) return fail("scene '" + folder + "' has no top.png (needed by --cameras 3)");
    if (polar && s.polar_raw.empty()) return fail("scene '" + folder + "' has no polar_raw.png (needed by --polarized)");
    match_config c = base;
    if (!a.has("--vertical-ratio")) c.parameters.vertical_ratio = static_cast<float>(s.baseline_ratio);
    if (!a.has("-d")) {
      if (s.disparities == 0) return fail("scene '" + folder + "' gives no num_disparities; pass -d N");
      const matcher_parameters d = match_config::default_parameters(s.disparities);
      c.parameters.disparities = d.disparities;
    }
    for (const auto& m : s.masks)
      if (std::find(labels.begin(), labels.end(), m.first) == labels.end()) labels.push_back(m.first);
    status st;
    image<float> disparity(s.left.width(), s.left.height());
    double elapsed = 0;
    if (polar) {
      if (s.polar_bits != 0) c.mosaic.bits = s.polar_bits;
      for (int i = 0; i < 4; ++i) c.mosaic.pattern.angles[i] = s.polar_pattern[i];
      auto matcher = make_polarized(c, s.left.width(), s.left.height(), st);
      if (!matcher) return fail("scene '" + s.name + "': " + st.message());
      if (status r = matcher->compute(s.polar_raw.view(), s.right.view(), s.top.view(), disparity.view()); !r)
        return fail("scene '" + s.name + "': " + r.message());
      elapsed = matcher->timing().total;
      if (a.has("--wires")) {
        image<std::uint8_t> intensity(s.left.width(), s.left.height());
        for (int y = 0; y < intensity.height(); ++y)
          for (int x = 0; x < intensity.width(); ++x) intensity(x, y) = matcher->intensity()(x, y);
        const image_view<const std::uint8_t> none[3] = {};
        long n = 0;
        const auto tw = std::chrono::steady_clock::now();
        if (status r = apply_wires(c, intensity.view(), s.right.view(), c.cameras == 3 ? s.top.view() : image_view<const std::uint8_t>{},
                                   none, disparity.view(), n);
            !r)
          return fail("scene '" + s.name + "': wires: " + r.message());
        elapsed += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tw).count();
      }
    } else {
      auto matcher = make_matcher(c, s.left.width(), s.left.height(), st);
      if (!matcher) return fail("scene '" + s.name + "': " + st.message());
      if (status r = matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view()); !r)
        return fail("scene '" + s.name + "': " + r.message());
      elapsed = matcher->timing().total;
      if (a.has("--wires")) {
        const image_view<const std::uint8_t> none[3] = {};
        long n = 0;
        const auto tw = std::chrono::steady_clock::now();
        if (status r = apply_wires(c, s.left.view(), s.right.view(), c.cameras == 3 ? s.top.view() : image_view<const std::uint8_t>{},
                                   none, disparity.view(), n);
            !r)
          return fail("scene '" + s.name + "': wires: " + r.message());
        elapsed += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tw).count();
      }
    }
    auto score = [&](const image<float>& d, double ms, const std::string& name) {
      scene_row row;
      row.name = name;
      row.disparities = c.parameters.disparities;
      row.all = evaluate(d.view(), s.truth.view());
      for (const auto& m : s.masks) row.masks.emplace_back(m.first, evaluate(d.view(), s.truth.view(), m.second.view()));
      row.density = density(d.view());
      row.ms = ms;
      return row;
    };
    ours.push_back(score(disparity, elapsed, s.name));
    std::fprintf(stderr, "tristereo eval: %s  %dx%d N=%d  bad-2 %.2f %%  %.1f ms\n", s.name.c_str(), s.left.width(),
                 s.left.height(), c.parameters.disparities, ours.back().all.bad2(), ours.back().ms);
    if (opencv) {
      opencv_result r;
      opencv_sgbm(s.left.view(), s.right.view(), c.parameters.disparities, disparity.view(), r, sgbm_mode::sgbm,
                  c.threads);
      theirs.push_back(score(disparity, r.milliseconds, s.name));
      theirs.back().method = "opencv-sgbm";
      std::fprintf(stderr, "tristereo eval: %s  OpenCV SGBM bad-2 %.2f %%  %.1f ms\n", s.name.c_str(),
                   theirs.back().all.bad2(), r.milliseconds);
    }
  }
  std::vector<scene_row> all = ours;
  if (opencv) {
    std::vector<scene_row> merged;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      merged.push_back(ours[i]);
      merged.push_back(theirs[i]);
    }
    print_table(ours, labels);
    std::printf("\nOpenCV %s StereoSGBM (MODE_SGBM, blockSize 7, P1 8*49, P2 32*49):\n\n", opencv_version().c_str());
    print_table(theirs, labels);
    all = merged;
  } else {
    print_table(ours, labels);
  }
  if (a.has("--json")) {
    if (status s = io::write_file(a.get("--json"), json_rows(all)); !s)
      return fail("cannot write '" + a.get("--json") + "': " + s.message());
  }
  return 0;
}

int cmd_demo(const std::vector<std::string>& args) {
  arguments a;
  std::string error;
  if (!a.parse(args, {"--scene", "--threads"}, {}, error)) return fail(error);
  const std::string folder = a.get("--scene", TRISTEREO_DEMO_SCENE);
  scene s;
  if (!load_scene(folder, s, error)) return fail(error);
  if (s.disparities == 0) return fail("scene '" + folder + "' gives no num_disparities");
  match_config c;
  c.parameters = match_config::default_parameters(s.disparities);
  long threads = 1;
  if (!a.get_int("--threads", 1, 256, threads, error)) return fail(error);
  c.threads = static_cast<int>(threads);
  status st;
  auto matcher = make_matcher(c, s.left.width(), s.left.height(), st);
  if (!matcher) return fail(st.message());
  image<float> disparity(s.left.width(), s.left.height());
  if (status r = matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view()); !r) return fail(r.message());
  double best = matcher->timing().total;
  for (int i = 0; i < 4; ++i) {  // the first run warms caches; report the best of five
    matcher->compute(s.left.view(), s.right.view(), s.top.view(), disparity.view());
    best = std::min(best, matcher->timing().total);
  }
  const std::string png = folder + "/tristereo_disparity.png", pfm = folder + "/tristereo_disparity.pfm";
  outputs out;
  out.add(pfm, io::encode_pfm(disparity.view()));
  out.add(png, colour_png(disparity, s.disparities));
  if (!out.commit(error)) return fail(error);
  std::printf("tristereo demo: scene %s, %dx%d, %d disparities, census %s, %d paths, %d pyramid levels\n", s.name.c_str(),
              s.left.width(), s.left.height(), s.disparities, c.census.c_str(), c.paths, c.scales);
  if (!s.truth.empty()) {
    const accuracy all = evaluate(disparity.view(), s.truth.view());
    std::printf("  bad-2 (all known pixels): %.2f %%\n", all.bad2());
    for (const auto& m : s.masks)
      std::printf("  bad-2 (%s): %.2f %%\n", m.first.c_str(), evaluate(disparity.view(), s.truth.view(), m.second.view()).bad2());
  }
  std::printf("  time: %.1f ms (best of 5, %d thread%s), %.0f million disparity evaluations per second\n", best,
              c.threads, c.threads == 1 ? "" : "s", static_cast<double>(s.left.width()) * s.left.height() * s.disparities / (best * 1e3));
  if (opencv_available()) {
    image<float> theirs(s.left.width(), s.left.height());
    opencv_result r;
    double their_best = 1e30;
    for (int i = 0; i < 3; ++i) {
      opencv_sgbm(s.left.view(), s.right.view(), s.disparities, theirs.view(), r, sgbm_mode::sgbm, c.threads);
      their_best = std::min(their_best, r.milliseconds);
    }
    if (!s.truth.empty())
      std::printf("  OpenCV %s StereoSGBM: bad-2 %.2f %%, %.1f ms (best of 3)\n", opencv_version().c_str(),
                  evaluate(theirs.view(), s.truth.view()).bad2(), their_best);
  }
  std::printf("  wrote %s and %s\n", png.c_str(), pfm.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return fail("missing command: match, eval or demo (try tristereo --help)");
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "match") return cmd_match(args);
  if (command == "eval") return cmd_eval(args);
  if (command == "demo") return cmd_demo(args);
#if TRISTEREO_WITH_RENDER
  if (command == "scene") return tristereo::tool::cmd_scene(args);
#endif
  if (command == "--help" || command == "-h" || command == "help") return usage();
  if (command == "--version") {
    std::printf("tristereo %d.%d.%d (%s)\n", TRISTEREO_VERSION_MAJOR, TRISTEREO_VERSION_MINOR, TRISTEREO_VERSION_PATCH,
                tristereo::simd::default_arch::name());
    return 0;
  }
  return fail("unknown command '" + command + "': use match, eval, scene or demo (try tristereo --help)");
}
