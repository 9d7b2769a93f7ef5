#!/usr/bin/env python3
"""An independent renderer for the pcd source's tests: numpy ray casting (Moller-Trumbore on
an ASCII PLY mesh read here; the table an analytic plane), not sortcell's rasteriser. Renders a
mesh standing on a table, seen by a Kinect v1-like pinhole camera with Gaussian depth noise,
and writes the files of DESIGN.md by hand (no PCL): scene.pcd (binary, organised, x y z rgb
with rgb a packed float and alpha 0, NaN where no ray hits), camera.yaml (nested 4x4),
truth.xml, and hits.txt (pixels that hit anything, pixels that hit the mesh).

usage: raycast_scene.py MESH.ply OUT_DIR
exit 77 when numpy is missing (the test is skipped then).
"""
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(77)

W, H, F = 640, 480, 525.0
CX, CY = 319.5, 239.5


def look_at(eye, target):
    """T_robot_camera of a camera at eye looking at target: x right, y down, z forward."""
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, y, z, eye
    return t


def read_ascii_ply(path):
    """Vertices, per-vertex colours (0..1, red where the file has none) and triangles."""
    with open(path) as f:
        if f.readline().strip() != "ply" or f.readline().split()[:2] != ["format", "ascii"]:
            sys.exit(path + ": expected an ASCII PLY file")
        counts, props, element = {}, [], None
        for line in f:
            words = line.split()
            if words[:1] == ["element"]:
                element, counts[words[1]] = words[1], int(words[2])
            elif words[:1] == ["property"] and element == "vertex":
                props.append(words[-1])
            elif words[:1] == ["end_header"]:
                break
        rows = [f.readline().split() for _ in range(counts.get("vertex", 0))]
        values = np.array(rows, dtype=float).reshape(-1, len(props))
        faces = [f.readline().split() for _ in range(counts.get("face", 0))]
    if not faces or any(face[0] != "3" for face in faces):
        sys.exit(path + ": expected a triangle mesh")
    column = {name: i for i, name in enumerate(props)}
    vertices = values[:, [column["x"], column["y"], column["z"]]]
    if all(c in column for c in ("red", "green", "blue")):
        colours = values[:, [column["red"], column["green"], column["blue"]]] / 255.0
    else:
        colours = np.tile([0.8, 0.1, 0.1], (len(vertices), 1))
    return vertices, colours, np.array([face[1:4] for face in faces], dtype=int)


def main(mesh_file, out):
    vertices, colours, triangles = read_ascii_ply(mesh_file)
    lo, hi = vertices.min(0), vertices.max(0)
    position = np.array([0.55, 0.05, 0.0])
    vertices = vertices + position - np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    pose = look_at(np.array([1.2, -0.1, 0.7]), np.array([0.55, 0.0, 0.0]))
    u, v = np.meshgrid(np.arange(W), np.arange(H))
    directions = np.stack([(u - CX) / F, (v - CY) / F, np.ones_like(u, dtype=float)], -1)
    directions = directions.reshape(-1, 3) @ pose[:3, :3].T  # robot frame, camera z = 1
    eye = pose[:3, 3]

    # The table: the plane z = 0 over x in [0.15, 0.95], y in [-0.6, 0.6].
    t = -eye[2] / directions[:, 2]
    at = eye + t[:, None] * directions
    t[(t <= 0) | (at[:, 0] < 0.15) | (at[:, 0] > 0.95) | (np.abs(at[:, 1]) > 0.6)] = np.inf
    rgb = np.tile([0.6, 0.6, 0.6], (W * H, 1))
    on_mesh = np.zeros(W * H, bool)

    # The mesh, ray by ray against every triangle (Moller-Trumbore), only for the pixels
    # inside its projected bounding box.
    lo, hi = vertices.min(0), vertices.max(0)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    in_camera = (corners - eye) @ pose[:3, :3]
    pu, pv = F * in_camera[:, 0] / in_camera[:, 2] + CX, F * in_camera[:, 1] / in_camera[:, 2] + CY
    box = ((u >= pu.min() - 1) & (u <= pu.max() + 1) & (v >= pv.min() - 1) & (v <= pv.max() + 1))
    candidates = np.flatnonzero(box.reshape(-1))
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    for chunk in np.array_split(candidates, max(1, len(candidates) // 256)):
        d = directions[chunk][:, None, :]
        p = np.cross(d, e2[None])
        det = np.einsum("rtk,tk->rt", p, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = eye - a
            w1 = np.einsum("rtk,tk->rt", p, s) * inv
            q = np.cross(s, e1)
            w2 = np.einsum("rk,tk->rt", directions[chunk], q) * inv
            hit_t = np.einsum("tk,tk->t", e2, q)[None] * inv
        ok = (np.abs(det) > 1e-12) & (w1 >= 0) & (w2 >= 0) & (w1 + w2 <= 1) & (hit_t > 0)
        hit_t = np.where(ok, hit_t, np.inf)
        best = np.argmin(hit_t, axis=1)
        rows = np.arange(len(chunk))
        nearest = hit_t[rows, best]
        closer = nearest < t[chunk]
        idx, tri = chunk[closer], triangles[best[closer]]
        t[idx] = nearest[closer]
        x1, x2 = w1[rows, best][closer, None], w2[rows, best][closer, None]
        rgb[idx] = (1 - x1 - x2) * colours[tri[:, 0]] + x1 * colours[tri[:, 1]] + x2 * colours[tri[:, 2]]
        on_mesh[idx] = True
    found = np.isfinite(t)

    # Camera-frame points: with camera z = 1 the ray parameter is the depth; 1 mm of
    # Gaussian depth noise along each ray.
    depth = t + np.random.default_rng(3).normal(0.0, 0.001, t.shape)
    camera = np.stack([(u.reshape(-1) - CX) / F * depth, (v.reshape(-1) - CY) / F * depth,
                       depth], -1)
    camera[~found] = np.nan
    rgb8 = np.clip(np.round(rgb * 255), 0, 255).astype(np.uint32)
    packed = ((rgb8[:, 0] << 16) | (rgb8[:, 1] << 8) | rgb8[:, 2]).view(np.float32)
    body = np.hstack([camera.astype(np.float32), packed[:, None]])

    with open(out + "/scene.pcd", "wb") as f:
        f.write(("# .PCD v0.7 - numpy ray casting\nVERSION 0.7\nFIELDS x y z rgb\n"
                 "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH %d\nHEIGHT %d\n"
                 "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA binary\n" % (W, H, W * H)).encode())
        f.write(body.astype("<f4").tobytes())
    rows = "\n".join("  - [" + ", ".join("%.9g" % x for x in r) + "]" for r in pose)
    with open(out + "/camera.yaml", "w") as f:
        f.write("width: %d\nheight: %d\nfx: %g\nfy: %g\ncx: %g\ncy: %g\nT_robot_camera:\n%s\n"
                % (W, H, F, F, CX, CY, rows))
    centre, size = (lo + hi) / 2, hi - lo
    with open(out + "/truth.xml", "w") as f:
        f.write('<?xml version="1.0"?>\n<semantic_map frame="robot" stamp="0">\n'
                '  <object id="1" category="fruit" name="apple" colour="red" x="%.6f" y="%.6f" '
                'z="%.6f" qx="0" qy="0" qz="0" qw="1" length="%.6f" width="%.6f" height="%.6f"/>\n'
                "</semantic_map>\n" % (*centre, *size))
    with open(out + "/hits.txt", "w") as f:
        f.write("%d %d\n" % (int(found.sum()), int(on_mesh.sum())))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
