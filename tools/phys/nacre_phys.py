# nacre phys: builds the physical scene a nacre material stands for (docs/physics.md) in Blender
# and renders it with Cycles until it converges. Run by `nacre phys` (tools/cli/cli_phys.c):
#   blender -b --factory-startup --python tools/phys/nacre_phys.py -- SCENE.json OUT.f32
# SCENE.json (written by tools/phys/scene.c) holds everything in nacre's world (metres, +Y up);
# this script turns it into Blender's (+Z up) and writes the converged linear RGBA image as raw
# float32, row 0 at the top, to OUT.f32. Lines starting "nacre-phys:" on stdout
# are for nacre: "progress SAMPLES CHANGE SECONDS" after every round, "done SAMPLES CHANGE SECONDS".
# Pure Python on purpose: Debian's Blender has no numpy.
import array
import json
import math
import os
import sys
import time

import bpy


def say(*words):
    print("nacre-phys:", *words, flush=True)


def to_blender(v):
    """nacre/glTF world (+Y up) to Blender's (+Z up): (x, y, z) -> (x, -z, y)."""
    return (v[0], -v[2], v[1])


def reset_scene(d):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.engine = 'CYCLES'
    cy = sc.cycles
    cy.device = 'CPU'
    cy.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    cy.use_adaptive_sampling = False
    cy.sample_clamp_direct = 0.0
    cy.sample_clamp_indirect = 0.0
    cy.blur_glossy = 0.0
    cy.caustics_reflective = True
    cy.caustics_refractive = True
    b = d["bounces"]
    cy.max_bounces = b["max"]
    cy.diffuse_bounces = b["max"]
    cy.glossy_bounces = b["max"]
    cy.transmission_bounces = b["max"]
    cy.volume_bounces = b["volume"]
    cy.transparent_max_bounces = b["transparent"]
    # The pixel filter (docs/physics.md, section 5). "box": each sample anywhere in its pixel,
    # weighted alike, the footprint of nacre's 4 x 4 supersampling (Cycles' box filter is always
    # one pixel wide, whatever its width says). "point": a Gaussian 0.01 px wide, each sample
    # near the pixel centre, where nacre's rasterizer samples at one sample per pixel.
    if d.get("pixel_filter", "box") == "point":
        cy.pixel_filter_type = 'GAUSSIAN'
        cy.filter_width = 0.01
    else:
        cy.pixel_filter_type = 'BOX'
        cy.filter_width = 1.0
    sc.render.resolution_x = d["width"]
    sc.render.resolution_y = d["height"]
    sc.render.resolution_percentage = 100
    sc.render.pixel_aspect_x = sc.render.pixel_aspect_y = 1
    sc.render.film_transparent = True  # alpha is coverage, as in nacre's image
    sc.render.use_persistent_data = True  # the scene is built once for all rounds
    vs = sc.view_settings
    vs.view_transform = 'Standard'
    vs.look = 'None'
    vs.exposure = 0.0
    vs.gamma = 1.0
    sc.sequencer_colorspace_settings.name = 'Linear'
    im = sc.render.image_settings
    im.file_format = 'OPEN_EXR'
    im.color_mode = 'RGBA'
    im.color_depth = '32'
    im.exr_codec = 'ZIP'
    return sc


def add_camera(sc, cam):
    data = bpy.data.cameras.new("nacre-camera")
    data.sensor_fit = 'VERTICAL'
    data.angle_y = math.radians(cam["fov_deg"])
    data.clip_start = cam["near"]
    data.clip_end = cam["far"]
    ob = bpy.data.objects.new("nacre-camera", data)
    f, u = to_blender(cam["forward"]), to_blender(cam["up"])
    s = (f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0])
    e = to_blender(cam["eye"])
    # Blender's camera looks down its -Z with +Y up: columns right, up, -forward, eye.
    import mathutils
    ob.matrix_world = mathutils.Matrix(((s[0], u[0], -f[0], e[0]), (s[1], u[1], -f[1], e[1]),
                                        (s[2], u[2], -f[2], e[2]), (0, 0, 0, 1)))
    sc.collection.objects.link(ob)
    sc.camera = ob


