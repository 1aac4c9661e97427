/* The shaders' parameters (params.h), following docs/technique.md. Layer parameters are
 * computed once in double; the GPU blocks are those values in float, so the renderer and the CPU
 * reference start from the same numbers. */
#include "params.h"

#include <math.h>
#include <string.h>

#include "nacre/optics.h"

_Static_assert(NACRE_MAX_LAYERS <= 64, "layer bit sets are two 32-bit specialization constants");
_Static_assert(NACRE_WRAP_REPEAT == 0 && NACRE_WRAP_CLAMP == 1 && NACRE_WRAP_MIRROR == 2,
               "GpuLayer.sampler holds nacre_wrap's values in two bits per axis");

void nacre_params_layers(const nacre_material *m, const int *base_map, const int *opacity_map,
                         const int *normal_map, nacre_layer_params out[NACRE_MAX_LAYERS])
{
    double total = nacre_material_total_depth(m);
    double ref = m->view_falloff_m > 0 ? m->view_falloff_m : total;
    if (ref < 1e-6) ref = 1e-6; /* 1 micrometre: keeps e_k continuous as depths go to zero */
    double cum = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        nacre_layer_params *p = &out[k];
        double d = k > 0 ? l->depth_m : 0.0;
        cum += d;
        double next = k + 1 < m->layer_count ? m->layers[k + 1].depth_m : 0.0;
        p->base_map = base_map[k], p->opacity_map = opacity_map[k], p->normal_map = normal_map[k];
        p->op_map = l->opacity_source != NACRE_SOURCE_CONSTANT;
        p->op_base_alpha = l->opacity_source == NACRE_SOURCE_BASE_ALPHA;
        p->sampler = (uint32_t)l->wrap_u << NACRE_SAMPLER_WRAP_U_SHIFT | (uint32_t)l->wrap_v << NACRE_SAMPLER_WRAP_V_SHIFT |
                     (l->filter == NACRE_FILTER_NEAREST ? NACRE_SAMPLER_NEAREST : 0u) |
                     (l->minify == NACRE_MINIFY_BASE ? NACRE_SAMPLER_BASE_LEVEL : 0u);
        nacre_material_light_radii(m, k, p->light_r, p->light_R);
        p->cum_depth = cum;
        p->exponent = next / ref;
        /* The keys' numbers as stored (layer 0's depth is 0: validated). */
#define COPY_GPU_F1(f) p->f = l->f;
#define COPY_GPU_F3(f) for (int c = 0; c < 3; ++c) p->f[c] = l->f[c];
#define COPY_GPU(shape, f) COPY_GPU_##shape(f)
#define COPY_NO_GPU(shape, f)
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    COPY_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
        p->depth_m = d; /* d_k: 0 for layer 0, whatever an edited material holds there */
        /* A scattering gap's glow and absorption are its medium's (nacre/optics.h); the light
         * radii above already are. */
        nacre_gap_optics o;
        nacre_material_gap_optics(m, k, &o);
        for (int c = 0; o.derived && c < 3; ++c) p->glow[c] = o.glow[c], p->sigma_a[c] = o.absorption[c];
    }
}

static nacre_gpu_vec3 vec3_of(const double v[3]) { return (nacre_gpu_vec3){(float)v[0], (float)v[1], (float)v[2]}; }

static struct GpuLayer gpu_layer(const nacre_layer_params *p)
{
    struct GpuLayer g = {
        .base_map = p->base_map,
        .opacity_map = p->opacity_map,
        .opacity_from_base = p->op_base_alpha,
        .normal_map = p->normal_map,
        .sampling = p->sampler,
        .exponent = (float)p->exponent,
        .light_radius = vec3_of(p->light_R),
    };
#define GPU_GPU_F1(f) g.f = (float)p->f;
#define GPU_GPU_F3(f) g.f = vec3_of(p->f);
#define GPU_GPU(shape, f) GPU_GPU_##shape(f)
#define GPU_NO_GPU(shape, f)
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    GPU_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
    return g;
}

