"""Somagraph results in Blender 3.4: a body mesh, a MAPT stack (.vdb), salient points and graphs.

Loads what Somagraph writes (meshes as PLY/OBJ, grid stacks from vdb.export or the GridStack
cache form, Points and Graph PLY files), gives each a colour map, and then either lists the
grids as JSON, renders a PNG with Cycles on the CPU, saves a .blend, or (without -b) leaves the
scene open for a person to explore. docs/blender.md is the guide.

    blender -b --python-exit-code 1 --python tools/blender/soma_blender.py -- \
        --mesh body.ply --vdb mapt.vdb --points cass.points.ply --graph rsg.graph.ply \
        --list --render body.png

Coordinates are taken as Somagraph writes them: metres, z up (Blender's own frame), so no axis
conversion is applied; `--up y` converts y-up OBJ files.
"""

import argparse
import json
import math
import os
import sys

import bmesh
import bpy
import mathutils
import numpy as np

# ----------------------------------------------------------------------------------------------
# Colour maps: control points (position, r, g, b) in linear RGB-ish sRGB values; matplotlib's
# viridis, inferno and coolwarm sampled at a few stops, "labels" a categorical map for body parts.
COLOUR_MAPS = {
    "viridis": [(0.0, 0.267, 0.005, 0.329), (0.25, 0.230, 0.322, 0.546), (0.5, 0.128, 0.567, 0.551),
                (0.75, 0.369, 0.789, 0.383), (1.0, 0.993, 0.906, 0.144)],
    "inferno": [(0.0, 0.001, 0.000, 0.014), (0.25, 0.341, 0.062, 0.429), (0.5, 0.735, 0.216, 0.330),
                (0.75, 0.978, 0.557, 0.035), (1.0, 0.988, 0.998, 0.645)],
    "coolwarm": [(0.0, 0.230, 0.299, 0.754), (0.5, 0.865, 0.865, 0.865), (1.0, 0.706, 0.016, 0.150)],
    "gray": [(0.0, 0.05, 0.05, 0.05), (1.0, 0.95, 0.95, 0.95)],
}
# Body-part labels 0..6 (hw::BodyPart: 1 head, 2 trunk, 3/4 arms, 5/6 legs), then repeating.
LABEL_COLOURS = [(0.6, 0.6, 0.6), (0.90, 0.62, 0.00), (0.34, 0.71, 0.91), (0.00, 0.62, 0.45),
                 (0.94, 0.89, 0.26), (0.00, 0.45, 0.70), (0.84, 0.37, 0.00), (0.80, 0.47, 0.65)]


class SomaBlenderError(Exception):
    """A bad input: the message names the file or element and what was expected."""


def colour_map_rgb(name, t):
    """Colours (n x 3) of values t in [0, 1] (clamped) under a named colour map."""
    if name == "labels":
        idx = np.asarray(np.rint(t), dtype=np.int64) % len(LABEL_COLOURS)
        return np.asarray(LABEL_COLOURS)[idx]
    stops = COLOUR_MAPS[name]
    t = np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)
    pos = [s[0] for s in stops]
    return np.stack([np.interp(t, pos, [s[c] for s in stops]) for c in (1, 2, 3)], axis=-1)


# ----------------------------------------------------------------------------------------------
# PLY reading (ascii and binary; vertex, face and edge elements with any scalar properties), so
# that descriptor columns (intensity, scale, label ...) survive; Blender 3.4's importer drops them.
PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
             "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
             "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def read_ply_header(path, data):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise SomaBlenderError(f"{path}: not a PLY file (expected 'ply' ... 'end_header')")
    body_start = data.index(b"\n", end) + 1
    fmt, elements, comments = None, [], []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if not words:
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "comment":
            comments.append(line[len("comment "):])
        elif words[0] == "element":
            elements.append({"name": words[1], "count": int(words[2]), "props": []})
        elif words[0] == "property":
            if not elements:
                raise SomaBlenderError(f"{path}: property before any element")
            if words[1] == "list":
                elements[-1]["props"].append((words[4], "list", words[2], words[3]))
            else:
                elements[-1]["props"].append((words[2], words[1], None, None))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise SomaBlenderError(f"{path}: unknown PLY format '{fmt}'")
    return fmt, elements, comments, body_start