def add_lights(sc, d):
    import mathutils
    for i, l in enumerate(d["lights"]):
        data = bpy.data.lights.new("nacre-sun-%d" % i, 'SUN')
        data.angle = 0.0
        c = l["color"]
        peak = max(c)
        # nacre's direct light has no 1/pi (docs/physics.md, units): a white Lambertian plane
        # facing a light of intensity 1 shows 1, which is a sun of irradiance pi.
        data.energy = math.pi * peak
        data.color = tuple(x / peak for x in c) if peak > 0 else (1, 1, 1)
        ob = bpy.data.objects.new(data.name, data)
        to_light = mathutils.Vector(to_blender(l["direction"])).normalized()
        # A sun shines down its local -Z.
        ob.rotation_euler = (-to_light).to_track_quat('-Z', 'Y').to_euler()
        sc.collection.objects.link(ob)
    world = bpy.data.worlds.new("nacre-world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    a = d["ambient"]
    # A uniform sky of radiance A gives a Lambertian plane of albedo B the radiance B A: nacre's
    # ambient term B A, no factor.
    bg.inputs["Color"].default_value = (a[0], a[1], a[2], 1)
    bg.inputs["Strength"].default_value = 1.0
    env = d.get("environment")
    if env:
        add_environment(world, bg, env)
        # The camera sees the world only with "background": env (nacre render --background env).
        sc.render.film_transparent = not env["background"]
    sc.world = world


def add_environment(world, ambient, env):
    """An Environment Texture beside the ambient's uniform sky, at nacre's convention
    (docs/lookdev.md): nacre's yaw Y is Blender's rotation about +Z by Y, and an image's u maps
    to Blender's world 90 degrees off nacre's, so the texture's vector is turned by 90 - rotation
    degrees about +Z; strength is pi x nacre's intensity (the scene JSON's)."""
    nodes, links = world.node_tree.nodes, world.node_tree.links
    out = nodes["World Output"]
    coord = nodes.new('ShaderNodeTexCoord')
    mapping = nodes.new('ShaderNodeMapping')
    mapping.vector_type = 'POINT'
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(90.0 - env["rotation"]))
    tex = nodes.new('ShaderNodeTexEnvironment')
    tex.image = bpy.data.images.load(env["map"], check_existing=True)
    tex.image.colorspace_settings.name = 'Linear'
    tex.interpolation = 'Linear'
    sky = nodes.new('ShaderNodeBackground')
    sky.inputs["Strength"].default_value = env["strength"]
    add = nodes.new('ShaderNodeAddShader')
    links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], sky.inputs["Color"])
    links.new(sky.outputs["Background"], add.inputs[0])
    links.new(ambient.outputs["Background"], add.inputs[1])
    links.new(add.outputs["Shader"], out.inputs["Surface"])


def image_node(nodes, path, non_color):
    n = nodes.new('ShaderNodeTexImage')
    n.image = bpy.data.images.load(path, check_existing=True)
    n.image.colorspace_settings.name = 'Non-Color' if non_color else 'sRGB'
    # Colour and alpha apart, as nacre reads them: Blender's default (straight) premultiplies an
    # RGBA map's colour by its alpha before the Color output, which made a base map's grey 200 at
    # alpha 64 under a constant opacity 0.032 where nacre shows 0.578 (issue 23).
    n.image.alpha_mode = 'CHANNEL_PACKED'
    n.interpolation = 'Linear'
    n.extension = 'REPEAT'
    return n


def normal_map_node(nodes, links, path, strength):
    """A tangent-space normal map on the UVs: its Normal output."""
    nm = image_node(nodes, path, True)
    nmap = nodes.new('ShaderNodeNormalMap')
    nmap.space = 'TANGENT'
    nmap.uv_map = "UVMap"
    nmap.inputs["Strength"].default_value = strength
    links.new(nm.outputs["Color"], nmap.inputs["Color"])
    return nmap.outputs["Normal"]


def empty_material(name):
    """A node material with nothing but its output: (material, nodes, links, output)."""
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes, links = m.node_tree.nodes, m.node_tree.links
    for n in list(nodes):
        nodes.remove(n)
    return m, nodes, links, nodes.new('ShaderNodeOutputMaterial')