bool nacre_params_own_lightmap_uv(const nacre_material *m, const nacre_mesh *mesh)
{
    return m->lighting == NACRE_LIGHTING_LIGHTMAP && mesh->lightmap_uv != NACRE_LIGHTMAP_UV_UV0;
}

const char *nacre_params_surface_map(const nacre_material *m, int kind)
{
    bool emits = m->emission[0] > 0 || m->emission[1] > 0 || m->emission[2] > 0;
    switch (kind) {
    case 0: return emits ? m->emission_path : NULL;
    case 1: return m->occlusion_strength > 0 ? m->occlusion_path : NULL;
    case 2: return m->specular_model == NACRE_SPECULAR_GGX ? m->metallic_roughness_path : NULL;
    default: return NULL;
    }
}

void nacre_params_init(nacre_params *p, const nacre_material *m, const nacre_mesh *mesh,
                       const int *base_map, const int *opacity_map, const int *normal_map,
                       const int surface_map[NACRE_SURFACE_MAP_KINDS], int lightmap_size)
{
    memset(p, 0, sizeof *p);
    p->layer_count = m->layer_count;
    nacre_params_layers(m, base_map, opacity_map, normal_map, p->layers);
    for (int k = 0; k < m->layer_count; ++k) {
        p->gpu[k] = gpu_layer(&p->layers[k]);
        /* The zero-radius flag follows the radii the shader would get, in float. */
        nacre_gpu_vec3 r = vec3_of(p->layers[k].light_r);
        p->propagate[k] = (struct PassPush){.layer = k, .size = lightmap_size, .flags = r.x > 0 || r.y > 0 || r.z > 0 ? 0 : 1,
                                            .radius_m = r};
    }
    p->lm_own_uv = nacre_params_own_lightmap_uv(m, mesh);
    /* Only where a colour is not white: elsewhere the product is the base, and the composite
     * (and the G-buffer's colour target) stay as they were. */
    for (uint32_t i = 0; m->vertex_color && !p->vertex_color && i < mesh->vertex_count; ++i) {
        const float *c = mesh->vertices[i].color;
        p->vertex_color = c[0] != 1.0f || c[1] != 1.0f || c[2] != 1.0f;
    }
    /* A light-map UV of its own needs the stretch map: it holds UV0 for the layer maps, and the
     * light-map density changes from island to island. */
    p->stretch = m->lighting == NACRE_LIGHTING_LIGHTMAP && (!mesh->uv_density_uniform || p->lm_own_uv);
    memcpy(p->bounds_min, mesh->bounds_min, sizeof p->bounds_min);
    memcpy(p->bounds_max, mesh->bounds_max, sizeof p->bounds_max);
    memcpy(p->density_mean, mesh->uv_density_mean, sizeof p->density_mean);
    memcpy(p->ambient, m->ambient, sizeof p->ambient);
    p->spec_strength = m->specular_strength;
    p->spec_power = m->specular_power;
    p->spec_model = m->specular_model;
    p->spec_roughness = m->specular_roughness;
    p->spec_metallic = m->specular_metallic;
    memcpy(p->emission, m->emission, sizeof p->emission);
    p->occlusion_strength = m->occlusion_strength;
    for (int i = 0; i < NACRE_SURFACE_MAP_KINDS; ++i) p->surface_map[i] = surface_map[i];
}

static void set_bit(uint32_t *lo, uint32_t *hi, int k)
{
    if (k < 32) *lo |= 1u << k;
    else *hi |= 1u << (k - 32);
}

