#include "rig_io.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <tristereo/geometry/reprojection.hpp>
#include <tristereo/stages/remap.hpp>

#include "image_io.hpp"
#include "opencv_baseline.hpp"

namespace tristereo {
namespace tool {

namespace {

using nlohmann::json;

bool refuse(std::string& error, const std::string& message) {
  error = message;
  return false;
}

// A JSON number at key of object o (named where in the message).
bool number(const json& o, const char* key, const std::string& where, double& out,
            std::string& error) {
  if (!o.contains(key) || !o[key].is_number())
    return refuse(error, where + "." + key + " must be a number");
  out = o[key].get<double>();
  return true;
}

bool numbers(const json& o, const char* key, const std::string& where, double* out, std::size_t lo,
             std::size_t hi, std::string& error) {
  if (!o.contains(key))
    return refuse(error, where + "." + key + " must be an array of " + std::to_string(lo) +
                             (lo == hi ? "" : " to " + std::to_string(hi)) + " numbers");
  const json& a = o[key];
  if (!a.is_array() || a.size() < lo || a.size() > hi)
    return refuse(error, where + "." + key + " must be an array of " + std::to_string(lo) +
                             (lo == hi ? "" : " to " + std::to_string(hi)) + " numbers");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) return refuse(error, where + "." + key + " must hold numbers");
    out[i] = a[i].get<double>();
  }
  return true;
}

bool camera_from_json(const json& o, const std::string& where, camera_model& c,
                      std::string& error) {
  if (!o.is_object()) return refuse(error, where + " must be an object");
  double w = 0, h = 0;
  if (!number(o, "width", where, w, error) || !number(o, "height", where, h, error) ||
      !number(o, "fx", where, c.fx, error) || !number(o, "fy", where, c.fy, error) ||
      !number(o, "cx", where, c.cx, error) || !number(o, "cy", where, c.cy, error))
    return false;
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 1e6 || h > 1e6)
    return refuse(error, where + ".width and .height must be positive integers");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  if (o.contains("distortion") && !numbers(o, "distortion", where, c.distortion, 4, 5, error))
    return false;
  if (o.contains("R")) {
    const json& r = o["R"];
    if (!r.is_array() || r.size() != 3)
      return refuse(error, where + ".R must be 3 rows of 3 numbers");
    for (int i = 0; i < 3; ++i) {
      if (!r[i].is_array() || r[i].size() != 3)
        return refuse(error, where + ".R must be 3 rows of 3 numbers");
      for (int j = 0; j < 3; ++j) {
        if (!r[i][j].is_number()) return refuse(error, where + ".R must hold numbers");
        c.rotation[3 * i + j] = r[i][j].get<double>();
      }
    }
  }
  if (o.contains("t") && !numbers(o, "t", where, c.translation, 3, 3, error)) return false;
  return true;
}

json camera_to_json(const camera_model& c) {
  const double* r = c.rotation;
  return {{"width", c.width},
          {"height", c.height},
          {"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"distortion",
           {c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3], c.distortion[4]}},
          {"R", {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}}},
          {"t", {c.translation[0], c.translation[1], c.translation[2]}}};
}

// The pinhole of a rectified camera with focal f and principal point (cx, cy).
camera_model pinhole(int w, int h, double f, double cx, double cy) {
  camera_model c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = cx;
  c.cy = cy;
  return c;
}

