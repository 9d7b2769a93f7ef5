#!/usr/bin/python3
"""bench/bench.py: every measurement of bench/run.sh, in one run, and docs/benchmarks.md.

Run through bench/run.sh (it builds first). All scenes are generated or linked into a
temporary folder; every figure of the report comes from this one run.
"""
import argparse
import datetime
import json
import math
import os
import platform
import random
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from rotation import quaternion  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(os.path.dirname(ROOT), "shared", "data")
CONFIGS = os.path.join(ROOT, "configs")
PIPELINES = ["global", "cshot", "fpfh", "pcl-baseline", "open3d"]
OURS = ["global", "cshot", "fpfh"]
# Scaling points are timed after an untimed pass over their scenes (first-use work apart).
WARM_UP = ["--warm-up"]


def log(msg):
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", flush=True)


def run(cmd, both=False, **kw):
    """Runs a command; returns (stdout, wall ms), with both: stdout + stderr. A failure stops
    the bench with its stderr."""
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    ms = (time.perf_counter() - t) * 1000.0
    if p.returncode != 0:
        sys.exit(f"bench: error: {' '.join(cmd)} exited {p.returncode}\n{p.stderr[-3000:]}")
    return (p.stdout + "\n" + p.stderr if both else p.stdout), ms


def pct(values, q):
    return float(np.percentile(values, q)) if values else float("nan")


def med(values):
    return float(statistics.median(values)) if values else float("nan")


