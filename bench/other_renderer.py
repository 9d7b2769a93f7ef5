#!/usr/bin/python3
"""Fruit scenes from a second renderer, written independently of sortcell's own
(core/render): a z-buffer rasteriser in numpy over the shared YCB meshes, read here from
their ASCII PLY and full-size texture maps; light in linear space with a specular lobe and
cast shadows (a shadow map), then sRGB; and an active-stereo depth camera in place of the
Kinect v1 model:
noise in disparity that is correlated over neighbouring pixels, no depth where the second
imager cannot see the point, foreground depth bleeding over edges. Nothing here is
sortcell code or tuned to it; the point is to measure the recogniser on frames it was not
built beside (docs/recognition.md, "Other renderers").

Each scene folder holds scene.pcd (binary, organised, x y z rgb in the camera's optical
frame, NaN where there is no depth), camera.yaml and truth.xml in the formats of
DESIGN.md, so `sortcell eval --truth SET` scores them.

usage: other_renderer.py --set apart|touching --seed S [--count N] --out DIR [--no-noise]
                         [--sharp-edges]
  apart: 7 upright fruit apart (like sortcell's D); touching: 8-12 fruit in groups of
  2-4 that touch, tilted up to 25 deg, sized 0.9-1.1, with 2-3 boxes and cans.
Needs numpy and PIL (exit 77 without them), and scipy for the touching set; the system's
python3 has them (python3-numpy, python3-pil, python3-scipy).
"""
import argparse
import math
import os
import sys

try:
    import numpy as np
    from PIL import Image
except ImportError:  # python3-numpy, python3-pil
    sys.exit(77)

from rotation import quaternion  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data",
                    "ycb_fruit")
# Mesh folder -> name, colour and model id in the truth (sortcell's model ids, so that
# rotation errors are reported; the scoring compares names and colours).
FRUIT = {
    "011_banana": ("banana", "yellow", "011_banana"),
    "012_strawberry": ("strawberry", "red", "012_strawberry"),
    "013_apple": ("apple", "red", "013_apple"),
    "013_apple/green": ("apple", "green", "013_apple_green"),
    "014_lemon": ("lemon", "yellow", "014_lemon"),
    "015_peach": ("peach", "orange", "015_peach"),
    "016_pear": ("pear", "green", "016_pear"),
    "017_orange": ("orange", "orange", "017_orange"),
    "018_plum": ("plum", "purple", "018_plum"),
}

# A depth camera of the RealSense D400 kind, not at the default cell's camera pose.
WIDTH, HEIGHT, FX, FY, CX, CY = 640, 480, 615.0, 615.0, 322.4, 238.1
EYE, TARGET = np.array([1.22, 0.08, 0.82]), np.array([0.55, 0.02, 0.0])
BASELINE, DEPTH_FOCAL = 0.05, 425.0  # stereo pair: metres, pixels
DISPARITY_SIGMA = 0.08               # pixels, half correlated over about 8 pixels
LIGHT = np.array([-0.4, -0.5, 1.0]) / np.linalg.norm([-0.4, -0.5, 1.0])
AMBIENT, DIFFUSE, SPECULAR, SHININESS = 0.30, 0.75, 0.20, 30.0


def look_at(eye, target):
    """T_robot_camera of a camera at eye looking at target: x right, y down, z forward."""
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, np.cross(z, x), z, eye
    return t


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