bool rig_from_json(const json& j, camera_rig& rig, std::string& error) {
  if (j.value("format", "") == "tristereo-rig") {
    if (!j.contains("cameras") || !j["cameras"].is_object())
      return refuse(error, "the rig has no \"cameras\" object");
    const json& cams = j["cameras"];
    if (!cams.contains("base") || !cams.contains("right"))
      return refuse(error, "the rig needs cameras \"base\" and \"right\"");
    if (!camera_from_json(cams["base"], "cameras.base", rig.base, error) ||
        !camera_from_json(cams["right"], "cameras.right", rig.right, error))
      return false;
    rig.has_top = cams.contains("top");
    return !rig.has_top || camera_from_json(cams["top"], "cameras.top", rig.top, error);
  }
  if (j.contains("calibration") && j["calibration"].is_object())  // an unrectified scene's rig
    return rig_from_json(j["calibration"], rig, error);
  if (j.contains("focal_px")) {  // a scene folder's scene.json (examples/tool/render)
    double f = 0, w = 0, h = 0, b = 0;
    double pp[2] = {0, 0};
    if (!number(j, "focal_px", "scene.json", f, error) ||
        !number(j, "width", "scene.json", w, error) ||
        !number(j, "height", "scene.json", h, error) ||
        !number(j, "baseline_m", "scene.json", b, error) ||
        !numbers(j, "principal_point", "scene.json", pp, 2, 2, error))
      return false;
    const int iw = static_cast<int>(w), ih = static_cast<int>(h);
    rig.base = rig.right = pinhole(iw, ih, f, pp[0], pp[1]);
    rig.right.translation[0] = -b;
    double bv = 0;
    if (j.contains("baseline_vertical_m") &&
        !number(j, "baseline_vertical_m", "scene.json", bv, error))
      return false;
    rig.has_top = bv > 0;
    if (rig.has_top) {
      rig.top = pinhole(iw, ih, f, pp[0], pp[1]);
      rig.top.translation[1] = bv;
    }
    return true;
  }
  return refuse(error,
                "a JSON rig file needs \"format\": \"tristereo-rig\" (or a scene.json's focal_px)");
}

// Middlebury 2014's calib.txt: key=value lines; cam0/cam1 as [fx 0 cx; 0 fy cy; 0 0 1],
// baseline in millimetres, doffs = cam1's cx - cam0's cx in pixels.
bool rig_from_middlebury(const std::string& text, camera_rig& rig, std::string& error) {
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t eq = line.find('=');
    if (line.empty()) continue;
    if (eq == std::string::npos)
      return refuse(error, "calib.txt: a line without '=': '" + line + "'");
    values[line.substr(0, eq)] = line.substr(eq + 1);
  }
  for (const char* key : {"cam0", "cam1", "baseline", "width", "height"})
    if (!values.count(key)) return refuse(error, std::string("calib.txt: no ") + key + "=");
  auto matrix = [&](const char* key, double(&m)[9]) {
    std::string s = values[key];
    for (char& ch : s)
      if (ch == '[' || ch == ']' || ch == ';') ch = ' ';
    std::istringstream in(s);
    for (double& v : m)
      if (!(in >> v))
        return refuse(error, std::string("calib.txt: ") + key + " must be a 3x3 matrix");
    std::string rest;
    if (in >> rest)
      return refuse(error, std::string("calib.txt: ") + key + " must be a 3x3 matrix");
    return true;
  };
  auto scalar = [&](const char* key, double& v) {
    char* end = nullptr;
    v = std::strtod(values[key].c_str(), &end);
    if (end == values[key].c_str() || *end != '\0')
      return refuse(error, std::string("calib.txt: ") + key + " must be a number");
    return true;
  };
  double k0[9], k1[9], baseline_mm = 0, w = 0, h = 0;
  if (!matrix("cam0", k0) || !matrix("cam1", k1) || !scalar("baseline", baseline_mm) ||
      !scalar("width", w) || !scalar("height", h))
    return false;
  if (values.count("doffs")) {
    double doffs = 0;
    if (!scalar("doffs", doffs)) return false;
    if (std::fabs(doffs - (k1[2] - k0[2])) > 1e-3)
      return refuse(error, "calib.txt: doffs disagrees with cam1's cx - cam0's cx");
  }
  rig.base = pinhole(static_cast<int>(w), static_cast<int>(h), k0[0], k0[2], k0[5]);
  rig.base.fy = k0[4];
  rig.right = pinhole(static_cast<int>(w), static_cast<int>(h), k1[0], k1[2], k1[5]);
  rig.right.fy = k1[4];
  rig.right.translation[0] = -baseline_mm / 1000.0;
  rig.has_top = false;
  return true;
}