def read_ply_binary_element(path, element, data, offset, endian):
    """Reads one element; returns ({property: array or list of arrays}, new offset)."""
    name, count, props = element["name"], element["count"], element["props"]
    if not any(p[1] == "list" for p in props):
        dtype = np.dtype([(p[0], endian + PLY_TYPES[p[1]]) for p in props])
        if offset + dtype.itemsize * count > len(data):
            raise SomaBlenderError(f"{path}: element '{name}': expected {count} records, the file ends first")
        rec = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
        return {p[0]: rec[p[0]] for p in props}, offset + dtype.itemsize * count
    if len(props) != 1:
        raise SomaBlenderError(f"{path}: element '{name}': only a single list property is supported")
    prop, _, count_type, item_type = props[0]
    count_dt, item_dt = np.dtype(endian + PLY_TYPES[count_type]), np.dtype(endian + PLY_TYPES[item_type])
    # Fast path: every list has the length of the first (triangle meshes).
    if count and offset + count_dt.itemsize <= len(data):
        n = int(np.frombuffer(data, count_dt, 1, offset)[0])
        rec_dt = np.dtype([("n", count_dt), ("v", item_dt, (n,))])
        if offset + rec_dt.itemsize * count <= len(data):
            rec = np.frombuffer(data, rec_dt, count, offset)
            if np.all(rec["n"] == n):
                return {prop: rec["v"]}, offset + rec_dt.itemsize * count
    lists = []
    for i in range(count):
        if offset + count_dt.itemsize > len(data):
            raise SomaBlenderError(f"{path}: element '{name}': expected {count} records, the file ends after {i}")
        n = int(np.frombuffer(data, count_dt, 1, offset)[0])
        offset += count_dt.itemsize
        if offset + n * item_dt.itemsize > len(data):
            raise SomaBlenderError(f"{path}: element '{name}' {i}: list of {n} runs past the end of the file")
        lists.append(np.frombuffer(data, item_dt, n, offset))
        offset += n * item_dt.itemsize
    return {prop: lists}, offset


def read_ply_ascii_elements(path, elements, text):
    lines = iter(text.splitlines())
    out = {}
    for element in elements:
        name, props = element["name"], element["props"]
        columns = {p[0]: [] for p in props}
        for i in range(element["count"]):
            line = next(lines, None)
            while line is not None and not line.strip():
                line = next(lines, None)
            if line is None:
                raise SomaBlenderError(f"{path}: element '{name}': expected {element['count']} lines, the file ends after {i}")
            words, k = line.split(), 0
            try:
                for prop, kind, _, _ in props:
                    if kind == "list":
                        n = int(words[k])
                        columns[prop].append(np.array([float(w) for w in words[k + 1:k + 1 + n]]))
                        k += 1 + n
                    else:
                        columns[prop].append(float(words[k]))
                        k += 1
            except (IndexError, ValueError):
                raise SomaBlenderError(f"{path}: element '{name}' {i}: expected {len(props)} properties, got '{line}'")
        out[name] = {prop: (values if kind == "list" else np.asarray(values))
                     for (prop, kind, _, _), values in zip(props, columns.values())}
    return out


def read_ply(path):
    """{'elements': {name: {property: values}}, 'comments': [...]} of a PLY file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SomaBlenderError(f"{path}: cannot read: {e.strerror}")
    fmt, elements, comments, offset = read_ply_header(path, data)
    if fmt == "ascii":
        parsed = read_ply_ascii_elements(path, elements, data[offset:].decode("ascii", "replace"))
    else:
        endian = "<" if fmt == "binary_little_endian" else ">"
        parsed = {}
        for element in elements:
            parsed[element["name"]], offset = read_ply_binary_element(path, element, data, offset, endian)
    vertex = parsed.get("vertex", {})
    for axis in "xyz":
        if axis not in vertex:
            raise SomaBlenderError(f"{path}: element 'vertex' has no property '{axis}'")
    return {"elements": parsed, "comments": comments}


def ply_positions(ply):
    v = ply["elements"]["vertex"]
    return np.stack([np.asarray(v[a], dtype=np.float64) for a in "xyz"], axis=-1)


# ----------------------------------------------------------------------------------------------
# Scene building.
def link(obj):
    bpy.context.scene.collection.objects.link(obj)
    return obj


def normalised(values, value_range):
    lo, hi = value_range if value_range else (float(np.min(values)), float(np.max(values)))
    return (np.asarray(values, dtype=np.float64) - lo) / (hi - lo if hi > lo else 1.0)


def new_material(name, colour=(0.7, 0.7, 0.7), alpha=1.0, colour_attribute=None, emission=0.0):
    """A Principled BSDF; base colour from a colour attribute when given; alpha < 1 lets the
    volume inside a body show through."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Alpha"].default_value = alpha
    bsdf.inputs["Roughness"].default_value = 0.6
    if colour_attribute:
        attr = mat.node_tree.nodes.new("ShaderNodeAttribute")
        attr.attribute_name = colour_attribute
        mat.node_tree.links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
        if emission > 0:
            mat.node_tree.links.new(attr.outputs["Color"], bsdf.inputs["Emission"])
    elif emission > 0:
        bsdf.inputs["Emission"].default_value = (*colour, 1.0)
    bsdf.inputs["Emission Strength"].default_value = emission
    if alpha < 1.0:
        mat.blend_method = "BLEND"  # EEVEE and the viewport; Cycles uses the alpha directly
    return mat


