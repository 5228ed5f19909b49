// Procedural grey-level textures in surface coordinates (u along a surface, v up it; metres).
// Every texture is band-limited to the pixel footprint it is sampled at, so the three cameras
// see the same surface brightness where they see the same surface.
#pragma once

#include <cstdint>

namespace tristereo {
namespace render {

enum class pattern : std::uint8_t {
  noise,    // multi-octave gradient noise (period = coarsest wavelength)
  stucco,   // plaster: blotches and fine grain
  bricks,   // running bond: period = brick pitch, aspect = course height, line = mortar joint
  tiles,    // square tiles: period = pitch, line = grout; little variation, so it repeats
  stripes,  // horizontal stripes: period along v, aspect = share of `albedo`, rest `accent`
  slats,   // horizontal slats (blinds, louvres): period along v, aspect = slat share, gaps `accent`
  siding,  // horizontal clapboards with a shadow line under each board
  pickets,     // vertical boards: period along u, aspect = board share, pointed tops at size_v
  chain_link,  // diamond wire mesh: period = mesh pitch, line = wire thickness
  foliage,     // leaves (period = leaf size) in clusters, holes where clusters thin out
  crown,       // foliage inside an irregular ellipse of size_u x size_v (tree-crown billboards)
  treeline,    // foliage under an irregular skyline of height about size_v (far backgrounds)
  bark,        // vertical grain (poles, trunks)
  asphalt,     // road surface: speckle and patches
  grass,       // lawn: blades and patches
  roof_tiles,  // horizontal rows of tiles (edges parallel to the baseline)
  panels,      // rectangular cladding panels: period = width, aspect = height, line = seam
};

struct texture {
  pattern kind = pattern::noise;
  double albedo = 0.5;            // mean reflectance of the main component
  double contrast = 0.3;          // relative variation of the main component
  double period = 1.0;            // main spatial scale in metres (see pattern)
  double aspect = 0.5;            // second parameter (see pattern)
  double line = 0.01;             // joint / wire width in metres
  double accent = 0.2;            // albedo of the second component (mortar, gaps, seams)
  double grain = 0.12;            // relative amplitude of fine noise added to every pattern
  double grain_scale = 0.08;      // coarsest wavelength of that noise, metres
  double size_u = 0, size_v = 0;  // extent, for shapes (crown, treeline, pickets)
  bool cutout = false;  // holes of the pattern are transparent (fences, foliage, slatted screens)
  std::uint64_t seed = 1;
};

struct texel {
  double albedo = 0;
  bool opaque = true;
};

// The texture at (u, v) for a pixel footprint of `footprint` metres.
texel sample_texture(const texture& t, double u, double v, double footprint);
// Opacity only (cheaper; what a ray needs to decide whether it passes a cutout).
bool texture_opaque(const texture& t, double u, double v, double footprint);

}  // namespace render
}  // namespace tristereo