// KITTI's calib_cam_to_cam.txt: "KEY: numbers" lines; camera xx's S_xx (size), K_xx, D_xx and
// its pose against camera 00, R_xx and T_xx (OpenCV's convention). 00 is the base, 01 the right
// camera, 02 (where the file has it) the top one.
bool rig_from_kitti(const std::string& text, camera_rig& rig, std::string& error) {
  std::map<std::string, std::vector<double>> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::istringstream in(line.substr(colon + 1));
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    values[line.substr(0, colon)] = v;
  }
  auto camera = [&](const char* id, camera_model& c) {
    const std::string k = id;
    const std::vector<double>&size = values["S_" + k], &K = values["K_" + k], &D = values["D_" + k],
          &R = values["R_" + k], &T = values["T_" + k];
    if (size.size() != 2 || K.size() != 9 || (D.size() != 5 && D.size() != 4) || R.size() != 9 ||
        T.size() != 3)
      return refuse(error, "calib_cam_to_cam.txt: camera " + k + " needs S_" + k + " (2), K_" + k +
                               " (9), D_" + k + " (5), R_" + k + " (9) and T_" + k + " (3)");
    c.width = static_cast<int>(size[0]);
    c.height = static_cast<int>(size[1]);
    c.fx = K[0];
    c.cx = K[2];
    c.fy = K[4];
    c.cy = K[5];
    for (std::size_t i = 0; i < 5; ++i) c.distortion[i] = i < D.size() ? D[i] : 0;
    for (int i = 0; i < 9; ++i) c.rotation[i] = R[i];
    for (int i = 0; i < 3; ++i) c.translation[i] = T[i];
    return true;
  };
  if (!camera("00", rig.base) || !camera("01", rig.right)) return false;
  rig.has_top = values.count("K_02") != 0;
  return !rig.has_top || camera("02", rig.top);
}

void put_le32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

}  // namespace