class Bench:
    def __init__(self, args):
        self.a = args
        self.quick = args.quick
        self.build = os.path.abspath(args.build)
        self.sortcell = os.path.join(self.build, "bin", "sortcell")
        self.rec_exe = os.path.join(self.build, "bin", "sortcell-bench-recognition")
        self.pcl_exe = os.path.join(self.build, "bin", "sortcell-bench-pcl-baseline")
        self.tmp = tempfile.mkdtemp(prefix="sortcell-bench-")
        self.results = os.path.join(self.tmp, "results.jsonl")
        self.out_md = os.path.abspath(args.out)
        self.fig_dir = os.path.join(os.path.dirname(self.out_md), "benchmarks")
        os.makedirs(self.fig_dir, exist_ok=True)
        self.t_start = time.time()
        # The cells' default cache folder (views, descriptors, grids): warm or not at the start.
        self.cache_dir = os.path.join(
            os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "sortcell")
        self.cache_files = sum(len(files) for _, _, files in os.walk(self.cache_dir))
        n = 2 if self.quick else 20
        self.n_scenes = {"A": n, "B": n, "C": n, "D": n, "H": n}
        self.n_open3d = 1 if self.quick else 4     # scenes per set for Open3D (slow)
        self.n_pcl = 1 if self.quick else 10       # scenes per set for the PCL baseline
        self.n_process = 1 if self.quick else 5    # scenes per set timed as whole processes
        self.n_scaling = 1 if self.quick else 5    # seeds per point of the scaling curves
        self.n_sessions = 10 if self.quick else 100
        self.process_ms = {}                      # (pipeline, scene dir) -> whole process ms
        self.sets = {}                            # set name -> scene dirs
        self.extra_stages = {}                    # (pipeline, scene dir) -> stage ms
        self.notes = []

    # ----------------------------------------------------------------- configs
    def config(self, src, name, recogniser_params=None, plugin=None):
        """A copy of a cell config with its paths made absolute, in the temp folder."""
        with open(src) as f:
            cfg = yaml.safe_load(f)
        base = os.path.dirname(os.path.abspath(src))

        def absolutise(node):
            if isinstance(node, dict):
                return {k: absolutise(v) for k, v in node.items()}
            if isinstance(node, list):
                return [absolutise(v) for v in node]
            if isinstance(node, str) and not os.path.isabs(node) and ("/" in node or "." in node):
                path = os.path.join(base, node)
                if os.path.exists(path):
                    return path
            return node

        cfg = absolutise(cfg)
        rec = cfg["plugins"]["recogniser"]
        if plugin:
            rec["plugin"] = plugin
        if recogniser_params:
            rec.setdefault("params", {}).update(recogniser_params)
        path = os.path.join(self.tmp, "configs", name + ".yaml")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            yaml.safe_dump(cfg, f)
        return path

    def fruit_config(self, pipeline):
        return os.path.join(CONFIGS, {"global": "fruit_cell_global.yaml",
                                      "cshot": "fruit_cell_cshot.yaml",
                                      "fpfh": "fruit_cell_fpfh.yaml"}[pipeline])

    def milk_config(self, pipeline):
        return os.path.join(CONFIGS, {"global": "milk_scene.yaml",
                                      "cshot": "milk_scene_cshot.yaml",
                                      "fpfh": "milk_scene_fpfh.yaml"}[pipeline])

    # ----------------------------------------------------------------- scenes
    def make_scenes(self):
        data = os.path.join(self.tmp, "data")
        for s, n in self.n_scenes.items():
            run([self.sortcell, "synth", "--dataset", s, "--count", str(n), "--out", data])
            self.sets[s] = sorted(
                (os.path.join(data, s, d) for d in os.listdir(os.path.join(data, s))),
                key=lambda p: int(p.rsplit("_", 1)[1]))
        # The real PCL scene: both milk models, true poses from the models' scene_pose.
        milk = os.path.join(self.tmp, "milk", "scene_milk")
        os.makedirs(milk)
        os.symlink(os.path.join(DATA, "pcl", "milk_cartoon_all_small_clorox.pcd"),
                   os.path.join(milk, "scene.pcd"))
        with open(os.path.join(milk, "camera.yaml"), "w") as f:
            f.write("width: 640\nheight: 480\nfx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\n"
                    "T_robot_camera: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n")
        objects = []
        for i, d in enumerate(sorted(os.listdir(os.path.join(CONFIGS, "models", "milk"))), 1):
            with open(os.path.join(CONFIGS, "models", "milk", d, "model.yaml")) as f:
                m = yaml.safe_load(f)
            T = np.array(m["scene_pose"], dtype=float).reshape(4, 4)
            c = T[:3, :3] @ np.array(m["box_centre"]) + T[:3, 3]
            q = quaternion(T[:3, :3])
            sz = m["size"]
            objects.append(
                f'<object id="{i}" category="{m["category"]}" name="{m["name"]}" '
                f'colour="{m["colour"]}" x="{c[0]}" y="{c[1]}" z="{c[2]}" qx="{q[0]}" '
                f'qy="{q[1]}" qz="{q[2]}" qw="{q[3]}" length="{sz["length"]}" '
                f'width="{sz["width"]}" height="{sz["height"]}" model="{m["id"]}"/>')
        with open(os.path.join(milk, "truth.xml"), "w") as f:
            f.write('<?xml version="1.0"?>\n<semantic_map frame="robot" stamp="0">\n'
                    + "\n".join(objects) + "\n</semantic_map>\n")
        self.sets["milk"] = [milk]
        # The real OSD tabletop scenes: truth from their per-point labels.
        osd_dir = os.path.join(DATA, "osd_mosd")
        self.sets["OSD"] = []
        for name in sorted(os.listdir(osd_dir)):
            if not name.endswith(".pcd"):
                continue
            d = os.path.join(self.tmp, "osd", name[:-4])
            run([self.rec_exe, "osd-truth", "--out", d, os.path.join(osd_dir, name)])
            os.symlink(os.path.join(osd_dir, name), os.path.join(d, "scene.pcd"))
            self.sets["OSD"].append(d)
            if self.quick and len(self.sets["OSD"]) >= 3:
                break

    # ----------------------------------------------------------------- pipelines
    def ours(self, pipeline, config, set_name, scenes, label=None, stride=1, extra=(),
             process=True):
        """One of our recognisers over scenes in one process, plus whole-process times."""
        label = label or pipeline
        cmd = [self.rec_exe, "recognise", "--config", config, "--pipeline", label, "--set",
               set_name, "--out", self.results, "--stride", str(stride), *extra, *scenes]
        p = subprocess.run(["nice", "-n", "10", *cmd], capture_output=True, text=True)
        if p.returncode != 0:  # a crashing recogniser is a result too: say so, go on
            last = (p.stderr.strip().splitlines() or ["(no message)"])[-1][:300]
            log(f"{label} on {set_name} FAILED (exit {p.returncode}): {last}")
            self.notes.append(f"`{label}` on set {set_name} failed (exit {p.returncode}): {last}")
            return
        if process:
            for d in scenes[: self.n_process]:
                _, ms = run(["nice", "-n", "10", self.sortcell, "recognise", "--config", config,
                             "--camera", os.path.join(d, "camera.yaml"),
                             os.path.join(d, "scene.pcd"),
                             "--out", os.path.join(self.tmp, "process_map.xml")])
                self.process_ms[(label, d)] = ms

    def score_tsv(self, pipeline, set_name, tsv, extra=()):
        run([self.rec_exe, "score", "--pipeline", pipeline, "--set", set_name, "--out",
             self.results, "--input", tsv, *extra])

    def table_area(self):
        """The default cell's work area (its table, 5 cm under to 30 cm over the top, as
        `global` crops), as --work-area arguments for the peers."""
        with open(os.path.join(CONFIGS, "fruit_cell.yaml")) as f:
            table = yaml.safe_load(f)["cell"]["table"]
        lo, hi = table["min"], table["max"]
        return ["--work-area", *map(str, [lo[0], lo[1], lo[2] - 0.05, hi[0], hi[1], hi[2] + 0.30])]

    def pcl_baseline(self, models, set_name, scenes, work_area=()):
        maps = os.path.join(self.tmp, "maps", "pcl-baseline", set_name)
        os.makedirs(maps, exist_ok=True)
        tsv = os.path.join(maps, "list.tsv")
        with open(tsv, "w") as f:
            for d in scenes:
                m = os.path.join(maps, os.path.basename(d) + ".xml")
                out, ms = run(["nice", "-n", "10", self.pcl_exe, "--models", models, "--camera",
                               os.path.join(d, "camera.yaml"), "--out", m, *work_area,
                               os.path.join(d, "scene.pcd")])
                j = json.loads(out)
                self.extra_stages[("pcl-baseline", d)] = j.get("stages", {})
                f.write(f"{d}\t{m}\t{j['pipeline_ms']}\t{ms}\t{j['cpu_ms']}\n")
        self.score_tsv("pcl-baseline", set_name, tsv)

    def open3d(self, models, set_name, scenes, work_area=()):
        maps = os.path.join(self.tmp, "maps", "open3d", set_name)
        tsv = os.path.join(maps, "list.tsv")
        os.makedirs(maps, exist_ok=True)
        run(["nice", "-n", "10", "/usr/bin/python3", os.path.join(ROOT, "bench", "open3d_pipeline.py"),
             "--models", models, "--out-dir", maps, "--tsv", tsv, *work_area, *scenes])
        self.score_tsv("open3d", set_name, tsv)

    def recognition(self):
        fruit = os.path.join(CONFIGS, "models", "fruit")
        milk_models = os.path.join(CONFIGS, "models", "milk")
        if self.a.sets:
            self.sets_only(self.a.sets.split(","), fruit)
            return
        for p in OURS:
            log(f"milk scene: {p}")
            self.ours(p, self.milk_config(p), "milk", self.sets["milk"])
        log("milk scene: pcl-baseline, open3d")
        self.pcl_baseline(milk_models, "milk", self.sets["milk"])
        self.open3d(milk_models, "milk", self.sets["milk"])
        for p in OURS:  # OSD: segmentation only, the milk cells' settings with the fruit models
            log(f"OSD: {p}")
            cfg = self.config(self.milk_config(p), f"osd_{p}", {"models": fruit})
            self.ours(p, cfg, "OSD", self.sets["OSD"], extra=["--segmentation",
                                                              "--max-distance", "0.03"])
        self.sets_only(["A", "B", "C", "D", "H"], fruit)

    def sets_only(self, names, fruit):
        for s in names:
            scenes = self.sets[s]
            for p in OURS:
                log(f"set {s}: {p} ({len(scenes)} scenes)")
                self.ours(p, self.fruit_config(p), s, scenes)
            log(f"set {s}: pcl-baseline ({self.n_pcl}), open3d ({self.n_open3d})")
            self.pcl_baseline(fruit, s, scenes[: self.n_pcl], self.table_area())
            self.open3d(fruit, s, scenes[: self.n_open3d], self.table_area())

    def scaling(self):
        parts = self.a.scaling.split(",")
        data = os.path.join(self.tmp, "scaling")
        self.objects_sets = {}
        for k in [1, 3, 5, 7, 10, 15] if "objects" in parts else []:
            dirs = []
            for seed in range(1, self.n_scaling + 1):
                d = os.path.join(data, f"k{k}", f"scene_{seed}")
                # Many objects apart may not fit a random draw on the table: draw again
                # (another seed) a few times before the point is given up.
                for draw in range(10):
                    synth = subprocess.run(
                        [self.sortcell, "synth", "--seed", str(100 * k + seed + 10000 * draw),
                         "--objects", str(k), "--out", d], capture_output=True, text=True)
                    if synth.returncode == 0:
                        dirs.append(d)
                        break
                else:
                    log(f"scaling: {k} objects apart do not fit the table: {synth.stderr.strip()}")
            if not dirs:
                continue
            self.objects_sets[k] = dirs
            for p in OURS:
                log(f"scaling: {k} objects, {p}")
                self.ours(p, self.fruit_config(p), f"objects-{k}", dirs, extra=WARM_UP,
                          process=False)
        d_scenes = self.sets["D"][: self.n_scaling]
        lib_scenes = self.smallest_library_scenes(data, 5) if "library" in parts else []
        for n in [5, 10, 20, 50] if "library" in parts else []:
            lib = os.path.join(self.tmp, "libraries", f"lib{n}")
            run([self.rec_exe, "variants", "--from", os.path.join(CONFIGS, "models", "fruit"),
                 "--count", str(n), "--out", lib])
            for p in ["global", "cshot"]:
                log(f"scaling: library of {n}, {p}")
                cfg = self.config(self.fruit_config(p), f"lib{n}_{p}", {"models": lib})
                self.ours(p, cfg, f"library-{n}", lib_scenes, extra=WARM_UP, process=False)
        for stride in [1, 2, 3, 4] if "density" in parts else []:
            for p in OURS:
                log(f"scaling: density 1/{stride}^2, {p}")
                self.ours(p, self.fruit_config(p), f"density-{stride}", d_scenes, stride=stride,
                          extra=WARM_UP, process=False)

    def smallest_library_scenes(self, data, n):
        """Scenes of 7 fruit drawn only from the models a library of n holds (the first n of
        the fruit library, as `variants` takes them), so that every library of the curve
        can name every fruit and only its size differs."""
        fruit = os.path.join(CONFIGS, "models", "fruit")
        objects = []
        for d in sorted(e for e in os.listdir(fruit) if os.path.isdir(os.path.join(fruit, e)))[:n]:
            with open(os.path.join(fruit, d, "model.yaml")) as f:
                m = yaml.safe_load(f)
            objects.append({"name": m["name"], "colour": m["colour"]})
        os.makedirs(data, exist_ok=True)
        world = os.path.join(data, f"library{n}_world.yaml")
        with open(world, "w") as f:
            yaml.safe_dump({"objects": [objects[i % len(objects)] for i in range(7)]}, f)
        scenes = []
        for seed in range(1, self.n_scaling + 1):
            d = os.path.join(data, f"library{n}", f"scene_{seed}")
            run([self.sortcell, "synth", "--world", world, "--seed", str(seed), "--out", d])
            scenes.append(d)
        return scenes

    # ----------------------------------------------------------------- images
    def images(self):
        self.pictures = {}
        default = os.path.join(CONFIGS, "fruit_cell.yaml")
        picks = [(s, self.sets[s][0], default) for s in ["A", "B", "C", "D", "H"]]
        picks.append(("milk", self.sets["milk"][0], self.milk_config("global")))
        picks.append(("OSD", self.sets["OSD"][-1],
                      self.config(self.milk_config("global"), "osd_image",
                                  {"models": os.path.join(CONFIGS, "models", "fruit")})))
        for s, d, cfg in picks:
            png = os.path.join(self.fig_dir, f"recognise_{s}.png")
            run([self.sortcell, "recognise", "--config", cfg, "--camera",
                 os.path.join(d, "camera.yaml"), os.path.join(d, "scene.pcd"), "--image", png,
                 "--out", os.path.join(self.tmp, "image_map.xml")])
            self.pictures[s] = (os.path.basename(png), os.path.basename(d))

    # ----------------------------------------------------------------- sessions
    def sessions(self):
        """Table 5: generated worlds and dialogues through `sortcell run`."""
        rng = random.Random(5)
        kinds = [("apple", "red", "red apples"), ("apple", "green", "green apples"),
                 ("banana", None, "bananas"), ("lemon", None, "lemons"),
                 ("orange", None, "oranges"), ("peach", None, "peaches"),
                 ("pear", None, "pears"), ("plum", None, "plums"),
                 ("strawberry", None, "strawberries")]
        templates = ["Put all {obj} in the {loc} basket.", "Place the {obj} in the {loc} basket.",
                     "Please put the {obj} into the {loc} basket.",
                     "Move all {obj} to the {loc} basket.", "Put the {obj} on the {loc}."]
        cfg = os.path.join(CONFIGS, "fruit_cell.yaml")
        self.session_rows = []
        for i in range(self.n_sessions):
            d = os.path.join(self.tmp, "sessions", f"s{i}")
            os.makedirs(d)
            present = rng.sample(kinds, rng.randint(1, 3))
            world = {"seed": 1000 + i, "objects": [], "destinations": [
                {"name": "basket", "location": "left"}, {"name": "basket", "location": "right"}]}
            for name, colour, _ in present:
                o = {"name": name, "count": rng.randint(1, 3)}
                if colour:
                    o["colour"] = colour
                world["objects"].append(o)
            lines, valid = [], []
            absent = [k for k in kinds if k not in present]
            if rng.random() < 0.4:   # incomplete: no destination
                lines.append(f"Sort the {rng.choice(present)[2]}.")
            if rng.random() < 0.4:   # invalid: not on the table, or no such destination
                if rng.random() < 0.5:
                    lines.append(f"Put all {rng.choice(absent)[2]} in the left basket.")
                else:
                    lines.append(f"Put the {rng.choice(present)[2]} in the back box.")
            for name, colour, plural in present:
                loc = rng.choice(["left", "right"])
                lines.append(rng.choice(templates).format(obj=plural, loc=loc))
                valid.append((name, colour, loc))
            wpath, spath = os.path.join(d, "world.yaml"), os.path.join(d, "script.txt")
            with open(wpath, "w") as f:
                yaml.safe_dump(world, f)
            with open(spath, "w") as f:
                f.write("\n".join(lines) + "\n")
            report = os.path.join(d, "report.json")
            out, wall = run(["nice", "-n", "10", self.sortcell, "--log-level", "debug", "run",
                             "--config", cfg, "--fresh", "--state", os.path.join(d, "state"),
                             "--world", wpath, "--script", spath, "--report", report],
                            both=True)  # the log (stderr) carries the time stamps
            with open(report) as f:
                rep = json.load(f)
            self.session_rows.append(self.score_session(d, cfg, world, lines, valid, rep, out,
                                                        wall))
            if i % 10 == 9:
                log(f"sessions: {i + 1} of {self.n_sessions}")

    def score_session(self, d, cfg, world, lines, valid, rep, out, wall):
        acquired = 0
        for name, colour, loc in valid:
            acquired += any(r["object"]["name"] == name
                            and (colour is None or r["object"]["colour"] == colour)
                            and r["destination"]["location"] == loc for r in rep["rules"])
        expected = {(n, c): loc for n, c, loc in valid}
        correct = sum(expected.get((o["name"], o["colour"] if o["name"] == "apple" else None))
                      == o["final"] for o in rep["objects"])
        # Wall time from the final command to the program handed to the bus (the first
        # motion row follows it at once): the log's millisecond stamps.
        stamp = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3})\] \[([^\]]+)\] \[\w+\] (.*)")
        t_final, latency = None, None
        final_text = lines[-1]
        for line in out.splitlines():
            m = stamp.match(line)
            if not m:
                continue
            t = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp()
            if m.group(2).startswith("rule_matcher") and f"'{final_text}'" in m.group(3):
                t_final, latency = t, None
            elif t_final is not None and latency is None and m.group(2).startswith("language") \
                    and "rows" in m.group(3):
                latency = (t - t_final) * 1000.0
        # Simulated time of the sorting motions: the program the cell writes for the world's
        # true map and the acquired rules, compiled; the sum of its rows' durations.
        sim_s = None
        rules = lines[-len(valid):]
        truth = os.path.join(d, "truth")
        run([self.sortcell, "synth", "--world", os.path.join(d, "world.yaml"), "--out", truth,
             "--config", cfg])
        cmd = [self.sortcell, "program", "emit", "--config", cfg, "--map",
               os.path.join(truth, "truth.xml"), "--out", os.path.join(d, "sort.rl")]
        for r in rules:
            cmd += ["--rule", r]
        run(cmd)
        table, _ = run([self.sortcell, "program", "compile", "--config", cfg,
                        os.path.join(d, "sort.rl")])
        sim_s = 0.0
        for row in table.splitlines()[1:]:
            parts = row.split()
            if len(parts) >= 5:
                try:
                    sim_s += float(parts[4])
                except ValueError:
                    pass
        return {"valid": len(valid), "acquired": acquired, "objects": len(rep["objects"]),
                "correct": correct, "picks": rep["picks"], "completed": rep["completed"],
                "latency_ms": latency, "sim_s": sim_s, "wall_ms": wall, "lines": len(lines),
                "dir": d}

    # ----------------------------------------------------------------- summaries
    def load_rows(self):
        rows = []
        if not os.path.exists(self.results):
            return rows
        with open(self.results) as f:
            for line in f:
                r = json.loads(line)
                if "process_ms" not in r:
                    r["process_ms"] = self.process_ms.get((r["pipeline"], r["scene"]))
                if "stages" not in r and (r["pipeline"], r["scene"]) in self.extra_stages:
                    r["stages"] = self.extra_stages[(r["pipeline"], r["scene"])]
                rows.append(r)
        return rows


