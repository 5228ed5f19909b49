// The Python module `tristereo`: the matchers of the `tristereo` tool on numpy arrays.
//
// The keyword options are the tool's `match` options under Python names (--p1: p1,
// --min-disparity: min_disparity, -d: disparities, --no-subpixel: subpixel=False). The module
// hands them to the tool's own parser, so that their ranges, defaults, checks and messages are
// the tool's, and its docstrings are the tool's --help text. The pipelines are the tool's too
// (tool/matcher.hpp), so a disparity from Python equals the tool's PFM bit for bit.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include <tristereo/io/pfm.hpp>
#include <tristereo/polarization/mosaic.hpp>

#include "image_io.hpp"
#include "matcher.hpp"
#include "options.hpp"

namespace py = pybind11;

namespace tristereo {
namespace python {
namespace {

using tool::match_config;

bool is_bool(const py::handle& value) {
  return py::isinstance<py::bool_>(value) ||
         py::isinstance(value, py::module_::import("numpy").attr("bool_"));
}

void check_size(int width, int height) {
  if (width < 1 || height < 1)
    throw py::value_error("width and height must be positive, got " + std::to_string(width) + "x" +
                          std::to_string(height));
}

// ---------------------------------------------------------------- options

// The pipelines an option applies to: every one (dense), those with a top camera, the polarized.
enum class scope { dense, top, polar };
enum class pipeline { binocular, trinocular, polarized, polarized_top };

// How a keyword's value becomes the tool's arguments: "--p1 24"; a flag given for True
// (exact_sums=True: --exact-sums); a flag given for False (subpixel=False: --no-subpixel).
enum class form { value, flag, inverted_flag };

struct option {
  const char* name;  // the keyword
  const char* cli;   // the tool's option
  scope applies;
  form given = form::value;
};

constexpr option options[] = {
    {"disparities", "-d", scope::dense},
    {"min_disparity", "--min-disparity", scope::dense},
    {"census", "--census", scope::dense},
    {"paths", "--paths", scope::dense},
    {"scales", "--scales", scope::dense},
    {"p1", "--p1", scope::dense},
    {"p2", "--p2", scope::dense},
    {"adaptive_p2", "--adaptive-p2", scope::dense},
    {"uniqueness", "--uniqueness", scope::dense},
    {"lr_check", "--lr-check", scope::dense},
    {"speckle_size", "--speckle-size", scope::dense},
    {"speckle_range", "--speckle-range", scope::dense},
    {"threads", "--threads", scope::dense},
    {"upsample", "--upsample", scope::dense},
    {"spatial", "--spatial", scope::dense},
    {"level_weights", "--level-weights", scope::dense},
    {"subpixel", "--no-subpixel", scope::dense, form::inverted_flag},
    {"exact_sums", "--exact-sums", scope::dense, form::flag},
    {"weighting", "--weighting", scope::top},
    {"weight_regularization", "--weight-regularization", scope::top},
    {"vertical_ratio", "--vertical-ratio", scope::top},
    {"polar_pattern", "--polar-pattern", scope::polar},
    {"polar_bits", "--polar-bits", scope::polar},
    {"dolp_threshold", "--dolp-threshold", scope::polar},
    {"specular_cleanup", "--specular-cleanup", scope::polar},
    {"span_gap", "--span-gap", scope::polar},
    {"reflection_reach", "--reflection-reach", scope::polar},
    {"plane_fill", "--no-plane-fill", scope::polar, form::inverted_flag},
};

bool applies(const option& o, pipeline p) {
  switch (o.applies) {
    case scope::dense:
      return true;
    case scope::top:
      return p == pipeline::trinocular || p == pipeline::polarized_top;
    case scope::polar:
      return p == pipeline::polarized || p == pipeline::polarized_top;
  }
  return false;
}

const option* find_option(const std::string& name) {
  for (const option& o : options)
    if (name == o.name) return &o;
  return nullptr;
}

// The tool's declarations of the options (help text, ranges, the parser).
void declare(tool::arguments& a) {
  tool::add_match_options(a, false);
  tool::add_polar_options(a);
}

// A keyword is a whole word: "-d" in "-d 64 exceeds", not in "--lr-d".
bool is_word_at(const std::string& s, std::size_t at, std::size_t length) {
  const auto part_of_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  };
  return (at == 0 || !part_of_name(s[at - 1])) &&
         (at + length >= s.size() || !part_of_name(s[at + length]));
}

// The tool's message with the option names said as the keywords ("--p2 254": "p2 254").
std::string pythonic(std::string message) {
  for (const option& o : options) {
    const std::string cli = o.cli;
    const std::string name = o.given == form::flag            ? std::string(o.name) + "=True"
                             : o.given == form::inverted_flag ? std::string(o.name) + "=False"
                                                              : std::string(o.name);
    for (std::size_t at = message.find(cli); at != std::string::npos; at = message.find(cli, at)) {
      if (is_word_at(message, at, cli.size())) {
        message.replace(at, cli.size(), name);
        at += name.size();
      } else {
        at += cli.size();
      }
    }
  }
  return message;
}

// What a matcher was made with (or the defaults, from a default match_config): the options of
// pipeline p as Python values.
py::dict settings(const match_config& c, pipeline p) {
  const matcher_parameters& m = c.parameters;
  py::dict d;
  d["disparities"] = m.disparities;
  d["min_disparity"] = m.min_disparity;
  d["census"] = c.census;
  d["paths"] = c.paths;
  d["scales"] = c.scales;
  d["p1"] = m.penalties.p1;
  d["p2"] = m.penalties.p2;
  d["adaptive_p2"] = m.penalties.adaptive_scale;
  d["uniqueness"] = m.uniqueness;
  d["lr_check"] = m.lr_tolerance;
  d["speckle_size"] = m.speckle_size;
  d["speckle_range"] = m.speckle_range;
  d["threads"] = c.threads;
  d["upsample"] = m.upsample.disparity == disparity_interpolation::paper ? "paper" : "unbiased";
  d["spatial"] = m.upsample.spatial == spatial_interpolation::bilinear ? "bilinear" : "nearest";
  d["level_weights"] = py::make_tuple(m.level_weights[0], m.level_weights[1], m.level_weights[2]);
  d["subpixel"] = m.subpixel;
  d["exact_sums"] = m.exact_sums;
  if (p == pipeline::trinocular || p == pipeline::polarized_top) {
    d["weighting"] = m.weighting == trinocular_weighting::sum ? "sum" : "structure";
    d["weight_regularization"] = m.weight_regularization;
    d["vertical_ratio"] = m.vertical_ratio;
  }
  if (p == pipeline::polarized || p == pipeline::polarized_top) {
    const int* a = c.mosaic.pattern.angles;
    d["polar_pattern"] = py::make_tuple(a[0], a[1], a[2], a[3]);
    d["polar_bits"] = c.mosaic.bits != 0 ? c.mosaic.bits : mosaic_format{}.bits;
    d["dolp_threshold"] = c.dolp_threshold;
    d["specular_cleanup"] = c.cleanup_radius;
    d["span_gap"] = c.span_gap;
    d["reflection_reach"] = c.reflection_reach;
    d["plane_fill"] = c.fill_planes;
  }
  return d;
}

std::string keyword_list(pipeline p) {
  std::string s;
  for (const option& o : options)
    if (applies(o, p)) s += (s.empty() ? "" : ", ") + std::string(o.name);
  return s;
}

// The keywords as the tool's command line, parsed and checked by the tool's own code; width:
// the image width the disparity range must fit.
match_config configure(const py::kwargs& keywords, pipeline p, int width) {
  std::vector<std::string> args;
  for (const auto& item : keywords) {
    const std::string key = py::str(item.first);
    const option* o = find_option(key);
    if (o == nullptr || !applies(*o, p)) {
      std::string near;  // the closest keyword, within 2 edits
      int distance = 3;
      for (const option& other : options)
        if (const int d = tool::edit_distance(key, other.name); applies(other, p) && d < distance) {
          distance = d;
          near = other.name;
        }
      throw py::type_error("unexpected keyword '" + key + "'" +
                           (near.empty() ? "" : " (did you mean " + near + "?)") +
                           "; the options are: " + keyword_list(p));
    }
    const py::handle value = item.second;
    const std::string cli = o->cli;
    if (o->given != form::value) {
      if (!is_bool(value))
        throw py::type_error(std::string(o->name) + " takes True or False, got " +
                             std::string(py::repr(value)));
      if (value.cast<bool>() == (o->given == form::flag)) args.push_back(cli);
      continue;
    }
    if (py::isinstance<py::bool_>(value))
      throw py::type_error(std::string(o->name) + " takes a number or a name, not " +
                           std::string(py::repr(value)));
    std::string text;
    if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
      for (const auto& part : value) text += (text.empty() ? "" : ",") + std::string(py::str(part));
    } else {
      text = py::str(value);
    }
    args.push_back(cli);
    args.push_back(text);
  }
  tool::arguments a("match", "");
  declare(a);
  int exit_status = 0;
  std::string error;
  match_config c;
  if (!a.parse(args, exit_status, error) || !tool::read_match_config(a, false, c, error) ||
      ((p == pipeline::polarized || p == pipeline::polarized_top) &&
       !tool::read_polar_config(a, c, error)))
    throw py::value_error(pythonic(error));
  if (c.mosaic.bits == 0) c.mosaic.bits = mosaic_format{}.bits;  // the library's default, 12
  if (!tool::check_match_config(c, width, error)) throw py::value_error(pythonic(error));
  c.cameras = p == pipeline::trinocular || p == pipeline::polarized_top ? 3 : 2;
  return c;
}

// ---------------------------------------------------------------- errors and arrays

// The library's status as a Python exception: MemoryError, OSError or ValueError.
[[noreturn]] void raise(const status& s, const std::string& context = "") {
  const std::string message =
      std::string(s.message()) + (context.empty() ? "" : " (" + context + ")");
  if (s.code() == errc::out_of_memory) throw std::bad_alloc();
  if (s.code() == errc::io_error) {
    PyErr_SetString(PyExc_OSError, message.c_str());
    throw py::error_already_set();
  }
  throw py::value_error(message);
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) {
  return py::str(a.dtype());
}

// name must be a 2-D numpy array of T whose rows are contiguous (any row stride).
template <class T>
image_view<T> view_of(py::array& a, const char* name) {
  const py::ssize_t size = static_cast<py::ssize_t>(sizeof(T));
  if (a.ndim() != 2)
    throw py::value_error(std::string(name) + " must be a 2-D array (height, width), got shape " +
                          shape_text(a));
  if (a.strides(1) != size || a.strides(0) < size * a.shape(1) || a.strides(0) % size != 0)
    throw py::value_error(std::string(name) + " must have contiguous rows (got strides (" +
                          std::to_string(a.strides(0)) + ", " + std::to_string(a.strides(1)) +
                          ")); pass numpy.ascontiguousarray(" + name + ")");
  if (a.shape(0) > (1 << 30) || a.shape(1) > (1 << 30))
    throw py::value_error(std::string(name) + " is too large: shape " + shape_text(a));
  T* data = static_cast<T*>(const_cast<void*>(a.data()));
  return {data, static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), a.strides(0) / size};
}