void nacre_params_spec(const nacre_params *p, const nacre_material *m, uint32_t lights,
                       uint32_t spec[NACRE_SC_COUNT])
{
    memset(spec, 0, sizeof(uint32_t) * NACRE_SC_COUNT);
    bool blur_base = false, light_channels = false, base_channels = false, blur_map = false;
    for (int k = 0; k < p->layer_count; ++k) {
        const nacre_layer_params *l = &p->layers[k];
        bool base_map = l->base_map >= 0;
        /* In float, as the shaders compare them. */
        nacre_gpu_vec3 r = vec3_of(l->light_r), R = vec3_of(l->light_R), b = vec3_of(l->blur);
        if (r.x != r.y || r.y != r.z || R.x != R.y || R.y != R.z) light_channels = true;
        if (base_map && l->cum_depth > 0 && (b.x != b.y || b.y != b.z)) base_channels = true;
        if (base_map) set_bit(&spec[NACRE_SC_BASE_LO], &spec[NACRE_SC_BASE_HI], k);
        if (l->op_map) set_bit(&spec[NACRE_SC_OPMAP_LO], &spec[NACRE_SC_OPMAP_HI], k);
        if (l->normal_map >= 0) set_bit(&spec[NACRE_SC_NORMAL_LO], &spec[NACRE_SC_NORMAL_HI], k);
        if (base_map && (l->blur[0] > 0 || l->blur[1] > 0 || l->blur[2] > 0) && l->cum_depth > 0) blur_base = true;
        if ((base_map || l->op_map) && (l->blur[0] > 0 || l->blur[1] > 0 || l->blur[2] > 0) && l->cum_depth > 0)
            blur_map = true;
    }
    spec[NACRE_SC_LAYERS] = (uint32_t)p->layer_count;
    spec[NACRE_SC_TAPS] = (uint32_t)m->taps;
    spec[NACRE_SC_LIGHTING] = (uint32_t)m->lighting;
    spec[NACRE_SC_SPECULAR] = m->specular_model == NACRE_SPECULAR_GGX ? NACRE_HL_GGX
                              : m->specular_strength > 0              ? NACRE_HL_BLINN_PHONG
                                                                      : NACRE_HL_OFF;
    if (m->emission[0] > 0 || m->emission[1] > 0 || m->emission[2] > 0) spec[NACRE_SC_SURFACE] |= NACRE_SURFACE_EMISSION;
    static const uint32_t MAP_BITS[NACRE_SURFACE_MAP_KINDS] = {NACRE_SURFACE_EMISSION_MAP, NACRE_SURFACE_OCCLUSION_MAP,
                                                               NACRE_SURFACE_MR_MAP};
    for (int i = 0; i < NACRE_SURFACE_MAP_KINDS; ++i)
        if (p->surface_map[i] >= 0) spec[NACRE_SC_SURFACE] |= MAP_BITS[i];
    for (int k = 0; k < p->layer_count; ++k)
        for (int c = 0; c < 3; ++c)
            if ((float)p->layers[k].base_factor[c] != 1.0f) spec[NACRE_SC_SURFACE] |= NACRE_SURFACE_BASE_FACTOR;
    if (p->vertex_color) spec[NACRE_SC_SURFACE] |= NACRE_SURFACE_VERTEX_COLOR;
    for (int k = 0; k < p->layer_count; ++k)
        if (p->layers[k].sampler != 0) spec[NACRE_SC_SURFACE] |= NACRE_SURFACE_SAMPLERS;
    spec[NACRE_SC_STRETCH] = p->stretch;
    spec[NACRE_SC_LM_UV] = p->lm_own_uv;
    spec[NACRE_SC_SHADOWING] = m->interlayer_shadowing;
    spec[NACRE_SC_BLUR_BASE] = blur_base;
    spec[NACRE_SC_LIGHTS] = lights;
    spec[NACRE_SC_LIGHT_CHANNELS] = light_channels;
    spec[NACRE_SC_BASE_CHANNELS] = base_channels && blur_base;
    spec[NACRE_SC_INTERREFLECTION] = m->interreflection;
    /* Only where some map is blurred: the pyramid is built for no other (engine/gpu/texture.c). */
    spec[NACRE_SC_BASE_PYRAMID] = m->base_blur == NACRE_BASE_BLUR_PYRAMID && blur_map;
    for (int k = 1; k < m->layer_count; ++k)
        for (int c = 0; c < 3; ++c)
            if ((float)p->layers[k].sigma_a[c] > 0) spec[NACRE_SC_ABSORPTION] = 1;
    if (m->ior > 0) { /* else both stay 0: the talk's shader */
        spec[NACRE_SC_OPTICS] = m->fresnel ? 2u : 1u;
        memcpy(&spec[NACRE_SC_IOR], &m->ior, sizeof(float));
        if (m->fresnel) { /* the closure's r_i, from the optics module (shaders/interface.glsl) */
            const float ri = (float)nacre_optics_internal_reflectance(m->ior);
            memcpy(&spec[NACRE_SC_IOR_RI], &ri, sizeof(float));
        }
    }
}

