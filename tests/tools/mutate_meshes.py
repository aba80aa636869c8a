#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Hostile-file run of issue #20: mutated meshes through `gics info --json`.

From the bundled meshes (whole, and small patches of them) in every encoding the readers take
(OFF, binary OFF, OBJ, ASCII and binary PLY, ASCII and binary STL), writes COUNT mutated
files with a fixed seed: byte flips, truncation, huge or negative header counts, NaN / inf /
1e308 coordinates, binary garbage, very long lines, unicode, duplicated header lines, bad face
lines, a second PLY element, keyword typos, special whole files, and combinations. Each file
goes through `gics info --json FILE` with a time limit and an address-space cap (none under
ASan, whose shadow memory needs more). The outcomes:

  accepted   exit 0, nothing on stderr, JSON on stdout
  refused    exit 1, exactly one stderr line, starting with "gics: error:"

Anything else is a failure: a timeout, a sanitizer report, memory exhaustion (bad_alloc, or
the cap), a crash, exit 3 (internal error), other stderr lines, another exit code. Prints a
table of outcomes per encoding and every failure (index, mutation, stderr); failing files are
kept in --keep-dir. Exits 1 on any failure. File I of a run is reproducible on its own:
`--only I` with the same --seed. Standard library only.
"""

import argparse
import json
import os
import pathlib
import random
import resource
import signal
import struct
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import convert_mesh  # noqa: E402

ENCODINGS = convert_mesh.FORMATS
TEXT = {"off", "obj", "ply-ascii", "stl-ascii"}
PATCH_FACES = 200

HUGE_TEXT = ["2147483647", "2147483648", "4294967295", "4294967296", "9223372036854775807",
             "9223372036854775808", "18446744073709551616", "99999999999999999999999", "-1",
             "-2147483648", "-9223372036854775808", "1e9", "0x7fffffff", "+5", "3.5"]
HUGE_U32 = [0x7FFFFFFF, 0x80000000, 0xFFFFFFFF, 0x40000000, 0x00FFFFFF, 0x10000000]
BAD_NUMBERS = ["NaN", "nan", "-nan", "inf", "-inf", "Infinity", "1e308", "-1e308", "1e309",
               "-1e309", "1e-400", "0x1p1024", "1.#INF", "", "1e", "--1", "1,5", "\uff11",
               "1e99999", "nan(0x1)", "0" * 400 + "1"]
BAD_FLOAT_BITS = [0x7FC00000, 0x7F800000, 0xFF800000, 0x7F7FFFFF, 0x00000001, 0xFFFFFFFF]
UNICODE = ["\u00e9", "\u221e", "\u202e", "\ufeff", "\u200b", "\U0001d7d9", "\uff2f", "\uff11\uff12",
           "\x00", "\u0301"]
RAW_BAD_UTF8 = [b"\xff\xfe", b"\xc0\xaf", b"\xed\xa0\x80", b"\x80"]
BAD_FACES = {
    "off": ["-1 0 1 2", "3 0 1", "3 0 1 2 3 4 5", "2147483648 0 1 2", "9223372036854775807 0 1 2",
            "0", "1 0", "2 0 1", "3 0 0 0", "3 0 1 -1", "3 0 1 4294967297", "3 0 1 99999999",
            "3 0 1 2.5", "3 a b c", "", "4294967299 0 1 2", "-2147483648 0 1 2", "3 0 1 2 junk"],
    "obj": ["f -1 0 1", "f 0 1 2", "f 1 1 1", "f 1 2", "f", "f 1/2/3/4 2 3", "f -999999999 1 2",
            "f 1 2 9223372036854775807", "f 1//", "f //1 2 3", "f 1 2 -9223372036854775808",
            "f 1 2 4294967297", "f 1.5 2 3", "f 1 2 3" + " 1" * 100000],
    "stl-ascii": ["vertex 0 NaN 0", "vertex 0 1 nan", "vertex 0 0", "vertex 0 0 0 0",
                  "vertex 1e309 0 0", "vertex inf 0 0", "endloop", "outer loop", "facet normal 0 0",
                  "endfacet", "vertex", "facet normal nan nan nan"],
}
BAD_FACES["ply-ascii"] = BAD_FACES["off"]
PLY_TYPOS = [("end_header", "end_headers"), ("end_header", "end_headr"), ("end_header", "end header"),
             ("end_header", "END_HEADER"), ("end_header", "end_header junk"),
             ("format ascii 1.0", "format ascii x"), ("format ascii 1.0", "format ascii"),
             ("format ascii 1.0", "format"), ("format ascii 1.0", "format ascii 2.0"),
             ("format binary_little_endian 1.0", "format binary_little_endian x"),
             ("format binary_little_endian 1.0", "format binary_little_endian"),
             ("format binary_big_endian 1.0", "format binary_middle_endian 1.0"),
             ("format binary_big_endian 1.0", "format ascii 1.0"),
             ("format binary_little_endian 1.0", "format binary_big_endian 1.0"),
             ("format ascii 1.0", "format binary_little_endian 1.0"),
             ("property float x", "property flaot x"), ("property float y", "property y"),
             ("property float z", "property double z"),
             ("property list uchar int vertex_indices", "property list uchar vertex_indices"),
             ("property list uchar int vertex_indices", "property list uchar float vertex_indices"),
             ("property list uchar int vertex_indices", "property list int int vertex_indices"),
             ("property list uchar int vertex_indices", "property list uchar int"),
             ("element vertex", "elemnt vertex"), ("element face", "element faces"),
             ("ply\n", "plyx\n"), ("ply\n", "PLY\n"), ("ply\n", "ply\r\n"), ("\n", "\r\n")]
OFF_TYPOS = [("OFF", "OFFF"), ("OFF", "0FF"), ("OFF", "OF"), ("OFF", "COFF"), ("OFF", "NOFF"),
             ("OFF", "4OFF"), ("OFF", "nOFF"), ("OFF", "STOFF"), ("OFF", "OFF BINARY"),
             ("OFF", "CNOFF"), ("OFF", "off"), ("OFF\n", "OFF\r\n"), ("OFF BINARY", "OFF"),
             ("OFF BINARY", "COFF BINARY"), ("OFF BINARY", "OFF  BINARY"), ("OFF BINARY", "OFF BINARYX")]
OBJ_TYPOS = [("\nv ", "\nvv "), ("\nf ", "\nF "), ("\nv ", "\nv\t"), ("\nf ", "\nf\t"),
             ("\nv ", "\nvt "), ("\nf ", "\nl "), ("\n", "\r\n"), ("\n", "\\\n")]
STL_TYPOS = [("endsolid", "endsolidx"), ("endsolid", "end solid"), ("endsolid", ""),
             ("facet normal", "facet normall"), ("vertex", "vertx"), ("outer loop", "outerloop"),
             ("solid", "SOLID"), ("endloop", "endlop"), ("endfacet", ""), ("facet", "facet facet")]
SPECIAL_FILES = {
    "off": [b"", b"OFF", b"OFF\n", b"OFF\n0 0 0\n", b"OFF\n3 1 0\n", b"OFF\n-1 -1 0\n",
            b"OFF\n9223372036854775807 1 0\n0 0 0\n", b"\x00" * 1000, b"OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"],
    "off-binary": [b"OFF BINARY", b"OFF BINARY\n", b"OFF BINARY\n" + struct.pack(">iIi", 3, 1 << 31, 0) + b"\x00" * 36,
                   b"OFF BINARY\n" + struct.pack(">iii", 3, 0x7FFFFFFF, 0) + b"\x00" * 36,
                   b"OFF BINARY\n" + struct.pack(">iii", -1, -1, -1),
                   b"OFF BINARY\n" + struct.pack(">iii", 0x7FFFFFFF, 1, 0)],
    "obj": [b"", b"v 0 0 0\n", b"f 1 2 3\n", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3",
            b"\xef\xbb\xbfv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", b"\x00" * 1000],
    "ply": [b"", b"ply", b"ply\n", b"ply\nformat ascii 1.0\nend_header\n",
            b"ply\nformat ascii 1.0\nelement vertex 9223372036854775807\nproperty float x\n"
            b"element face 1\nproperty list uchar int vertex_indices\nend_header\n",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
            b"property float y\nproperty float z\nelement face 2147483648\n"
            b"property list uchar int vertex_indices\nend_header\n" + b"\x00" * 40],
    "stl": [b"", b"solid", b"solid x\nendsolid x\n", b"\x00" * 84, b"\x00" * 80 + b"\xff\xff\xff\xff",
            b"solid" + b"\x00" * 79 + struct.pack("<I", 1) + b"\x00" * 50, b"\x00" * 83],
}


def family(encoding):
    return encoding.split("-")[0]


def lines_of(data):
    return data.split(b"\n")


def join(lines):
    return b"\n".join(lines)


def header_end(data, encoding):
    """Bytes of the text header: PLY up to end_header, binary OFF its first line, STL 84."""
    if family(encoding) == "ply":
        i = data.find(b"end_header")
        return len(data) if i < 0 else data.find(b"\n", i) + 1 or len(data)
    if encoding == "off-binary":
        return data.find(b"\n") + 1
    if encoding == "stl-binary":
        return min(84, len(data))
    return min(len(data), 256)


def replace_first(data, old, new):
    return data.replace(old.encode(), new.encode(), 1) if old.encode() in data else None


# Each mutator takes (rng, data, encoding) and returns (bytes, label) or None if it does not
# apply; the driver then falls back to byte flips.

def m_flip(rng, data, enc):
    out = bytearray(data)
    n = rng.choice([1, 2, 4, 8, 32])
    near_header = rng.random() < 0.5
    for _ in range(n):
        limit = header_end(data, enc) if near_header else len(out)
        pos = rng.randrange(max(1, min(limit, len(out))))
        if pos < len(out):
            out[pos] = rng.randrange(256) if rng.random() < 0.5 else out[pos] ^ (1 << rng.randrange(8))
    return bytes(out), f"flip {n} bytes" + (" in the header" if near_header else "")


def m_truncate(rng, data, enc):
    if rng.random() < 0.3:
        cut = rng.randrange(min(len(data), header_end(data, enc) + 64) + 1)
    else:
        cut = rng.randrange(len(data) + 1)
    return data[:cut], f"truncate at {cut} of {len(data)}"


def _text_count_line(lines, enc):
    if family(enc) == "off":
        for i, line in enumerate(lines):
            t = line.split()
            if t and not t[0].startswith(b"#") and (i > 0 or len(t) > 1):
                return i
    return None


def m_huge_count(rng, data, enc):
    value = rng.choice(HUGE_TEXT)
    if family(enc) == "ply":
        which = rng.choice([b"element vertex ", b"element face "])
        i = data.find(which)
        j = data.find(b"\n", i)
        return data[:i + len(which)] + value.encode() + data[j:], f"{which.decode()}{value}"
    if enc == "off":
        lines = lines_of(data)
        i = _text_count_line(lines, enc)
        t = lines[i].split()
        k = rng.randrange(min(2, len(t)))
        t[k] = value.encode()
        lines[i] = b" ".join(t)
        return join(lines), f"OFF count {k} = {value}"
    if enc == "obj":
        lines = lines_of(data)
        faces = [i for i, l in enumerate(lines) if l.startswith(b"f ")]
        i = rng.choice(faces)
        lines[i] = b"f 1 2 " + value.encode()
        return join(lines), f"OBJ face reference {value}"
    if enc == "off-binary":
        field = rng.randrange(3)
        word = rng.choice(HUGE_U32)
        off = len(b"OFF BINARY\n") + 4 * field
        return data[:off] + struct.pack(">I", word) + data[off + 4:], f"binary OFF count {field} = {word:#x}"
    if enc == "stl-binary":
        count = struct.unpack("<I", data[80:84])[0]
        word = rng.choice(HUGE_U32 + [count + 1, count * 2, count - 1])
        return data[:80] + struct.pack("<I", word & 0xFFFFFFFF) + data[84:], f"STL count {word:#x}"
    if enc == "stl-ascii":
        i = data.find(b"endloop")
        extra = b"vertex 0 0 0\n" * rng.choice([1, 4, 1000])
        return data[:i] + extra + data[i:], "extra vertices in a loop"
    return None


def _vertex_slot(rng, data, enc):
    """(offset, byte order) of a random float32 coordinate of a binary encoding, within the data."""
    if enc == "off-binary":
        start, order, count = 23, ">", 3 * struct.unpack(">i", data[11:15])[0]
        offset = lambda k: start + 4 * k  # noqa: E731
    elif enc in ("ply-le", "ply-be"):
        start, order = header_end(data, enc), "<" if enc == "ply-le" else ">"
        count = 3 * int(data[data.find(b"element vertex ") + 15:].split(b"\n", 1)[0])
        offset = lambda k: start + 4 * k  # noqa: E731
    else:  # stl-binary
        start, order, count = 84, "<", 9 * struct.unpack("<I", data[80:84])[0]
        offset = lambda k: 84 + 50 * (k // 9) + 12 + 4 * (k % 9)  # noqa: E731
    count = min(count, max(0, (len(data) - start) // 4))
    if count <= 0:
        raise ValueError("no coordinates")
    return offset(rng.randrange(count)), order


def m_bad_coordinate(rng, data, enc):
    value = rng.choice(BAD_NUMBERS)
    lines = lines_of(data)
    if enc in TEXT:
        if enc == "obj":
            rows = [i for i, l in enumerate(lines) if l.startswith(b"v ")]
            first = 1
        elif enc == "stl-ascii":
            rows = [i for i, l in enumerate(lines) if l.strip().startswith(b"vertex")]
            first = 1
        else:
            start = (lines.index(b"end_header") + 1 if enc == "ply-ascii"
                     else _text_count_line(lines, enc) + 1)
            nv = (int(data[data.find(b"element vertex ") + 15:].split(b"\n", 1)[0])
                  if enc == "ply-ascii" else int(lines[start - 1].split()[0]))
            rows = list(range(start, start + nv))
            first = 0
        i = rng.choice(rows)
        t = lines[i].split()
        k = first + rng.randrange(3)
        t[k] = value.encode()
        lines[i] = (b"      " if enc == "stl-ascii" else b"") + b" ".join(t)
        return join(lines), f"coordinate {value!r}"
    off, order = _vertex_slot(rng, data, enc)
    if off + 4 > len(data):
        raise ValueError("coordinate past the end")
    bits = rng.choice(BAD_FLOAT_BITS)
    return data[:off] + struct.pack(order + "I", bits) + data[off + 4:], f"coordinate bits {bits:#010x}"


def m_garbage(rng, data, enc):
    choice = rng.randrange(3)
    size = rng.choice([1, 16, 256, 4096, 65536])
    junk = bytes(rng.randrange(256) for _ in range(size))
    if choice == 0 and len(data) > 1:
        pos = rng.randrange(len(data))
        return data[:pos] + junk + data[pos + size:], f"{size} random bytes at {pos}"
    if choice == 1:
        return data + junk, f"{size} random bytes appended"
    keep = header_end(data, enc)
    return data[:keep] + junk, f"header then {size} random bytes"


def m_long_line(rng, data, enc):
    length = rng.choice([65536, 1 << 20, 4 << 20])
    pattern = rng.choice([b"1", b" ", b"a", b"1 ", b"#", b"-", b"9"])
    line = (pattern * (length // len(pattern) + 1))[:length]
    if enc in ("ply-ascii", "ply-le", "ply-be") and rng.random() < 0.5:
        i = data.find(b"\n", data.find(b"format")) + 1
        return data[:i] + b"comment " + line + b"\n" + data[i:], f"{length}-byte comment line"
    if enc in TEXT:
        lines = lines_of(data)
        i = rng.randrange(len(lines))
        if rng.random() < 0.5:
            lines[i] = lines[i] + b" " + line
            return join(lines), f"line {i + 1} extended by {length} bytes of {pattern!r}"
        lines.insert(i, line)
        return join(lines), f"{length}-byte line of {pattern!r} before line {i + 1}"
    end = header_end(data, enc)
    return data[:end - 1] + line + data[end - 1:], f"header line extended by {length} bytes"


def m_unicode(rng, data, enc):
    if rng.random() < 0.3:
        bad = rng.choice(RAW_BAD_UTF8)
    else:
        bad = rng.choice(UNICODE).encode("utf-8")
    where = rng.random()
    if where < 0.3:
        return bad + data, f"{bad!r} before the first byte"
    limit = header_end(data, enc) if where < 0.7 else len(data)
    spaces = [i for i in range(min(limit, len(data))) if data[i:i + 1] in (b" ", b"\n")] or [0]
    pos = rng.choice(spaces)
    return data[:pos] + bad + data[pos:], f"{bad!r} at byte {pos}"


def m_duplicate_header(rng, data, enc):
    if enc in ("stl-binary",):
        return data[:84] + data, "84-byte header twice"
    if enc == "off-binary":
        return b"OFF BINARY\n" + data, "'OFF BINARY' line twice"
    end = header_end(data, enc)
    lines = lines_of(data[:end])
    candidates = [i for i, l in enumerate(lines) if l.strip()]
    if family(enc) == "ply":
        candidates = [i for i in candidates if not lines[i].startswith(b"end_header")] or candidates
    elif enc == "off":
        candidates = candidates[:2]
    elif enc == "stl-ascii":
        candidates = candidates[:3]
    i = rng.choice(candidates)
    lines.insert(i, lines[i])
    return join(lines) + data[end:], f"header line {lines[i][:40]!r} twice"


def m_bad_face(rng, data, enc):
    lines = lines_of(data)
    if enc in ("off", "ply-ascii"):
        if enc == "off":
            start = _text_count_line(lines, enc) + 1
            nv = int(lines[start - 1].split()[0])
        else:
            start = lines.index(b"end_header") + 1
            nv = int(data[data.find(b"element vertex ") + 15:].split(b"\n", 1)[0])
        rows = [i for i in range(start + nv, len(lines)) if lines[i].strip()]
        line = rng.choice(BAD_FACES[enc])
    elif enc == "obj":
        rows = [i for i, l in enumerate(lines) if l.startswith(b"f ")]
        line = rng.choice(BAD_FACES[enc])
    elif enc == "stl-ascii":
        rows = [i for i, l in enumerate(lines) if l.strip()][1:-1]
        line = rng.choice(BAD_FACES[enc])
    else:
        return _bad_binary_face(rng, data, enc)
    i = rng.choice(rows)
    lines[i] = line.encode()
    return join(lines), f"face line {i + 1} -> {line[:40]!r}"


def _bad_binary_face(rng, data, enc):
    if enc == "stl-binary":
        n = struct.unpack("<I", data[80:84])[0]
        t = 84 + 50 * rng.randrange(n)
        vertex = data[t + 12:t + 24]
        return data[:t + 12] + vertex * 3 + data[t + 48:], "triangle with three equal corners"
    if enc == "off-binary":
        nv = struct.unpack(">i", data[11:15])[0]
        pos = 23 + 12 * nv
        if rng.random() < 0.5:
            value = rng.choice([-1, 0, 1, 2, 0x7FFFFFFF, -0x80000000])
            return data[:pos] + struct.pack(">i", value) + data[pos + 4:], f"first face corner count {value}"
        k = rng.randrange(1, 5)
        value = rng.choice([-1, nv, 0x7FFFFFFF])
        at = pos + 4 * k
        return data[:at] + struct.pack(">i", value) + data[at + 4:], f"first face field {k} = {value}"
    order = "<" if enc == "ply-le" else ">"
    start = header_end(data, enc)
    nv = int(data[data.find(b"element vertex ") + 15:].split(b"\n", 1)[0])
    pos = start + 12 * nv
    if rng.random() < 0.5:
        value = rng.choice([0, 1, 2, 255])
        return data[:pos] + bytes([value]) + data[pos + 1:], f"first face corner count {value}"
    value = rng.choice([-1, nv, 0x7FFFFFFF, -0x80000000])
    at = pos + 1 + 4 * rng.randrange(3)
    return data[:at] + struct.pack(order + "i", value) + data[at + 4:], f"first face index {value}"


def m_second_element(rng, data, enc):
    if family(enc) != "ply":
        return m_duplicate_header(rng, data, enc)
    extra = rng.choice([
        "element face 1\nproperty list uchar int vertex_indices\n",
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n",
        "element face 0\nproperty list uchar int vertex_indices\n",
        "element material 1000000000\nproperty float a\n",
        "element material 9223372036854775807\nproperty list uint int a\n",
        "property list uchar int vertex_indices\n",
        "property float w\n",
        "element\n", "property\n", "element vertex\n",
    ])
    i = data.find(b"end_header")
    return data[:i] + extra.encode() + data[i:], f"header gains {extra.splitlines()[0]!r}"


def m_typo(rng, data, enc):
    table = {"ply": PLY_TYPOS, "off": OFF_TYPOS, "obj": OBJ_TYPOS, "stl": STL_TYPOS}[family(enc)]
    options = [(a, b) for a, b in table if a.encode() in data[:max(header_end(data, enc), 4096)]
               or (a.encode() in data and family(enc) in ("obj", "stl"))]
    if enc == "stl-binary":
        return b"solid" + data[5:], "binary STL whose header starts with 'solid'"
    if not options:
        return None
    old, new = rng.choice(options)
    if rng.random() < 0.7 or family(enc) == "ply":
        out = replace_first(data, old, new)
        label = f"{old!r} -> {new!r}"
    else:
        out = data.replace(old.encode(), new.encode())
        label = f"every {old!r} -> {new!r}"
    return out, label


def m_special(rng, data, enc):
    key = "off-binary" if enc == "off-binary" else family(enc)
    whole = rng.choice(SPECIAL_FILES[key])
    return whole, f"special file of {len(whole)} bytes {whole[:24]!r}"


MUTATORS = [("flip", m_flip), ("truncate", m_truncate), ("huge-count", m_huge_count),
            ("bad-coordinate", m_bad_coordinate), ("garbage", m_garbage), ("long-line", m_long_line),
            ("unicode", m_unicode), ("duplicate-header", m_duplicate_header), ("bad-face", m_bad_face),
            ("second-element", m_second_element), ("typo", m_typo), ("special", m_special),
            ("combination", None)]


def mutate(rng, data, enc, name):
    if name == "combination":
        labels = []
        for _ in range(rng.choice([2, 3])):
            sub_name, sub = rng.choice(MUTATORS[:-2])
            data, label = _apply(rng, data, enc, sub_name, sub)
            labels.append(label)
        return data, " + ".join(labels)
    return _apply(rng, data, enc, name, dict(MUTATORS)[name])


def _apply(rng, data, enc, name, function):
    try:
        result = function(rng, data, enc)
    except (ValueError, IndexError, struct.error):
        result = None  # an earlier mutation broke the structure this one looks for
    if result is None:
        result = m_flip(rng, data, enc)
    return result[0], f"{name}: {result[1]}"


def base_files():
    """(label, encoding, bytes) of every bundled mesh, a patch of each, and a tetrahedron."""
    # The bundled meshes only: the hostile corpus (tests/data/hostile/) is no base to mutate.
    paths = sorted((ROOT / "resources" / "meshes").glob("*.o[fb][fj]"))
    meshes = []
    for path in paths:
        points, faces = convert_mesh.read_mesh(path)
        meshes.append((path.stem, (points, faces)))
        meshes.append((f"{path.stem}_patch", convert_mesh.patch(points, faces, PATCH_FACES)))
    meshes.append(("tetrahedron", convert_mesh.builtin_meshes()["tetrahedron"]))
    return [(name, enc, convert_mesh.encode(enc, *mesh)) for name, mesh in meshes for enc in ENCODINGS]


def generate(index, seed, bases):
    """File `index` of the run: (name, encoding, bytes, label); depends on (seed, index) only."""
    rng = random.Random(f"{seed}/{index}")
    base_name, enc, data = bases[index % len(bases)]
    name, _ = MUTATORS[index % len(MUTATORS)]
    mutated, label = mutate(rng, data, enc, name)
    file_name = f"m{index:05d}_{base_name}_{enc}{convert_mesh.extension(enc)}"
    return file_name, enc, mutated, f"{base_name} {enc}: {label}"


def uses_asan(gics):
    with open(gics, "rb") as f:
        return b"__asan_init" in f.read()


def classify(rc, timed_out, stdout, stderr):
    err = stderr.decode("utf-8", "replace")
    if timed_out:
        return "timeout"
    if any(s in err for s in ("AddressSanitizer", "LeakSanitizer", "runtime error:",
                              "UndefinedBehaviorSanitizer")):
        return "sanitizer report"
    if "bad_alloc" in err or "out of memory" in err.lower() or "length_error" in err:
        return "memory (bad_alloc)"
    if rc < 0:
        return f"crash ({signal.Signals(-rc).name})"
    if rc == 3:
        return "internal error (exit 3)"
    if rc == 1:
        lines = err.rstrip("\n").split("\n")
        if len(lines) == 1 and lines[0].startswith("gics: error:") and err.endswith("\n"):
            return "refused (one line)"
        return "refused, other stderr lines"
    if rc == 0:
        if err:
            return "accepted, stderr not empty"
        try:
            json.loads(stdout)
        except ValueError:
            return "accepted, no JSON on stdout"
        return "accepted"
    return f"exit {rc}"


GOOD = ("accepted", "refused (one line)")


class Run:
    """One `gics info --json FILE` in flight."""

    def __init__(self, gics, path, as_cap):
        self.path = path
        self.out = tempfile.TemporaryFile()
        self.err = tempfile.TemporaryFile()
        preexec = None
        if as_cap:
            def preexec():
                resource.setrlimit(resource.RLIMIT_AS, (as_cap, as_cap))
        self.started = time.monotonic()
        self.proc = subprocess.Popen([gics, "info", "--json", str(path)], stdout=self.out,
                                     stderr=self.err, stdin=subprocess.DEVNULL, preexec_fn=preexec)
        self.timed_out = False
        self.status = None
        self.rusage = None

    def poll(self, timeout):
        pid, status, rusage = os.wait4(self.proc.pid, os.WNOHANG)
        if pid == 0:
            if time.monotonic() - self.started > timeout and not self.timed_out:
                self.timed_out = True
                self.proc.kill()
            return False
        self.status, self.rusage = status, rusage
        self.proc.returncode = os.waitstatus_to_exitcode(status)
        self.seconds = time.monotonic() - self.started
        return True

    def result(self, head=65536):
        self.out.seek(0)
        self.err.seek(0)
        stdout, stderr = self.out.read(), self.err.read(head)
        self.out.close()
        self.err.close()
        return self.proc.returncode, stdout, stderr


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gics", required=True, help="the gics binary")
    parser.add_argument("--count", type=int, default=3000, help="files to generate (default 3000)")
    parser.add_argument("--seed", default="20", help="the run's seed (default 20)")
    parser.add_argument("--only", type=int, action="append", help="run only file I (repeatable)")
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds per file (default 20)")
    parser.add_argument("--as-cap-gb", type=float, default=4.0,
                        help="address-space cap per run, GiB (default 4; 0: none; none under ASan)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--keep-dir", help="where failing files are kept (default: a temp folder)")
    parser.add_argument("--keep-all", action="store_true", help="keep every file, not only failures")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    args = parser.parse_args()

    gics = str(pathlib.Path(args.gics).resolve())
    asan = uses_asan(gics)
    as_cap = 0 if asan or args.as_cap_gb <= 0 else int(args.as_cap_gb * (1 << 30))
    keep = pathlib.Path(args.keep_dir or tempfile.mkdtemp(prefix="gics-mutate-"))
    keep.mkdir(parents=True, exist_ok=True)
    for old in keep.glob("m*_*.*"):
        old.unlink()
    work = pathlib.Path(tempfile.mkdtemp(prefix="gics-mutate-work-"))
    bases = base_files()
    indices = args.only or list(range(args.count))
    print(f"mutate_meshes: {len(indices)} files from {len(bases)} base files (seed {args.seed}), "
          f"{args.timeout:g} s timeout, address-space cap "
          f"{'none (ASan)' if asan else f'{as_cap / (1 << 30):g} GiB' if as_cap else 'none'}, "
          f"{args.jobs} jobs", flush=True)

    results = []
    running = []
    pending = list(indices)
    started = time.monotonic()
    while pending or running:
        while pending and len(running) < args.jobs:
            index = pending.pop(0)
            file_name, enc, data, label = generate(index, args.seed, bases)
            path = work / file_name
            path.write_bytes(data)
            run = Run(gics, path, as_cap)
            running.append((index, enc, label, len(data), run))
        time.sleep(0.002)
        for item in list(running):
            index, enc, label, size, run = item
            if not run.poll(args.timeout):
                continue
            running.remove(item)
            rc, stdout, stderr = run.result()
            outcome = classify(rc, run.timed_out, stdout, stderr)
            kept = None
            if outcome not in GOOD or args.keep_all:
                kept = keep / run.path.name
                run.path.replace(kept)
            else:
                run.path.unlink()
            results.append({"index": index, "encoding": enc, "label": label, "size": size,
                            "outcome": outcome, "seconds": run.seconds,
                            "max_rss_mb": run.rusage.ru_maxrss / 1024, "stderr": stderr, "kept": kept})
            if not args.quiet and len(results) % 100 == 0:
                print(f"  {len(results)}/{len(indices)} in {time.monotonic() - started:.0f} s",
                      flush=True)
    work.rmdir()
    results.sort(key=lambda r: r["index"])
    elapsed = time.monotonic() - started

    outcomes = sorted({r["outcome"] for r in results}, key=lambda o: (o not in GOOD, o))
    print(f"\n{len(results)} files in {elapsed:.0f} s\n")
    print("| outcome | " + " | ".join(ENCODINGS) + " | total |")
    print("|---|" + "---|" * (len(ENCODINGS) + 1))
    for outcome in outcomes:
        row = [sum(1 for r in results if r["outcome"] == outcome and r["encoding"] == e)
               for e in ENCODINGS]
        print(f"| {outcome} | " + " | ".join(map(str, row)) + f" | {sum(row)} |")
    slowest = max(results, key=lambda r: r["seconds"])
    biggest = max(results, key=lambda r: r["max_rss_mb"])
    print(f"\nslowest: m{slowest['index']:05d} {slowest['seconds']:.2f} s; largest peak RSS: "
          f"m{biggest['index']:05d} {biggest['max_rss_mb']:.0f} MiB")

    failures = [r for r in results if r["outcome"] not in GOOD]
    if failures:
        print(f"\n{len(failures)} failures (files kept in {keep}):")
        for r in failures:
            err = r["stderr"].decode("utf-8", "replace").rstrip("\n").split("\n")
            shown = " | ".join(line[:160] for line in err[:2])
            print(f"  m{r['index']:05d} [{r['outcome']}] {r['label'][:140]} ({r['size']} bytes, "
                  f"{r['seconds']:.1f} s, {r['max_rss_mb']:.0f} MiB): {len(err)} stderr lines: {shown}")
        print(f"\nreproduce one: {sys.argv[0]} --gics {args.gics} --seed {args.seed} --only INDEX")
        return 1
    print("\nno failures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