def summarise(rows):
    """Per (pipeline, set): times, rates and errors."""
    groups = {}
    for r in rows:
        groups.setdefault((r["pipeline"], r["set"]), []).append(r)
    out = {}
    for key, rs in groups.items():
        truth = sum(r["score"]["truth"] for r in rs)
        errs = [e for r in rs for e in r["score"]["errors"]]
        rot = [e["rot_deg"] for e in errs if "rot_deg" in e]
        pm = [r["process_ms"] for r in rs if r.get("process_ms") is not None]
        out[key] = {
            "scenes": len(rs), "truth": truth,
            "ms": {r["scene"]: r["pipeline_ms"] for r in rs},
            "cpu": {r["scene"]: r["cpu_ms"] for r in rs if r.get("cpu_ms") is not None},
            "median_ms": med([r["pipeline_ms"] for r in rs]),
            "median_cpu_ms": med([r["cpu_ms"] for r in rs if r.get("cpu_ms") is not None]),
            "p90_ms": pct([r["pipeline_ms"] for r in rs], 90),
            "median_process_ms": med(pm), "p90_process_ms": pct(pm, 90),
            "accurate": sum(r["score"]["accurate"] for r in rs) / truth if truth else float("nan"),
            "missed": sum(r["score"]["missed"] for r in rs) / truth if truth else float("nan"),
            "false": sum(r["score"]["false"] for r in rs) / truth if truth else float("nan"),
            "unknown": sum(r["score"]["unknown"] for r in rs),
            "rmse": math.sqrt(np.mean([e["dx"] ** 2 + e["dy"] ** 2 + e["dz"] ** 2 for e in errs]))
            if errs else float("nan"),
            "rmse_xyz": [math.sqrt(np.mean([e[k] ** 2 for e in errs])) if errs else float("nan")
                         for k in ("dx", "dy", "dz")],
            "size_rmse": math.sqrt(np.mean([e["size"] ** 2 for e in errs])) if errs else float("nan"),
            "rot_median": med(rot) if rot else None,
            "rot_n": len(rot),
            "stages": {},
            "load_ms": med([r["load_ms"] for r in rs if "load_ms" in r]) if "load_ms" in rs[0] else None,
            "map_ms": med([r["map_ms"] for r in rs if "map_ms" in r]) if "map_ms" in rs[0] else None,
            "points": med([r["points"] for r in rs]) if "points" in rs[0] else None,
        }
        stages = {}
        for r in rs:
            for k, v in r.get("stages", {}).items():
                stages.setdefault(k, []).append(v)
        out[key]["stages"] = {k: med(v) for k, v in stages.items()}
        if all("seen" in r for r in rs):
            seen = {k: sum(r["seen"][k] for r in rs)
                    for k in ("truth", "accurate", "missed", "false", "hidden", "hidden_found")}
            out[key]["seen"] = seen
    return out