def set_vertex_colours(mesh, rgb, name="soma_colour"):
    attr = mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT")
    rgba = np.concatenate([rgb, np.ones((len(rgb), 1))], axis=1).astype(np.float32)
    attr.data.foreach_set("color", rgba.ravel())
    return name


def mesh_from_arrays(name, positions, polygons):
    """A Blender mesh from vertex positions (n x 3) and polygons (an m x k array or a list)."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", np.asarray(positions, dtype=np.float32).ravel())
    if len(polygons):
        sizes = np.array([len(p) for p in polygons], dtype=np.int32)
        flat = np.concatenate([np.asarray(p, dtype=np.int64) for p in polygons]).astype(np.int32)
        if flat.size and (flat.min() < 0 or flat.max() >= len(positions)):
            raise SomaBlenderError(f"{name}: a face names vertex {int(flat.max())} of {len(positions)}")
        mesh.loops.add(len(flat))
        mesh.loops.foreach_set("vertex_index", flat)
        mesh.polygons.add(len(sizes))
        mesh.polygons.foreach_set("loop_start", np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int32))
        mesh.polygons.foreach_set("loop_total", sizes)
    mesh.update()
    mesh.validate()
    return mesh


def load_body_mesh(path, args):
    """A PLY or OBJ mesh; coloured by a vertex property through a colour map when asked."""
    name = os.path.splitext(os.path.basename(path))[0]
    ext = os.path.splitext(path)[1].lower()
    if ext == ".obj":
        if not os.path.isfile(path):
            raise SomaBlenderError(f"{path}: no such file")
        if args.mesh_property:
            raise SomaBlenderError(f"{path}: --mesh-property needs a PLY mesh (OBJ has no vertex properties)")
        forward, up = ("NEGATIVE_Z", "Y") if args.up == "y" else ("Y", "Z")
        bpy.ops.wm.obj_import(filepath=path, forward_axis=forward, up_axis=up)
        parts = list(bpy.context.selected_objects)
        if not parts:
            raise SomaBlenderError(f"{path}: the OBJ file holds no mesh")
        bpy.context.view_layer.objects.active = parts[0]
        if len(parts) > 1:  # one object per OBJ group: join them into one body
            bpy.ops.object.join()
        obj = bpy.context.view_layer.objects.active
        obj.name = name
        values = None
    elif ext == ".ply":
        ply = read_ply(path)
        faces = ply["elements"].get("face", {})
        polygons = next(iter(faces.values()), [])
        obj = link(bpy.data.objects.new(name, mesh_from_arrays(name, ply_positions(ply), polygons)))
        values = ply["elements"]["vertex"].get(args.mesh_property) if args.mesh_property else None
        if args.mesh_property and values is None:
            raise SomaBlenderError(f"{path}: element 'vertex' has no property '{args.mesh_property}'")
    else:
        raise SomaBlenderError(f"{path}: expected a .ply or .obj mesh")
    if values is not None:
        cmap = "labels" if args.mesh_property == "label" else args.mesh_colour_map
        t = values if cmap == "labels" else normalised(values, None)
        attribute = set_vertex_colours(obj.data, colour_map_rgb(cmap, t))
        obj.data.materials.append(new_material(name + "_material", alpha=args.mesh_alpha, colour_attribute=attribute))
    else:
        obj.data.materials.clear()
        obj.data.materials.append(new_material(name + "_material", alpha=args.mesh_alpha))
    return obj


def load_grid_stack(path):
    """A volume object holding every grid of a .vdb file, and the grids' [name, type, channels]."""
    if not os.path.isfile(path):
        raise SomaBlenderError(f"{path}: no such file")
    volume = bpy.data.volumes.new(os.path.splitext(os.path.basename(path))[0])
    volume.filepath = path
    if not volume.grids.load():
        raise SomaBlenderError(f"{path}: Blender cannot read the grids: {volume.grids.error_message}")
    obj = link(bpy.data.objects.new(volume.name, volume))
    grids = [{"name": g.name, "type": g.data_type, "channels": g.channels} for g in volume.grids]
    return obj, grids