def add_object(sc, bm, name, material):
    """bm (freed here) as a mesh object with one material."""
    me = bpy.data.meshes.new(name)
    bm.to_mesh(me)
    bm.free()
    me.materials.append(material)
    ob = bpy.data.objects.new(me.name, me)
    sc.collection.objects.link(ob)


def set_base(nodes, links, lay, color):
    """The layer's base colour into the socket color: its map (an sRGB texture, returned for its
    alpha) or its constant (None returned)."""
    if lay.get("base_map"):
        base = image_node(nodes, lay["base_map"], False)
        links.new(base.outputs["Color"], color)
        return base
    c = lay["base"]
    color.default_value = (c[0], c[1], c[2], 1)
    return None


def set_opacity(nodes, links, lay, base, fac):
    """The layer's opacity into the socket fac: a constant, or a map's R (or the base map's alpha)
    times the scale, clamped to [0, 1]."""
    src = lay["opacity_source"]
    if src == "constant":
        fac.default_value = min(max(lay["opacity"], 0.0), 1.0)
        return
    if src == "map":
        om = image_node(nodes, lay["opacity_map"], True)
        sep = nodes.new('ShaderNodeSeparateColor')
        links.new(om.outputs["Color"], sep.inputs["Color"])
        value = sep.outputs[0]
    else:
        value = base.outputs["Alpha"]
    scale = nodes.new('ShaderNodeMath')
    scale.operation = 'MULTIPLY'
    scale.use_clamp = True
    scale.inputs[1].default_value = lay["opacity"]
    links.new(value, scale.inputs[0])
    links.new(scale.outputs[0], fac)


def sheet_material(d, k):
    """Layer k's sheet: Mix(alpha; Transparent(sqrt(tint)), Diffuse(base)) (docs/physics.md)."""
    lay = d["layers"][k]
    m, nodes, links, out = empty_material("nacre-layer-%d" % k)
    diffuse = nodes.new('ShaderNodeBsdfDiffuse')
    diffuse.inputs["Roughness"].default_value = 0.0
    clear = nodes.new('ShaderNodeBsdfTransparent')
    t = lay["tint"]
    clear.inputs["Color"].default_value = (math.sqrt(t[0]), math.sqrt(t[1]), math.sqrt(t[2]), 1)
    mix = nodes.new('ShaderNodeMixShader')
    base = set_base(nodes, links, lay, diffuse.inputs["Color"])
    set_opacity(nodes, links, lay, base, mix.inputs["Fac"])
    if lay.get("normal_map"):
        normal = normal_map_node(nodes, links, lay["normal_map"], lay["normal_strength"])
        links.new(normal, diffuse.inputs["Normal"])
    links.new(clear.outputs[0], mix.inputs[1])
    links.new(diffuse.outputs[0], mix.inputs[2])
    shader = mix.outputs[0]
    spec = d["specular"]
    # Under an interface the highlight is the interface's own mirror reflection (add_interface).
    if k == 0 and spec["strength"] > 0 and not d.get("interface"):
        # Blinn-Phong k_s (N.H)^p on nacre's scale is a normalized Blinn-Phong lobe of weight
        # k_s 8 / (p + 8); Beckmann with alpha^2 = 2 / (p + 2) has the same shape, and Cycles'
        # roughness is sqrt(alpha). No Fresnel, as in nacre.
        p = spec["power"]
        gl = nodes.new('ShaderNodeBsdfGlossy')
        gl.distribution = 'BECKMANN'
        gl.inputs["Roughness"].default_value = (2.0 / (p + 2.0)) ** 0.25
        w = spec["strength"] * 8.0 / (p + 8.0)
        gl.inputs["Color"].default_value = (w, w, w, 1)
        if lay.get("normal_map"):
            links.new(normal, gl.inputs["Normal"])
        add = nodes.new('ShaderNodeAddShader')
        links.new(shader, add.inputs[0])
        links.new(gl.outputs[0], add.inputs[1])
        shader = add.outputs[0]
    links.new(shader, out.inputs["Surface"])
    return m


