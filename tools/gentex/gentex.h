/* gentex.h - what the parts of nacre_gentex, the generator of materials/textures/, share:
 * the small maths, the periodic noise (noise.c), the image helpers (image.c), the per-material
 * generators (heart.c, skin.c, alien.c, jelly.c, deep.c) and the PNG writer (png.c). main.c has
 * the texture list and the command line.
 *
 * The committed PNGs must be exactly what this program writes, so everything here is
 * deterministic: integer hashing instead of rand(), only floor/sqrt/fabs from libm (exact in
 * IEEE arithmetic, unlike sin/exp/pow whose last bits differ between libm versions), no FMA
 * contraction (built with -ffp-contract=off), and zlib's compress2 at a fixed level.
 *
 * Every texture tiles: all noise is periodic over the unit square, because the renderer samples
 * with REPEAT addressing and parallax offsets wrap across the edges.
 *
 * Conventions the material format expects: base maps are sRGB colour (mixing is done in sRGB,
 * which is how an artist would paint them), alpha or grey opacity maps are linear, normal maps
 * are tangent space RGB = n*0.5+0.5 with +Z up, red along +u and green towards the top row of
 * the image (-v, as v = 0 is the first row): the OpenGL/glTF convention the engine's tangent
 * frames follow (engine/mesh/mesh.c).
 */
#ifndef NACRE_GENTEX_H
#define NACRE_GENTEX_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* ------------------------------------------------------------------------------------------ */
/* Small maths. Colours are sRGB triples in 0..1.                                              */

typedef struct rgb {
    double r, g, b;
} rgb;

static inline double clamp01(double x) { return x < 0.0 ? 0.0 : x > 1.0 ? 1.0 : x; }
static inline double fract(double x) { return x - floor(x); }
static inline double mixd(double a, double b, double t) { return a + (b - a) * t; }
static inline double smoothstep(double e0, double e1, double x)
{
    double t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}
static inline double maxd(double a, double b) { return a > b ? a : b; }
static inline rgb mixc(rgb a, rgb b, double t)
{
    return (rgb){mixd(a.r, b.r, t), mixd(a.g, b.g, t), mixd(a.b, b.b, t)};
}
static inline rgb scalec(rgb a, double s) { return (rgb){a.r * s, a.g * s, a.b * s}; }

/* A sine-shaped wave of period 1 in [-1, 1] (two parabolas, C1), without libm's sin. */
static inline double wave(double t)
{
    double s = fract(t);
    return s < 0.5 ? 16.0 * s * (0.5 - s) : -16.0 * (s - 0.5) * (1.0 - s);
}

/* Thin lines along the zero set of a noise value n: 1 on the line, 0 beyond width w. */
static inline double line_of(double n, double w) { return 1.0 - smoothstep(0.0, w, fabs(n)); }

/* ------------------------------------------------------------------------------------------ */
/* Periodic noise (noise.c). Lattice coordinates wrap with the given periods, so a pattern      */
/* sampled at (u * px, v * py) for integer px, py repeats exactly over the unit square.        */

uint32_t hash3(int32_t x, int32_t y, uint32_t seed);
/* Uniform in [0, 1) from a hash and a small salt picking an independent value. */
double hash01(uint32_t h, uint32_t salt);
/* i modulo p, in [0, p). */
int32_t wrapi(int32_t i, int32_t p);

/* Gradient noise, roughly [-1, 1], period px by py lattice cells. */
double gnoise(double x, double y, int px, int py, uint32_t seed);
/* Value noise in [0, 1], period px by py. */
double vnoise(double x, double y, int px, int py, uint32_t seed);
/* Fractal sum of gradient noise over the unit square: the first octave has `period` cells per
 * side, each further one twice as many. Roughly [-1, 1]. */
double fbm_xy(double u, double v, int pu, int pv, int octaves, double gain, uint32_t seed);
double fbm(double u, double v, int period, int octaves, double gain, uint32_t seed);
/* Distance to the zero set of fbm_xy(), to first order (|n| / |grad n|), in units of v when one
 * unit of u is `aspect` units of v long. Lines drawn from it keep their width where the noise is
 * flat, where |n| alone would swell into blobs. */
