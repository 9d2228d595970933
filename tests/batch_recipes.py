#!/usr/bin/env python3
"""The scale-out recipes of docs/batch.md, run as written on a small batch.

A recipe is the fenced code block that follows a `<!-- recipe: NAME -->` line in the document; it
is run unchanged, with `shadelab` found on PATH (a folder holding a link to the built binary) and
a small job file, jobs.json, in the folder it runs in. Its outputs are then compared with an
unsharded run of the same job file: the same file set, byte for byte, and each shard's own summary
(summary-shard-I-of-N.json) listing exactly its slice.

    batch_recipes.py parallel --exe SHADELAB --dir SCRATCH   the GNU parallel recipe (a CTest test)
    batch_recipes.py extract NAME                          print a recipe
    batch_recipes.py setup --exe SHADELAB --dir SCRATCH    write jobs.json, link shadelab, and run
                                                           the unsharded batch into SCRATCH/whole
    batch_recipes.py compare --dir SCRATCH --shards N      check SCRATCH/results against it

scripts/test-slurm.sh uses the last three for the Slurm array job.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(SOURCE, "docs", "batch.md")
SCENES = os.path.join(SOURCE, "data", "scenes")

# Twelve work items at 64x64: a turntable in two methods, a still EXR and a camera path. Over four
# shards of three items, the turntable's job is split across three shards.
JOBS = {"jobs": [
    {"name": "tt", "scene": os.path.join(SCENES, "default.json"), "size": [64, 64],
     "shading": ["flat", "phong"], "output": "tt_{shading}_{frame:02}.png",
     "turntable": {"frames": 4}},
    {"name": "lecture", "scene": os.path.join(SCENES, "lecture_example.json"), "size": [64, 64],
     "output": "lecture.exr"},
    {"name": "path", "scene": os.path.join(SCENES, "default.json"), "size": [64, 64],
     "output": "path_{frame}.png", "frames": 3,
     "camera_path": [{"position": [0, 1, 6]}, {"position": [5, 2, 3], "fov_y": 30}]},
]}
# The file names the job file defines (docs/batch.md "Output names"), written out by hand.
EXPECTED = sorted([f"tt_{s}_{f:02}.png" for s in ("flat", "phong") for f in range(4)] +
                  ["lecture.exr"] + [f"path_{f}.png" for f in range(3)])


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def extract(name, doc=DOC):
    """The fenced block after `<!-- recipe: NAME -->` in `doc`."""
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"<!-- recipe: " + re.escape(name) + r" -->\s*\n```[a-z]*\n(.*?)\n```", text,
                  re.S)
    check(m is not None, f"{doc}: no recipe '{name}' (a <!-- recipe: {name} --> line, then a "
                         "fenced block)")
    return m.group(1) + "\n"


def images(folder):
    """Every file under `folder` but the summaries, relative to it -> its SHA-256."""
    out = {}
    for root, _, names in os.walk(folder):
        for n in names:
            path = os.path.join(root, n)
            rel = os.path.relpath(path, folder)
            if re.fullmatch(r"summary(-shard-\d+-of-\d+)?\.json", rel):
                continue
            with open(path, "rb") as f:
                out[rel] = hashlib.sha256(f.read()).hexdigest()
    return out


def same_pixels(a, b):
    """Every channel of every pixel equal (OpenImageIO's oiiotool, another implementation). For
    EXR, whose header holds the time it was written (OpenImageIO's DateTime attribute), so that
    two runs a second apart are never byte-identical."""
    r = subprocess.run(["oiiotool", "--fail", "0", "--warn", "0", a, b, "--diff"],
                       capture_output=True, text=True)
    return r.returncode == 0


def environment(scratch):
    env = dict(os.environ)
    env["PATH"] = os.path.join(scratch, "bin") + os.pathsep + env.get("PATH", "")
    env["SHADELAB_VALIDATION"] = "1"  # a validation message fails the batch
    return env


def setup(exe, scratch):
    """A fresh scratch folder: bin/shadelab, jobs.json, and the unsharded run in whole/."""
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(os.path.join(scratch, "bin"))
    os.symlink(os.path.abspath(exe), os.path.join(scratch, "bin", "shadelab"))
    with open(os.path.join(scratch, "jobs.json"), "w", encoding="utf-8") as f:
        json.dump(JOBS, f, indent=2)
    r = subprocess.run([os.path.join(scratch, "bin", "shadelab"), "batch", "jobs.json", "--out", "whole", "--progress", "none"],
                       cwd=scratch, env=environment(scratch), capture_output=True, text=True)
    check(r.returncode == 0, f"the unsharded batch failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    whole = images(os.path.join(scratch, "whole"))
    check(sorted(whole) == EXPECTED, f"the unsharded batch wrote {sorted(whole)}, "
                                     f"not {EXPECTED}")
    check(len(set(whole.values())) == len(whole), "two outputs of the unsharded batch are equal: "
                                                  "frames, methods and cameras must differ")
    check(os.path.isfile(os.path.join(scratch, "whole", "summary.json")),
          "the unsharded batch wrote no whole/summary.json")


def summaries(scratch, shards):
    """Each shard's summary, checked against its shard and the files; returns them in order."""
    results = os.path.join(scratch, "results")
    listed = []
    out = []
    for i in range(shards):
        path = os.path.join(results, f"summary-shard-{i}-of-{shards}.json")
        check(os.path.isfile(path), f"shard {i}/{shards} wrote no {path}")
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
        check(s["shard"] == {"index": i, "count": shards}, f"{path}: shard is {s['shard']}")
        check(s["status"] == "ok", f"{path}: status {s['status']}, error {s['error']}")
        for job in s["jobs"]:
            listed += [os.path.relpath(os.path.join(scratch, o), results) for o in job["outputs"]]
        out.append(s)
    check(sorted(listed) == EXPECTED,
          f"the shards' summaries list {sorted(listed)} (duplicates?), not {EXPECTED}")
    check(sum(s["frames"] for s in out) == len(EXPECTED), "the shards' frames do not add up")
    return out


def compare(scratch, shards):
    """The shards' outputs in results/ equal the unsharded run's in whole/, byte for byte."""
    whole = images(os.path.join(scratch, "whole"))
    sharded = images(os.path.join(scratch, "results"))
    check(sorted(sharded) == sorted(whole),
          f"the shards wrote {sorted(sharded)}, the unsharded run {sorted(whole)}")
    differ = [n for n in whole if whole[n] != sharded[n] and
              not (n.endswith(".exr") and same_pixels(os.path.join(scratch, "whole", n),
                                                      os.path.join(scratch, "results", n)))]
    check(not differ, f"not identical to the unsharded run: {differ}")
    return summaries(scratch, shards)


def run_recipe(script, scratch):
    return subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=scratch,
                          env=environment(scratch), capture_output=True, text=True)


def parallel(exe, scratch):
    """The GNU parallel recipe: run as written, compared, then run again (nothing to do)."""
    check(shutil.which("parallel"), "GNU parallel is not installed (scripts/install-deps.sh)")
    script = extract("gnu-parallel")
    shards = len(re.search(r":::((?: \d+)+)", script).group(1).split())
    setup(exe, scratch)
    start = time.monotonic()
    r = run_recipe(script, scratch)
    check(r.returncode == 0, f"the recipe failed ({r.returncode}):\n{script}{r.stdout}{r.stderr}")
    print(f"recipe: {shards} shards in {time.monotonic() - start:.1f} s")
    compare(scratch, shards)
    for i in range(shards):  # what each shard says on stdout: where its JSON went
        line = f"summary: results/summary-shard-{i}-of-{shards}.json\n"
        check(line in r.stdout, f"no '{line.strip()}' on stdout:\n{r.stdout}")
    check("{" not in r.stdout, f"JSON on stdout:\n{r.stdout}")

    # Again, as a retried array would: --resume leaves nothing to do, and it says so.
    stamps = {n: os.stat(os.path.join(scratch, "results", n)).st_mtime_ns for n in EXPECTED}
    r = run_recipe(script, scratch)
    check(r.returncode == 0, f"the rerun failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    out = r.stdout + r.stderr
    check(out.count("nothing to do") == 2 * shards, f"each shard must say 'nothing to do' on "
                                                    f"stderr and stdout:\n{out}")
    check("ETA" not in out and "0/0" not in out, f"a progress line with nothing to do:\n{out}")
    for n, stamp in stamps.items():
        check(os.stat(os.path.join(scratch, "results", n)).st_mtime_ns == stamp,
              f"the rerun rewrote {n}")
    for s in summaries(scratch, shards):
        check(s["rendered"] == 0 and s["resumed"] == s["frames"],
              f"shard {s['shard']}: rendered {s['rendered']}, resumed {s['resumed']}")
    print(f"ok: {shards} shards equal the unsharded run; the rerun had nothing to do")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("action", choices=["parallel", "extract", "setup", "compare"])
    p.add_argument("name", nargs="?", help="the recipe (extract)")
    p.add_argument("--exe", help="the shadelab binary")
    p.add_argument("--dir", help="scratch folder (emptied)")
    p.add_argument("--shards", type=int)
    a = p.parse_args()
    if a.dir:
        a.dir = os.path.abspath(a.dir)  # the recipes run in it
    try:
        if a.action == "extract":
            sys.stdout.write(extract(a.name))
        elif a.action == "setup":
            setup(a.exe, a.dir)
        elif a.action == "compare":
            compare(a.dir, a.shards)
            print(f"ok: {a.shards} shards equal the unsharded run")
        else:
            parallel(a.exe, a.dir)
    except Failure as e:
        print(f"batch_recipes.py: FAILED: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