class Mesh:
    """A triangle mesh with per-vertex normals and, when it has a texture, (s, t)."""

    def __init__(self, vertices, faces, normals, uv=None, texture=None, colours=None):
        self.vertices, self.faces, self.normals = vertices, faces, normals
        self.uv, self.texture, self.colours = uv, texture, colours
        if texture is not None:
            self.colours = self.sample(uv)
            span = np.ptp(uv[faces], axis=1).max(axis=1)
            self.seam = span > 0.05  # faces whose (s, t) jump across the atlas

    def sample(self, uv):
        h, w, _ = self.texture.shape
        col = np.clip(uv[:, 0], 0, 1) * (w - 1)
        row = (1 - np.clip(uv[:, 1], 0, 1)) * (h - 1)
        return self.texture[row.round().astype(int), col.round().astype(int)]

    def albedo(self, face, bary):
        """Linear albedo at hits given by face index and barycentric (u, v)."""
        w = np.stack([1 - bary[:, 0] - bary[:, 1], bary[:, 0], bary[:, 1]], axis=1)
        corners = self.faces[face]
        colour = (self.colours[corners] * w[:, :, None]).sum(axis=1)
        if self.texture is not None:
            inside = ~self.seam[face]
            uv = (self.uv[corners[inside]] * w[inside, :, None]).sum(axis=1)
            colour[inside] = self.sample(uv)
        return colour

    def normal(self, face, bary):
        w = np.stack([1 - bary[:, 0] - bary[:, 1], bary[:, 0], bary[:, 1]], axis=1)
        n = (self.normals[self.faces[face]] * w[:, :, None]).sum(axis=1)
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    def moved(self, T):
        m = Mesh.__new__(Mesh)
        m.__dict__.update(self.__dict__)
        m.vertices = self.vertices @ T[:3, :3].T + T[:3, 3]
        m.normals = self.normals @ T[:3, :3].T
        return m


def read_ply(path):
    with open(path) as f:
        props, counts, element = [], {}, None
        for line in f:
            w = line.split()
            if w[:1] == ["element"]:
                element, counts[w[1]] = w[1], int(w[2])
            elif w[:1] == ["property"] and element == "vertex":
                props.append(w[-1])
            elif w[:1] == ["end_header"]:
                break
        values = np.loadtxt(f, max_rows=counts["vertex"])
        faces = np.loadtxt(f, max_rows=counts["face"], dtype=np.int64)[:, 1:4]
    col = {p: i for i, p in enumerate(props)}
    pick = lambda *names: values[:, [col[n] for n in names]]
    return pick("x", "y", "z"), faces, pick("nx", "ny", "nz"), pick("s", "t")


def load_fruit(key, rng):
    folder = key.split("/")[0]
    vertices, faces, normals, uv = read_ply(os.path.join(DATA, folder, "nontextured.ply"))
    texture_path = os.path.join(DATA, folder, "texture_map.png")
    if os.path.exists(texture_path):
        texture = srgb_to_linear(np.asarray(Image.open(texture_path).convert("RGB")) / 255.0)
        if key.endswith("/green"):
            # A green apple of its own: the red apple's shading kept, its hue made green.
            luminance = texture @ np.array([0.2126, 0.7152, 0.0722])
            texture = np.clip(luminance[..., None] / luminance.mean() *
                              np.array([0.16, 0.36, 0.05]), 0, 1)
        return Mesh(vertices, faces, normals, uv, texture)
    # The strawberry's scan has no texture: red, with yellow seeds at random vertices.
    colours = np.tile(srgb_to_linear(np.array([0.80, 0.10, 0.13])), (len(vertices), 1))
    seeds = rng.random(len(vertices)) < 0.06
    colours[seeds] = srgb_to_linear(np.array([0.85, 0.72, 0.30]))
    return Mesh(vertices, faces, normals, colours=colours)


def grid_box(size, colour, cell=0.01):
    """A box standing on z = 0, centred on the origin, its faces cut into cells (so every
    triangle stays small on screen)."""
    vertices, faces = [], []
    for axis in range(3):
        for side in (0.0, 1.0):
            a, b = [k for k in range(3) if k != axis]
            na, nb = max(1, int(size[a] / cell)), max(1, int(size[b] / cell))
            s, t = np.meshgrid(np.linspace(0, 1, na + 1), np.linspace(0, 1, nb + 1), indexing="ij")
            p = np.zeros((na + 1, nb + 1, 3))
            p[..., axis], p[..., a], p[..., b] = side, s, t
            base = sum(len(v) for v in vertices)
            vertices.append(p.reshape(-1, 3))
            i = np.arange(na)[:, None] * (nb + 1) + np.arange(nb)[None, :]
            i = i.reshape(-1) + base
            faces += [np.stack([i, i + nb + 1, i + 1], 1), np.stack([i + 1, i + nb + 1, i + nb + 2], 1)]
    v = (np.concatenate(vertices) - [0.5, 0.5, 0.0]) * size
    return solid(v, np.concatenate(faces), colour)