def ratio_to_cshot(summary, pipeline, set_name, kind="ms"):
    """Median time (wall "ms" or "cpu") of `pipeline` over cshot's, on the scenes both ran."""
    a, b = summary.get((pipeline, set_name)), summary.get(("cshot", set_name))
    if not a or not b:
        return None
    common = [s for s in a[kind] if s in b[kind]]
    if not common:
        return None
    return med([a[kind][s] for s in common]) / med([b[kind][s] for s in common])


def fit_power(xs, ys):
    """time = a * x^b by least squares in log-log; returns b."""
    lx, ly = np.log(np.array(xs, float)), np.log(np.array(ys, float))
    b, _ = np.polyfit(lx, ly, 1)
    return float(b)


def growth_word(b):
    if math.isnan(b):
        return "–"
    if b < 0.85:
        return "sub-linear"
    if b <= 1.15:
        return "about linear"
    return "super-linear"


def fmt(v, digits=1, unit=""):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{digits}f}{unit}"


def fmt_pct(v):
    return "–" if v is None or math.isnan(v) else f"{100 * v:.1f} %"


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = os.getloadavg()
    return (f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} "
            f"{platform.release()}; load average at the end {load[0]:.1f} / {load[1]:.1f} / "
            f"{load[2]:.1f} (1/5/15 min)")


