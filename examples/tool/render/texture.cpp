#include "texture.hpp"

#include <cmath>

#include "noise.hpp"
#include "vec.hpp"

namespace tristereo {
namespace render {

namespace {

// Fraction of a pixel footprint centred at `position` covered by the band [0, width) of a
// repeating pattern with the given period: a box-filtered step, so thin lines fade smoothly
// into the mean instead of aliasing.
double band_coverage(double position, double period, double width, double footprint) {
  const double f = std::fmax(footprint, 1e-9);
  auto integral = [&](double x) {  // integral of the band indicator from 0 to x
    const double n = std::floor(x / period);
    const double r = x - n * period;
    return n * width + std::fmin(r, width);
  };
  return clamp((integral(position + 0.5 * f) - integral(position - 0.5 * f)) / f, 0.0, 1.0);
}

double positive_mod(double a, double m) {
  return a - m * std::floor(a / m);
}

// Leaf clusters: where this is low the crown is thin and has holes.
double leaf_density(const texture& t, double u, double v, double footprint) {
  return 0.5 + 0.5 * fbm(u, v, t.period * 8.0, 2, footprint, t.seed ^ 0x51ull);
}

// Leaves: bright leaf centres, dark gaps between them; dense clusters are brighter (less shadow).
double leaf_shade(const texture& t, double u, double v, double footprint, double density) {
  double shade = 0.85;
  const double w = octave_weight(t.period, footprint);
  if (w > 0) {
    const cell_sample c = cellular(u / t.period, v / t.period, t.seed);
    const double lit = 0.55 + 0.9 * to_unit(c.id);  // leaf orientation to the sun
    const double edge = smoothstep(0.0, 0.35, c.second - c.distance);  // dark between leaves
    shade = lerp(0.85, lit * (0.35 + 0.65 * edge), w);
  }
  return shade * (0.75 + 0.5 * density);
}

texel evaluate(const texture& t, double u, double v, double footprint, bool opacity_only) {
  texel out{t.albedo, true};
  double a = t.albedo;
  switch (t.kind) {
    case pattern::noise:
      a = t.albedo * (1.0 + t.contrast * fbm(u, v, t.period, 7, footprint, t.seed));
      break;
    case pattern::stucco: {
      const double blotch = fbm(u, v, t.period, 4, footprint, t.seed);
      const double speck = fbm(u, v, 0.02, 3, footprint, t.seed ^ 0x77ull);
      a = t.albedo * (1.0 + t.contrast * blotch + 0.5 * t.contrast * speck);
      break;
    }
    case pattern::bricks: {
      const double course = t.aspect;
      const double row = std::floor(v / course);
      const double shift = positive_mod(row, 2.0) * 0.5 * t.period;
      const double col = std::floor((u + shift) / t.period);
      const std::uint64_t id =
          hash_lattice(t.seed, static_cast<std::int64_t>(col), static_cast<std::int64_t>(row));
      const double brick = t.albedo * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0)) *
                           (1.0 + 0.5 * t.contrast * fbm(u, v, 0.06, 3, footprint, id));
      // Mortar: horizontal joints at the bottom of each course, vertical ones staggered.
      const double mh = band_coverage(v, course, t.line, footprint);
      const double mv = band_coverage(u + shift, t.period, t.line, footprint);
      const double mortar = 1.0 - (1.0 - mh) * (1.0 - mv);
      a = lerp(brick, t.accent, mortar);
      break;
    }
    case pattern::tiles: {
      const double iu = std::floor(u / t.period), iv = std::floor(v / t.period);
      const std::uint64_t id =
          hash_lattice(t.seed, static_cast<std::int64_t>(iu), static_cast<std::int64_t>(iv));
      const double tile = t.albedo * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0));
      const double g = 1.0 - (1.0 - band_coverage(u, t.period, t.line, footprint)) *
                                 (1.0 - band_coverage(v, t.period, t.line, footprint));
      a = lerp(tile, t.accent, g);
      break;
    }
    case pattern::stripes: {
      const double on = band_coverage(v, t.period, t.aspect * t.period, footprint);
      a = lerp(t.accent, t.albedo, on);
      break;
    }
    case pattern::slats: {
      const double phase = positive_mod(v, t.period) / t.period;  // 0 at the bottom of a slat
      const double slat = band_coverage(v, t.period, t.aspect * t.period, footprint);
      if (t.cutout) {
        out.opaque = slat >= 0.5;
        if (opacity_only) return out;
      }
      // A curved slat is lit more at its top than its bottom.
      const double across = phase / std::fmax(t.aspect, 1e-3);
      const double shade =
          lerp(1.0, 0.65 + 0.5 * clamp(across, 0.0, 1.0), octave_weight(t.period, footprint));
      const std::uint64_t id =
          hash_lattice(t.seed, 0, static_cast<std::int64_t>(std::floor(v / t.period)));
      const double board = t.albedo * shade * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0));
      a = t.cutout ? board : lerp(t.accent, board, slat);
      break;
    }
    case pattern::siding: {
      const double phase = positive_mod(v, t.period) / t.period;
      const std::uint64_t id =
          hash_lattice(t.seed, 0, static_cast<std::int64_t>(std::floor(v / t.period)));
      const double board =
          t.albedo * (0.8 + 0.35 * phase) * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0));
      const double shadow = band_coverage(v, t.period, t.line, footprint);  // under the board above
      a = lerp(board, t.accent, shadow);
      break;
    }
    case pattern::pickets: {
      const double board_width = t.aspect * t.period;
      const double in_board = positive_mod(u, t.period);
      const double centre = std::fabs(in_board - 0.5 * board_width);
      const double top = t.size_v - std::fmax(0.0, centre) * 1.2;  // pointed top
      const bool on = band_coverage(u, t.period, board_width, footprint) >= 0.5 && v <= top;
      out.opaque = on || !t.cutout;
      if (opacity_only) return out;
      const std::uint64_t id =
          hash_lattice(t.seed, static_cast<std::int64_t>(std::floor(u / t.period)), 0);
      a = on ? t.albedo * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0)) *
                   (1.0 + 0.3 * fbm(u * 6.0, v, 0.3, 3, footprint, id))
             : t.accent;
      break;
    }
    case pattern::chain_link: {
      // Two families of diagonal wires; a slight waviness as woven mesh has.
      const double s = 0.70710678;
      const double p = (u + v) * s, q = (u - v) * s;
      const double wave = 0.15 * t.line * std::sin(6.283185307179586 * q / t.period);
      const double w1 = band_coverage(p + wave, t.period * s, t.line, footprint);
      const double w2 = band_coverage(q, t.period * s, t.line, footprint);
      const double cover = 1.0 - (1.0 - w1) * (1.0 - w2);
      out.opaque = cover >= 0.5;
      if (opacity_only) return out;
      a = t.albedo * (1.0 + t.contrast * fbm(u, v, 0.5, 2, footprint, t.seed));
      break;
    }
    case pattern::foliage:
    case pattern::crown:
    case pattern::treeline: {
      bool inside = true;
      if (t.kind == pattern::crown) {
        // an ellipse with a noisy outline (radius 0.4 .. 1.25 of the half-size); outside the
        // outer bound a ray passes without any noise evaluated (most crossings of a crown)
        const double cu = (u / t.size_u - 0.5) * 2.0, cv = (v / t.size_v - 0.5) * 2.0;
        const double r = std::sqrt(cu * cu + cv * cv);
        if (r >= 1.25) {
          out.opaque = !t.cutout;
          if (opacity_only || t.cutout) return out;
        }
        if (r > 0.4) {
          const double edge = 0.82 +
                              0.22 * gradient_noise(cu / r * 2.5 + 7.0, cv / r * 2.5, t.seed) +
                              0.12 * fbm(u, v, t.period * 6.0, 1, footprint, t.seed ^ 0x99ull);
          inside = r < edge;
        }
      } else if (t.kind == pattern::treeline) {
        const double h =
            t.size_v * (0.62 + 0.3 * fbm(u, 0.0, t.size_v * 2.5, 5, footprint, t.seed ^ 0x1234ull));
        inside = v < h;
      }
      if (!inside && t.cutout) {
        out.opaque = false;
        return out;
      }
      const double density = t.aspect > 0 || !opacity_only ? leaf_density(t, u, v, footprint) : 1.0;
      out.opaque = !t.cutout || (inside && density >= t.aspect);
      if (opacity_only) return out;
      a = t.albedo * leaf_shade(t, u, v, footprint, density) *
          (1.0 + 0.5 * t.contrast * fbm(u, v, t.period * 3.0, 2, footprint, t.seed ^ 0x3ull));
      break;
    }
    case pattern::bark:
      a = t.albedo * (1.0 + t.contrast * fbm(u * 8.0, v, t.period, 5, footprint, t.seed));
      break;
    case pattern::asphalt: {
      const double patch = fbm(u, v, t.period, 3, footprint, t.seed);
      const double speck = fbm(u, v, 0.03, 3, footprint, t.seed ^ 0x55ull);
      a = t.albedo * (1.0 + t.contrast * patch + 0.8 * t.contrast * speck);
      break;
    }
    case pattern::grass: {
      const double patch = fbm(u, v, t.period, 4, footprint, t.seed);
      const double blades = fbm(u * 3.0, v, 0.06, 3, footprint, t.seed ^ 0x66ull);
      a = t.albedo * (1.0 + t.contrast * patch + 0.7 * t.contrast * blades);
      break;
    }
    case pattern::roof_tiles: {
      const double row = std::floor(v / t.period);
      const double phase = positive_mod(v, t.period) / t.period;
      const double shift = positive_mod(row, 2.0) * 0.5 * t.aspect;
      const double col = std::floor((u + shift) / t.aspect);
      const std::uint64_t id =
          hash_lattice(t.seed, static_cast<std::int64_t>(col), static_cast<std::int64_t>(row));
      const double tile =
          t.albedo * (0.7 + 0.45 * phase) * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0));
      const double joint = band_coverage(u + shift, t.aspect, t.line, footprint);
      a = lerp(tile, t.accent, 0.6 * joint);
      break;
    }
    case pattern::panels: {
      const double iu = std::floor(u / t.period), iv = std::floor(v / t.aspect);
      const std::uint64_t id =
          hash_lattice(t.seed, static_cast<std::int64_t>(iu), static_cast<std::int64_t>(iv));
      const double stain = fbm(u, v, 0.8, 4, footprint, id);
      const double panel =
          t.albedo * (1.0 + t.contrast * (2.0 * to_unit(id) - 1.0) + 0.6 * t.contrast * stain);
      const double seam = 1.0 - (1.0 - band_coverage(u, t.period, t.line, footprint)) *
                                    (1.0 - band_coverage(v, t.aspect, t.line, footprint));
      a = lerp(panel, t.accent, seam);
      break;
    }
  }
  if (opacity_only) return out;
  if (t.grain > 0)
    a *= 1.0 + t.grain * fbm(u, v, t.grain_scale, 4, footprint, t.seed ^ 0xabcdefull);
  out.albedo = clamp(a, 0.0, 1.0);
  return out;
}

}  // namespace

texel sample_texture(const texture& t, double u, double v, double footprint) {
  return evaluate(t, u, v, footprint, false);
}

bool texture_opaque(const texture& t, double u, double v, double footprint) {
  if (!t.cutout) return true;
  return evaluate(t, u, v, footprint, true).opaque;
}

}  // namespace render
}  // namespace tristereo
