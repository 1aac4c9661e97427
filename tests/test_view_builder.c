/* The viewer's worker (tools/view/builder.c): a request replaced while the one before is under
 * way (a slow build, the test hook's delay) hands over the newest alone, its light maps
 * complete; a failed build hands over its message; cancel_wait and stop leave nothing behind.
 * Validation (threads included) stays clean. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "builder.h"
#include "render_util.h"
#include "testlib.h"

/* Waits (at most a minute) for a result. */
static bool wait_take(view_builder *b, nacre_renderer **r, nacre_error *err, int *tag)
{
    for (int i = 0; i < 6000; ++i) {
        if (view_builder_take(b, r, err, tag, NULL, NULL)) return true;
        nanosleep(&(struct timespec){0, 10000000L}, NULL);
    }
    return false;
}

static view_build_request request(const nacre_material *m, const nacre_mesh *mesh, int tag)
{
    view_build_request q = {.tag = tag, .complete = true};
    nacre_error err = {0};
    CHECK(nacre_material_clone(m, &q.material, &err) == NACRE_OK);
    q.desc = (nacre_renderer_desc){.material = q.material, .mesh = mesh, .width = 48, .height = 32,
                                   .lightmap_steps = 1};
    return q;
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "view_builder");
    nacre_context *ctx = rt_context_create();
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    view_builder b;
    nacre_error err = {0};
    if (!rt_load("materials/heart.json", "heart", &m, &mesh) || !view_builder_start(&b, ctx, &err)) goto done;
    b.delay_ms = 300;
    if (nt_case("newest_wins")) {
        view_build_request a = request(m, mesh, 1), c = request(m, mesh, 2);
        view_builder_request(&b, &a);
        view_builder_request(&b, &c); /* before the first is done: it replaces it */
        CHECK(view_builder_busy(&b));
        nacre_renderer *r = NULL;
        int tag = 0;
        CHECK(wait_take(&b, &r, &err, &tag));
        CHECK_MSG(tag == 2 && r, "the newest request's renderer (tag %d): %s", tag, err.message);
        CHECK_MSG(r && !nacre_renderer_refining(r, NULL, NULL), "its light maps complete on the worker");
        CHECK_MSG(!view_builder_busy(&b), "nothing else under way: the older request was dropped");
        nacre_renderer_destroy(r);
    }
    if (nt_case("failure")) {
        nacre_mesh empty = *mesh;
        empty.index_count = 0; /* refused: no triangles */
        view_build_request bad = request(m, &empty, 3);
        view_builder_request(&b, &bad);
        nacre_renderer *r = NULL;
        int tag = 0;
        CHECK(wait_take(&b, &r, &err, &tag));
        CHECK_MSG(tag == 3 && !r && err.message[0], "a failed build hands over its message (\"%s\")", err.message);
    }
    if (nt_case("scene_edit")) {
        /* A scene edit (viewer_scene.c): a shallow copy of the scene with one object's material
         * replaced, both owned by the request and freed with it. */
        nacre_scene *sc = NULL;
        CHECK(nacre_scene_load("tests/data/scenes/shadow_plane.json", &sc, &err) == NACRE_OK);
        if (sc) {
            view_build_request q = {.tag = 6, .complete = true};
            q.scene = malloc(sizeof *q.scene);
            nacre_scene_object *objects = malloc(sc->object_count * sizeof *objects);
            CHECK(q.scene && objects && nacre_material_clone(sc->objects[0].material, &q.material, &err) == NACRE_OK);
            *q.scene = *sc;
            memcpy(objects, sc->objects, sc->object_count * sizeof *objects);
            q.material->ambient[0] += 0.25f;
            objects[0].material = q.material;
            q.scene->objects = objects;
            q.desc = (nacre_renderer_desc){.scene = q.scene, .width = 48, .height = 32, .lightmap_steps = 1};
            view_builder_request(&b, &q);
            nacre_renderer *r = NULL;
            int tag = 0;
            CHECK(wait_take(&b, &r, &err, &tag));
            CHECK_MSG(tag == 6 && r && nacre_renderer_stats(r)->object_count == sc->object_count,
                      "the edited scene's renderer: %s", err.message);
            nacre_renderer_destroy(r);
            nacre_scene_destroy(sc);
        }
    }
    if (nt_case("cancel")) {
        view_build_request a = request(m, mesh, 4);
        view_builder_request(&b, &a);
        view_builder_cancel_wait(&b);
        CHECK_MSG(!view_builder_busy(&b), "cancel_wait: nothing waits, nothing under way");
        a = request(m, mesh, 5);
        view_builder_request(&b, &a); /* left to stop, which drops it */
    }
    view_builder_stop(&b);
done:
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("view_builder");
}
