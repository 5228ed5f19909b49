#include "scene.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include <nlohmann/json.hpp>
#include <tristereo/io/pfm.hpp>

#include "image_io.hpp"
#include "rig_io.hpp"

namespace tristereo {
namespace tool {

namespace {
bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}
std::string basename_of(const std::string& folder) {
  std::string f = folder;
  while (f.size() > 1 && f.back() == '/') f.pop_back();
  const auto slash = f.find_last_of('/');
  return slash == std::string::npos ? f : f.substr(slash + 1);
}
int tsv_disparities(const std::string& dataset, const std::string& name) {
  std::ifstream in(dataset + "/scenes.tsv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, '\t')) header.push_back(col);
  }
  const auto it = std::find(header.begin(), header.end(), "suggested_num_disparities");
  if (it == header.end()) return 0;
  const std::size_t column = static_cast<std::size_t>(it - header.begin());
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> cells;
    std::string cell;
    while (std::getline(ss, cell, '\t')) cells.push_back(cell);
    if (!cells.empty() && cells[0] == name && column < cells.size())
      return std::atoi(cells[column].c_str());
  }
  return 0;
}
}  // namespace

bool load_scene(const std::string& folder, scene& s, std::string& error) {
  s.folder = folder;
  s.name = basename_of(folder);
  auto fail = [&](const std::string& file, const status& st) {
    error = "cannot read '" + folder + "/" + file + "': " + st.message();
    return false;
  };
  if (status st = load_grey8(folder + "/left.png", s.left); !st) return fail("left.png", st);
  if (status st = load_grey8(folder + "/right.png", s.right); !st) return fail("right.png", st);
  if (exists(folder + "/top.png")) {
    if (status st = load_grey8(folder + "/top.png", s.top); !st) return fail("top.png", st);
    if (s.top.width() != s.left.width() || s.top.height() != s.left.height()) {
      error = "'" + folder + "/top.png' differs in size from left.png";
      return false;
    }
  }
  if (exists(folder + "/polar_raw.png")) {
    decoded raw;
    if (status st = load_image(folder + "/polar_raw.png", raw); !st)
      return fail("polar_raw.png", st);
    if (raw.grey.width() != s.left.width() || raw.grey.height() != s.left.height()) {
      error = "'" + folder + "/polar_raw.png' differs in size from left.png";
      return false;
    }
    s.polar_raw = std::move(raw.grey);
  }
  if (exists(folder + "/gt.pfm")) {
    if (status st = io::read_pfm(folder + "/gt.pfm", s.truth); !st) return fail("gt.pfm", st);
    if (s.truth.width() != s.left.width() || s.truth.height() != s.left.height()) {
      error = "'" + folder + "/gt.pfm' differs in size from left.png";
      return false;
    }
  }
  std::vector<std::string> mask_files;
  if (DIR* d = ::opendir(folder.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "nonocc.png" ||
          (n.rfind("mask_", 0) == 0 && n.size() > 9 && n.substr(n.size() - 4) == ".png"))
        mask_files.push_back(n);
    }
    ::closedir(d);
  }
  std::sort(mask_files.begin(), mask_files.end(), [](const std::string& a, const std::string& b) {
    return (a == "nonocc.png") != (b == "nonocc.png") ? a == "nonocc.png" : a < b;
  });
  for (const auto& f : mask_files) {
    image<std::uint8_t> m;
    if (status st = load_grey8(folder + "/" + f, m); !st) return fail(f, st);
    if (m.width() != s.left.width() || m.height() != s.left.height()) {
      error = "'" + folder + "/" + f + "' differs in size from left.png";
      return false;
    }
    std::string label = f.substr(0, f.size() - 4);
    if (label.rfind("mask_", 0) == 0) label = label.substr(5);
    s.masks.emplace_back(label, std::move(m));
  }
  std::ifstream file(folder + "/scene.json");
  bool has_rig = false;  // scene.json gives the rig (tristereo scene)
  if (file) {
    // the keys eval needs; a missing key keeps its default, a malformed file is an error
    const nlohmann::json j = nlohmann::json::parse(file, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      error = "cannot read '" + folder + "/scene.json': not a JSON object";
      return false;
    }
    has_rig = j.contains("calibration") || j.contains("focal_px");
    try {
      s.disparities = j.value("num_disparities", 0);
      s.baseline_ratio = j.value("baseline_ratio", s.baseline_ratio);
      if (const auto p = j.find("polarization"); p != j.end() && p->is_object()) {
        s.polar_bits = p->value("bits", 0);
        if (const auto pattern = p->find("pattern");
            pattern != p->end() && pattern->is_array() && pattern->size() == 4)
          for (int i = 0; i < 4; ++i)
            s.polar_pattern[i] = (*pattern)[static_cast<std::size_t>(i)].get<int>();
      }
    } catch (const nlohmann::json::exception& e) {
      error = "cannot read '" + folder + "/scene.json': " + e.what();
      return false;
    }
  }
  // the rig's geometry, and an unrectified scene's (tristereo scene --unrectified) raw images
  // rectified with it into the grid of the ground truth
  if (has_rig) {
    camera_rig rig;
    std::string rig_error;
    if (!load_rig(folder + "/scene.json", rig, rig_error, !s.top.empty())) {
      error = "cannot read the rig of '" + folder + "/scene.json': " + rig_error;
      return false;
    }
    s.has_geometry = static_cast<bool>(rectified_geometry(rig, s.geometry));
    if (!s.has_geometry) {
      rectification r;
      if (status st = rectify_images(rig, s.top.empty() ? 2 : 3, {&s.left, &s.right, &s.top}, r);
          !st)
        return fail("scene.json", st);
      s.polar_raw = image<std::uint16_t>();  // a mosaic is not resampled: no polarized run
      s.rectified_here = true;
      s.has_geometry = static_cast<bool>(rectified_geometry(r.rectified, s.geometry));
    }
  }
  if (s.disparities == 0) {
    const auto slash = folder.find_last_of('/');
    s.disparities =
        tsv_disparities(slash == std::string::npos ? "." : folder.substr(0, slash), s.name);
  }
  return true;
}

std::vector<std::string> list_scenes(const std::string& dir) {
  std::vector<std::string> out;
  if (exists(dir + "/left.png")) return {dir};  // a scene folder itself
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      if (exists(dir + "/" + n + "/left.png")) out.push_back(dir + "/" + n);
    }
    ::closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace tool
}  // namespace tristereo
