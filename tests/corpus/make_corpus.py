#!/usr/bin/env python3
"""Writes the committed bad-input mesh corpus (tests/corpus/mesh/).

File names say what a stage must do with them:
  bad-*   refused: exit 1, one line "pfc-<stage>: error: ...", no output file
  edge-*  legitimately usable or refused cleanly (exit 0, or exit 1 as above)
The JSON corpus is made at run time by tests/bad_input_test.cpp (it needs
fingerprints of real outputs).  Rerun this script after editing it."""
import os, struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mesh")
os.makedirs(HERE, exist_ok=True)

TV = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TF = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def off(verts, faces, counts=None, extra=""):
    nv, nf = counts if counts else (len(verts), len(faces))
    s = "OFF\n%s %s 0\n" % (nv, nf)
    s += "".join("%s %s %s\n" % v for v in verts)
    s += "".join(("%d " % len(f)) + " ".join(str(i) for i in f) + "\n" for f in faces)
    return s + extra


def obj(verts, faces):
    s = "".join("v %s %s %s\n" % v for v in verts)
    return s + "".join("f " + " ".join(str(i) for i in f) + "\n" for f in faces)


def ply_ascii(verts, faces, counts=None, props="", vals=None):
    nv, nf = counts if counts else (len(verts), len(faces))
    s = ("ply\nformat ascii 1.0\nelement vertex %s\nproperty float x\nproperty float y\n"
         "property float z\n%selement face %s\nproperty list uchar int vertex_indices\nend_header\n"
         % (nv, props, nf))
    for i, v in enumerate(verts):
        s += "%s %s %s" % v + ("" if vals is None else " %s" % vals[i]) + "\n"
    s += "".join(("%d " % len(f)) + " ".join(str(i) for i in f) + "\n" for f in faces)
    return s


def ply_binary(verts, faces, counts=None):
    nv, nf = counts if counts else (len(verts), len(faces))
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
         "property float y\nproperty float z\nelement face %d\n"
         "property list uchar int vertex_indices\nend_header\n" % (nv, nf)).encode()
    b = b"".join(struct.pack("<3f", *v) for v in verts)
    b += b"".join(struct.pack("<B", len(f)) + struct.pack("<%di" % len(f), *f) for f in faces)
    return h + b


def stl_binary(tris, count=None):
    b = b"pfc corpus".ljust(80, b" ") + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    return b


def stl_ascii(tris, cut=False):
    s = "solid pfc\n"
    for t in tris:
        s += " facet normal 0 0 0\n  outer loop\n" + "".join("   vertex %s %s %s\n" % p for p in t)
        s += "  endloop\n endfacet\n"
    s += "endsolid pfc\n"
    return s[: len(s) // 2] if cut else s


TRIS = [tuple(TV[i] for i in f) for f in TF]
# Two tetrahedra glued at vertex 0 (a non-manifold vertex, closed surfaces).
BOW_V = TV + [(-1, 0, 0), (0, -1, 0), (0, 0, -1)]
BOW_F = TF + [(0, 4, 5), (0, 6, 4), (0, 5, 6), (4, 6, 5)]
# Three triangles on one edge (0, 1).
FIN_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)]
FIN_F = [(0, 1, 2), (1, 0, 3), (0, 1, 4)]
# The five-vertex Moebius band: triangles {i, i+1, i+2} mod 5.
MOB_V = [(1, 0, 0), (0.3, 0.95, 0.2), (-0.8, 0.6, -0.2), (-0.8, -0.6, 0.2), (0.3, -0.95, -0.2)]
MOB_F = [(i, (i + 1) % 5, (i + 2) % 5) for i in range(5)]
TWO_V = TV + [(x + 3, y, z) for (x, y, z) in TV]
TWO_F = TF + [(a + 4, b + 4, c + 4) for (a, b, c) in TF]