def filter_material(d, k):
    """Layer k's sheet in the continuous-medium ground truth (nacre phys --truth,
    docs/physics.md): a thin absorbing film in the medium, no reflector. Light crossing it keeps
    sqrt(tint ((1 - alpha) + alpha base)) per crossing, so what returns from the medium below is
    coloured by the layer's base where the layer is opaque and by its tint alone where it is
    clear: the layer's texture as absorption at its depth, its colour the medium's own glow."""
    lay = d["layers"][k]
    m, nodes, links, out = empty_material("nacre-film-%d" % k)
    cover = nodes.new('ShaderNodeMixRGB')  # (1 - alpha) white + alpha base
    cover.blend_type = 'MIX'
    cover.inputs["Color1"].default_value = (1, 1, 1, 1)
    base = set_base(nodes, links, lay, cover.inputs["Color2"])
    set_opacity(nodes, links, lay, base, cover.inputs["Fac"])
    tint = nodes.new('ShaderNodeMixRGB')
    tint.blend_type = 'MULTIPLY'
    tint.inputs["Fac"].default_value = 1.0
    t = lay["tint"]
    tint.inputs["Color2"].default_value = (t[0], t[1], t[2], 1)
    links.new(cover.outputs["Color"], tint.inputs["Color1"])
    sep = nodes.new('ShaderNodeSeparateColor')
    links.new(tint.outputs["Color"], sep.inputs["Color"])
    comb = nodes.new('ShaderNodeCombineColor')
    for i in range(3):
        root = nodes.new('ShaderNodeMath')
        root.operation = 'SQRT'
        links.new(sep.outputs[i], root.inputs[0])
        links.new(root.outputs[0], comb.inputs[i])
    clear = nodes.new('ShaderNodeBsdfTransparent')
    links.new(comb.outputs["Color"], clear.inputs["Color"])
    links.new(clear.outputs[0], out.inputs["Surface"])
    return m


def curved(d):
    """A curved mesh's scene carries each vertex's offset direction (docs/physics.md, section 1)."""
    return d["mesh"].get("offsets") is not None


def offset_verts(d, z):
    """The mesh's vertices moved in by depth z (Blender's coordinates): along the one normal of a
    flat mesh, along each position's offset direction on a curved one."""
    mesh = d["mesh"]
    pos = mesh["positions"]
    off = mesh["offsets"] if curved(d) else mesh["normal"] * (len(pos) // 3)
    return [to_blender((pos[i] - z * off[i], pos[i + 1] - z * off[i + 1], pos[i + 2] - z * off[i + 2]))
            for i in range(0, len(pos), 3)]


def faces(d):
    idx = d["mesh"]["indices"]
    return [tuple(idx[t:t + 3]) for t in range(0, len(idx), 3)]


def curved_mesh(d, name, verts, tris):
    """A Blender mesh of a curved sheet: the same UVs, and shading by the mesh's own normals (an
    offset surface has the normals of the one it is offset from) rather than the facets'."""
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], tris)
    add_uvs(d, me)
    nrm = d["mesh"]["normals"]
    me.polygons.foreach_set("use_smooth", [True] * len(me.polygons))
    me.use_auto_smooth = True  # Blender 3.4 uses custom normals only with it
    me.normals_split_custom_set_from_vertices([to_blender(nrm[i:i + 3]) for i in range(0, len(nrm), 3)])
    return me


def add_uvs(d, me):
    uv = d["mesh"]["uvs"]
    layer = me.uv_layers.new(name="UVMap")
    for loop in me.loops:
        u, v = uv[2 * loop.vertex_index], uv[2 * loop.vertex_index + 1]
        layer.data[loop.index].uv = (u, 1.0 - v)  # nacre's v = 0 is the image's top row


def add_sheets(sc, d):
    sheets = []
    for k, lay in enumerate(d["layers"]):
        name = "nacre-sheet-%d" % k
        verts = offset_verts(d, lay["z_m"])
        if curved(d):
            me = curved_mesh(d, name, verts, faces(d))
        else:
            me = bpy.data.meshes.new(name)
            me.from_pydata(verts, [], faces(d))
            add_uvs(d, me)
        # The ground truth keeps the deepest sheet as the floor the medium lies on.
        film = d.get("truth") and k + 1 < len(d["layers"])
        me.materials.append(filter_material(d, k) if film else sheet_material(d, k))
        ob = bpy.data.objects.new(me.name, me)
        sc.collection.objects.link(ob)
        sheets.append(me)
    return sheets


