#include "bench_data.hpp"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

#include <tristereo/core/image.hpp>

#include "image_io.hpp"

namespace bench {

namespace {
tristereo::image<std::uint8_t> resample(const tristereo::image<std::uint8_t>& a, int w, int h) {
  tristereo::image<std::uint8_t> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5) * a.width() / w - 0.5, v = (y + 0.5) * a.height() / h - 0.5;
      int iu = static_cast<int>(u), iv = static_cast<int>(v);
      iu = iu < 0 ? 0 : (iu > a.width() - 2 ? a.width() - 2 : iu);
      iv = iv < 0 ? 0 : (iv > a.height() - 2 ? a.height() - 2 : iv);
      const double fu = u - iu, fv = v - iv;
      const double p = (a(iu, iv) * (1 - fu) + a(iu + 1, iv) * fu) * (1 - fv) +
                       (a(iu, iv + 1) * (1 - fu) + a(iu + 1, iv + 1) * fu) * fv;
      out(x, y) = static_cast<std::uint8_t>(p < 0 ? 0 : (p > 255 ? 255 : p + 0.5));
    }
  return out;
}
}  // namespace

struct stored_pair {
  tristereo::image<std::uint8_t> left, right;
  stereo_pair view;
};

const stereo_pair& pair_of_size(int width, int height) {
  static std::map<std::pair<int, int>, stored_pair> cache;
  auto it = cache.find({width, height});
  if (it != cache.end()) return it->second.view;
  tristereo::image<std::uint8_t> l, r;
  const std::string dir = TRISTEREO_BENCH_DATA "/middlebury/cones";
  if (!tristereo::tool::load_grey8(dir + "/left.png", l) ||
      !tristereo::tool::load_grey8(dir + "/right.png", r)) {
    std::fprintf(stderr, "benchmark data missing under %s\n", dir.c_str());
    std::exit(2);
  }
  stored_pair& p = cache[{width, height}];
  p.left = resample(l, width, height);
  p.right = resample(r, width, height);
  p.view = {{p.left.data(), width, height, p.left.stride()},
            {p.right.data(), width, height, p.right.stride()}};
  return p.view;
}

}  // namespace bench
