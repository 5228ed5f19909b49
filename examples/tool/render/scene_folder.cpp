#include "scene_folder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <tristereo/io/pfm.hpp>

#include "image_io.hpp"
#include "rig_io.hpp"

namespace tristereo {
namespace render {

namespace {

using json = nlohmann::ordered_json;  // keeps the keys in the order written

// Six significant digits, as the scene's parameters are known (and floats print without noise).
double num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return std::strtod(b, nullptr);
}

json vec(vec3 v) {
  return {num(v.x), num(v.y), num(v.z)};
}

json camera_json(const char* file, const radiometry& r) {
  return {{"file", file},
          {"gain", num(r.gain)},
          {"offset", num(r.offset)},
          {"noise_sigma", num(r.noise)}};
}

bool is_dir(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool exists(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0;
}

bool is_real_dir(const std::string& p) {  // a folder, not a link to one
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Removes a folder this tool made (files and sub-folders; links are removed, never followed).
void remove_tree(const std::string& dir) {
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      const std::string p = dir + "/" + n;
      if (is_real_dir(p))
        remove_tree(p);
      else
        ::unlink(p.c_str());
    }
    ::closedir(d);
  }
  ::rmdir(dir.c_str());
}

bool empty_dir(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return false;
  bool empty = true;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") empty = false;
  }
  ::closedir(d);
  return empty;
}

bool write_bytes(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

std::string mask_png(const image<std::uint8_t>& m) {
  std::vector<std::uint8_t> packed(static_cast<std::size_t>(m.width()) * m.height());
  for (int y = 0; y < m.height(); ++y)
    std::memcpy(&packed[static_cast<std::size_t>(y) * m.width()], m.row(y), m.width());
  return tool::encode_png(packed.data(), m.width(), m.height(), 1);
}

}  // namespace

std::string scene_json(const scene_setup& s, const render_output& out) {
  const rig& r = s.cameras;
  const polar_sensor& p = s.polar;
  json j;
  j["format"] = "tristereo scene 1";
  j["preset"] = s.preset;
  j["description"] = s.description;
  j["seed"] = s.seed;
  j["width"] = out.width;
  j["height"] = out.height;
  j["num_disparities"] = out.num_disparities;
  j["max_disparity"] = num(out.max_disparity);
  j["focal_px"] = num(out.truth_focal);
  j["principal_point"] = {num(out.truth_cx), num(out.truth_cy)};
  j["baseline_m"] = num(r.baseline);
  j["baseline_vertical_m"] = num(r.baseline * r.ratio);
  j["baseline_ratio"] = num(r.ratio);
  if (r.unrectified) {
    // the raw rig (tristereo rig JSON); focal_px, principal_point and the ground truth belong to
    // its rectified base camera (tristereo rectify --rig scene.json)
    j["calibration"] = json::parse(tool::rig_json(calibration(r)));
    j["rectified"] = false;
    j["rectified_note"] =
        "left/right/top.png and polar_raw.png are the raw cameras'; gt.pfm and the masks the "
        "rectified base camera's: rectify the images with the calibration (tristereo rectify, "
        "match --rig scene.json, eval) to compare";
  }
  j["disparity"] =
      "d = focal_px * baseline_m / Z; base(x, y) matches right(x - d, y) and top(x, y + "
      "baseline_ratio * d); gt.pfm: "
      "first surface hit at the pixel centre (glass, not its reflection), a wire's own disparity "
      "inside mask_wire, +inf "
      "for the sky";
  j["intensity_model"] =
      "value = gain * 255 * (exposure * radiance)^(1 / gamma) + offset + N(0, noise_sigma^2), "
      "rounded, clipped to "
      "[0, 255]";
  j["exposure"] = num(s.exposure);
  j["gamma"] = num(s.gamma);
  j["cameras"] = {{"base", camera_json("left.png", s.base)},
                  {"right", camera_json("right.png", s.right)},
                  {"top", camera_json("top.png", s.top)}};
  j["polarization"] = {
      {"file", "polar_raw.png"},
      {"pattern", {p.angles[0], p.angles[1], p.angles[2], p.angles[3]}},
      {"pattern_order",
       "(x % 2, y % 2) = (0, 0), (1, 0), (0, 1), (1, 1); degrees from image +x towards image +y"},
      {"bits", p.bits},
      {"black_level", 0},
      {"model",
       "dn = gain * full_scale * exposure * (S0 + S1 cos 2phi + S2 sin 2phi) / 2 + shot and read "
       "noise"},
      {"gain", num(p.gain)},
      {"full_scale", num(p.full_scale)},
      {"electrons_per_dn", num(p.electrons_per_dn)},
      {"read_noise_dn", num(p.read_noise)},
      {"glass_ior", 1.5},
      {"truth", {"dolp_truth.pfm", "aop_truth.pfm"}}};
  j["rig"] = {{"position", vec(r.position)},
              {"yaw", num(r.yaw)},
              {"pitch", num(r.pitch)},
              {"world", "x east, y up, z north, metres"}};
  j["sun"] = vec(s.scene.environment.sun);
  j["supersampling"] =
      "4x4 stratified per pixel (2x2 first, all 16 at edges, wires and fine detail)";
  j["rays"] = out.rays;
  j["masks"] = {{"nonocc", "known and visible from the right camera"},
                {"wire", "a wire covers >= 1/4 of the pixel"},
                {"specular", "glass at the pixel centre"},
                {"occluded", "known, not visible from the right camera"},
                {"occluded_top", "known, not visible from the top camera"}};
  return j.dump(2) + "\n";
}

std::vector<named_file> encode_scene(const scene_setup& s, const render_output& out) {
  auto grey = [](const image<std::uint8_t>& img) { return mask_png(img); };
  std::vector<named_file> f;
  f.push_back({"left.png", grey(out.left)});
  f.push_back({"right.png", grey(out.right)});
  f.push_back({"top.png", grey(out.top)});
  f.push_back({"polar_raw.png", tool::encode_png16(out.polar_raw.view())});
  f.push_back({"gt.pfm", io::encode_pfm(out.truth.view())});
  f.push_back({"nonocc.png", grey(out.nonocc)});
  f.push_back({"mask_wire.png", grey(out.wire)});
  f.push_back({"mask_specular.png", grey(out.specular)});
  f.push_back({"mask_occluded.png", grey(out.occluded)});
  f.push_back({"mask_occluded_top.png", grey(out.occluded_top)});
  f.push_back({"dolp_truth.pfm", io::encode_pfm(out.dolp.view())});
  f.push_back({"aop_truth.pfm", io::encode_pfm(out.aop.view())});
  f.push_back({"scene.json", scene_json(s, out)});
  return f;
}

bool write_folders(const std::string& dir, const std::vector<folder_content>& content,
                   const std::string& marker, std::string& error) {
  std::string target = dir;
  while (target.size() > 1 && target.back() == '/') target.pop_back();
  if (exists(target) && !is_dir(target)) {
    error = "'" + target + "' exists and is not a folder";
    return false;
  }
  const bool replace = is_dir(target);
  if (replace && !empty_dir(target) && !exists(target + "/" + marker)) {
    error = "'" + target + "' exists and was not written by tristereo scene (no " + marker +
            "); not replacing it";
    return false;
  }
  for (const auto& c : content)
    for (const auto& f : c.files)
      if (f.bytes.empty()) {
        error = "cannot encode " + f.name;
        return false;
      }
  const std::string partial = target + ".partial";
  if (exists(partial)) remove_tree(partial);  // left over from an interrupted run
  auto fail = [&](const std::string& what) {
    error = what + ": " + std::strerror(errno);
    remove_tree(partial);
    return false;
  };
  if (::mkdir(partial.c_str(), 0777) != 0) {
    error = "cannot create '" + partial + "': " + std::strerror(errno);
    return false;
  }
  for (const auto& c : content) {
    const std::string folder = c.subfolder.empty() ? partial : partial + "/" + c.subfolder;
    if (!c.subfolder.empty() && ::mkdir(folder.c_str(), 0777) != 0)
      return fail("cannot create '" + folder + "'");
    for (const auto& f : c.files)
      if (!write_bytes(folder + "/" + f.name, f.bytes))
        return fail("cannot write '" + folder + "/" + f.name + "'");
  }
  std::string old;
  if (replace) {  // move the old folder aside first, so dir never holds a mixture
    old = target + ".old";
    if (exists(old)) remove_tree(old);
    if (::rename(target.c_str(), old.c_str()) != 0)
      return fail("cannot move '" + target + "' aside");
  }
  if (::rename(partial.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    if (replace) ::rename(old.c_str(), target.c_str());
    remove_tree(partial);
    error = "cannot rename '" + partial + "' to '" + target + "': " + why;
    return false;
  }
  if (replace) remove_tree(old);
  return true;
}

}  // namespace render
}  // namespace tristereo
