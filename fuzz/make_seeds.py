#!/usr/bin/env python3
"""Writes small seed inputs for the fuzz targets into fuzz/corpus/<target>/.

    python3 fuzz/make_seeds.py            # generated seeds only
    python3 fuzz/make_seeds.py --assets   # plus the Khronos .glb files from
                                          # $TEXMAP_ASSETS (corpus only: the
                                          # corpus folder is gitignored)

Only the standard library: PNG, TGA, EXR, glTF and GLB are written by hand.
"""
import base64
import json
import os
import shutil
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(w, h, color_type, bit_depth, rows, interlace=0, palette=None):
    """rows: list of raw scanline bytes (without the filter byte)."""
    def chunk(t, data):
        c = struct.pack(">I", len(data)) + t + data
        return c + struct.pack(">I", zlib.crc32(t + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, bit_depth, color_type, 0, 0, interlace)
    raw = b"".join(b"\x00" + r for r in rows)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
    if palette:
        out += chunk(b"PLTE", palette)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def grey8(w, h):
    return png(w, h, 0, 8, [bytes((x * 255 // max(w - 1, 1) + y * 7) & 255 for x in range(w)) for y in range(h)])


def grey16(w, h):
    return png(w, h, 0, 16, [b"".join(struct.pack(">H", (x * 65535 // max(w - 1, 1)) ^ (y * 911)) for x in range(w)) for y in range(h)])


def rgba8(w, h):
    return png(w, h, 6, 8, [bytes(v for x in range(w) for v in ((x * 40) & 255, (y * 60) & 255, 128, 255)) for y in range(h)])


def rgb16(w, h):
    return png(w, h, 2, 16, [b"".join(struct.pack(">HHH", x * 9000, y * 9000, 100) for x in range(w)) for y in range(h)])


def palette4(w, h):
    rows = [bytes(((x % 4) << 6) | ((x % 3) << 4) | ((y % 4) << 2) | 1 for x in range((w + 3) // 4)) for y in range(h)]
    return png(w, h, 3, 2, rows, palette=bytes([0, 0, 0, 85, 85, 85, 170, 170, 170, 255, 255, 255]))


def grey_alpha8(w, h):
    return png(w, h, 4, 8, [bytes(v for x in range(w) for v in (x * 30 & 255, 200)) for y in range(h)])


def interlaced(w, h):
    # Adam7 interlacing: pass sub-images, each row with its filter byte.
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    raw = b""
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, w, dx))
        ys = list(range(y0, h, dy))
        if not xs or not ys:
            continue
        for y in ys:
            raw += b"\x00" + bytes((x * 17 + y * 5) & 255 for x in xs)

    def chunk(t, data):
        c = struct.pack(">I", len(data)) + t + data
        return c + struct.pack(">I", zlib.crc32(t + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 1)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def tga(w, h, rle=False, bpp=8):
    kind = {8: 3, 24: 2, 32: 2}[bpp] + (8 if rle else 0)
    hdr = struct.pack("<BBBHHBHHHHBB", 0, 0, kind, 0, 0, 0, 0, 0, w, h, bpp, 0x20)
    px = bpp // 8
    if not rle:
        data = bytes((x * 20 + y * 3 + c) & 255 for y in range(h) for x in range(w) for c in range(px))
    else:
        data = b""
        for y in range(h):
            data += bytes([0x80 | (w - 1)]) + bytes(((y * 30 + c) & 255) for c in range(px))
    return hdr + data


def exr(w, h, f):
    def attr(name, ty, value):
        return name.encode() + b"\0" + ty.encode() + b"\0" + struct.pack("<i", len(value)) + value

    chans = ["B", "G", "R"]
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) for c in chans) + b"\0"
    win = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    out = b"\x76\x2f\x31\x01" + struct.pack("<I", 2)
    out += attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0")
    out += attr("dataWindow", "box2i", win) + attr("displayWindow", "box2i", win)
    out += attr("lineOrder", "lineOrder", b"\0") + attr("pixelAspectRatio", "float", struct.pack("<f", 1))
    out += attr("screenWindowCenter", "v2f", b"\0" * 8) + attr("screenWindowWidth", "float", struct.pack("<f", 1))
    out += b"\0"
    row = w * 4 * len(chans)
    first = len(out) + 8 * h
    out += b"".join(struct.pack("<Q", first + y * (8 + row)) for y in range(h))
    for y in range(h):
        out += struct.pack("<ii", y, row)
        for _ in chans:
            out += b"".join(struct.pack("<f", f(x, y)) for x in range(w))
    return out


# --- glTF ------------------------------------------------------------------

def f32(*v):
    return struct.pack("<%df" % len(v), *v)


def triangle_bin():
    pos = f32(0, 0, 0, 1, 0, 0, 0, 1, 0)
    uv = f32(0, 0, 1, 0, 0, 1)
    idx = struct.pack("<4H", 0, 1, 2, 0)
    return pos + uv + idx  # 36 + 24 + 8 bytes, as fuzz_targets/gltf_import.rs's b.bin


def triangle_doc(uri, length, extra_prim=None):
    prim = {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}
    if extra_prim:
        prim.update(extra_prim)
    buf = {"byteLength": length}
    if uri is not None:
        buf["uri"] = uri
    return {
        "asset": {"version": "2.0"},
        "buffers": [buf],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 24},
            {"buffer": 0, "byteOffset": 60, "byteLength": 6},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "meshes": [{"primitives": [prim]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }


def data_uri(b, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(b).decode())


def glb(doc, bin_chunk):
    j = json.dumps(doc, separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    b = bin_chunk + b"\0" * (-len(bin_chunk) % 4)
    body = struct.pack("<I4s", len(j), b"JSON") + j
    if bin_chunk is not None:
        body += struct.pack("<I4s", len(b), b"BIN\0") + b
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def gltf_seeds():
    b = triangle_bin()
    out = {}
    out["external.gltf"] = json.dumps(triangle_doc("b.bin", len(b)))
    out["data_uri.gltf"] = json.dumps(triangle_doc(data_uri(b), len(b)))
    out["triangle.glb"] = glb(triangle_doc(None, len(b)), b)

    # Material with a data-URI PNG used as base colour and normal map.
    doc = triangle_doc(data_uri(b), len(b), {"material": 0})
    doc["images"] = [{"uri": data_uri(rgba8(2, 2), "image/png")}, {"uri": "t.png"}]
    doc["textures"] = [{"source": 0}, {"source": 1}]
    doc["materials"] = [{
        "name": "m", "doubleSided": True,
        "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.25, 1], "baseColorTexture": {"index": 0},
                                 "roughnessFactor": 0.4, "metallicFactor": 0.1},
        "normalTexture": {"index": 1, "scale": 0.7},
    }]
    out["material.gltf"] = json.dumps(doc)

    # GLB with an image in a buffer view.
    img = rgba8(2, 2)
    bin2 = b + img
    doc = triangle_doc(None, len(bin2), {"material": 0})
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(b), "byteLength": len(img)})
    doc["images"] = [{"bufferView": 3, "mimeType": "image/png"}]
    doc["textures"] = [{"source": 0}]
    doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    out["image_view.glb"] = glb(doc, bin2)

    # Supplied normals and tangents, a sparse accessor, a second node.
    nt = f32(0, 0, 1, 0, 0, 1, 0, 0, 1) + f32(1, 0, 0, 1, 1, 0, 0, -1, 0, 0, 0, 0)
    sparse_idx = bytes([1, 0, 0, 0])
    sparse_val = f32(2, 0, 0)
    bin3 = b + nt + sparse_idx + sparse_val
    doc = triangle_doc(data_uri(bin3), len(bin3))
    doc["bufferViews"] += [
        {"buffer": 0, "byteOffset": 68, "byteLength": 36},
        {"buffer": 0, "byteOffset": 104, "byteLength": 48},
        {"buffer": 0, "byteOffset": 152, "byteLength": 4},
        {"buffer": 0, "byteOffset": 156, "byteLength": 12},
    ]
    doc["accessors"] += [
        {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC4"},
    ]
    doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 5, "componentType": 5121},
                                     "values": {"bufferView": 6}}
    doc["meshes"][0]["primitives"][0]["attributes"].update({"NORMAL": 3, "TANGENT": 4})
    doc["nodes"] = [{"mesh": 0, "children": [1], "translation": [1, 2, 3]},
                    {"mesh": 0, "rotation": [0, 0.7071, 0, 0.7071], "scale": [2, 2, 2]}]
    out["attributes_sparse.gltf"] = json.dumps(doc)

    # Camera, lights, no indices, strided positions, unsigned-byte indices.
    doc = triangle_doc(data_uri(b), len(b))
    del doc["meshes"][0]["primitives"][0]["indices"]
    doc["extensionsUsed"] = ["KHR_lights_punctual", "KHR_texture_transform"]
    doc["extensionsRequired"] = ["KHR_lights_punctual"]
    doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1, 1, 1], "intensity": 3},
        {"type": "point", "intensity": 800, "range": 5},
        {"type": "spot", "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}}]}}
    doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}}]
    doc["nodes"] = [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]},
                    {"extensions": {"KHR_lights_punctual": {"light": 0}}},
                    {"extensions": {"KHR_lights_punctual": {"light": 1}}, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 3, 0, 1]},
                    {"extensions": {"KHR_lights_punctual": {"light": 2}}}]
    doc["scenes"] = [{"nodes": [0, 1, 2, 3, 4]}]
    out["camera_lights.gltf"] = json.dumps(doc)

    # A quad as two triangles with u8 indices and a stride; a points primitive.
    q = f32(0, 0, 0, 9, 1, 0, 0, 9, 1, 1, 0, 9, 0, 1, 0, 9)  # stride 16
    idx = bytes([0, 1, 2, 0, 2, 3])
    bq = q + idx
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(bq), "uri": data_uri(bq)}],
        "bufferViews": [{"buffer": 0, "byteLength": 64, "byteStride": 16},
                        {"buffer": 0, "byteOffset": 64, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5121, "count": 6, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1},
                                   {"attributes": {"POSITION": 0}, "mode": 0}]}],
        "nodes": [{"mesh": 0}],
    }
    out["quad_stride.gltf"] = json.dumps(doc)
    return out