py::array as_array(const py::handle& h, const char* name) {
  if (!py::isinstance<py::array>(h))
    throw py::type_error(std::string(name) + " must be a numpy array, got " +
                         std::string(py::str(h.get_type().attr("__name__"))));
  return py::reinterpret_borrow<py::array>(h);
}

// An 8-bit grey image from a uint8 array (its own memory) or a uint16 one (shifted as the tool
// reads 16-bit files: the largest sample keeps its top 8 bits).
struct grey8 {
  py::array array;  // keeps the memory alive
  image<std::uint8_t> converted;
  image_view<const std::uint8_t> view;
};

grey8 to_grey8(const py::handle& h, const char* name) {
  grey8 g;
  g.array = as_array(h, name);
  if (py::isinstance<py::array_t<std::uint8_t>>(g.array)) {
    g.view = view_of<std::uint8_t>(g.array, name);
  } else if (py::isinstance<py::array_t<std::uint16_t>>(g.array)) {
    const image_view<const std::uint16_t> v = view_of<std::uint16_t>(g.array, name);
    if (status s = tool::grey8_of(v, tool::significant_bits(v), g.converted); !s) raise(s, name);
    g.view = g.converted.view();
  } else {
    throw py::value_error(std::string(name) + " must be uint8 or uint16 (grey), got " +
                          dtype_text(g.array) + " with shape " + shape_text(g.array));
  }
  return g;
}

