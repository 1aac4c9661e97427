/* mesh_build.h - internal: meshes made from arrays under a transform, for scenes (mesh.c,
 * mesh_xform.c). The transform is applied before the mesh is finished, so normals, tangents,
 * UV density, bounds and the light-map UV are those of the placed mesh (world metres). */
#ifndef NACRE_MESH_BUILD_H
#define NACRE_MESH_BUILD_H

#include <stdbool.h>

#include "io.h"
#include "nacre/mesh.h"

/* A mesh from the io arrays (copied): `name` is the mesh's, `label` starts its messages. xform:
 * column-major 4x4 with a positive determinant, or NULL for none. */
nacre_result nacre_mesh_from_io(const char *name, const char *label, const nacre_io_mesh *io, const double *xform,
                                nacre_mesh **out, nacre_error *err);
/* A built-in shape (nacre_mesh_create_builtin) under xform. */
nacre_result nacre_mesh_builtin_xform(const char *name, const double *xform, nacre_mesh **out, nacre_error *err);
/* Total triangle area, square metres. */
double nacre_mesh_area(const nacre_mesh *m);

/* mesh_xform.c: positions by xform, normals by its inverse transpose, tangents' xyz by its upper
 * 3x3 (both renormalised), in place on an unfinished mesh. */
void nacre_mesh_apply_xform(nacre_mesh *m, const double xform[16]);

#endif