def commit():
    try:
        sha = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True).stdout.strip()
        # The bench's own outputs (the report and its pictures) do not count.
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no",
                                "--", ".", ":!docs/benchmarks.md", ":!docs/benchmarks"],
                               capture_output=True, text=True).stdout.strip()
        return sha + (" (with uncommitted changes in the working tree)" if dirty else "")
    except OSError:
        return "unknown"


# --------------------------------------------------------------------- report
def plot_objects(summary, path):
    plt.figure(figsize=(6, 4))
    for p in OURS:
        ks = [k for k in [1, 3, 5, 7, 10, 15] if (p, f"objects-{k}") in summary]
        plt.plot(ks, [summary[(p, f"objects-{k}")]["median_cpu_ms"] for k in ks], "o-", label=p)
    plt.xlabel("objects per scene")
    plt.ylabel("median pipeline CPU time per scene (ms)")
    plt.yscale("log")
    plt.grid(True, which="both", alpha=0.3)
    plt.legend()
    plt.title("Time vs objects (640x480 rendered scenes)")
    plt.tight_layout()
    plt.savefig(path, dpi=90)
    plt.close()


def plot_accuracy(summary, path):
    sets = ["A", "B", "C", "D", "H"]
    plt.figure(figsize=(7, 4))
    w = 0.16
    for i, p in enumerate(PIPELINES):
        vals = [100 * summary[(p, s)]["accurate"] if (p, s) in summary else 0 for s in sets]
        plt.bar(np.arange(len(sets)) + (i - 2) * w, vals, w, label=p)
    plt.xticks(range(len(sets)), sets)
    plt.ylabel("accurate (% of truth objects)")
    plt.ylim(0, 105)
    plt.legend(fontsize=8)
    plt.title("Accuracy per dataset")
    plt.tight_layout()
    plt.savefig(path, dpi=90)
    plt.close()


def plot_stages(summary, path):
    plt.figure(figsize=(7, 4))
    names = [p for p in PIPELINES if (p, "D") in summary and summary[(p, "D")]["stages"]]
    for i, p in enumerate(names):
        left = 0.0
        for stage, ms in summary[(p, "D")]["stages"].items():
            plt.barh(i, ms, left=left)
            plt.text(left + ms / 2, i, stage, ha="center", va="center", fontsize=6, rotation=90)
            left += ms
    plt.yticks(range(len(names)), names)
    plt.xscale("symlog", linthresh=1)
    plt.xlabel("median ms per stage, set D (7 objects, 307,200 points)")
    plt.title("Where the time goes")
    plt.tight_layout()
    plt.savefig(path, dpi=90)
    plt.close()