// A float32 (height, width) array: out when given (checked), else a new one.
py::array_t<float> output(const py::object& out, int width, int height, const char* name) {
  if (out.is_none()) return py::array_t<float>({height, width});
  py::array a = as_array(out, name);
  if (!py::isinstance<py::array_t<float>>(a))
    throw py::value_error(std::string(name) + " must be float32, got " + dtype_text(a));
  if (!a.writeable()) throw py::value_error(std::string(name) + " is read-only");
  (void)view_of<float>(a, name);
  if (a.shape(0) != height || a.shape(1) != width)
    throw py::value_error(std::string(name) + " has shape " + shape_text(a) + ", the images (" +
                          std::to_string(height) + ", " + std::to_string(width) + ")");
  return py::reinterpret_borrow<py::array_t<float>>(a);
}

image_view<float> view_of(py::array_t<float>& a) {
  return {a.mutable_data(), static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)),
          a.strides(0) / static_cast<py::ssize_t>(sizeof(float))};
}

std::string size_text(image_view<const std::uint8_t> v) {
  return std::to_string(v.width) + "x" + std::to_string(v.height);
}

template <class T>
py::array_t<T> copy_of(image_view<const T> v) {
  py::array_t<T> a({v.height, v.width});
  for (int y = 0; y < v.height; ++y)
    std::memcpy(a.mutable_data(y, 0), v.row(y), sizeof(T) * static_cast<std::size_t>(v.width));
  return a;
}