def volume_material(grid, colour_map, value_range, density, emission):
    """Cycles/EEVEE volume shader: the grid's value mapped to [0, 1] drives density, colour (the
    colour map, as a colour ramp) and emission, so the volume reads without careful lighting."""
    mat = bpy.data.materials.new(grid + "_volume")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.remove(nodes["Principled BSDF"])
    attr = nodes.new("ShaderNodeAttribute")
    attr.attribute_name = grid
    remap = nodes.new("ShaderNodeMapRange")
    remap.clamp = True
    remap.inputs["From Min"].default_value, remap.inputs["From Max"].default_value = value_range
    ramp = nodes.new("ShaderNodeValToRGB")
    stops = COLOUR_MAPS[colour_map]
    ramp.color_ramp.elements[0].position, ramp.color_ramp.elements[1].position = stops[0][0], stops[-1][0]
    for stop in stops[1:-1]:
        ramp.color_ramp.elements.new(stop[0])
    for element, stop in zip(ramp.color_ramp.elements, stops):
        element.color = (*stop[1:], 1.0)
    scaled = nodes.new("ShaderNodeMath")
    scaled.operation = "MULTIPLY"
    scaled.inputs[1].default_value = density
    volume = nodes.new("ShaderNodeVolumePrincipled")
    links.new(attr.outputs["Fac"], remap.inputs["Value"])
    links.new(remap.outputs["Result"], ramp.inputs["Fac"])
    links.new(remap.outputs["Result"], scaled.inputs[0])
    links.new(scaled.outputs["Value"], volume.inputs["Density"])
    links.new(ramp.outputs["Color"], volume.inputs["Color"])
    links.new(ramp.outputs["Color"], volume.inputs["Emission Color"])
    glow = nodes.new("ShaderNodeMath")
    glow.operation = "MULTIPLY"
    glow.inputs[1].default_value = emission
    links.new(remap.outputs["Result"], glow.inputs[0])
    links.new(glow.outputs["Value"], volume.inputs["Emission Strength"])
    links.new(volume.outputs["Volume"], nodes["Material Output"].inputs["Volume"])
    return mat


def load_points(path, args):
    """Salient points as small spheres, coloured by one descriptor column through a colour map;
    returns how many."""
    ply = read_ply(path)
    positions = ply_positions(ply)
    name = os.path.splitext(os.path.basename(path))[0]
    columns = ply["elements"]["vertex"]
    prop = args.points_property if args.points_property in columns else None
    if args.points_property and prop is None and args.points_property != "intensity":
        raise SomaBlenderError(f"{path}: element 'vertex' has no property '{args.points_property}'")
    bm = bmesh.new()
    colours = colour_map_rgb(args.points_colour_map, normalised(columns[prop], None)) if prop else None
    per_vertex = []
    for i, p in enumerate(positions):
        made = bmesh.ops.create_icosphere(bm, subdivisions=2, radius=args.point_radius,
                                          matrix=mathutils.Matrix.Translation(p))
        per_vertex += [i] * len(made["verts"])
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    obj = link(bpy.data.objects.new(name, mesh))
    if colours is not None:
        attribute = set_vertex_colours(mesh, colours[np.asarray(per_vertex, dtype=np.int64)])
        mesh.materials.append(new_material(name + "_material", colour_attribute=attribute, emission=0.5))
    else:
        mesh.materials.append(new_material(name + "_material", colour=(1.0, 0.1, 0.1), emission=0.5))
    return len(positions)


def load_graph(path, args):
    """A graph's polylines (PLY edges) as tubes: a curve with one poly spline per edge; returns the
    edge count."""
    ply = read_ply(path)
    positions = ply_positions(ply)
    edges = ply["elements"].get("edge")
    if edges is None or "vertex1" not in edges or "vertex2" not in edges:
        raise SomaBlenderError(f"{path}: expected an 'edge' element with vertex1 and vertex2 (a Somagraph Graph PLY)")
    name = os.path.splitext(os.path.basename(path))[0]
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "3D"
    curve.bevel_depth = args.graph_radius
    for i, (a, b) in enumerate(zip(np.asarray(edges["vertex1"], int), np.asarray(edges["vertex2"], int))):
        if not (0 <= a < len(positions) and 0 <= b < len(positions)):
            raise SomaBlenderError(f"{path}: edge {i} names vertex {max(a, b)} of {len(positions)}")
        spline = curve.splines.new("POLY")
        spline.points.add(1)
        spline.points[0].co = (*positions[a], 1.0)
        spline.points[1].co = (*positions[b], 1.0)
    link(bpy.data.objects.new(name, curve))
    curve.materials.append(new_material(name + "_material", colour=(1.0, 1.0, 1.0), emission=0.3))
    return len(curve.splines)