def height_seeds():
    return {
        "grey8.png": grey8(8, 6),
        "grey16.png": grey16(5, 4),
        "rgba8.png": rgba8(4, 4),
        "rgb16.png": rgb16(3, 2),
        "palette2.png": palette4(7, 3),
        "grey_alpha.png": grey_alpha8(4, 2),
        "interlaced.png": interlaced(9, 9),
        "one.png": grey8(1, 1),
        "grey.tga": tga(4, 3),
        "rgb_rle.tga": tga(5, 2, rle=True, bpp=24),
        "rgba.tga": tga(2, 2, bpp=32),
        "ramp.exr": exr(4, 2, lambda x, y: x / 4 + y / 8),
        "wide.exr": exr(3, 3, lambda x, y: (x - 1) * 10.0),
    }


def scene_seeds():
    """Scene files for the scene_file target; t.png, h.png and m.gltf sit
    beside them (see fuzz_targets/scene_file.rs)."""
    return {
        "documented.toml": """[camera]
eye = [1.5, 1.5, 1.5]
target = [0.0, 0.0, 0.0]
fov_y_deg = 45.0

[[light]]
kind = "point"
position = [2.0, 1.0, -1.1]
shadows = true

[[material]]
name = "bricks"
base_color = "t.png"
normal_map = "t.png"
height_map = "h.png"
height_convention = "depth"
height_scale = 0.09
roughness = 0.4

[[material]]
name = "ground"
color = [0.0, 0.08, 0.0]

[[object]]
mesh = "cube"
size = [1.0, 1.0, 1.0]
translation = [0.0, 0.0, 0.0]
rotation_deg = [0.0, 30.0, 0.0]
material = "bricks"

[[object]]
mesh = "plane"
size = [4.0, 4.0]
material = "ground"
""",
        "procedural.toml": """name = "p"
ambient = [0.1, 0.1, 0.1]
[[light]]
kind = "spot"
position = [0, 4, 0]
target = [0, 0, 0]
cone_deg = 30
inner_cone_deg = 20
range = 20
intensity = 40
color = [1, 0.9, 0.8]
[[light]]
kind = "directional"
direction = [0.3, -1, 0.2]
shadows = false
[[material]]
name = "shapes"
procedural = "shapes"
texture_size = 16
height_scale = 0.1
uv_scale = 2
[[material]]
name = "tiles"
procedural = "tiles"
texture_size = 8
metallic = 0.5
double_sided = true
normal_scale = 0.5
[[object]]
mesh = "sphere"
size = [0.5]
scale = [2]
material = "shapes"
[[object]]
mesh = "plane"
size = [3, 2]
rotation_deg = [90, 0, 45]
material = "tiles"
""",
        "gltf.toml": """[camera]
eye = [0, 0, 3]
target = [0, 0, 0]
near = 0.1
far = 50
[[material]]
name = "m"
procedural = "checker"
texture_size = 4
color = [0.5, 0.5, 0.5, 1]
[[object]]
mesh = "m.gltf"
translation = [1, 0, 0]
scale = [1, 2, 3]
[[object]]
mesh = "m.gltf"
material = "m"
[[object]]
mesh = "cube"
""",
        "bricks.toml": """[[material]]
name = "b"
procedural = "bricks"
texture_size = 8
base_color = "t.png"
[[object]]
mesh = "cube"
size = [2, 1, 0.5]
material = "b"
""",
    }


def write(target, files):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    for name, data in files.items():
        if isinstance(data, str):
            data = data.encode()
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)
    print("%s: %d seeds in %s" % (target, len(files), d))


def main():
    write("gltf_import", gltf_seeds())
    write("height_map_bake", height_seeds())
    write("scene_file", scene_seeds())
    if "--assets" in sys.argv:
        root = os.environ.get("TEXMAP_ASSETS")
        src = os.path.join(root or "", "khronos", "glb")
        if root and os.path.isdir(src):
            for f in sorted(os.listdir(src)):
                if f.endswith(".glb"):
                    shutil.copy(os.path.join(src, f), os.path.join(HERE, "corpus", "gltf_import", "asset-" + f))
                    os.chmod(os.path.join(HERE, "corpus", "gltf_import", "asset-" + f), 0o644)
            print("copied the Khronos .glb files from", src)
        else:
            print("TEXMAP_ASSETS not set or has no khronos/glb; no asset seeds")


if __name__ == "__main__":
    main()