bool load_rig(const std::string& path, camera_rig& rig, std::string& error, bool top, int width,
              int height) {
  const std::size_t comma = path.find(',');
  const std::string first_path = path.substr(0, comma);
  std::ifstream file(first_path, std::ios::binary);
  if (!file) return refuse(error, "cannot open file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  rig = camera_rig{};
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return refuse(error, "empty rig file");
  bool ok = false;
  if (text.compare(first, 5, "%YAML") == 0 || text.compare(first, 5, "<?xml") == 0) {
    // OpenCV's FileStorage (stereoCalibrate's outputs), possibly two files: intrinsics,extrinsics
    std::vector<std::string> paths{first_path};
    if (comma != std::string::npos) paths.push_back(path.substr(comma + 1));
    ok = opencv_read_rig(paths, width, height, rig, error);
  } else if (comma != std::string::npos) {
    return refuse(error, "only OpenCV's YAML or XML calibration comes in two files");
  } else if (text[first] == '{') {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return refuse(error, "not a JSON object");
    try {
      ok = rig_from_json(j, rig, error);
    } catch (const json::exception& e) {
      return refuse(error, e.what());
    }
  } else if (text.find("K_00:") != std::string::npos) {
    ok = rig_from_kitti(text, rig, error);
  } else {
    ok = rig_from_middlebury(text, rig, error);
  }
  if (!ok) return false;
  if (!top) rig.has_top = false;  // the top camera is not used: not checked either
  if (status s = validate(rig); !s) return refuse(error, s.message());
  return true;
}

std::string rig_json(const camera_rig& rig) {
  json cams = {{"base", camera_to_json(rig.base)}, {"right", camera_to_json(rig.right)}};
  if (rig.has_top) cams["top"] = camera_to_json(rig.top);
  return json{{"format", "tristereo-rig"}, {"version", 1}, {"cameras", cams}}.dump(2) + "\n";
}

std::string depth_png_mm(image_view<const float> disparity, const stereo_geometry& g) {
  image<std::uint16_t> mm(disparity.width, disparity.height);
  for (int y = 0; y < disparity.height; ++y)
    for (int x = 0; x < disparity.width; ++x) {
      double p[3];
      const double v = reproject(g, x, y, disparity(x, y), p) ? std::round(1000.0 * p[2]) : 0;
      mm(x, y) = v >= 1 && v <= 65535 ? static_cast<std::uint16_t>(v) : 0;
    }
  return encode_png16(mm.view());
}

std::string point_cloud_ply(image_view<const float> disparity, image_view<const std::uint8_t> base,
                            const stereo_geometry& g, const double* rotation) {
  std::string body;
  long count = 0;
  for (int y = 0; y < disparity.height; ++y)
    for (int x = 0; x < disparity.width; ++x) {
      double p[3];
      if (!reproject(g, x, y, disparity(x, y), p)) continue;
      if (rotation != nullptr) {
        const double q[3] = {p[0], p[1], p[2]};
        for (int i = 0; i < 3; ++i)
          p[i] = rotation[3 * i] * q[0] + rotation[3 * i + 1] * q[1] + rotation[3 * i + 2] * q[2];
      }
      for (double v : p) {
        const float f = static_cast<float>(v);
        std::uint32_t bits;
        std::memcpy(&bits, &f, sizeof bits);
        put_le32(body, bits);
      }
      body.push_back(static_cast<char>(base(x, y)));
      ++count;
    }
  return "ply\nformat binary_little_endian 1.0\ncomment tristereo: base camera frame, metres\n"
         "element vertex " +
         std::to_string(count) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar intensity\n"
         "end_header\n" +
         body;
}

namespace {

template <class T>
status rectify_with_map(const camera_rig& raw, const rectification& r, int k,
                        image_view<const T> src, image<T>& dst) {
  const camera_model& cam = k == 0 ? raw.base : k == 1 ? raw.right : raw.top;
  const camera_model& rect = k == 0   ? r.rectified.base
                             : k == 1 ? r.rectified.right
                                      : r.rectified.top;
  if (src.width != cam.width || src.height != cam.height)
    return {errc::size_mismatch, "an image differs in size from its camera in the rig"};
  image<std::int16_t> xy(2 * rect.width, rect.height);
  image<std::uint16_t> fraction(rect.width, rect.height);
  if (status s = dst.resize(rect.width, rect.height); !s) return s;
  if (status s = rectification_map(cam, r.rotation[k], rect, xy.view(), fraction.view()); !s)
    return s;
  return remap<T>(src, xy.view(), fraction.view(), dst.view());
}

}  // namespace

status rectify_images(const camera_rig& raw, int cameras, image<std::uint8_t>* const (&images)[3],
                      rectification& r) {
  if (status s = rectify(raw, rectification_parameters{}, r); !s) return s;
  for (int k = 0; k < cameras; ++k) {
    image<std::uint8_t> rectified;
    if (status s = rectify_image(raw, r, k, images[k]->view(), rectified); !s) return s;
    *images[k] = std::move(rectified);
  }
  return {};
}

status rectify_image(const camera_rig& raw, const rectification& r, int k,
                     image_view<const std::uint8_t> src, image<std::uint8_t>& dst) {
  return rectify_with_map(raw, r, k, src, dst);
}
status rectify_image(const camera_rig& raw, const rectification& r, int k,
                     image_view<const std::uint16_t> src, image<std::uint16_t>& dst) {
  return rectify_with_map(raw, r, k, src, dst);
}

}  // namespace tool
}  // namespace tristereo