def add_interface(sc, d, sheet0):
    """With an ior: a smooth dielectric boundary a hair above sheet 0, the same mesh and UVs,
    bent by layer 0's normal map (docs/physics.md). Camera and bounce rays are reflected or
    refracted by the exact Fresnel weight (total internal reflection on the way out included).
    Cycles' Glass leaves out that radiance is compressed by 1 / n^2 leaving a medium of index n
    (and raised by n^2 entering it), which makes a diffuse layer under glass return more light
    than falls on it; so the boundary is built as Mix(Fresnel; Refraction, sharp Glossy) with the
    refraction weighted by 1 / n^2 where a ray from the camera side enters (front face) and n^2
    where it leaves (back face). A sun of angle 0 seen through a smooth refractor is a caustic no
    path can sample, so shadow rays cross the boundary as a clear surface of transmittance 1 - F
    at their own angle: for a flat boundary and parallel light the irradiance below is exactly
    that (the refracted beam keeps its power per unit area of the plane)."""
    itf = d.get("interface")
    if not itf:
        return
    import bmesh
    import mathutils
    m, nodes, links, out = empty_material("nacre-interface")
    n_ior = itf["ior"]
    geo = nodes.new('ShaderNodeNewGeometry')

    def by_face(front, back):
        """front on a front face, back on a back face."""
        m_ = nodes.new('ShaderNodeMath')
        m_.operation = 'MULTIPLY_ADD'
        m_.inputs[1].default_value = back - front
        m_.inputs[2].default_value = front
        links.new(geo.outputs["Backfacing"], m_.inputs[0])
        return m_.outputs[0]

    def grey(value):
        c = nodes.new('ShaderNodeCombineColor')
        for i in range(3):
            links.new(value, c.inputs[i])
        return c.outputs[0]

    normal = None
    if itf.get("normal_map"):
        normal = normal_map_node(nodes, links, itf["normal_map"], itf["normal_strength"])
    # Camera and bounce rays: the node inverts the IOR on back faces, as the boundary does.
    fres = nodes.new('ShaderNodeFresnel')
    fres.inputs["IOR"].default_value = n_ior
    refr = nodes.new('ShaderNodeBsdfRefraction')
    refr.distribution = 'SHARP'
    refr.inputs["Roughness"].default_value = 0.0
    refr.inputs["IOR"].default_value = n_ior
    links.new(grey(by_face(1.0 / (n_ior * n_ior), n_ior * n_ior)), refr.inputs["Color"])
    refl = nodes.new('ShaderNodeBsdfGlossy')
    refl.distribution = 'SHARP'
    refl.inputs["Roughness"].default_value = 0.0
    refl.inputs["Color"].default_value = (1, 1, 1, 1)
    glass = nodes.new('ShaderNodeMixShader')
    links.new(fres.outputs[0], glass.inputs["Fac"])
    links.new(refr.outputs[0], glass.inputs[1])
    links.new(refl.outputs[0], glass.inputs[2])
    # Shadow rays meet the boundary from below at the sun's outside angle: the reflectance they
    # need is the one from outside at that angle, which the node gives a back face for 1 / n.
    sfres = nodes.new('ShaderNodeFresnel')
    links.new(by_face(n_ior, 1.0 / n_ior), sfres.inputs["IOR"])
    if normal is not None:
        for node in (fres, refr, refl, sfres):
            links.new(normal, node.inputs["Normal"])
    inv = nodes.new('ShaderNodeMath')
    inv.operation = 'SUBTRACT'
    inv.inputs[0].default_value = 1.0
    links.new(sfres.outputs[0], inv.inputs[1])
    clear = nodes.new('ShaderNodeBsdfTransparent')
    links.new(grey(inv.outputs[0]), clear.inputs["Color"])
    path = nodes.new('ShaderNodeLightPath')
    mix = nodes.new('ShaderNodeMixShader')
    links.new(path.outputs["Is Shadow Ray"], mix.inputs["Fac"])
    links.new(glass.outputs[0], mix.inputs[1])
    links.new(clear.outputs[0], mix.inputs[2])
    links.new(mix.outputs[0], out.inputs["Surface"])
    if curved(d):
        # Outward by its height along the sheets' own offset directions, shaded by their normals.
        me = curved_mesh(d, "nacre-interface", offset_verts(d, d["layers"][0]["z_m"] + itf["z_m"]), faces(d))
        me.materials.append(m)
        sc.collection.objects.link(bpy.data.objects.new(me.name, me))
        return
    up = mathutils.Vector(to_blender(d["mesh"]["normal"]))
    bm = bmesh.new()
    bm.from_mesh(sheet0)
    bmesh.ops.translate(bm, verts=bm.verts, vec=up * -itf["z_m"])
    add_object(sc, bm, "nacre-interface", m)