# ----------------------------------------------------------------------------------------------
# Rendering.
def world_bounds(objects):
    """Axis-aligned bounds (min, max) of the objects' bounding boxes in world space."""
    bpy.context.view_layer.update()
    corners = []
    for obj in objects:
        m = obj.matrix_world
        corners += [m @ mathutils.Vector(c) for c in obj.bound_box]
    if not corners:
        raise SomaBlenderError("nothing to render: give --mesh or --vdb")
    pts = np.array([tuple(c) for c in corners])
    return pts.min(axis=0), pts.max(axis=0)


def setup_camera_and_light(bounds, view, width, height):
    """An orthographic camera framing the bounds from the front (-y, where a Somagraph body faces)
    or the side (+x), and a sun light from the camera side."""
    lo, hi = bounds
    centre, size = (lo + hi) / 2, hi - lo
    direction = np.array([0.0, -1.0, 0.0]) if view == "front" else np.array([1.0, 0.0, 0.0])
    cam_data = bpy.data.cameras.new("camera")
    cam_data.type = "ORTHO"
    across = size[0] if view == "front" else size[1]
    # ortho_scale spans the longer side of the image; fit both extents with a 10% margin.
    aspect = width / height
    cam_data.ortho_scale = 1.1 * (max(across, size[2] * aspect) if aspect >= 1 else max(across / aspect, size[2]))
    cam_data.clip_end = 10 * float(np.linalg.norm(size)) + 10
    cam = link(bpy.data.objects.new("camera", cam_data))
    cam.location = tuple(centre + direction * (float(np.linalg.norm(size)) + 1.0))
    cam.rotation_euler = (math.pi / 2, 0.0, 0.0) if view == "front" else (math.pi / 2, 0.0, math.pi / 2)
    bpy.context.scene.camera = cam
    sun = link(bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN")))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(60), 0.0, math.radians(-20 if view == "front" else 70))


def render_png(path, args):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = args.samples
    scene.cycles.use_denoising = False
    scene.cycles.volume_step_rate = args.volume_step_rate
    scene.render.film_transparent = args.transparent  # background alpha 0: what is drawn is what has alpha
    scene.render.resolution_x, scene.render.resolution_y = args.resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.filepath = os.path.abspath(path)
    world = bpy.data.worlds.new("world")
    world.color = (0.02, 0.02, 0.02)
    scene.world = world
    bpy.ops.render.render(write_still=True)
    if not os.path.isfile(path):
        raise SomaBlenderError(f"{path}: Cycles did not write the image")


def image_stats(path):
    """What a PNG shows: coverage (alpha > 0.05), and among covered pixels the fraction that is
    saturated (max - min of RGB over max > 0.25: the volume's colour map, since bodies are gray
    by default) and the luminance spread."""
    if not os.path.isfile(path):
        raise SomaBlenderError(f"{path}: no such image")
    image = bpy.data.images.load(os.path.abspath(path))
    w, h = image.size
    px = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(-1, 4)
    covered = px[:, 3] > 0.05
    rgb = px[covered, :3]
    mx, mn = rgb.max(axis=1) if len(rgb) else np.zeros(0), rgb.min(axis=1) if len(rgb) else np.zeros(0)
    saturated = (mx - mn) > 0.25 * np.maximum(mx, 1e-6)
    luminance = rgb @ np.array([0.2126, 0.7152, 0.0722]) if len(rgb) else np.zeros(1)
    return {"width": w, "height": h, "covered_fraction": float(covered.mean()),
            "saturated_fraction_of_covered": float(saturated.mean()) if len(rgb) else 0.0,
            "luminance_std_of_covered": float(luminance.std())}


# ----------------------------------------------------------------------------------------------
def parse_args(argv):
    p = argparse.ArgumentParser(prog="soma_blender.py", description=__doc__.split("\n")[0])
    p.add_argument("--mesh", action="append", default=[], help="body mesh (.ply or .obj), metres; repeatable")
    p.add_argument("--vdb", help="grid stack or grid file (.vdb) from vdb.export or the cache")
    p.add_argument("--points", action="append", default=[], help="salient points PLY (cass.extract); repeatable")
    p.add_argument("--graph", action="append", default=[], help="graph PLY with edges (rsg.*, segment stick); repeatable")
    p.add_argument("--grid", default="jmapt", help="grid that the volume shader shows (default jmapt)")
    p.add_argument("--range", type=float, nargs=2, metavar=("LO", "HI"), default=None,
                   help="grid values mapped to the colour map's ends; below LO the volume is empty "
                        "(default 0.1 1: MAPT 1 is a whole sphere, the thesis's salient threshold is 0.2; smapt 0 0.3 m)")
    p.add_argument("--colour-map", default="inferno", choices=sorted(COLOUR_MAPS), help="volume colour map")
    p.add_argument("--density", type=float, default=60.0, help="volume density (1/m) at the top of the range")
    p.add_argument("--emission", type=float, default=60.0, help="volume emission (per metre of path) at the top of the range")
    p.add_argument("--mesh-property", default=None, help="PLY vertex property colouring the mesh (label, gray, ...)")
    p.add_argument("--mesh-colour-map", default="viridis", choices=sorted(COLOUR_MAPS))
    p.add_argument("--mesh-alpha", type=float, default=0.15, help="mesh opacity, so the volume inside shows")
    p.add_argument("--points-property", default="intensity", help="descriptor column colouring the points")
    p.add_argument("--points-colour-map", default="viridis", choices=sorted(COLOUR_MAPS))
    p.add_argument("--point-radius", type=float, default=0.015, help="sphere radius of a point (m)")
    p.add_argument("--graph-radius", type=float, default=0.004, help="tube radius of graph edges (m)")
    p.add_argument("--up", choices=["y", "z"], default="z", help="up axis of OBJ files (Somagraph writes z)")
    p.add_argument("--list", action="store_true", help="print the grids (name, type, channels) as one JSON line on stdout")
    p.add_argument("--render", metavar="PNG", help="render the scene with Cycles (CPU) to this PNG")
    p.add_argument("--resolution", type=lambda s: tuple(int(v) for v in s.split("x")), default=(240, 320),
                   metavar="WxH", help="render size in pixels (default 240x320)")
    p.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel (default 16)")
    p.add_argument("--volume-step-rate", type=float, default=2.0, help="Cycles volume step rate (larger: faster)")
    p.add_argument("--transparent", action="store_true", help="transparent background (alpha 0) instead of dark gray")
    p.add_argument("--view", choices=["front", "side"], default="front")
    p.add_argument("--save-blend", metavar="FILE", help="save the scene as a .blend file")
    p.add_argument("--image-stats", metavar="PNG", help="print coverage statistics of a PNG as JSON and exit")
    return p.parse_args(argv)


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)


