#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes a mesh (OFF or OBJ) in every encoding the readers take, for seeds and mutations.

    convert_mesh.py IN OUT --format FORMAT
    convert_mesh.py IN --all DIR [--stem NAME]   # one file per format into DIR

Formats: off, off-binary, obj, ply-ascii, ply-le, ply-be, stl-ascii, stl-binary.
Binary OFF follows Geomview's layout: 'OFF BINARY\\n', big-endian int32 #V #F #E, #V x 3
big-endian float32, then per face int32 n, n int32 indices, int32 ncolors, ncolors float32.
STL holds triangles only: polygons are fan-triangulated. Standard library only.
"""

import argparse
import math
import pathlib
import struct
import sys

FORMATS = ("off", "off-binary", "obj", "ply-ascii", "ply-le", "ply-be", "stl-ascii", "stl-binary")


def extension(fmt):
    """The file extension a format is read by (read_polygon_soup dispatches on it)."""
    return "." + fmt.split("-")[0]


def _tokens(text):
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            yield line.split()


def read_off(text):
    lines = _tokens(text)
    header = next(lines)
    counts = header[1:] if len(header) > 1 else next(lines)
    nv, nf = int(counts[0]), int(counts[1])
    points = [tuple(float(x) for x in next(lines)[:3]) for _ in range(nv)]
    faces = []
    for _ in range(nf):
        t = next(lines)
        n = int(t[0])
        faces.append([int(x) for x in t[1:1 + n]])
    return points, faces


def read_obj(text):
    points, faces = [], []
    for t in _tokens(text):
        if t[0] == "v":
            points.append(tuple(float(x) for x in t[1:4]))
        elif t[0] == "f":
            face = []
            for corner in t[1:]:
                i = int(corner.split("/")[0])
                face.append(i - 1 if i > 0 else len(points) + i)
            faces.append(face)
    return points, faces


def read_mesh(path):
    """(points, faces) of an ASCII OFF or OBJ file; faces are 0-based index lists."""
    path = pathlib.Path(path)
    text = path.read_text(encoding="utf-8", errors="replace")
    if path.suffix.lower() == ".off":
        return read_off(text)
    if path.suffix.lower() == ".obj":
        return read_obj(text)
    raise ValueError(f"{path}: only OFF and OBJ inputs are converted")


def builtin_meshes():
    """Two closed meshes small enough to be seeds as they are: a tetrahedron, a quad cube."""
    tetra = ([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)],
             [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    cube = ([(float(x), float(y), float(z)) for x in (0, 1) for y in (0, 1) for z in (0, 1)],
            [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])
    return {"tetrahedron": tetra, "cube": cube}


def patch(points, faces, count):
    """The first `count` faces reached from face 0 across shared edges, vertices renumbered in
    order of use: a small piece of a real mesh, keeping its coordinates."""
    by_edge = {}
    for f, face in enumerate(faces):
        for k in range(len(face)):
            by_edge.setdefault(frozenset((face[k], face[(k + 1) % len(face)])), []).append(f)
    seen, queue, order = {0}, [0], []
    while queue and len(order) < count:
        f = queue.pop(0)
        order.append(f)
        face = faces[f]
        for k in range(len(face)):
            for g in by_edge[frozenset((face[k], face[(k + 1) % len(face)]))]:
                if g not in seen:
                    seen.add(g)
                    queue.append(g)
    index = {}
    for f in order:
        for v in faces[f]:
            index.setdefault(v, len(index))
    new_points = [None] * len(index)
    for v, i in index.items():
        new_points[i] = points[v]
    return new_points, [[index[v] for v in faces[f]] for f in order]


def _num(x):
    return repr(float(x))


def _triangles(faces):
    for face in faces:
        for k in range(1, len(face) - 1):
            yield face[0], face[k], face[k + 1]


def _normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / length for x in n]


def write_off(points, faces):
    out = [f"OFF\n{len(points)} {len(faces)} 0\n"]
    out += [" ".join(map(_num, p)) + "\n" for p in points]
    out += [f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces]
    return "".join(out).encode()


def write_off_binary(points, faces):
    out = [b"OFF BINARY\n", struct.pack(">iii", len(points), len(faces), 0)]
    out += [struct.pack(">3f", *p) for p in points]
    for f in faces:
        out.append(struct.pack(f">i{len(f)}ii", len(f), *f, 0))
    return b"".join(out)


def write_obj(points, faces):
    out = ["# written by convert_mesh.py\n"]
    out += ["v " + " ".join(map(_num, p)) + "\n" for p in points]
    out += ["f " + " ".join(str(i + 1) for i in f) + "\n" for f in faces]
    return "".join(out).encode()


def _ply_header(fmt, points, faces):
    return (f"ply\nformat {fmt} 1.0\ncomment written by convert_mesh.py\n"
            f"element vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\n"
            f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")


def write_ply_ascii(points, faces):
    out = [_ply_header("ascii", points, faces)]
    out += [" ".join(map(_num, p)) + "\n" for p in points]
    out += [f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces]
    return "".join(out).encode()


def write_ply_binary(points, faces, little):
    e = "<" if little else ">"
    fmt = "binary_little_endian" if little else "binary_big_endian"
    out = [_ply_header(fmt, points, faces).encode()]
    out += [struct.pack(e + "3f", *p) for p in points]
    out += [struct.pack(f"{e}B{len(f)}i", len(f), *f) for f in faces]
    return b"".join(out)


def write_stl_ascii(points, faces):
    out = ["solid gics\n"]
    for t in _triangles(faces):
        a, b, c = (points[i] for i in t)
        out.append("  facet normal " + " ".join(map(_num, _normal(a, b, c))) + "\n    outer loop\n")
        out += ["      vertex " + " ".join(map(_num, p)) + "\n" for p in (a, b, c)]
        out.append("    endloop\n  endfacet\n")
    out.append("endsolid gics\n")
    return "".join(out).encode()


def write_stl_binary(points, faces):
    triangles = list(_triangles(faces))
    out = [b"binary STL written by convert_mesh.py".ljust(80, b" "), struct.pack("<I", len(triangles))]
    for t in triangles:
        a, b, c = (points[i] for i in t)
        out.append(struct.pack("<12fH", *_normal(a, b, c), *a, *b, *c, 0))
    return b"".join(out)


def encode(fmt, points, faces):
    """The bytes of the mesh in `fmt` (one of FORMATS)."""
    writers = {
        "off": write_off, "off-binary": write_off_binary, "obj": write_obj,
        "ply-ascii": write_ply_ascii, "ply-le": lambda p, f: write_ply_binary(p, f, True),
        "ply-be": lambda p, f: write_ply_binary(p, f, False), "stl-ascii": write_stl_ascii,
        "stl-binary": write_stl_binary,
    }
    return writers[fmt](points, faces)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", help="an ASCII OFF or OBJ mesh")
    parser.add_argument("output", nargs="?", help="the file to write (with --format)")
    parser.add_argument("--format", choices=FORMATS)
    parser.add_argument("--all", metavar="DIR", help="write every format into DIR")
    parser.add_argument("--stem", help="file name stem with --all (default: the input's)")
    args = parser.parse_args()
    points, faces = read_mesh(args.input)
    if args.all:
        out_dir = pathlib.Path(args.all)
        out_dir.mkdir(parents=True, exist_ok=True)
        stem = args.stem or pathlib.Path(args.input).stem
        for fmt in FORMATS:
            (out_dir / f"{stem}_{fmt.replace('-', '_')}{extension(fmt)}").write_bytes(
                encode(fmt, points, faces))
        return 0
    if not (args.output and args.format):
        parser.error("give OUT and --format, or --all DIR")
    pathlib.Path(args.output).write_bytes(encode(args.format, points, faces))
    return 0


if __name__ == "__main__":
    sys.exit(main())