def cylinder(radius, height, colour, sides=48, rings=8):
    """A can standing on z = 0, centred on the origin, capped."""
    a = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], 1)
    levels = np.linspace(0, height, rings + 1)
    side = np.concatenate([np.c_[ring, np.full(sides, z)] for z in levels])
    centres = np.array([[0, 0, 0.0], [0, 0, height]])
    v = np.concatenate([side, centres])
    faces = []
    for r in range(rings):
        i = r * sides + np.arange(sides)
        j = r * sides + (np.arange(sides) + 1) % sides
        faces += [np.stack([i, j, i + sides], 1), np.stack([j, j + sides, i + sides], 1)]
    i, j = np.arange(sides), (np.arange(sides) + 1) % sides
    faces += [np.stack([np.full(sides, len(side)), j, i], 1),
              np.stack([np.full(sides, len(side) + 1), rings * sides + i, rings * sides + j], 1)]
    return solid(v, np.concatenate(faces), colour)


def solid(vertices, faces, colour):
    """A plain-coloured mesh with face normals (flat shading: its vertices are not shared
    across edges in the normal)."""
    tri = vertices[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    flat = np.arange(3 * len(faces)).reshape(-1, 3)
    return Mesh(tri.reshape(-1, 3), flat, np.repeat(n, 3, axis=0),
                colours=np.tile(srgb_to_linear(np.array(colour)), (3 * len(faces), 1)))


def placed_at(mesh, xy, yaw):
    T = np.eye(4)
    T[:3, :3] = rot_z(yaw)
    T[:2, 3] = xy
    return mesh.moved(T)


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rot_axis(axis, a):
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


class Placed:
    """A fruit in the scene: its mesh key, scale and pose (model frame -> robot frame)."""

    def __init__(self, key, base, scale, R):
        self.key, self.scale, self.R = key, scale, R
        local = base.vertices * scale @ R.T
        self.t = np.array([0.0, 0.0, -local[:, 2].min()])  # resting on the table
        self.base = base
        self.local = local

    def pose(self):
        T = np.eye(4)
        T[:3, :3] = self.R * self.scale
        T[:3, 3] = self.t
        return T

    def mesh(self):
        return self.base.moved(self.pose())

    def radius(self):
        return np.linalg.norm(self.local[:, :2] - self.local[:, :2].mean(axis=0), axis=1).max()

    def truth(self, i, visible):
        name, colour, model = FRUIT[self.key]
        lo, hi = self.base.vertices.min(axis=0), self.base.vertices.max(axis=0)
        centre = self.R @ ((lo + hi) / 2 * self.scale) + self.t
        size = (hi - lo) * self.scale
        q = quaternion(self.R)
        return (f'  <object id="{i}" category="fruit" name="{name}" colour="{colour}" '
                f'x="{centre[0]:.6f}" y="{centre[1]:.6f}" z="{centre[2]:.6f}" '
                f'qx="{q[0]:.6f}" qy="{q[1]:.6f}" qz="{q[2]:.6f}" qw="{q[3]:.6f}" '
                f'length="{size[0]:.6f}" width="{size[1]:.6f}" height="{size[2]:.6f}" '
                f'confidence="1" model="{model}" visible="{visible:.3f}"/>')


def layout(kind, rng, meshes):
    """The fruit (Placed) and the distractor meshes of one scene."""
    keys = sorted(FRUIT)
    fruit = []
    if kind == "apart":
        while len(fruit) < 7:
            key = keys[rng.integers(len(keys))]
            f = Placed(key, meshes[key], 1.0, rot_z(rng.uniform(0, 2 * np.pi)))
            for _ in range(200):
                f.t[:2] = rng.uniform([0.33, -0.36], [0.77, 0.36])
                if all(np.linalg.norm(f.t[:2] - g.t[:2]) > f.radius() + g.radius() + 0.02
                       for g in fruit):
                    fruit.append(f)
                    break
        return fruit, []
    # touching: groups of 2-4, each fruit slid towards one placed before until they touch
    total, centres = int(rng.integers(8, 13)), []
    while len(fruit) < total:
        for _ in range(500):
            c = rng.uniform([0.38, -0.32], [0.72, 0.32])
            if all(np.linalg.norm(c - d) > 0.22 for d in centres):
                break
        centres.append(c)
        group = []
        for _ in range(min(int(rng.integers(2, 5)), total - len(fruit))):
            key = keys[rng.integers(len(keys))]
            tilt = rng.uniform(0, math.radians(10 if key == "011_banana" else 25))
            a = rng.uniform(0, 2 * np.pi)
            R = rot_axis(np.array([math.cos(a), math.sin(a), 0.0]), tilt) @ rot_z(
                rng.uniform(0, 2 * np.pi))
            f = Placed(key, meshes[key], rng.uniform(0.9, 1.1), R)
            f.t[:2] = c
            if group:
                from scipy.spatial import cKDTree  # python3-scipy, for this set only
                tree = cKDTree(np.concatenate([g.mesh().vertices for g in group]))
                anchor = group[rng.integers(len(group))].t[:2]
                b = rng.uniform(0, 2 * np.pi)
                direction = np.array([math.cos(b), math.sin(b)])
                near, far = 0.0, 0.25
                for _ in range(14):  # bisect the distance at which they just touch
                    f.t[:2] = anchor + direction * (near + far) / 2
                    if tree.query(f.mesh().vertices)[0].min() < 0.0015:
                        near = (near + far) / 2
                    else:
                        far = (near + far) / 2
                f.t[:2] = anchor + direction * far
            group.append(f)
        fruit += group
    distractors, spots = [], []
    colours = [(0.75, 0.12, 0.10), (0.85, 0.75, 0.15), (0.20, 0.55, 0.20), (0.25, 0.30, 0.70),
               (0.55, 0.40, 0.25)]
    for _ in range(int(rng.integers(2, 4))):
        colour = colours[rng.integers(len(colours))]
        for _ in range(500):
            xy = rng.uniform([0.33, -0.38], [0.77, 0.38])
            if all(np.linalg.norm(xy - f.t[:2]) > f.radius() + 0.08 for f in fruit) and all(
                    np.linalg.norm(xy - d) > 0.14 for d in spots):
                break
        spots.append(xy)
        if rng.random() < 0.5:
            m = grid_box(rng.uniform([0.06, 0.04, 0.03], [0.12, 0.08, 0.10]), colour)
        else:
            m = cylinder(rng.uniform(0.025, 0.04), rng.uniform(0.05, 0.13), colour)
        distractors.append(placed_at(m, xy, rng.uniform(0, np.pi)))
    return fruit, distractors


def table_and_floor():
    """The table (its top at z = 0, a little larger than the cell's table) and a floor."""
    top = placed_at(grid_box(np.array([0.72, 1.02, 0.03]), (0.60, 0.56, 0.50)), [0.55, 0.0], 0)
    top.vertices[:, 2] -= 0.03
    floor = placed_at(grid_box(np.array([4.0, 4.0, 0.01]), (0.30, 0.30, 0.32), cell=0.1),
                      [0.5, 0.0], 0)
    floor.vertices[:, 2] -= 0.74
    return [top, floor]


def rasterise(V, width, height, perspective=None):
    """Z-buffer of triangles V (T x 3 x 3: view-frame coordinates, z forward). With
    perspective = (fx, fy, cx, cy) pixel (u, v) is the ray through ((u - cx) / fx,
    (v - cy) / fy, 1); without, x and y are already pixels (an orthographic view).
    Returns depth (H x W, inf where empty), the triangle index (-1) and perspective-correct
    barycentric weights (H x W x 3)."""
    z = V[..., 2]
    if perspective:
        fx, fy, cx, cy = perspective
        keep = (z > 0.05).all(axis=1)
        u = np.where(keep[:, None], fx * V[..., 0] / np.maximum(z, 1e-9) + cx, -1e9)
        v = np.where(keep[:, None], fy * V[..., 1] / np.maximum(z, 1e-9) + cy, -1e9)
    else:
        u, v = V[..., 0], V[..., 1]
    lo_u, hi_u = np.ceil(u.min(1)), np.floor(u.max(1))
    lo_v, hi_v = np.ceil(v.min(1)), np.floor(v.max(1))
    on = (hi_u >= 0) & (lo_u < width) & (hi_v >= 0) & (lo_v < height) & (hi_u >= lo_u) & (
        hi_v >= lo_v)
    extent = np.maximum(hi_u - lo_u, hi_v - lo_v) + 1
    pix, depth, tri, bary = [], [], [], []
    previous = 0
    for k in (1, 2, 4, 8, 16, 32, 64, 128):
        idx = np.nonzero(on & (extent > previous) & (extent <= k))[0]
        previous = k
        for chunk in np.array_split(idx, max(1, len(idx) * k * k // 4_000_000 + 1)):
            if not len(chunk):
                continue
            du, dv = np.meshgrid(np.arange(k), np.arange(k))
            pu = lo_u[chunk, None] + du.reshape(1, -1)
            pv = lo_v[chunk, None] + dv.reshape(1, -1)
            tu, tv = u[chunk], v[chunk]
            # Edge functions: barycentric weights of each candidate pixel centre.
            area = (tu[:, 1] - tu[:, 0]) * (tv[:, 2] - tv[:, 0]) - (tu[:, 2] - tu[:, 0]) * (
                tv[:, 1] - tv[:, 0])
            ok_area = np.abs(area) > 1e-12
            safe = np.where(ok_area, area, 1.0)[:, None]
            w1 = ((pu - tu[:, [0]]) * (tv[:, [2]] - tv[:, [0]]) - (tu[:, [2]] - tu[:, [0]]) *
                  (pv - tv[:, [0]])) / safe
            w2 = ((tu[:, [1]] - tu[:, [0]]) * (pv - tv[:, [0]]) - (pu - tu[:, [0]]) *
                  (tv[:, [1]] - tv[:, [0]])) / safe
            w0 = 1 - w1 - w2
            inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0) & ok_area[:, None] & (pu >= 0) & (
                pu < width) & (pv >= 0) & (pv < height) & (du.reshape(1, -1) <= hi_u[chunk, None] -
                                                            lo_u[chunk, None]) & (
                dv.reshape(1, -1) <= hi_v[chunk, None] - lo_v[chunk, None])
            r, c = np.nonzero(inside)
            w = np.stack([w0[r, c], w1[r, c], w2[r, c]], 1)
            zt = z[chunk[r]]
            if perspective:
                w = w / zt
                d = 1 / w.sum(1)
                w = w * d[:, None]
            else:
                d = (w * zt).sum(1)
            pix.append((pv[r, c] * width + pu[r, c]).astype(np.int64))
            depth.append(d)
            tri.append(chunk[r])
            bary.append(w)
    out_depth = np.full(width * height, np.inf)
    out_tri = np.full(width * height, -1)
    out_bary = np.zeros((width * height, 3))
    if pix:
        pix, depth = np.concatenate(pix), np.concatenate(depth)
        tri, bary = np.concatenate(tri), np.concatenate(bary)
        order = np.lexsort((depth, pix))
        first = order[np.r_[True, pix[order][1:] != pix[order][:-1]]]
        out_depth[pix[first]], out_tri[pix[first]], out_bary[pix[first]] = (
            depth[first], tri[first], bary[first])
    return (out_depth.reshape(height, width), out_tri.reshape(height, width),
            out_bary.reshape(height, width, 3))


def to_view(meshes, T):
    """All triangles in the frame T (view -> robot), and each one's mesh and face."""
    V = np.concatenate([m.vertices[m.faces] for m in meshes])
    Tinv = np.linalg.inv(T)
    V = V @ Tinv[:3, :3].T + Tinv[:3, 3]
    owner = np.concatenate([np.full(len(m.faces), i) for i, m in enumerate(meshes)])
    face = np.concatenate([np.arange(len(m.faces)) for m in meshes])
    return V, owner, face


def light_frame():
    """An orthographic view from the light: 1 mm pixels over the table, z towards it."""
    z = -LIGHT
    x = np.cross(z, [0, 1.0, 0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, np.cross(z, x), z
    T[:3, 3] = np.array([0.55, 0.0, 0.0]) - 2.0 * z
    return T


def render(meshes, T, rng, noise, bleed, shadow_casters):
    """Colour (0..1 sRGB, H x W x 3), camera-frame points (H x W x 3, NaN: no depth) and
    the mesh index seen at each pixel (-1: none)."""
    intrinsics = (FX, FY, CX, CY)
    V, owner, face = to_view(meshes, T)
    z, tri, bary = rasterise(V, WIDTH, HEIGHT, intrinsics)
    z, tri, bary = z.reshape(-1), tri.reshape(-1), bary.reshape(-1, 3)
    ok = np.isfinite(z)
    u, v = np.meshgrid(np.arange(WIDTH), np.arange(HEIGHT))
    rays = np.stack([(u - CX) / FX, (v - CY) / FY, np.ones(u.shape)], -1).reshape(-1, 3)
    cam = rays * np.where(ok, z, 0)[:, None]
    points = cam @ T[:3, :3].T + T[:3, 3]
    seen = np.where(ok, owner[np.maximum(tri, 0)], -1)

    albedo, normal = np.zeros((len(z), 3)), np.zeros((len(z), 3))
    for i, m in enumerate(meshes):
        sel = seen == i
        if sel.any():
            albedo[sel] = m.albedo(face[tri[sel]], bary[sel][:, 1:])
            normal[sel] = m.normal(face[tri[sel]], bary[sel][:, 1:])
    view = -(rays @ T[:3, :3].T)
    view /= np.linalg.norm(view, axis=1, keepdims=True)
    normal = np.where((normal * view).sum(1, keepdims=True) < 0, -normal, normal)

    # Cast shadows from a shadow map: 1 mm pixels seen from the light.
    L = light_frame()
    SV, _, _ = to_view(shadow_casters, L)
    size = 1600
    SV[..., :2] = SV[..., :2] * 1000 + size / 2
    shadow_depth, _, _ = rasterise(SV, size, size)
    lp = points @ np.linalg.inv(L)[:3, :3].T + np.linalg.inv(L)[:3, 3]
    su = np.clip(np.round(lp[:, 0] * 1000 + size / 2).astype(int), 0, size - 1)
    sv = np.clip(np.round(lp[:, 1] * 1000 + size / 2).astype(int), 0, size - 1)
    lit = lp[:, 2] <= shadow_depth[sv, su] + 0.003

    n_dot_l = np.clip(normal @ LIGHT, 0, None) * lit
    half = (view + LIGHT) / np.linalg.norm(view + LIGHT, axis=1, keepdims=True)
    spec = SPECULAR * np.clip((normal * half).sum(1), 0, None) ** SHININESS * lit
    linear = albedo * (AMBIENT + DIFFUSE * n_dot_l)[:, None] + spec[:, None]
    colour = linear_to_srgb(linear * np.array([1.03, 1.0, 0.97]))
    if noise:
        colour = colour + rng.normal(0, 2.5 / 255, colour.shape)

    depth = np.where(ok, z, np.nan)
    if noise:
        # No depth where the second imager cannot see the point.
        T2 = T.copy()
        T2[:3, 3] += T[:3, 0] * BASELINE
        V2, _, _ = to_view(meshes, T2)
        z2, _, _ = rasterise(V2, WIDTH, HEIGHT, intrinsics)
        p2 = points @ np.linalg.inv(T2)[:3, :3].T + np.linalg.inv(T2)[:3, 3]
        u2 = np.round(FX * p2[:, 0] / np.maximum(p2[:, 2], 1e-9) + CX).astype(int)
        v2 = np.round(FY * p2[:, 1] / np.maximum(p2[:, 2], 1e-9) + CY).astype(int)
        inside = (u2 >= 0) & (u2 < WIDTH) & (v2 >= 0) & (v2 < HEIGHT)
        hidden = ~inside | (p2[:, 2] > z2[np.clip(v2, 0, HEIGHT - 1),
                                           np.clip(u2, 0, WIDTH - 1)] + 0.004)
        depth[hidden] = np.nan
        # Disparity noise, half of it smooth over about 8 pixels (the matching window).
        coarse = rng.normal(0, 1, (HEIGHT // 8 + 1, WIDTH // 8 + 1))
        smooth = np.kron(coarse, np.ones((8, 8)))[:HEIGHT, :WIDTH].reshape(-1)
        disparity = DEPTH_FOCAL * BASELINE / depth
        disparity += DISPARITY_SIGMA * (0.7 * smooth + 0.7 * rng.normal(0, 1, len(depth)))
        disparity = np.round(disparity * 32) / 32  # 1/32-pixel steps
        depth = DEPTH_FOCAL * BASELINE / disparity
        # Foreground depth bleeds one or two pixels over an edge (a match window half on it).
        img = depth.reshape(HEIGHT, WIDTH)
        out = img.copy()
        for shift in (1, 2, -1, -2) if bleed else ():
            neighbour = np.roll(img, shift, axis=1)
            bleed = (neighbour < img - 0.02) & (rng.random(img.shape) < 0.5 / abs(shift))
            out[bleed] = neighbour[bleed]
        depth = out.reshape(-1)
        depth[rng.random(len(depth)) < 0.005] = np.nan
    cam = rays * depth[:, None]
    return colour.reshape(HEIGHT, WIDTH, 3), cam.reshape(HEIGHT, WIDTH, 3), seen


def write_pcd(path, points, colour):
    rgb8 = (np.clip(colour, 0, 1) * 255).round().astype(np.uint32)
    packed = (rgb8[..., 0] << 16) | (rgb8[..., 1] << 8) | rgb8[..., 2]
    data = np.zeros((HEIGHT, WIDTH), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                                            ("rgb", "<f4")])
    for i, k in enumerate("xyz"):
        data[k] = points[..., i]
    data["rgb"] = packed.view(np.float32)
    header = (f"# .PCD v0.7 - written by bench/other_renderer.py\nVERSION 0.7\n"
              f"FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
              f"WIDTH {WIDTH}\nHEIGHT {HEIGHT}\nVIEWPOINT 0 0 0 1 0 0 0\n"
              f"POINTS {WIDTH * HEIGHT}\nDATA binary\n")
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(data.tobytes())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", choices=["apart", "touching"], required=True)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--count", type=int, default=1)
    ap.add_argument("--out", required=True)
    ap.add_argument("--no-noise", action="store_true", help="ideal depth and colour")
    ap.add_argument("--sharp-edges", action="store_true",
                    help="no foreground depth bleeding over edges")
    a = ap.parse_args()
    class Meshes(dict):  # each fruit's mesh read when a scene first draws it
        def __missing__(self, key):
            self[key] = load_fruit(key, np.random.default_rng(0))
            return self[key]
    base = Meshes()
    T = look_at(EYE, TARGET)
    for seed in range(a.seed, a.seed + a.count):
        rng = np.random.default_rng(seed)
        fruit, distractors = layout(a.set, rng, base)
        fixed = table_and_floor()
        fruit_meshes = [f.mesh() for f in fruit]
        meshes = fixed + distractors + fruit_meshes
        colour, points, seen = render(meshes, T, rng, not a.no_noise, not a.sharp_edges,
                                      [fixed[0]] + distractors + fruit_meshes)
        first = len(fixed) + len(distractors)
        lines = []
        for i, (f, m) in enumerate(zip(fruit, fruit_meshes)):
            V, _, _ = to_view([m], T)
            alone = np.isfinite(rasterise(V, WIDTH, HEIGHT, (FX, FY, CX, CY))[0]).sum()
            lines.append(f.truth(i + 1, (seen == first + i).sum() / alone if alone else 0.0))
        for k, m in enumerate(distractors):
            lo, hi = m.vertices.min(axis=0), m.vertices.max(axis=0)
            c, size = (lo + hi) / 2, hi - lo
            lines.append(f'  <object id="{len(fruit) + k + 1}" category="distractor" name="unknown" '
                         f'x="{c[0]:.6f}" y="{c[1]:.6f}" z="{c[2]:.6f}" qx="0" qy="0" qz="0" qw="1" '
                         f'length="{size[0]:.6f}" width="{size[1]:.6f}" height="{size[2]:.6f}" '
                         'confidence="1"/>')
        d = os.path.join(a.out, f"scene_{seed}")
        os.makedirs(d, exist_ok=True)
        write_pcd(os.path.join(d, "scene.pcd"), points, colour)
        with open(os.path.join(d, "truth.xml"), "w") as f:
            f.write('<?xml version="1.0"?>\n<semantic_map frame="robot" stamp="0">\n' +
                    "\n".join(lines) + "\n</semantic_map>\n")
        with open(os.path.join(d, "camera.yaml"), "w") as f:
            f.write(f"width: {WIDTH}\nheight: {HEIGHT}\nfx: {FX}\nfy: {FY}\ncx: {CX}\ncy: {CY}\n"
                    "T_robot_camera: [" + ", ".join(f"{x:.9f}" for x in T.reshape(-1)) + "]\n")
        Image.fromarray((np.clip(colour, 0, 1) * 255).astype(np.uint8)).save(
            os.path.join(d, "scene.png"))
        print(d, len(fruit), "fruit", len(distractors), "distractors", file=sys.stderr)


if __name__ == "__main__":
    main()