files = {
    # OFF
    "bad-empty.off": "",
    # A carriage return glued "OFF" to "BINARY" (fuzzing: OpenMesh then read counts out of the text).
    "bad-off-keyword-cr-binary.off": "OFF\rBINARY",
    "bad-whitespace-only.off": " \n\t\n",
    "bad-header-only.off": "OFF\n",
    "bad-truncated-vertices.off": off(TV[:2], [], counts=(4, 4)),
    "bad-truncated-faces.off": off(TV, TF[:2], counts=(4, 4)),
    "bad-truncated-mid-line.off": off(TV, TF)[:-4],
    "bad-counts-not-numbers.off": "OFF\nfour four zero\n0 0 0\n",
    "bad-negative-counts.off": "OFF\n-4 -4 0\n0 0 0\n",
    "bad-huge-counts.off": "OFF\n2000000000 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    "bad-more-vertices-declared.off": off(TV, TF, counts=(40, 4)),
    "bad-index-out-of-range.off": off(TV, TF[:3] + [(1, 2, 9)]),
    "bad-negative-index.off": off(TV, TF[:3] + [(1, 2, -1)]),
    "bad-nan-coordinate.off": off(TV[:3] + [("nan", 0, 1)], TF),
    "bad-inf-coordinate.off": off(TV[:3] + [("inf", 0, 1)], TF),
    "bad-huge-coordinate.off": off(TV[:3] + [("1e999", 0, 1)], TF),
    "bad-vertices-only.off": off(TV, []),
    "bad-all-faces-degenerate.off": off(TV, [(0, 0, 1), (1, 2, 2), (3, 3, 3)]),
    "bad-faces-too-short.off": "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n1 3\n",
    "bad-nonmanifold-edge.off": off(FIN_V, FIN_F),
    "bad-nonmanifold-vertex.off": off(BOW_V, BOW_F),
    "bad-moebius.off": off(MOB_V, MOB_F),
    "bad-binary-garbage.off": "OFF\n4 4 0\n\x01\x02\x03\xff\xfe garbage \x00\x00\n",
    "bad-no-header.off": "4 4 0\n0 0 0\n1 0 0\n",
    "edge-single-triangle.off": off(TV[:3], [(0, 1, 2)]),
    "edge-duplicate-faces.off": off(TV, TF + [TF[1], (TF[2][1], TF[2][2], TF[2][0])]),
    "edge-zero-area-face.off": off([(0, 0, 0), (1, 0, 0), (2, 0, 0), (1, 1, 0)],
                                   [(0, 1, 3), (1, 2, 3), (0, 2, 1)]),
    "edge-two-components.off": off(TWO_V, TWO_F),
    "edge-isolated-vertex.off": off(TV + [(5, 5, 5)], TF),
    "edge-inconsistent-winding.off": off(TV, [TF[0], tuple(reversed(TF[1])), TF[2], TF[3]]),
    "edge-comments-and-quads.off": "OFF\n# a cube\n8 6 0\n" + "".join(
        "%d %d %d\n" % (x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)) +
        "4 0 1 3 2\n4 4 6 7 5\n4 0 4 5 1\n4 2 3 7 6\n4 0 2 6 4\n4 1 5 7 3\n",
    "edge-tetra-too-small-for-r.off": off(TV, TF),
    # OBJ
    "bad-obj-index-out-of-range.obj": obj(TV, TF[:3] + [(2, 3, 9)]),
    "bad-obj-zero-index.obj": obj(TV, [(0, 1, 2)]),
    "bad-obj-garbage.obj": "this is not\na mesh\n\x00\x01\x02\n",
    "bad-obj-vertices-only.obj": obj(TV, []),
    "bad-obj-nan.obj": obj(TV[:3] + [("nan", "nan", "nan")], [tuple(i + 1 for i in f) for f in TF]),
    "bad-obj-truncated.obj": obj(TV, [tuple(i + 1 for i in f) for f in TF])[:-4],
    "edge-obj-relative-indices.obj": obj(TV, [(-4, -2, -3), (-4, -3, -1), (-4, -1, -2), (-3, -2, -1)]),
    "edge-obj-texcoords-normals.obj": obj(TV, []) + "vt 0 0\nvn 0 0 1\n" + "".join(
        "f %d/1/1 %d/1/1 %d/1/1\n" % tuple(i + 1 for i in f) for f in TF),
    # PLY
    "bad-ply-truncated-header.ply": "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n",
    "bad-ply-no-end-header.ply": ply_ascii(TV, TF).replace("end_header\n", ""),
    "bad-ply-truncated-ascii.ply": ply_ascii(TV, TF)[:-20],
    "bad-ply-wrong-vertex-count.ply": ply_ascii(TV, TF, counts=(10, 4)),
    "bad-ply-wrong-face-count.ply": ply_ascii(TV, TF, counts=(4, 9)),
    "bad-ply-index-out-of-range.ply": ply_ascii(TV, TF[:3] + [(1, 2, 7)]),
    "bad-ply-unknown-format.ply": ply_ascii(TV, TF).replace("format ascii", "format zipped"),
    "bad-ply-nan.ply": ply_ascii(TV[:3] + [(0, "nan", 1)], TF),
    "bad-ply-nan-field.ply": ply_ascii(TV, TF, props="property float gauss_curv\n",
                                       vals=[0, 1, "nan", 2]),
    "bad-ply-huge-count.ply": ply_ascii(TV, TF, counts=(4000000000, 4)),
    "bad-ply-not-ply.ply": "solid nonsense\n",
    # Found by pfc-fuzz-mesh: a property line before any element crashed OpenMesh.
    "bad-ply-property-before-element.ply": ply_ascii(TV, TF).replace("element vertex 4\n", "", 1),
    "edge-ply-ascii.ply": ply_ascii(TV, TF),
    "edge-ply-field.ply": ply_ascii(TV, TF, props="property float gauss_curv\n", vals=[0, 1, 3, 2]),
    # STL
    "bad-stl-ascii-truncated.stl": stl_ascii(TRIS, cut=True),
    "bad-stl-ascii-empty-solid.stl": "solid pfc\nendsolid pfc\n",
    "edge-stl-ascii.stl": stl_ascii(TRIS),
}
bfiles = {
    "bad-ply-truncated-binary.ply": ply_binary(TV, TF)[:-10],
    "bad-ply-binary-index-out-of-range.ply": ply_binary(TV, TF[:3] + [(1, 2, 1000000)]),
    "bad-ply-binary-huge-list.ply": ply_binary(TV, TF, counts=(4, 4))[:-(13 * 4)]
        + struct.pack("<B", 255) + struct.pack("<3i", 0, 1, 2),
    "bad-ply-binary-nan.ply": ply_binary(TV[:3] + [(float("nan"), 0, 1)], TF),
    "bad-stl-truncated-binary.stl": stl_binary(TRIS, count=10)[:-60],
    "bad-stl-binary-nan.stl": stl_binary(TRIS[:3] + [((float("inf"), 0, 0), (1, 0, 0), (0, 1, 0))]),
    "edge-stl-binary.stl": stl_binary(TRIS),
    "bad-stl-zero-triangles.stl": stl_binary([]),
    "edge-ply-binary.ply": ply_binary(TV, TF),
}
for name in os.listdir(HERE):
    os.remove(os.path.join(HERE, name))
for name, text in files.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(text.encode("latin-1"))
for name, data in bfiles.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
print(len(files) + len(bfiles), "files in", HERE)