// ---------------------------------------------------------------- matchers

py::dict timing_dict(const matcher_timing& t) {
  py::dict d;
  d["census"] = t.census;
  d["hierarchy"] = t.hierarchy;
  d["forward"] = t.forward;
  d["backward"] = t.backward;
  d["speckle"] = t.speckle;
  d["total"] = t.total;
  return d;
}

// Binocular (no top) and Trinocular: a tool pipeline and the memory it keeps between calls.
class dense_matcher {
 public:
  dense_matcher(int width, int height, bool trinocular, py::kwargs keywords)
      : width_(width), height_(height), trinocular_(trinocular) {
    check_size(width, height);
    bool right_view = false;
    if (keywords.contains("right_view")) {
      const py::object value = keywords["right_view"];
      if (!is_bool(value))
        throw py::type_error("right_view takes True or False, got " + std::string(py::repr(value)));
      right_view = value.cast<bool>();
      PyDict_DelItemString(keywords.ptr(), "right_view");
    }
    const pipeline p = trinocular ? pipeline::trinocular : pipeline::binocular;
    config_ = configure(keywords, p, width);
    config_.parameters.right_view = right_view;
    status error;
    matcher_ = tool::make_matcher(config_, width, height, error);
    if (!matcher_)
      raise(error,
            "constructing a " + std::to_string(width) + "x" + std::to_string(height) + " matcher");
  }

