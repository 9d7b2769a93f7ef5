#!/usr/bin/python3
"""Open3D's global registration pipeline as a peer recogniser (bench/recognition).

The steps and parameters of Open3D's "Global registration" tutorial, scaled to tabletop
objects with a 5 mm voxel: voxel down-sampling, normals (radius 2 voxels), FPFH (radius
5 voxels), RANSAC on mutual feature matches (distance 1.5 voxels, edge-length 0.9 and
distance checkers, 100000 iterations / 0.999 confidence), point-to-plane ICP (1.5 voxels:
the tutorial's 0.4 voxel refines on full-resolution clouds; on the 5 mm voxels used here it
finds no correspondences).
With --work-area the scene is first moved into the robot frame and cropped to that box,
the crop sortcell's recognisers make to the cell's table. The dominant plane is then
removed (Open3D's segment_plane). Registration alone names no object: where several
models fit the same place (centres within --overlap), the best ICP fitness is kept. One model at a time, as
Open3D does it: each model of the library is registered to the scene once and reported
when the ICP fitness reaches --min-fitness.

  open3d_pipeline.py --models LIB --out-dir MAPS --tsv LIST.tsv
                     [--work-area XMIN YMIN ZMIN XMAX YMAX ZMAX] SCENE_DIR...

writes MAPS/<scene>.xml and appends "scene_dir map pipeline_ms process_ms cpu_ms" lines to the
TSV; process_ms is what a fresh process needs for that scene alone (import, models,
loading and the pipeline).
"""
import argparse
import os
import sys
import time

T_IMPORT = time.perf_counter()
import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402
import yaml  # noqa: E402

from rotation import quaternion  # noqa: E402

IMPORT_MS = (time.perf_counter() - T_IMPORT) * 1000.0


def read_camera(path):
    with open(path) as f:
        cam = yaml.safe_load(f)
    t = np.array(cam["T_robot_camera"], dtype=float).reshape(4, 4)
    return t


def load_models(lib):
    models = []
    for d in sorted(os.listdir(lib)):
        meta_path = os.path.join(lib, d, "model.yaml")
        if not os.path.isfile(meta_path):
            continue
        with open(meta_path) as f:
            meta = yaml.safe_load(f)
        cloud = o3d.io.read_point_cloud(os.path.join(lib, d, "cloud.pcd"))
        size = meta.get("size", {})
        meta["extents"] = [size.get("length", 0), size.get("width", 0), size.get("height", 0)]
        meta["box_centre"] = meta.get("box_centre", [0, 0, 0])
        models.append((meta, cloud))
    if not models:
        sys.exit(f"open3d_pipeline.py: error: {lib}: no models (model.yaml) found")
    return models


def features(cloud, voxel):
    down = cloud.voxel_down_sample(voxel)
    down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=voxel * 2, max_nn=30))
    fpfh = o3d.pipelines.registration.compute_fpfh_feature(
        down, o3d.geometry.KDTreeSearchParamHybrid(radius=voxel * 5, max_nn=100))
    return down, fpfh


def map_xml(objects):
    lines = ['<?xml version="1.0"?>', '<semantic_map frame="robot" stamp="0">']
    for i, (meta, pose, fitness) in enumerate(objects, 1):
        centre = centre_of(meta, pose)
        qx, qy, qz, qw = quaternion(pose[:3, :3])
        ext = meta["extents"]
        lines.append(
            f'  <object id="{i}" category="{meta.get("category", "")}" name="{meta["name"]}" '
            f'colour="{meta.get("colour", "") or ""}" shape="{meta.get("shape", "") or ""}" '
            f'x="{centre[0]}" y="{centre[1]}" z="{centre[2]}" '
            f'qx="{qx}" qy="{qy}" qz="{qz}" qw="{qw}" '
            f'length="{ext[0]}" width="{ext[1]}" height="{ext[2]}" '
            f'confidence="{min(1.0, fitness)}" model="{meta["id"]}"/>')
    lines.append("</semantic_map>")
    return "\n".join(lines) + "\n"


def centre_of(meta, pose):
    return pose[:3, :3] @ np.array(meta["box_centre"], dtype=float) + pose[:3, 3]


