#!/usr/bin/env python3
"""Fails when an #include goes up or sideways between the engine's layers.

Every layer takes its own CMake target engine/NAME, declared in engine/CMakeLists.txt with
`shadelab_layer(NAME ... LAYERS A B ...)`, and may include only its own headers, those of the
layers it lists and what they list in turn. The CMake file is the one table: this script reads
it, so the build's link graph and the code's include graph cannot drift apart. Separate targets
alone would not enforce it: every layer exports engine/ as its include root, so a header-only
type from a layer above would compile anyway.

Checked:
  - each layer lists only layers declared before it (the graph has no cycle);
  - every folder of engine/ is a declared layer;
  - every #include "x/..." in engine/L reaches L itself or a layer below it ("shadelab/..." is
    the GLSL side of the ABI layer, abi, and so is "controls/...");
  - apps/ may include any layer and apps/; benchmarks/ and fuzz/ any layer, never apps/.

Usage: check_layers.py [--root DIR]   (prints one line per problem; exit 1 if any)
       check_layers.py --self-test    (plants each kind of problem in a scratch tree)
"""
import argparse
import os
import re
import sys
import tempfile

KEYWORDS = {"SOURCES", "LAYERS", "LIBS", "PRIVATE_LIBS"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
# The GLSL headers shared with C++ (shaders/include/shadelab) and the negative controls beside
# them (shaders/include/controls) belong to the ABI layer.
ALIASES = {"shadelab": "abi", "controls": "abi"}


def read_layers(cmake_text):
    """[(name, [listed layers])] in declaration order."""
    text = re.sub(r"#[^\n]*", "", cmake_text)
    layers = []
    for m in re.finditer(r"\bshadelab_layer\s*\(([^)]*)\)", text):
        tokens = m.group(1).split()
        name, listed, section = tokens[0], [], None
        for t in tokens[1:]:
            if t in KEYWORDS:
                section = t
            elif section == "LAYERS":
                listed.append(t)
        layers.append((name, listed))
    return layers


def closures(layers):
    """Problems with the declarations, and each layer's reachable set (itself included)."""
    problems, below = [], {}
    for name, listed in layers:
        if name in below:
            problems.append(f"engine/CMakeLists.txt: layer {name} is declared twice")
        reach = {name}
        for dep in listed:
            if dep not in below:
                problems.append(
                    f"engine/CMakeLists.txt: layer {name} lists {dep}, which is not declared "
                    f"before it (layers must form a stack: no cycle, no forward reference)")
                continue
            reach |= below[dep]
        below[name] = reach
    return problems, below


def sources(folder):
    for dirpath, _, files in os.walk(folder):
        for f in sorted(files):
            if f.endswith((".h", ".cpp", ".hpp", ".inl")):
                yield os.path.join(dirpath, f)


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m and "/" in m.group(1):
                top = m.group(1).split("/")[0]
                yield number, m.group(1), ALIASES.get(top, top)


def check(root):
    engine = os.path.join(root, "engine")
    with open(os.path.join(engine, "CMakeLists.txt"), encoding="utf-8") as f:
        layers = read_layers(f.read())
    problems, reach = closures(layers)
    for entry in sorted(os.listdir(engine)):
        if os.path.isdir(os.path.join(engine, entry)) and entry not in reach:
            problems.append(f"engine/{entry}/: a folder that is not a layer (add a "
                            f"shadelab_layer to engine/CMakeLists.txt)")

    def check_folder(folder, allowed_for, what):
        for path in sources(os.path.join(root, folder)):
            rel = os.path.relpath(path, root)
            allowed = allowed_for(rel)
            if allowed is None:
                continue
            for number, target, top in includes(path):
                if top in allowed:
                    continue
                if top not in reach and top not in ("apps", "tests", "benchmarks", "fuzz"):
                    continue  # a path relative to the file's folder or a system header
                listed = ", ".join(sorted(allowed - {what(rel)})) or "nothing"
                problems.append(f"{rel}:{number}: includes {target}, but {top} is not below "
                                f"{what(rel)} (it may include: {listed})")

    layer_of = lambda rel: rel.split(os.sep)[1]
    check_folder("engine", lambda rel: reach.get(layer_of(rel)), layer_of)
    every_layer = set(reach)
    if os.path.isdir(os.path.join(root, "apps")):
        check_folder("apps", lambda rel: every_layer | {"apps"}, lambda rel: "apps")
    for folder in ("benchmarks", "fuzz"):
        if os.path.isdir(os.path.join(root, folder)):
            check_folder(folder, lambda rel: every_layer | {folder}, lambda rel, f=folder: f)
    return problems


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def self_test():
    """Each planted problem must be reported, and the clean tree must pass."""
    cmake = ("shadelab_layer(core SOURCES a.cpp)\n"
             "shadelab_layer(abi)\n"
             "shadelab_layer(scene SOURCES s.cpp LAYERS core abi)\n"
             "shadelab_layer(io SOURCES r.cpp\n  LAYERS scene LIBS x) # a comment (LAYERS gpu)\n")
    # name: (planted files, a text the report must contain; None: no report at all)
    cases = {
        "clean": ({}, None),
        "upward include": ({"engine/scene/s.h": '#include "io/r.h"\n'},
                           "engine/scene/s.h:1: includes io/r.h, but io is not below scene"),
        "sideways include at the bottom": ({"engine/core/a.h": '#include "abi/t.h"\n'},
                                           "abi is not below core"),
        "upward include of a GLSL header": ({"engine/core/a.h": '#include "shadelab/x.h"\n'},
                                            "includes shadelab/x.h, but abi is not below core"),
        "cycle": ({"engine/CMakeLists.txt": cmake.replace("LAYERS core abi", "LAYERS core io")},
                  "layer scene lists io, which is not declared before it"),
        "folder without a layer": ({"engine/extra/e.h": "\n"}, "engine/extra/: a folder"),
        "engine includes an app": ({"engine/io/r.cpp": '#include "apps/shadelab/commands.h"\n'},
                                   "apps is not below io"),
        "benchmark includes an app": ({"benchmarks/b.cpp": '#include "apps/shadelab/x.h"\n'},
                                      "apps is not below benchmarks"),
    }
    failures = 0
    for name, (planted, expected) in cases.items():
        with tempfile.TemporaryDirectory() as root:
            write(root, "engine/CMakeLists.txt", cmake)
            write(root, "engine/core/a.h", '#include <vector>\n#include "core/b.h"\n')
            write(root, "engine/abi/t.h", '#include "shadelab/config.h"\n')
            write(root, "engine/scene/s.h", '#include "core/a.h"\n#include "abi/t.h"\n')
            write(root, "engine/io/r.cpp", '#include "scene/s.h"\n#include "core/a.h"\n')
            write(root, "apps/shadelab/main.cpp", '#include "io/r.h"\n#include "apps/x.h"\n')
            write(root, "benchmarks/b.cpp", '#include "io/r.h"\n')
            for rel, text in planted.items():
                write(root, rel, text)
            problems = check(root)
        ok = not problems if expected is None else any(expected in p for p in problems)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {problems or 'no problem reported'}")
        failures += not ok
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."))
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    problems = check(os.path.abspath(args.root))
    for p in problems:
        print(p)
    if not problems:
        print("check_layers: every include goes down the layer stack")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
