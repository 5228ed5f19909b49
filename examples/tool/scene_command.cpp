#include "scene_command.hpp"

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "options.hpp"
#include "render/presets.hpp"
#include "render/scene_folder.hpp"

namespace tristereo {
namespace tool {

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "tristereo: %s\n", message.c_str());
  return 2;
}

std::string scene_name(const std::string& preset, std::uint64_t seed) {
  return preset + "_" + std::to_string(seed);
}

}  // namespace

int cmd_scene(const std::vector<std::string>& args) {
  arguments a("scene",
              "Render a synthetic trinocular + polarization scene folder with exact ground truth.");
  a.add_text("--preset", "NAME", "the scene to render (--list names them); required unless --all");
  a.add_int("--seed", 0, LONG_MAX, "random seed of the preset's variations", "1");
  a.add_text("--out", "DIR",
             "the scene folder to write (replaced whole if tristereo wrote it); required");
  a.add_flag("--all",
             "render the standard set, one sub-folder per scene, with a dataset.json (no --preset, "
             "--seed)");
  a.add_flag("--list", "print the presets and their descriptions");
  a.add_int("--width", 32, 8192, "image width in px", "the preset's");
  a.add_int("--height", 32, 8192, "image height in px", "the preset's");
  a.add_int("--threads", 1, 256, "render threads", "1");
  a.add_number("--baseline-ratio", 0.1, 10.0, "vertical over horizontal baseline",
               "the preset's (1: equal baselines)");
  a.add_flag("--unrectified",
             "raw cameras: rotations up to 3 degrees, unequal pinholes, lens distortion (k1 in "
             "[-0.3, 0.1]); scene.json's calibration gives the rig, gt.pfm and the masks are the "
             "rectified base camera's");
  a.add_number("--k1", -0.5, 0.5, "with --unrectified: every camera's k1", "drawn from the seed");
  std::string names;
  for (const auto& p : render::presets())
    names += (names.empty() ? "" : ", ") + std::string(p.name);
  a.set_footer("Presets: " + names +
               ".\nA progress line per scene goes to stderr, the summary to stdout.");
  std::string error;
  int rc = 0;
  if (!a.parse(args, rc, error)) return rc ? fail(error) : rc;
  if (a.has("--list")) {
    for (const auto& p : render::presets()) std::printf("%-18s %s\n", p.name, p.description);
    return 0;
  }
  const long seed = a.get_int("--seed", 1), width = a.get_int("--width", 0),
             height = a.get_int("--height", 0), threads = a.get_int("--threads", 1);
  const double ratio = a.get_double("--baseline-ratio", 0);  // 0: the preset's (equal baselines)
  if (!a.has("--out")) return fail("missing --out DIR");
  const bool all = a.has("--all");
  if (all && (a.has("--preset") || a.has("--seed")))
    return fail("--all renders the standard set; drop --preset and --seed");
  if (a.has("--k1") && !a.has("--unrectified")) return fail("--k1 needs --unrectified");
  if (!all && !a.has("--preset"))
    return fail("missing --preset NAME (or --all; tristereo scene --list names the presets)");

  std::vector<std::pair<std::string, std::uint64_t>> jobs;
  if (all)
    jobs = render::standard_set();
  else
    jobs.emplace_back(a.get("--preset"), static_cast<std::uint64_t>(seed));

  // Check every name before rendering anything.
  std::vector<render::folder_content> folders;
  render::render_options options;
  options.threads = static_cast<int>(threads);
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json index = {{"format", "tristereo dataset 1"},
                                  {"scenes", nlohmann::ordered_json::array()}};
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    render::scene_setup setup;
    if (!render::make_preset(jobs[i].first, jobs[i].second, static_cast<int>(width),
                             static_cast<int>(height), setup, error))
      return fail(error);
    if (ratio > 0) setup.cameras.ratio = ratio;
    if (a.has("--unrectified"))
      render::make_unrectified(setup.cameras, jobs[i].second ^ 0x9e3779b97f4a7c15ull,
                               a.get_double("--k1", std::nan("")));
    render::render_output out;
    render::render_scene(setup, options, out);
    if (!out.rectify_status)
      return fail(std::string("--unrectified: ") + out.rectify_status.message());
    const std::string name = scene_name(jobs[i].first, jobs[i].second);
    std::fprintf(stderr,
                 "tristereo scene: %s  %dx%d  N=%d  max disparity %.1f  %d primitives  %.1f "
                 "rays/pixel  %.0f ms\n",
                 name.c_str(), out.width, out.height, out.num_disparities, out.max_disparity,
                 out.primitives, static_cast<double>(out.rays) / (3.0 * out.width * out.height),
                 out.milliseconds);
    folders.push_back({all ? name : std::string(), render::encode_scene(setup, out)});
    index["scenes"].push_back(name);
  }
  if (all) folders.push_back({std::string(), {{"dataset.json", index.dump(2) + "\n"}}});
  if (!render::write_folders(a.get("--out"), folders, all ? "dataset.json" : "scene.json", error))
    return fail(error);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("tristereo scene: wrote %s (%zu scene%s, %.1f s)\n", a.get("--out").c_str(),
              jobs.size(), jobs.size() == 1 ? "" : "s", seconds);
  return 0;
}

}  // namespace tool
}  // namespace tristereo
