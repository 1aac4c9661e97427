/* Renderers of one context on two threads (nacre.h, "Threads"): one thread builds and draws the
 * heart (texture uploads, light maps, pipeline compiles) while another draws a sphere frame after
 * frame and submits on the context's queue itself under nacre_context_queue_lock, as the viewer's
 * swapchain does. Under validation (with its thread checks and synchronization validation) there
 * are no errors, and both pictures equal the ones made on one thread, bit for bit. Also
 * nacre_renderer_takes_in_place, which tells the viewer whether an edit needs a new renderer. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/vulkan.h"
#include "render_util.h"
#include "testlib.h"

#define W 64
#define H 48

typedef struct build_job {
    nacre_context *ctx;
    const nacre_material *m;
    const nacre_mesh *mesh;
    nacre_image img;
    bool ok;
    atomic_bool done;
} build_job;

static const nacre_frame_desc FRAME = {.camera = {.yaw_deg = 25, .pitch_deg = 10}};

/* The heart as the viewer's worker builds it, then one frame read back. */
static void *build(void *user)
{
    build_job *j = user;
    j->ok = rt_render(j->ctx, j->m, j->mesh, W, H, NACRE_PATH_AUTO, &FRAME, &j->img, NULL);
    atomic_store(&j->done, true);
    return NULL;
}

/* An empty submission of the application's own on the context's queue, under its lock. */
static bool own_submit(nacre_context *ctx)
{
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO};
    nacre_context_queue_lock(ctx);
    VkResult r = vkQueueSubmit(nacre_vk_queue(ctx), 1, &si, VK_NULL_HANDLE);
    nacre_context_queue_unlock(ctx);
    return r == VK_SUCCESS;
}

static void test_two_threads(nacre_context *ctx)
{
    nacre_material *heart = NULL, *sphere_m = NULL;
    nacre_mesh *heart_mesh = NULL, *sphere = NULL;
    if (!rt_load("materials/heart.json", "heart", &heart, &heart_mesh) ||
        !rt_load("materials/jelly.json", "sphere", &sphere_m, &sphere))
        goto done;
    /* One thread: the references. */
    nacre_image heart_ref = {0}, sphere_ref = {0}, img = {0};
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    CHECK(rt_render(ctx, heart, heart_mesh, W, H, NACRE_PATH_AUTO, &FRAME, &heart_ref, NULL));
    CHECK(rt_render(ctx, sphere_m, sphere, W, H, NACRE_PATH_AUTO, &FRAME, &sphere_ref, &r));
    if (!r) goto done;
    /* Two: the heart built on a thread while this one draws the sphere and submits its own. */
    build_job j = {.ctx = ctx, .m = heart, .mesh = heart_mesh};
    pthread_t t;
    CHECK(pthread_create(&t, NULL, build, &j) == 0);
    int frames = 0, same = 0, submits = 0;
    do {
        nacre_frame_desc f = FRAME;
        if (nacre_renderer_render(r, &f, &err) != NACRE_OK || nacre_renderer_read_image(r, &img, &err) != NACRE_OK) {
            CHECK_MSG(false, "the sphere's frame %d: %s", frames, err.message);
            break;
        }
        frames++;
        same += rt_max_diff(&img, &sphere_ref) == 0;
        nacre_image_free(&img);
        submits += own_submit(ctx);
    } while (!atomic_load(&j.done));
    pthread_join(t, NULL);
    CHECK_MSG(j.ok, "the heart built and drawn on the other thread");
    CHECK_MSG(same == frames, "%d of the sphere's %d frames equal the one-thread picture", same, frames);
    CHECK_MSG(submits == frames, "%d of %d own submissions under the lock", submits, frames);
    double d = j.ok ? rt_max_diff(&j.img, &heart_ref) : -1;
    CHECK_MSG(d == 0, "the heart built on a thread differs from the one-thread picture by %g", d);
    printf("two threads: the heart built and drawn on one while the sphere drew %d frames on the other; "
           "both pictures as on one thread (heart diff %g)\n", frames, d);
    nacre_image_free(&j.img);
    nacre_renderer_destroy(r);
    nacre_image_free(&heart_ref), nacre_image_free(&sphere_ref);
done:
    nacre_material_destroy(heart), nacre_material_destroy(sphere_m);
    nacre_mesh_destroy(heart_mesh), nacre_mesh_destroy(sphere);
}

/* In place: numbers; not: a lighting mode (new resources) or a material the object refuses. And
 * set_material agrees: in place it reads no texture again. */
static void test_in_place(nacre_context *ctx)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    nacre_error err = {0};
    if (!rt_load("materials/heart.json", "heart", &m, &mesh)) goto done;
    CHECK(rt_render(ctx, m, mesh, W, H, NACRE_PATH_AUTO, &FRAME, &img, &r));
    if (!r) goto done;
    CHECK(nacre_renderer_takes_in_place(r, 0, m));
    m->ambient[0] += 0.01f;
    CHECK(nacre_renderer_takes_in_place(r, 0, m));
    uint32_t reads = nacre_renderer_stats(r)->texture_reads;
    CHECK(nacre_renderer_set_material(r, 0, m, &err) == NACRE_OK);
    CHECK_MSG(nacre_renderer_stats(r)->texture_reads == reads, "in place: no texture read again");
    nacre_lighting was = m->lighting;
    m->lighting = was == NACRE_LIGHTING_NORMAL_TAPS ? NACRE_LIGHTING_LIGHTMAP : NACRE_LIGHTING_NORMAL_TAPS;
    CHECK_MSG(!nacre_renderer_takes_in_place(r, 0, m), "another lighting mode needs new resources");
    m->lighting = was;
    CHECK(!nacre_renderer_takes_in_place(r, 1, m));   /* no object 1 */
    CHECK(!nacre_renderer_takes_in_place(r, 0, NULL));
    CHECK(!nacre_renderer_takes_in_place(NULL, 0, m));
done:
    nacre_renderer_destroy(r);
    nacre_image_free(&img);
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "render_threads");
    nacre_context *ctx = rt_context_create();
    if (nt_case("two_threads")) test_two_threads(ctx);
    if (nt_case("in_place")) test_in_place(ctx);
    rt_context_finish(ctx);
    return nt_finish("render_threads");
}