def rgb(v):
    """A per-channel coefficient as [r, g, b] (the scene writes three; one number means grey)."""
    return list(v) if isinstance(v, list) else [v, v, v]


def solid_between(sc, d, z_top, z_bottom, material, name):
    """The closed solid between the sheets at depths z_top < z_bottom, its surfaces a hair
    (1e-4 of the depth between) inside both so that none lies on a sheet (docs/physics.md,
    section 1). A flat mesh: the top extruded down. A curved one: the top moved in along the
    offset directions over the bottom moved out, the bottom's faces turned inside out, joined by
    walls along the mesh's boundary edges; a closed mesh has none, and the solid is a shell."""
    import bmesh
    import mathutils
    eps = 1e-4 * (z_bottom - z_top)
    if curved(d):
        top, bottom = offset_verts(d, z_top + eps), offset_verts(d, z_bottom - eps)
        nv = len(top)
        tris = faces(d)
        polys = tris + [(c + nv, b + nv, a + nv) for a, b, c in tris]
        # A boundary edge a -> b (its triangle's order, the inside on its left seen from
        # outside): the wall a, a', b', b faces away from the triangle.
        bd = d["mesh"]["boundary"]
        polys += [(bd[i], bd[i] + nv, bd[i + 1] + nv, bd[i + 1]) for i in range(0, len(bd), 2)]
        me = bpy.data.meshes.new(name)
        me.from_pydata(top + bottom, [], polys)
        me.materials.append(material)
        sc.collection.objects.link(bpy.data.objects.new(me.name, me))
        return
    down = -mathutils.Vector(to_blender(d["mesh"]["normal"]))
    me = bpy.data.meshes.new(name + "-top")
    me.from_pydata(offset_verts(d, z_top), [], faces(d))
    bm = bmesh.new()
    bm.from_mesh(me)
    bmesh.ops.translate(bm, verts=bm.verts, vec=down * eps)
    grown = bmesh.ops.extrude_face_region(bm, geom=bm.faces[:])
    moved = [g for g in grown["geom"] if isinstance(g, bmesh.types.BMVert)]
    bmesh.ops.translate(bm, verts=moved, vec=down * (z_bottom - z_top - 2 * eps))
    bmesh.ops.recalc_face_normals(bm, faces=bm.faces[:])
    add_object(sc, bm, name, material)


def add_media(sc, d):
    """The media top down (docs/physics.md), each a solid of its own between its two depths."""
    for i, med in enumerate(d["media"]):
        add_medium(sc, d, med, "nacre-medium-%d" % i)


def add_medium(sc, d, med, name):
    """One medium between its depths z_top and z_bottom: a closed solid (solid_between) of
    homogeneous scattering and absorption with clear walls."""
    scatter, absorb = rgb(med["scatter_per_m"]), rgb(med["absorb_per_m"])
    m, nodes, links, out = empty_material(name)
    wall = nodes.new('ShaderNodeBsdfTransparent')
    # Per channel: Cycles' scattering is Color x Density, its absorption (1 - Color) x Density.
    sca = nodes.new('ShaderNodeVolumeScatter')
    s_max = max(scatter)
    sca.inputs["Density"].default_value = s_max
    sca.inputs["Color"].default_value = [c / s_max if s_max > 0 else 0.0 for c in scatter] + [1.0]
    sca.inputs["Anisotropy"].default_value = med["g"]
    ab = nodes.new('ShaderNodeVolumeAbsorption')
    a_max = max(absorb)
    ab.inputs["Density"].default_value = a_max
    ab.inputs["Color"].default_value = [1.0 - c / a_max if a_max > 0 else 1.0 for c in absorb] + [1.0]
    add = nodes.new('ShaderNodeAddShader')
    links.new(sca.outputs[0], add.inputs[0])
    links.new(ab.outputs[0], add.inputs[1])
    links.new(wall.outputs[0], out.inputs["Surface"])
    links.new(add.outputs[0], out.inputs["Volume"])
    solid_between(sc, d, med["z_top_m"], med["z_bottom_m"], m, name)