  py::object compute(const py::handle& left, const py::handle& right, const py::handle& top,
                     const py::object& out, bool confidence, bool right_disparity) {
    const char* base_name = trinocular_ ? "base" : "left";
    grey8 l = to_grey8(left, base_name), r = to_grey8(right, "right"), t;
    if (trinocular_) {
      if (top.is_none()) throw py::value_error("a Trinocular matcher needs the top image");
      t = to_grey8(top, "top");
    }
    py::array_t<float> disparity = output(out, l.view.width, l.view.height, "out");
    py::array_t<float> conf, right_disp;
    matcher_outputs more;
    if (confidence) {
      conf = py::array_t<float>({l.view.height, l.view.width});
      more.confidence = view_of(conf);
    }
    if (right_disparity) {
      right_disp = py::array_t<float>({l.view.height, l.view.width});
      more.right_disparity = view_of(right_disp);
    }
    const image_view<float> d = view_of(disparity);
    status s;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      s = matcher_->compute(l.view, r.view, t.view, d, more);
    }
    if (!s) {
      std::string sizes =
          std::string(base_name) + " " + size_text(l.view) + ", right " + size_text(r.view);
      if (trinocular_) sizes += ", top " + size_text(t.view);
      raise(s, sizes + "; the matcher's " + std::to_string(width_) + "x" + std::to_string(height_));
    }
    if (!confidence && !right_disparity) return std::move(disparity);
    py::list results;
    results.append(disparity);
    if (confidence) results.append(conf);
    if (right_disparity) results.append(right_disp);
    return py::tuple(results);
  }

  py::dict settings_dict() const {
    py::dict d = settings(config_, trinocular_ ? pipeline::trinocular : pipeline::binocular);
    d["right_view"] = config_.parameters.right_view;
    return d;
  }
  py::dict timing() const { return timing_dict(matcher_->timing()); }
  std::size_t memory_bytes() const { return matcher_->memory_bytes(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  bool trinocular_;
  match_config config_;
  std::unique_ptr<tool::any_matcher> matcher_;
  std::mutex mutex_;  // one compute() at a time on this matcher's memory
};

// Python's two classes (pybind11 binds a C++ type once).
struct binocular_matcher : dense_matcher {
  binocular_matcher(int width, int height, py::kwargs keywords)
      : dense_matcher(width, height, false, std::move(keywords)) {}
};
struct trinocular_matcher : dense_matcher {
  trinocular_matcher(int width, int height, py::kwargs keywords)
      : dense_matcher(width, height, true, std::move(keywords)) {}
};

// The polarization-aware pipeline: the micropolarizer mosaic as the base image.
class polarized_matcher {
 public:
  polarized_matcher(int width, int height, int cameras, py::kwargs keywords)
      : width_(width), height_(height), cameras_(cameras) {
    check_size(width, height);
    if (cameras != 2 && cameras != 3)
      throw py::value_error("cameras must be 2 or 3, got " + std::to_string(cameras));
    config_ = configure(keywords, kind(), width);
    status error;
    matcher_ = tool::make_polarized(config_, width, height, error);
    if (!matcher_)
      raise(error, "constructing a " + std::to_string(width) + "x" + std::to_string(height) +
                       " polarized matcher");
  }

  py::array_t<float> compute(const py::handle& raw, const py::handle& right, const py::handle& top,
                             const py::object& out) {
    py::array raw_array = as_array(raw, "raw");
    image<std::uint16_t> widened;
    image_view<const std::uint16_t> samples;
    const int bits = config_.mosaic.bits;
    if (py::isinstance<py::array_t<std::uint8_t>>(raw_array)) {
      if (bits != 8)
        throw py::value_error("raw has uint8 samples but the matcher was made with polar_bits=" +
                              std::to_string(bits) + " (make it with polar_bits=8)");
      const image_view<std::uint8_t> v = view_of<std::uint8_t>(raw_array, "raw");
      if (status s = widened.resize(v.width, v.height); !s) raise(s, "raw");
      for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) widened(x, y) = v(x, y);
      samples = widened.view();
    } else if (py::isinstance<py::array_t<std::uint16_t>>(raw_array)) {
      samples = view_of<std::uint16_t>(raw_array, "raw");
    } else {
      throw py::value_error("raw must be uint8 or uint16 (the mosaic's samples), got " +
                            dtype_text(raw_array) + " with shape " + shape_text(raw_array));
    }
    if (const int significant = tool::significant_bits(samples); significant > bits)
      throw py::value_error("raw has samples of " + std::to_string(significant) +
                            " bits, beyond polar_bits=" + std::to_string(bits));
    grey8 r = to_grey8(right, "right"), t;
    if (cameras_ == 3) {
      if (top.is_none())
        throw py::value_error("a Polarized matcher with cameras=3 needs the top image");
      t = to_grey8(top, "top");
    }
    py::array_t<float> disparity = output(out, samples.width, samples.height, "out");
    const image_view<float> d = view_of(disparity);
    status s;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      s = matcher_->compute(samples, r.view, t.view, d);
    }
    if (!s)
      raise(s, "raw " + std::to_string(samples.width) + "x" + std::to_string(samples.height) +
                   ", right " + size_text(r.view) + "; the matcher's " + std::to_string(width_) +
                   "x" + std::to_string(height_));
    return disparity;
  }

  py::dict settings_dict() const { return settings(config_, kind()); }
  py::array_t<float> dolp() const { return copy_of(matcher_->dolp()); }
  py::array_t<std::uint8_t> intensity() const { return copy_of(matcher_->intensity()); }
  py::array_t<std::uint8_t> filled() const { return copy_of(matcher_->filled()); }
  int regions() const { return matcher_->regions(); }
  int filled_regions() const { return matcher_->filled_regions(); }
  py::dict timing() const {
    const polarized_timing& t = matcher_->timing();
    py::dict d;
    d["demosaic"] = t.demosaic;
    d["match"] = t.match;
    d["plane_fill"] = t.fill;
    d["speckle"] = t.speckle;
    d["total"] = t.total;
    return d;
  }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  pipeline kind() const { return cameras_ == 3 ? pipeline::polarized_top : pipeline::polarized; }

  int width_, height_, cameras_;
  match_config config_;
  std::unique_ptr<tool::any_polarized> matcher_;
  std::mutex mutex_;
};

