/* Internal to the reference (engine/ref): a pixel's camera ray, its surface and its path down
 * through the layers (ref_pixel.c). The light-map marking walks the same path as the shading,
 * so both start from here. */
#ifndef NACRE_REF_PIXEL_H
#define NACRE_REF_PIXEL_H

#include <stdbool.h>

#include "ref_light.h"
#include "ref_scene.h"

/* State of one pixel while the layers are composited one after another. */
typedef struct ref_pixel {
    bool hit;
    ref_surface s;
    double Vw[3], V[3], N0w[3], mu;
    double Tv[3];          /* transmission vector (x, y, clamped z) */
    double uv[2], travelled;
    double view_t, light_t[3], colour[3];
    double view_a[3];      /* the gaps' absorption along the view (ref_shade_layer sets it at layer 0) */
    /* Interreflection (layers.glsl's Bounce): the stack above's view weight, reflectance from
     * below and diffuse light sent down (W, P, D of docs/technique.md 5.1); ref_shade_layer sets them at layer 0. */
    double bounce_W[3], bounce_P[3], bounce_D[3];
    /* The same composite for light of 1 at layer 0 (layers.glsl's unit, bounce.Du): the stack's
     * reflectance, which the interface closes. */
    double unit[3], bounce_Du[3];
    double base0[3];       /* layer 0's base (base_factor applied): the GGX metal's F0 */
} ref_pixel;

/* Casts the pixel's ray and sets up the state before layer 0. */
void ref_pixel_init(const ref_scene *sc, int x, int y, ref_pixel *px);
/* The parallax step into layer k (k >= 1), and the bend an inner normal map makes after it. */
void ref_pixel_enter(const ref_scene *sc, ref_pixel *px, int k);
void ref_pixel_bend(const ref_scene *sc, ref_pixel *px, int k);

#endif