def add_ground(sc, d):
    """nacre phys --ground: a level square (nacre's +Y up) of plain diffuse albedo under the
    object, lit by the same sun and world; the object's sheets cast their shadow on it."""
    g = d.get("ground")
    if not g:
        return
    m, nodes, links, out = empty_material("nacre-ground")
    diffuse = nodes.new('ShaderNodeBsdfDiffuse')
    diffuse.inputs["Roughness"].default_value = 0.0
    a = g["albedo"]
    diffuse.inputs["Color"].default_value = (a, a, a, 1)
    links.new(diffuse.outputs[0], out.inputs["Surface"])
    c, h = g["centre"], 0.5 * g["side_m"]
    # Counter-clockwise seen from above (+Y), so its normal points up.
    verts = [to_blender((c[0] + x, c[1], c[2] + z)) for x, z in ((-h, h), (h, h), (h, -h), (-h, -h))]
    me = bpy.data.meshes.new("nacre-ground")
    me.from_pydata(verts, [], [(0, 1, 2, 3)])
    me.materials.append(m)
    sc.collection.objects.link(bpy.data.objects.new(me.name, me))


def render_round(sc, samples, seed, path):
    sc.cycles.samples = samples
    sc.cycles.seed = seed
    bpy.ops.render.render(write_still=False)
    bpy.data.images["Render Result"].save_render(path)
    img = bpy.data.images.load(path)
    px = array.array('f', bytes(4 * len(img.pixels)))
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    os.unlink(path)
    return px


def rms_change(a, b, w, h):
    """RMS over the RGB of every pixel of the difference a - b."""
    s = 0.0
    for i in range(0, 4 * w * h, 4):
        dr, dg, db = a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]
        s += dr * dr + dg * dg + db * db
    return math.sqrt(s / (3 * w * h))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    with open(argv[0]) as f:
        d = json.load(f)
    output = argv[1]
    sc = reset_scene(d)
    add_camera(sc, d["camera"])
    add_lights(sc, d)
    sheets = add_sheets(sc, d)
    add_media(sc, d)
    add_interface(sc, d, sheets[0])
    add_ground(sc, d)
    w, h = d["width"], d["height"]
    conv = d["convergence"]
    tmp = output + ".round.exr"
    start = time.monotonic()
    # Rounds of independent seeds: round r adds as many samples as all before it, so the mean
    # doubles its sample count each round and the change between successive means is half the
    # difference of two equal-sized estimates (about the remaining noise, docs/physics.md).
    n = conv["start_samples"]
    mean = render_round(sc, n, 1, tmp)
    total, change, seed = n, float("inf"), 2
    while True:
        say("progress", total, "inf" if change == float("inf") else "%.6g" % change,
            "%.3f" % (time.monotonic() - start))
        if change < conv["tolerance"] or 2 * total > conv["max_samples"]:
            break
        more = render_round(sc, total, seed, tmp)
        seed += 1
        change = rms_change(more, mean, w, h) / 2
        for i in range(len(mean)):
            mean[i] = 0.5 * (mean[i] + more[i])
        total *= 2
    # Blender's pixels run bottom-up; nacre's images top-down.
    rows = array.array('f')
    for y in range(h - 1, -1, -1):
        rows.extend(mean[4 * w * y:4 * w * (y + 1)])
    with open(output, "wb") as f:
        rows.tofile(f)
    say("done", total, "%.6g" % change, "%.3f" % (time.monotonic() - start))


try:
    main()
except Exception as e:  # a clear last line for nacre to quote, and a failing exit status
    import traceback
    traceback.print_exc()
    say("error", "%s: %s" % (type(e).__name__, e))
    sys.stdout.flush()
    os._exit(1)