// ---------------------------------------------------------------- docstrings

// One line per keyword of pipeline p: the tool's help for the option, and the default.
std::string options_doc(pipeline p) {
  tool::arguments a("match", "");
  declare(a);
  const std::vector<tool::arguments::option_help> help = a.help();
  const py::dict defaults = settings(match_config{}, p);
  std::string doc =
      "Keyword options (the tool's `tristereo match` options; "
      "tristereo.defaults() lists them):\n";
  for (const option& o : options) {
    if (!applies(o, p)) continue;
    for (const auto& h : help) {
      if (h.name != o.cli) continue;
      std::string text = h.text;
      if (o.given != form::value)
        text = std::string(o.given == form::inverted_flag ? "False: " : "True: ") + text;
      if (!h.choices.empty()) {
        std::string choices = h.choices;
        for (std::size_t bar = choices.find('|'); bar != std::string::npos; bar = choices.find('|'))
          choices.replace(bar, 1, ", ");
        text += "; one of " + choices;
      }
      doc += "    " + std::string(o.name) + " (" + o.cli + "): " + pythonic(text) + "; default " +
             std::string(py::repr(defaults[o.name])) + "\n";
    }
  }
  return doc;
}

// The properties Binocular and Trinocular share.
template <class Matcher>
void dense_properties(py::class_<Matcher>& c) {
  c.def_property_readonly("settings", &dense_matcher::settings_dict,
                          "The options it was made with.")
      .def_property_readonly("timing", &dense_matcher::timing,
                             "Milliseconds per stage of the last compute().")
      .def_property_readonly("memory_bytes", &dense_matcher::memory_bytes, "The bytes it keeps.")
      .def_property_readonly("width", &dense_matcher::width)
      .def_property_readonly("height", &dense_matcher::height);
}

// The keyword the dense matchers take beside the tool's options.
constexpr const char* right_view_doc =
    "    right_view: compute() may return the right image's disparity (more memory); default "
    "False\n";

}  // namespace
}  // namespace python
}  // namespace tristereo

