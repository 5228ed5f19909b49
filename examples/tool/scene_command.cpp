#include "scene_command.hpp"

#include <chrono>
#include <climits>
#include <cstdio>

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
  arguments a;
  std::string error;
  if (!a.parse(
          args,
          {"--preset", "--seed", "--out", "--width", "--height", "--threads", "--baseline-ratio"},
          {"--all", "--list"}, error))
    return fail(error);
  if (a.has("--list")) {
    for (const auto& p : render::presets()) std::printf("%-18s %s\n", p.name, p.description);
    return 0;
  }
  long seed = 1, width = 0, height = 0, threads = 1;
  if (!a.get_int("--seed", 0, LONG_MAX, seed, error) ||
      !a.get_int("--width", 32, 8192, width, error) ||
      !a.get_int("--height", 32, 8192, height, error) ||
      !a.get_int("--threads", 1, 256, threads, error))
    return fail(error);
  double ratio = 0;  // 0: the preset's (equal baselines)
  if (!a.get_double("--baseline-ratio", 0.1, 10.0, ratio, error)) return fail(error);
  if (!a.has("--out")) return fail("missing --out DIR");
  const bool all = a.has("--all");
  if (all && (a.has("--preset") || a.has("--seed")))
    return fail("--all renders the standard set; drop --preset and --seed");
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
  std::string index = "{\n  \"format\": \"tristereo dataset 1\",\n  \"scenes\": [";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    render::scene_setup setup;
    if (!render::make_preset(jobs[i].first, jobs[i].second, static_cast<int>(width),
                             static_cast<int>(height), setup, error))
      return fail(error);
    if (ratio > 0) setup.cameras.ratio = ratio;
    render::render_output out;
    render::render_scene(setup, options, out);
    const std::string name = scene_name(jobs[i].first, jobs[i].second);
    std::fprintf(stderr,
                 "tristereo scene: %s  %dx%d  N=%d  max disparity %.1f  %d primitives  %.1f "
                 "rays/pixel  %.0f ms\n",
                 name.c_str(), out.width, out.height, out.num_disparities, out.max_disparity,
                 out.primitives, static_cast<double>(out.rays) / (3.0 * out.width * out.height),
                 out.milliseconds);
    folders.push_back({all ? name : std::string(), render::encode_scene(setup, out)});
    index += std::string(i ? ", " : "") + "\"" + name + "\"";
  }
  if (all) folders.push_back({std::string(), {{"dataset.json", index + "]\n}\n"}}});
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