double fbm_zero_dist_xy(double u, double v, int pu, int pv, double aspect, int octaves, double gain,
                        uint32_t seed);
double fbm_zero_dist(double u, double v, int period, int octaves, double gain, uint32_t seed);

/* Cellular (Worley) noise on a jittered grid of px by py cells in lattice coordinates. */
typedef struct cell {
    double f1, f2;  /* distances to the nearest and second nearest points, in cells */
    double dx, dy;  /* offset from the nearest point to the sample */
    uint32_t id;    /* hash of the nearest cell, stable across the wrap */
} cell;

cell worley(double x, double y, int px, int py, double jitter, uint32_t seed);
cell worley_uv(double u, double v, int cells, double jitter, uint32_t seed);

/* Round spots, at most one per cell (a `density` share of the cells has one), radii between
 * rmin and rmax cells (at most 1), edges soft over the outer `soft` share of the radius. Unlike
 * the nearest point of worley(), a spot is never clipped by a neighbouring cell. */
typedef struct spot {
    double cover;  /* 0 outside .. 1 inside */
    double d, r;   /* distance from the spot's centre and its radius, in cells */
    double dx, dy; /* offset from the centre to the sample */
    uint32_t id;
} spot;

spot spots_uv(double u, double v, int cells, double density, double rmin, double rmax, double soft,
              uint32_t seed);

/* ------------------------------------------------------------------------------------------ */
/* Images (image.c).                                                                           */

typedef struct image {
    int w, h, ch; /* ch: 1 grey, 3 RGB, 4 RGBA */
    unsigned char *px;
} image;

/* Stores colour c and alpha a at (x, y); a grey image stores a alone. */
void put_rgba(image *img, int x, int y, rgb c, double a);

/* Pixel centres in uv. */
static inline double pu(const image *img, int x) { return (x + 0.5) / img->w; }
static inline double pv(const image *img, int y) { return (y + 0.5) / img->h; }

typedef double (*height_fn)(double u, double v);

/* Fills img with the tangent-space normals of the height field fn; `slope` scales the height
 * differences. 0, or -1 when out of memory. */
int normal_map(image *img, height_fn fn, double slope);

/* ------------------------------------------------------------------------------------------ */
/* The generators: each fills a zeroed image of the size main.c's list gives; 0 on success.    */

int gen_heart_membrane(image *img);
int gen_heart_membrane_n(image *img);
int gen_heart_muscle(image *img);
int gen_heart_muscle_n(image *img);
int gen_skin_pores_n(image *img);
int gen_skin_epidermis(image *img);
int gen_skin_dermis(image *img);
int gen_skin_subcutis(image *img);
int gen_alien_scales_n(image *img);
int gen_alien_skin(image *img);
int gen_alien_spots(image *img);
int gen_alien_veins(image *img);
int gen_alien_cells(image *img);
int gen_alien_core(image *img);
int gen_jelly_surface_n(image *img);
int gen_jelly_specks(image *img);
int gen_jelly_bubbles(image *img);
int gen_jelly_strands(image *img);
int gen_jelly_bed(image *img);
int gen_deep_bands(image *img);
int gen_deep_dots(image *img);

/* ------------------------------------------------------------------------------------------ */
/* PNG (png.c): 8-bit, no interlace, every row with the Up filter or every row unfiltered,     */
/* whichever compresses smaller. The same pixels always give the same bytes.                   */

typedef struct buffer {
    unsigned char *data;
    size_t len, cap;
} buffer;

/* Appends len bytes; 0, or -1 when out of memory. */
int buf_put(buffer *b, const void *data, size_t len);
/* Appends img encoded as PNG to out; 0 on success. */
int png_encode(const image *img, buffer *out);
/* Reads back what png_encode wrote (chunk CRCs, header, inflated and unfiltered rows) and
 * compares it with the pixels, so the check also guards the encoder itself. 0 when they match. */
int png_verify(const buffer *png, const image *img);

#endif