int nacre_params_lights(const nacre_frame_desc *f, nacre_light out[NACRE_MAX_LIGHTS])
{
    nacre_light def = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1};
    nacre_light_direction(35, 40, def.direction);
    const nacre_light *in = f->light_count > 0 ? f->lights : &def;
    int n = f->light_count <= 0 ? 1 : f->light_count < NACRE_MAX_LIGHTS ? f->light_count : NACRE_MAX_LIGHTS;
    for (int i = 0; i < n; ++i) {
        nacre_light l = in[i];
        if (l.color[0] == 0 && l.color[1] == 0 && l.color[2] == 0) l.color[0] = l.color[1] = l.color[2] = 1;
        if (l.intensity == 0) l.intensity = 1;
        if (!isfinite(l.intensity)) l.intensity = 0;
        if (l.type != NACRE_LIGHT_POINT) l.type = NACRE_LIGHT_DIRECTIONAL;
        out[i] = l;
    }
    return n;
}

void nacre_params_frame(const nacre_params *p, const nacre_frame_desc *f, int width, int height,
                        nacre_frame_params *out)
{
    memset(out, 0, sizeof *out);
    struct FrameBlock *fb = &out->block;
    float eye[3];
    nacre_camera_eval(&f->camera, p->bounds_min, p->bounds_max, width, height, fb->view_proj.m, eye);
    fb->eye = (nacre_gpu_vec3){eye[0], eye[1], eye[2]};
    nacre_light lights[NACRE_MAX_LIGHTS];
    int n = nacre_params_lights(f, lights);
    for (int i = 0; i < n; ++i) {
        const nacre_light *l = &lights[i];
        bool point = l->type == NACRE_LIGHT_POINT;
        float v[3] = {l->position[0], l->position[1], l->position[2]};
        if (!point) {
            const float *d = l->direction;
            float len = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (!(len > 1e-12f) || !isfinite(len)) v[0] = v[2] = 0, v[1] = 1;
            else v[0] = d[0] / len, v[1] = d[1] / len, v[2] = d[2] / len;
        }
        fb->lights[i] = (struct GpuLight){.pos_dir = {v[0], v[1], v[2]}, .is_point = point,
                                          .color = {l->color[0] * l->intensity, l->color[1] * l->intensity,
                                                    l->color[2] * l->intensity}};
    }
    fb->ambient = (nacre_gpu_vec3){p->ambient[0], p->ambient[1], p->ambient[2]};
    for (int k = 0; k < NACRE_ENV_SH; ++k)
        fb->env_sh[k] = (struct GpuEnvCoef){.c = {f->env_sh[k][0], f->env_sh[k][1], f->env_sh[k][2]}};
    if (f->env_specular) fb->env_intensity = f->env_intensity, fb->env_turns = f->env_rotation_deg / 360.0f;
    fb->spec_strength = p->spec_strength;
    fb->spec_power = p->spec_power;
    fb->spec_roughness = p->spec_roughness;
    fb->spec_metallic = p->spec_metallic;
    fb->emission = (nacre_gpu_vec3){p->emission[0], p->emission[1], p->emission[2]};
    fb->occlusion_strength = p->occlusion_strength;
    fb->emission_map = p->surface_map[0], fb->occlusion_map = p->surface_map[1], fb->mr_map = p->surface_map[2];
    fb->density_mean = (nacre_gpu_vec2){p->density_mean[0], p->density_mean[1]};
    out->light_count = (uint32_t)n;
}