def best_per_place(found, overlap):
    """The fits in order of fitness, each dropped when a better one lies within `overlap`."""
    kept = []
    for meta, pose, fitness in sorted(found, key=lambda f: -f[2]):
        c = centre_of(meta, pose)
        if all(np.linalg.norm(c - centre_of(m, p)) >= overlap for m, p, _ in kept):
            kept.append((meta, pose, fitness))
    return kept


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--models", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--tsv", required=True)
    ap.add_argument("--voxel", type=float, default=0.005)
    ap.add_argument("--min-fitness", type=float, default=0.25)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work-area", type=float, nargs=6, default=None,
                    help="robot-frame box to keep: xmin ymin zmin xmax ymax zmax")
    ap.add_argument("--overlap", type=float, default=0.03,
                    help="fits whose centres lie closer than this (m) claim the same object")
    ap.add_argument("scenes", nargs="+")
    a = ap.parse_args()
    if hasattr(o3d.utility, "random"):
        o3d.utility.random.seed(a.seed)
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    reg = o3d.pipelines.registration
    voxel = a.voxel

    t0 = time.perf_counter()
    models = [(meta, *features(cloud, voxel)) for meta, cloud in load_models(a.models)]
    model_ms = (time.perf_counter() - t0) * 1000.0
    os.makedirs(a.out_dir, exist_ok=True)

    with open(a.tsv, "a") as tsv:
        for scene_dir in a.scenes:
            t_load = time.perf_counter()
            cloud = o3d.io.read_point_cloud(os.path.join(scene_dir, "scene.pcd"))
            cloud.remove_non_finite_points()  # an organised frame's NaN pixels
            cam_path = os.path.join(scene_dir, "camera.yaml")
            T = read_camera(cam_path) if os.path.exists(cam_path) else np.eye(4)
            load_ms = (time.perf_counter() - t_load) * 1000.0

            t = time.perf_counter()
            c = time.process_time()
            T_robot_scene = T
            if a.work_area:
                cloud.transform(T)
                cloud = cloud.crop(o3d.geometry.AxisAlignedBoundingBox(
                    np.array(a.work_area[:3]), np.array(a.work_area[3:])))
                T_robot_scene = np.eye(4)
            down = cloud.voxel_down_sample(voxel)
            if len(down.points) > 100:
                _, inliers = down.segment_plane(distance_threshold=0.01, ransac_n=3,
                                                num_iterations=1000)
                down = down.select_by_index(inliers, invert=True)
            down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=voxel * 2,
                                                                       max_nn=30))
            scene_fpfh = reg.compute_fpfh_feature(
                down, o3d.geometry.KDTreeSearchParamHybrid(radius=voxel * 5, max_nn=100))
            found = []
            for meta, m_down, m_fpfh in models:
                if len(down.points) < 10:
                    break
                dist = voxel * 1.5
                ransac = reg.registration_ransac_based_on_feature_matching(
                    m_down, down, m_fpfh, scene_fpfh, True, dist,
                    reg.TransformationEstimationPointToPoint(False), 3,
                    [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9),
                     reg.CorrespondenceCheckerBasedOnDistance(dist)],
                    reg.RANSACConvergenceCriteria(100000, 0.999))
                icp = reg.registration_icp(m_down, down, voxel * 1.5, ransac.transformation,
                                           reg.TransformationEstimationPointToPlane())
                if icp.fitness >= a.min_fitness:
                    found.append((meta, T_robot_scene @ icp.transformation, icp.fitness))
            found = best_per_place(found, a.overlap)
            pipeline_ms = (time.perf_counter() - t) * 1000.0
            cpu_ms = (time.process_time() - c) * 1000.0

            name = os.path.basename(os.path.normpath(scene_dir))
            map_path = os.path.join(a.out_dir, name + ".xml")
            with open(map_path, "w") as f:
                f.write(map_xml(found))
            process_ms = IMPORT_MS + model_ms + load_ms + pipeline_ms
            tsv.write(f"{scene_dir}\t{map_path}\t{pipeline_ms:.3f}\t{process_ms:.3f}\t{cpu_ms:.3f}\n")
            tsv.flush()


if __name__ == "__main__":
    main()