PYBIND11_MODULE(tristereo, m) {
  using namespace tristereo;
  using namespace tristereo::python;
  m.attr("__version__") = TRISTEREO_VERSION;
  m.doc() =
      "tristereo: census + semi-global matching for two and three cameras and a micropolarizer "
      "camera, on numpy arrays.\n\n"
      "Images are 2-D numpy arrays (height, width) of uint8, or uint16 (shifted down as the tool "
      "reads 16-bit files: the largest sample keeps its top 8 bits). Disparities are float32, "
      "+inf where invalid (numpy.isfinite tells the valid ones). Matchers keep their memory "
      "between calls and release the GIL while they compute. Errors are ValueError (TypeError "
      "for an unknown keyword) with the library's message.";

  const std::string dense_intro =
      "Binocular(width, height, **options): census + SGM for a rectified pair (base = left).\n\n"
      "compute(left, right, *, out=None, confidence=False, right_disparity=False) returns the "
      "left image's disparity (float32, +inf where invalid; into out when given), or a tuple "
      "with the confidence in [0, 1] and/or the right image's disparity after it. "
      "right_disparity needs right_view=True at construction.\n\n";
  const std::string dense_doc = dense_intro + options_doc(pipeline::binocular) + right_view_doc;
  py::class_<binocular_matcher> binocular_class(m, "Binocular", dense_doc.c_str());
  binocular_class.def(py::init<int, int, py::kwargs>(), py::arg("width"), py::arg("height"))
      .def(
          "compute",
          [](binocular_matcher& self, py::handle left, py::handle right, py::object out,
             bool confidence, bool right_disparity) {
            return self.compute(left, right, py::none(), out, confidence, right_disparity);
          },
          py::arg("left"), py::arg("right"), py::kw_only(), py::arg("out") = py::none(),
          py::arg("confidence") = false, py::arg("right_disparity") = false,
          "The left image's disparity (and the optional outputs, see the class).");
  dense_properties(binocular_class);

  const std::string tri_doc =
      "Trinocular(width, height, **options): census + SGM over a base, a right and a top camera "
      "(the top one above the base, its baseline vertical_ratio times the right one's), the two "
      "pairs' costs weighted per pixel.\n\n"
      "compute(base, right, top, *, out=None, confidence=False, right_disparity=False): as "
      "Binocular.compute.\n\n" +
      options_doc(pipeline::trinocular) + right_view_doc;
  py::class_<trinocular_matcher> trinocular_class(m, "Trinocular", tri_doc.c_str());
  trinocular_class.def(py::init<int, int, py::kwargs>(), py::arg("width"), py::arg("height"))
      .def("compute", &dense_matcher::compute, py::arg("base"), py::arg("right"), py::arg("top"),
           py::kw_only(), py::arg("out") = py::none(), py::arg("confidence") = false,
           py::arg("right_disparity") = false, "The base image's disparity (see the class).");
  dense_properties(trinocular_class);

  const std::string polar_doc =
      "Polarized(width, height, cameras=2, **options): the micropolarizer camera's mosaic as the "
      "base image; demosaic, degree of linear polarization, census + SGM against the right (and "
      "with cameras=3 the top) camera, and plane fill of the specular (reflective) regions.\n\n"
      "compute(raw, right, top=None, *, out=None) returns the disparity (float32, +inf where "
      "invalid), the mosaic's size. raw: uint16 samples of polar_bits significant bits, or uint8 "
      "with polar_bits=8. After it: dolp, intensity, filled, regions, filled_regions, timing.\n\n" +
      options_doc(pipeline::polarized_top);
  py::class_<polarized_matcher>(m, "Polarized", polar_doc.c_str())
      .def(py::init([](int width, int height, int cameras, py::kwargs kw) {
             return std::make_unique<polarized_matcher>(width, height, cameras, kw);
           }),
           py::arg("width"), py::arg("height"), py::arg("cameras") = 2)
      .def("compute", &polarized_matcher::compute, py::arg("raw"), py::arg("right"),
           py::arg("top") = py::none(), py::kw_only(), py::arg("out") = py::none(),
           "The disparity (see the class).")
      .def_property_readonly(
          "dolp", &polarized_matcher::dolp,
          "The last compute()'s degree of linear polarization (float32 in [0, 1]).")
      .def_property_readonly(
          "intensity", &polarized_matcher::intensity,
          "The last compute()'s demosaiced 8-bit intensity, the image that was matched.")
      .def_property_readonly(
          "filled", &polarized_matcher::filled,
          "The last compute()'s plane-filled pixels (uint8, nonzero where filled).")
      .def_property_readonly("regions", &polarized_matcher::regions,
                             "The last compute()'s number of specular regions.")
      .def_property_readonly("filled_regions", &polarized_matcher::filled_regions,
                             "How many of them were filled with a plane.")
      .def_property_readonly("settings", &polarized_matcher::settings_dict,
                             "The options it was made with.")
      .def_property_readonly("timing", &polarized_matcher::timing,
                             "Milliseconds per stage of the last compute().")
      .def_property_readonly("width", &polarized_matcher::width)
      .def_property_readonly("height", &polarized_matcher::height);

  m.def(
      "match",
      [](py::object left, py::object right, py::object top, py::object polar_raw, bool confidence,
         bool right_disparity, py::kwargs kw) -> py::object {
        if (!polar_raw.is_none()) {
          if (!left.is_none()) throw py::value_error("give left or polar_raw, not both");
          if (confidence || right_disparity)
            throw py::value_error("confidence and right_disparity are not offered with polar_raw");
          py::array raw = as_array(polar_raw, "polar_raw");
          if (!kw.contains("polar_bits"))  // as the tool reads files: 8-bit or 12-bit samples
            kw["polar_bits"] = py::isinstance<py::array_t<std::uint8_t>>(raw) ? 8 : 12;
          if (raw.ndim() != 2) (void)view_of<std::uint8_t>(raw, "polar_raw");  // says why
          polarized_matcher matcher(static_cast<int>(raw.shape(1)), static_cast<int>(raw.shape(0)),
                                    top.is_none() ? 2 : 3, kw);
          return matcher.compute(raw, right, top, py::none());
        }
        if (left.is_none()) throw py::value_error("match() needs left (or polar_raw) and right");
        py::array base = as_array(left, "left");
        if (base.ndim() != 2) (void)view_of<std::uint8_t>(base, "left");  // says why
        if (right_disparity) kw["right_view"] = true;
        dense_matcher matcher(static_cast<int>(base.shape(1)), static_cast<int>(base.shape(0)),
                              !top.is_none(), kw);
        return matcher.compute(base, right, top, py::none(), confidence, right_disparity);
      },
      py::arg("left") = py::none(), py::arg("right") = py::none(), py::kw_only(),
      py::arg("top") = py::none(), py::arg("polar_raw") = py::none(), py::arg("confidence") = false,
      py::arg("right_disparity") = false,
      "match(left, right, *, top=None, polar_raw=None, confidence=False, right_disparity=False, "
      "**options): one call, a matcher made for the images' size and dropped after: Binocular, "
      "Trinocular with top, Polarized with polar_raw in place of left (polar_bits: 8 for a uint8 "
      "mosaic, 12 for uint16, unless given). The options are the matchers' (see Binocular). For "
      "a stream of frames make a matcher once and call its compute().");

  m.def(
      "defaults",
      [](const std::string& name) {
        if (name == "binocular") return settings(match_config{}, pipeline::binocular);
        if (name == "trinocular") return settings(match_config{}, pipeline::trinocular);
        if (name == "polarized") return settings(match_config{}, pipeline::polarized_top);
        throw py::value_error("defaults() takes 'binocular', 'trinocular' or 'polarized', got '" +
                              name + "'");
      },
      py::arg("pipeline") = "binocular",
      "The keyword options of a pipeline ('binocular', 'trinocular' or 'polarized') and their "
      "defaults, the C++ library's.");

  m.def(
      "read_image",
      [](const std::string& path) -> py::array {
        tool::decoded d;
        if (status s = tool::load_image(path, d); !s) raise(s, path);
        const image_view<const std::uint16_t> v = d.grey.view();
        if (d.bits == 16) return copy_of(v);
        py::array_t<std::uint8_t> a({v.height, v.width});
        for (int y = 0; y < v.height; ++y)
          for (int x = 0; x < v.width; ++x)
            *a.mutable_data(y, x) = static_cast<std::uint8_t>(v(x, y));
        return std::move(a);
      },
      py::arg("path"),
      "An image file (PNG, PGM or PPM) as the tool reads it: grey (colour converted), uint8 or "
      "uint16 as the file's samples.");
  m.def(
      "read_pfm",
      [](const std::string& path) -> py::array_t<float> {
        image<float> img;
        if (status s = io::read_pfm(path, img); !s) raise(s, path);
        return copy_of(image_view<const float>(img.view()));
      },
      py::arg("path"), "A grey PFM file (the tool's disparity output) as float32, top row first.");
  m.def(
      "write_pfm",
      [](const std::string& path, py::handle disparity) {
        py::array a = as_array(disparity, "disparity");
        if (!py::isinstance<py::array_t<float>>(a))
          throw py::value_error("disparity must be float32, got " + dtype_text(a));
        const image_view<float> v = view_of<float>(a, "disparity");
        if (status s = io::write_pfm(path, v); !s) raise(s, path);
      },
      py::arg("path"), py::arg("disparity"),
      "Writes a float32 image as a grey PFM file, whole or not at all.");
  m.def(
      "colourise",
      [](py::handle disparity, float min_disparity, float max_disparity) {
        py::array a = as_array(disparity, "disparity");
        if (!py::isinstance<py::array_t<float>>(a))
          throw py::value_error("disparity must be float32, got " + dtype_text(a));
        const image_view<float> v = view_of<float>(a, "disparity");
        if (!(max_disparity > min_disparity))
          throw py::value_error("max_disparity must be above min_disparity");
        std::vector<std::uint8_t> rgb(static_cast<std::size_t>(v.width) * v.height * 3);
        tool::colourise(v, min_disparity, max_disparity, rgb.data());
        py::array_t<std::uint8_t> out({v.height, v.width, 3});
        std::memcpy(out.mutable_data(), rgb.data(), rgb.size());
        return out;
      },
      py::arg("disparity"), py::arg("min_disparity"), py::arg("max_disparity"),
      "The tool's colour map (Turbo, dark blue at min_disparity to dark red at max_disparity, "
      "black where invalid) as a (height, width, 3) uint8 RGB array.");
}
