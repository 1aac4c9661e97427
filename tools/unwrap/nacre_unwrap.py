# nacre unwrap's Blender side (tools/cli/cli_unwrap.c runs it): reads a glTF, gives every mesh a
# second UV set made for light maps (Smart UV Project: charts split where the surface turns
# past the angle limit, packed together for the whole file with a margin) and writes it back as
# glTF, where that set is TEXCOORD_1. UV0 and everything else the exporter keeps stay as they
# were. Python only because Blender's API is Python.
#
#   NACRE_UNWRAP_ANGLE=DEG NACRE_UNWRAP_MARGIN=UV blender -b --factory-startup --python nacre_unwrap.py -- IN OUT
#
# Prints "nacre-phys: done FACES 0 SECONDS" on success (the line the runner of nacre phys reads,
# tools/phys/blender.c); any failure exits non-zero with the reason on stderr.
import math
import os
import sys
import time

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer still writes numpy.bool, an alias numpy 1.24 removed:
# it fails on every file with "module 'numpy' has no attribute 'bool'". The alias meant bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

t0 = time.time()
args = sys.argv[sys.argv.index("--") + 1:]
src, dst = args[0], args[1]
angle = float(os.environ.get("NACRE_UNWRAP_ANGLE", "66"))
margin = float(os.environ.get("NACRE_UNWRAP_MARGIN", "0.008"))

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH" and len(o.data.polygons) > 0]
if not meshes:
    sys.stderr.write("nacre-unwrap: %s has no triangles\n" % src)
    sys.exit(3)

# A mesh drawn by several nodes shares one UV set between its copies, which light maps cannot:
# each copy gets its own mesh data first.
bpy.ops.object.select_all(action="DESELECT")
for o in meshes:
    o.select_set(True)
bpy.context.view_layer.objects.active = meshes[0]
bpy.ops.object.make_single_user(object=True, obdata=True)

for o in meshes:
    uv = o.data.uv_layers
    if len(uv) == 0:
        uv.new(name="UVMap")  # the exporter writes TEXCOORD_0 first; a file without it gets one
    while len(uv) > 1:
        uv.remove(uv[1])  # a TEXCOORD_1 of the file's own is replaced
    lm = uv.new(name="nacre_lightmap")
    uv.active = lm

# Every mesh in edit mode at once: Smart UV Project then packs all of them into one unit square,
# so no two parts of the file share a texel.
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
bpy.ops.uv.smart_project(angle_limit=math.radians(angle), island_margin=margin, area_weight=0.0,
                         correct_aspect=True, scale_to_bounds=False)
bpy.ops.object.mode_set(mode="OBJECT")

faces = sum(len(o.data.polygons) for o in meshes)  # reported; the islands are nacre's to count

fmt = "GLB" if dst.lower().endswith(".glb") else "GLTF_EMBEDDED"
bpy.ops.export_scene.gltf(filepath=dst, export_format=fmt, export_texcoords=True, export_normals=True,
                          export_materials="EXPORT", export_animations=True, export_skins=True,
                          export_morph=True, export_apply=False, use_selection=False)
print("nacre-phys: done %d 0 %.3f" % (faces, time.time() - t0))
sys.stdout.flush()