def run(args):
    if args.image_stats:
        print(json.dumps({"image": image_stats(args.image_stats)}), flush=True)
        return
    clear_scene()
    shown, grids, loaded = [], [], []
    for path in args.mesh:
        shown.append(load_body_mesh(path, args))
        loaded.append({"kind": "mesh", "file": path, "vertices": len(shown[-1].data.vertices),
                       "faces": len(shown[-1].data.polygons)})
    if args.vdb:
        volume, grids = load_grid_stack(args.vdb)
        if args.grid not in [g["name"] for g in grids]:
            raise SomaBlenderError(f"{args.vdb}: no grid named '{args.grid}' (has {', '.join(g['name'] for g in grids)})")
        value_range = args.range or ((0.0, 0.3) if args.grid == "smapt" else (0.1, 1.0))
        volume.data.materials.append(volume_material(args.grid, args.colour_map, value_range, args.density, args.emission))
        shown.append(volume)
    for path in args.points:
        loaded.append({"kind": "points", "file": path, "points": load_points(path, args)})
    for path in args.graph:
        loaded.append({"kind": "graph", "file": path, "edges": load_graph(path, args)})
    if args.list:
        print(json.dumps({"file": args.vdb, "grids": grids, "objects": loaded}), flush=True)
    if args.render or args.save_blend:
        setup_camera_and_light(world_bounds(shown), args.view, *args.resolution)
    if args.render:
        render_png(args.render, args)
    if args.save_blend:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save_blend))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    args = parse_args(argv)
    try:
        run(args)
    except SomaBlenderError as e:
        print(f"soma_blender: error: {e}", file=sys.stderr, flush=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