def write_report(b, rows, args):
    S = summarise(rows)
    out = []
    w = out.append
    w("# Benchmarks\n")
    w("Generated by `bench/run.sh" + (" --quick" if b.quick else "") + "`; never edited by hand. "
      "**Every figure below was measured in this one run, on the same scenes, on one machine**: "
      "no number is carried over from elsewhere, and every ratio compares two pipelines on the "
      "scenes both ran in this run.\n")
    w(f"- Date: {datetime.datetime.utcnow().strftime('%Y-%m-%d %H:%M UTC')}; run took "
      f"{(time.time() - b.t_start) / 60:.1f} min.")
    w(f"- Commit: {commit()}.")
    beside = ("the sessions ran one after the recognition measurements (`--serial`), so these "
              "had the machine to themselves" if args.serial else
              "the sessions ran beside the recognition measurements, in a second process, so "
              "absolute times are pessimistic (`--serial` runs them one after the other)")
    w(f"- Machine: {machine()}. Nothing else is stopped for the bench, and {beside}; pairs "
      "measured in the same run share the load.")
    w(f"- Cache: `{b.cache_dir}` held {b.cache_files} files at the start (model views, "
      "descriptors and nearest-point grids are read from it; where it starts empty, the first "
      "scenes that meet each model also build them, which raises the mean and p90 times).")
    w(f"- Mode: {'--quick (fewer scenes: ' if b.quick else 'full ('}"
      f"{b.n_scenes['A']} scenes per set A-D and H, Open3D on the first {b.n_open3d} and the PCL "
      f"baseline on the first {b.n_pcl} of each set, whole-process times on the first "
      f"{b.n_process}, {b.n_scaling} scenes per scaling point, {b.n_sessions} sessions).\n")
    w("Pipelines: `global`, `cshot`, `fpfh` are sortcell's recognisers (configs "
      "`fruit_cell_global.yaml`, `fruit_cell_cshot.yaml`, `fruit_cell_fpfh.yaml`; on the milk "
      "scene `milk_scene*.yaml`). `pcl-baseline` is PCL's correspondence-grouping tutorial with "
      "its documented defaults (`bench/pcl_baseline.cpp`: uniform sampling 1 cm / 3 cm, SHOT352 "
      "r = 2 cm, matches below 0.25, geometric consistency 1 cm / 5; every cluster reported). "
      "`open3d` is Open3D's global registration (`bench/open3d_pipeline.py`: 5 mm voxels, "
      "plane removed, FPFH, RANSAC on mutual feature matches, point-to-plane ICP, one model at a "
      "time, one instance per model, accepted at ICP fitness >= 0.25; where several models fit "
      "one place, within 3 cm, the best fitness is kept). On the fruit sets both peers get the "
      "crop sortcell's recognisers make: the scene in the robot frame, cut to the default cell's "
      "table (5 cm under to 30 cm over its top), so the baskets beside it are not searched.\n")
    w("Scoring (one code path for all, `sortcell-bench-recognition`): a recognition is accurate "
      "when its name (and for apples its colour) equals the truth's and its centre lies within "
      "2 cm; false = named recognitions matching no truth object, as a share of the truth "
      "objects. Pipeline time excludes file loading; whole-process time is a fresh process per "
      "scene (start-up, models, loading, recognition, writing the map).\n")

    # Side by side
    w("## Recognition side by side\n")
    w("Times: wall-clock median and 90th percentile of the pipeline's work per scene, the "
      "median process CPU time of that work (all threads; less sensitive to the shared "
      "machine's load), and the wall time of a whole process per scene. The last column is "
      "the ratio of the pipeline's median time to `cshot`'s on the same scenes (wall / CPU).\n")
    w("| set | pipeline | scenes | median ms | p90 ms | CPU median ms | process median ms | "
      "process p90 ms | accurate | missed | false | pos. RMSE mm | size RMSE mm | "
      "rot. median deg | time / cshot's |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in ["milk", "A", "B", "C", "D", "H"]:
        for p in PIPELINES:
            r = S.get((p, s))
            if not r:
                continue
            ratio = ratio_to_cshot(S, p, s)
            cpu_ratio = ratio_to_cshot(S, p, s, "cpu")
            ratios = f"{fmt(ratio, 2)} / {fmt(cpu_ratio, 2)}" if ratio else "–"
            w(f"| {s} | {p} | {r['scenes']} | {fmt(r['median_ms'])} | {fmt(r['p90_ms'])} | "
              f"{fmt(r['median_cpu_ms'])} | "
              f"{fmt(r['median_process_ms'], 0)} | {fmt(r['p90_process_ms'], 0)} | "
              f"{fmt_pct(r['accurate'])} | {fmt_pct(r['missed'])} | {fmt_pct(r['false'])} | "
              f"{fmt(1000 * r['rmse'])} | {fmt(1000 * r['size_rmse'])} | "
              f"{fmt(r['rot_median'])} | {ratios} |")
    w("")
    w("The milk scene is PCL's real Kinect frame with two truth objects (the exact cut-out "
      "`milk_color` and the tutorial's `milk` model in its exact pose): both are the same "
      "carton, so one recognition can match only one of them. Sets A-D hold 1, 3, 5, 7 fruit, "
      "H 10-15 touching, piled, tilted, size-varied fruit plus distractors (`sortcell synth`).\n")
    seen_rows = [(p, S[(p, "H")]) for p in PIPELINES
                 if (p, "H") in S and S[(p, "H")].get("seen", {}).get("hidden")]
    if seen_rows:
        w("### H counting only the fruit the camera sees\n")
        w("The same H maps scored again without the truth objects seen less than 10 % "
          "(truth.xml's `visible`, the share of its pixels the camera sees, written by `sortcell "
          "synth`; `sortcell eval --min-visible 0.1`): missing one is no miss, finding one is "
          "no false recognition.\n")
        w("| pipeline | fruit counted | hidden (found) | accurate | missed | false |")
        w("|---|---|---|---|---|---|")
        for p, r in seen_rows:
            v = r["seen"]
            rates = [fmt_pct(v[k] / v["truth"] if v["truth"] else float("nan"))
                     for k in ("accurate", "missed", "false")]
            w(f"| {p} | {v['truth']} | {v['hidden']} ({v['hidden_found']}) | "
              + " | ".join(rates) + " |")
        w("")
    w("### OSD tabletop scenes (segmentation)\n")
    w("The real OSD scenes have per-point instance labels and no poses or fruit, so they are "
      "scored as segmentation: each labelled object takes the nearest unassigned reported object "
      "(any name, `unknown` included) within 3 cm of its points' centroid. The recognisers run "
      "with the milk scene's settings (no work area, plane in any orientation) and the fruit "
      "library.\n")
    w("| pipeline | scenes | objects | median ms | p90 ms | found | missed | extra (per object) |")
    w("|---|---|---|---|---|---|---|---|")
    for p in OURS:
        r = S.get((p, "OSD"))
        if r:
            w(f"| {p} | {r['scenes']} | {r['truth']} | {fmt(r['median_ms'])} | "
              f"{fmt(r['p90_ms'])} | {fmt_pct(r['accurate'])} | {fmt_pct(r['missed'])} | "
              f"{fmt_pct(r['false'])} |")
    w("")
    plot_accuracy(S, os.path.join(b.fig_dir, "accuracy.png"))
    w("![accuracy per dataset](benchmarks/accuracy.png)\n")

    # Table 4
    w("## Table 4 analogue: datasets A-D\n")
    w("| set | pipeline | mean ms | median ms | accurate | missed | false | RMSE x / y / z mm | "
      "size RMSE mm |")
    w("|---|---|---|---|---|---|---|---|---|")
    for s in ["A", "B", "C", "D"]:
        for p in OURS:
            r = S.get((p, s))
            if not r:
                continue
            mean = statistics.mean(r["ms"].values())
            xyz = " / ".join(fmt(1000 * v) for v in r["rmse_xyz"])
            w(f"| {s} | {p} | {fmt(mean)} | {fmt(r['median_ms'])} | {fmt_pct(r['accurate'])} | "
              f"{fmt_pct(r['missed'])} | {fmt_pct(r['false'])} | {xyz} | "
              f"{fmt(1000 * r['size_rmse'])} |")
    w("")

    # Table 3
    w("## Table 3 analogue: time per stage for a 307,200-point frame\n")
    w("Set D (7 fruit, 640x480 = 307,200 points per frame), medians over its scenes. Load is "
      "reading scene.pcd and camera.yaml (the capture stand-in); map is writing the semantic map "
      "XML. Each recogniser names its own stages.\n")
    w("| pipeline | load ms | stages (median ms) | pipeline ms | map ms |")
    w("|---|---|---|---|---|")
    for p in PIPELINES:
        r = S.get((p, "D"))
        if not r:
            continue
        stages = ", ".join(f"{k} {fmt(v, 2)}" for k, v in r["stages"].items()) or "–"
        w(f"| {p} | {fmt(r['load_ms'])} | {stages} | {fmt(r['median_ms'])} | "
          f"{fmt(r['map_ms'], 2)} |")
    w("")
    plot_stages(S, os.path.join(b.fig_dir, "stages.png"))
    w("![stage breakdown](benchmarks/stages.png)\n")

    # Scaling
    w("## Scaling\n")
    w("Median process CPU time of the pipeline's work per scene (the wall times of this run "
      "are dominated by the machine's load); the exponent b is fitted in log-log. Each point's "
      "scenes are recognised once, untimed, before the timed pass (`--warm-up`): what a "
      "recogniser builds on first meeting a model (`global`'s nearest-point grids) is "
      "start-up work, and would otherwise be timed with whichever scenes "
      "meet that model first.\n")
    growth = {}
    w("### Objects per scene\n")
    w("| pipeline | " + " | ".join(f"{k} objects" for k in [1, 3, 5, 7, 10, 15]) +
      " | fit time ~ k^b | growth |")
    w("|---|" + "---|" * 8)
    for p in OURS:
        ks = [k for k in [1, 3, 5, 7, 10, 15] if (p, f"objects-{k}") in S]
        ts = [S[(p, f"objects-{k}")]["median_cpu_ms"] for k in ks]
        bexp = fit_power(ks, ts) if len(ks) > 2 else float("nan")
        growth[("objects", p)] = bexp
        cells = [f"{fmt(S[(p, f'objects-{k}')]['median_cpu_ms'])} ms"
                 if (p, f"objects-{k}") in S else "–" for k in [1, 3, 5, 7, 10, 15]]
        w(f"| {p} | " + " | ".join(cells) +
          f" | b = {fmt(bexp, 2)} | {growth_word(bexp)} |")
    w("")
    plot_objects(S, os.path.join(b.fig_dir, "time_vs_objects.png"))
    w("![time vs objects](benchmarks/time_vs_objects.png)\n")
    w("### Model-library size\n")
    w("Libraries of 5, 10, 20, 50 models: the 10 fruit models, then copies scaled by 0.7-1.3 "
      "with colour channels swapped (`sortcell-bench-recognition variants`); no procedural "
      "shapes. Scenes: 7 fruit apart, drawn only from the 5 models the smallest library holds, "
      "so that every library can name every fruit. Start-up (model views, descriptors) is "
      "excluded.\n")
    w("| pipeline | 5 | 10 | 20 | 50 | fit time ~ n^b | growth |")
    w("|---|---|---|---|---|---|---|")
    for p in ["global", "cshot"]:
        ns = [n for n in [5, 10, 20, 50] if (p, f"library-{n}") in S]
        ts = [S[(p, f"library-{n}")]["median_cpu_ms"] for n in ns]
        bexp = fit_power(ns, ts) if len(ns) > 2 else float("nan")
        growth[("library", p)] = bexp
        cells = [f"{fmt(S[(p, f'library-{n}')]['median_cpu_ms'])} ms"
                 if (p, f"library-{n}") in S else "–" for n in [5, 10, 20, 50]]
        w(f"| {p} | " + " | ".join(cells) +
          f" | b = {fmt(bexp, 2)} | {growth_word(bexp)} |")
    w("")
    w("### Cloud density\n")
    w("The same set-D views with every k-th row and column kept (k = 1..4).\n")
    w("| pipeline | " + " | ".join(f"k={k}" for k in [1, 2, 3, 4]) + " | fit time ~ points^b |")
    w("|---|---|---|---|---|---|")
    for p in OURS:
        ks = [k for k in [1, 2, 3, 4] if (p, f"density-{k}") in S]
        pts = [S[(p, f"density-{k}")]["points"] for k in ks]
        ts = [S[(p, f"density-{k}")]["median_cpu_ms"] for k in ks]
        bexp = fit_power(pts, ts) if len(ks) > 2 else float("nan")
        w(f"| {p} | " + " | ".join(f"{int(n)} pts: {fmt(t)} ms" for n, t in zip(pts, ts)) +
          f" | b = {fmt(bexp, 2)} ({growth_word(bexp)}) |")
    w("")

    # Table 5
    rows5 = b.session_rows
    w("## Table 5 analogue: simulated sorting sessions\n")
    w(f"{len(rows5)} sessions of `sortcell run --fresh` on `configs/fruit_cell.yaml` (the default "
      "cell: synthetic camera, default recogniser, text speech, simulated arm), each on a "
      "generated world (1-3 kinds of fruit, 1-3 of each, baskets left and right) with a "
      "generated typed dialogue: in 40 % of them first an incomplete rule (\"Sort the "
      "plums.\"), in 40 % an invalid one (a fruit not on the table, or the back box the cell "
      "does not have), then one valid rule per kind in one of five phrasings.\n")
    valid = sum(r["valid"] for r in rows5)
    acq = sum(r["acquired"] for r in rows5)
    objs = sum(r["objects"] for r in rows5)
    corr = sum(r["correct"] for r in rows5)
    picks = sum(r["picks"] for r in rows5)
    sim = sum(r["sim_s"] for r in rows5 if r["sim_s"])
    lat = [r["latency_ms"] for r in rows5 if r["latency_ms"] is not None]
    done = sum(1 for r in rows5 if r["completed"])
    w("| measure | value |")
    w("|---|---|")
    w(f"| rule acquisition (valid typed rules in the rule base) | {acq} / {valid} = "
      f"{fmt_pct(acq / valid if valid else float('nan'))} |")
    w(f"| correct sorting (objects in the basket their rule names) | {corr} / {objs} = "
      f"{fmt_pct(corr / objs if objs else float('nan'))} |")
    w(f"| sessions that cleared the table | {done} / {len(rows5)} |")
    w(f"| picks per minute of simulated motion time | {picks} picks / {fmt(sim / 60, 2)} min = "
      f"{fmt(picks / (sim / 60) if sim else float('nan'))} |")
    w(f"| wall time, final command to the program handed to the bus: median / p90 | "
      f"{fmt(med(lat), 0)} / {fmt(pct(lat, 90), 0)} ms ({len(lat)} sessions) |")
    w(f"| wall time per session (process): median | {fmt(med([r['wall_ms'] for r in rows5]), 0)} ms |")
    w("")
    w("Simulated motion time: the program `sortcell program emit` writes for the world's true "
      "map and the valid rules, compiled by `sortcell program compile`, summed over its rows' "
      "durations (the simulator runs those rows on the simulated clock). The latency runs from "
      "the rule matcher's log line for the final command to the language backend's line for "
      "the compiled round program, which the executor sends to the bus next; it includes the "
      "re-perception (rendering and recognition) that precedes every round.\n")

    # Pictures
    w("## What was recognised (`sortcell recognise --image`)\n")
    w("One scene per set, recognised by the default cell (`configs/fruit_cell.yaml`; milk: "
      "`configs/milk_scene.yaml`; OSD: its settings with the fruit library).\n")
    for s, (png, scene) in b.pictures.items():
        w(f"**{s}** ({scene}):\n\n![{s}](benchmarks/{png})\n")

    # Targets
    w("## Where the targets stand\n")
    g_d = S.get(("global", "D"))
    ad_acc = [S[("global", s)] for s in "ABCD" if ("global", s) in S]
    acc_ad = (sum(r["accurate"] * r["truth"] for r in ad_acc) / sum(r["truth"] for r in ad_acc)
              if ad_acc else float("nan"))
    h = S.get(("global", "H"))
    w("| target | measured | met |")
    w("|---|---|---|")
    if g_d:
        w(f"| default recogniser (`global`): median <= 5 ms pipeline time, 7 objects 640x480 | "
          f"{fmt(g_d['median_ms'])} ms wall, {fmt(g_d['median_cpu_ms'])} ms CPU (set D) | "
          f"{'yes' if g_d['median_ms'] <= 5 else 'no'} |")
    w(f"| `global` accurate >= 99.5 % on A-D | {fmt_pct(acc_ad)} | "
      f"{'yes' if acc_ad >= 0.995 else 'no'} |")
    if h:
        w(f"| `global` accurate >= 98 % on H | {fmt_pct(h['accurate'])} | "
          f"{'yes' if h['accurate'] >= 0.98 else 'no'} |")
    for s in ["A", "B", "C", "D", "H"]:
        r_o3d = ratio_to_cshot(S, "open3d", s)
        c, o = S.get(("cshot", s)), S.get(("open3d", s))
        if r_o3d and c and o:
            # accuracy of cshot on the scenes open3d ran
            w(f"| `cshot` >= 3x faster than Open3D at equal or better accuracy, set {s} | "
              f"Open3D/cshot time {fmt(r_o3d, 1)}x; accurate cshot {fmt_pct(c['accurate'])} "
              f"(all scenes) vs Open3D {fmt_pct(o['accurate'])} | "
              f"{'yes' if r_o3d >= 3 and c['accurate'] >= o['accurate'] else 'no'} |")
    for p in ["global", "cshot", "fpfh"]:
        bexp = growth.get(("objects", p))
        if bexp is not None and not math.isnan(bexp):
            w(f"| `{p}` time at most linear in objects | b = {fmt(bexp, 2)} | "
              f"{'yes' if bexp <= 1.15 else 'no'} |")
    for p in ["global", "cshot"]:
        bexp = growth.get(("library", p))
        if bexp is not None and not math.isnan(bexp):
            w(f"| `{p}` time sub-linear in library size | b = {fmt(bexp, 2)} | "
              f"{'yes' if bexp < 0.85 else 'no'} |")
    if valid:
        w(f"| rule acquisition 100 % for valid typed rules | {fmt_pct(acq / valid)} | "
          f"{'yes' if acq == valid else 'no'} |")
    if objs:
        w(f"| correct sorting >= 99 % | {fmt_pct(corr / objs)} | "
          f"{'yes' if corr / objs >= 0.99 else 'no'} |")
    w("")
    if b.notes:
        w("## Notes\n")
        for n in b.notes:
            w(f"- {n}")
        w("")
    w("## Reproduce\n")
    w("```sh\nbench/run.sh" + (" --quick" if b.quick else "") + "    # builds build-bench, "
      "runs everything, rewrites this file and docs/benchmarks/*.png\n```\n")
    w("Raw per-scene results of this run are JSON lines (`results.jsonl` in the run's temporary "
      "folder; `--keep` keeps it). See bench/README.md for each program.\n")
    with open(b.out_md, "w") as f:
        f.write("\n".join(out))


def main():
    ap = argparse.ArgumentParser(description="sortcell benchmarks")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--build", default=os.path.join(ROOT, "build-bench"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "benchmarks.md"))
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    ap.add_argument("--only", default="recognition,scaling,sessions,images",
                    help="comma-separated parts (for trying the bench out)")
    ap.add_argument("--sessions-json", default="",
                    help="write the session rows here (with --only sessions) or read them")
    ap.add_argument("--results-from", default="",
                    help="write the report from these results.jsonl files (comma-separated)")
    ap.add_argument("--note", action="append", default=[], help="a note for the report")
    ap.add_argument("--sets", default="", help="recognition on these of A,B,C,D,H only")
    ap.add_argument("--scaling", default="objects,library,density", help="which scaling curves")
    ap.add_argument("--serial", action="store_true",
                    help="run the sessions after the rest instead of beside it")
    args = ap.parse_args()
    b = Bench(args)
    if args.results_from:
        # Report only, from the results of earlier (parallel) runs of this bench.
        rows, seen = [], set()
        for path in args.results_from.split(","):
            b.results = path
            for r in b.load_rows():  # a scene measured twice counts once
                key = (r["pipeline"], r["set"], r["scene"].split("/sortcell-bench-")[-1]
                       .split("/", 1)[-1])
                if key not in seen:
                    seen.add(key)
                    rows.append(r)
        with open(args.sessions_json) as f:
            b.session_rows = json.load(f)
        b.notes += args.note
        b.pictures = {}
        for s in ["A", "B", "C", "D", "H", "milk", "OSD"]:
            if os.path.exists(os.path.join(b.fig_dir, f"recognise_{s}.png")):
                b.pictures[s] = (f"recognise_{s}.png", "first scene" if s != "OSD" else "last scene")
        write_report(b, rows, args)
        log(f"wrote {b.out_md}")
        return
    parts = args.only.split(",")
    log(f"temporary folder {b.tmp}")
    b.session_rows, b.pictures = [], {}
    child = None
    if not args.serial and "sessions" in parts and len(parts) > 1:
        # Two cores: the sessions run beside the recognition measurements, in a second process.
        args.sessions_json = os.path.join(b.tmp, "sessions.json")
        child = subprocess.Popen([sys.executable, os.path.abspath(__file__), "--only", "sessions",
                                  "--sessions-json", args.sessions_json, "--build", args.build]
                                 + (["--quick"] if args.quick else []))
        parts.remove("sessions")
    if args.only != "sessions":
        b.make_scenes()
    if "recognition" in parts:
        b.recognition()
    if "scaling" in parts:
        b.scaling()
    if "images" in parts:
        b.images()
    if child and child.wait() != 0:
        sys.exit("bench: error: the sessions process failed")
    if "sessions" in parts:
        b.sessions()
        if args.sessions_json:
            with open(args.sessions_json + ".part", "w") as f:
                json.dump(b.session_rows, f)
            os.replace(args.sessions_json + ".part", args.sessions_json)
    elif args.sessions_json:
        # Measured by a parallel `--only sessions` run of this bench: wait for it.
        for _ in range(720):
            if os.path.exists(args.sessions_json):
                break
            time.sleep(5)
        with open(args.sessions_json) as f:
            b.session_rows = json.load(f)
    if args.only == "sessions":
        log(f"wrote {args.sessions_json}")
        return
    write_report(b, b.load_rows(), args)
    log(f"wrote {b.out_md} in {(time.time() - b.t_start) / 60:.1f} min")
    if not args.keep:
        shutil.rmtree(b.tmp, ignore_errors=True)
    else:
        log(f"kept {b.tmp}")


if __name__ == "__main__":
    main()
