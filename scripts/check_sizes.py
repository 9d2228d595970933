#!/usr/bin/env python3
"""Fails when a file of engine/ or apps/ passes 800 lines or a function passes 90.

A function that needs more is two functions, a file that needs more is two concepts
(../shared/STYLE.md, habit 1; CONTRIBUTING.md). The sources are clang-formatted, so a function
defined at namespace scope starts at column 0 and its body ends with a lone "}" at column 0;
that is all this reads (functions defined inside a class body are not measured).

Usage: check_sizes.py [--root DIR] [--list N]   (--list: print the N longest functions)
       check_sizes.py --self-test
"""
import argparse
import os
import re
import sys
import tempfile

MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 90
FOLDERS = ("engine", "apps")
NOT_A_FUNCTION = re.compile(
    r"^(//|/\*|\*|#|}|namespace\b|struct\b|class\b|enum\b|union\b|using\b|typedef\b|"
    r"static_assert\b|extern\b|template\s*<[^>]*>\s*(struct|class)\b)")


def functions(lines):
    """(first line number, line count, signature) of each namespace-scope function body."""
    found, i = [], 0
    while i < len(lines):
        line = lines[i]
        if not line or line[0].isspace() or NOT_A_FUNCTION.match(line) or "(" not in line:
            i += 1
            continue
        # The signature runs until the line that opens the body, unless a ';' ends it first.
        j = i
        while j < len(lines) and not lines[j].rstrip().endswith("{") and ";" not in lines[j]:
            j += 1
        if j == len(lines) or ";" in lines[j] and not lines[j].rstrip().endswith("{"):
            i = j + 1
            continue
        if lines[j].rstrip().endswith("{") and lines[j].rstrip().endswith("= {"):
            i = j + 1  # an initialiser, not a body
            continue
        k = j + 1
        while k < len(lines) and lines[k].rstrip() != "}":
            if lines[k] and not lines[k][0].isspace() and not lines[k].startswith(("#", "//")):
                break  # a column-0 line inside: not a body we can measure
            k += 1
        if k < len(lines) and lines[k].rstrip() == "}":
            found.append((i + 1, k - i + 1, line.strip()))
            i = k + 1
        else:
            i = j + 1
    return found


def measure(root):
    files, funcs = [], []
    for folder in FOLDERS:
        for dirpath, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if not name.endswith((".h", ".cpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8", errors="replace") as f:
                    lines = f.read().split("\n")
                if lines and lines[-1] == "":
                    lines.pop()
                files.append((rel, len(lines)))
                funcs += [(rel, first, count, sig) for first, count, sig in functions(lines)]
    return files, funcs


def problems(root):
    files, funcs = measure(root)
    out = [f"{rel}: {n} lines (at most {MAX_FILE_LINES}: split it by concept)"
           for rel, n in files if n > MAX_FILE_LINES]
    out += [f"{rel}:{first}: {count}-line function (at most {MAX_FUNCTION_LINES}): {sig[:70]}"
            for rel, first, count, sig in funcs if count > MAX_FUNCTION_LINES]
    return out


def self_test():
    body = "\n".join(f"  x += {i};" for i in range(MAX_FUNCTION_LINES))
    long_function = f"int f(int x) {{\n{body}\n  return x;\n}}\n"
    short_function = "int g(int x,\n      int y) {\n#ifdef X\n  return x + y;\n#endif\n}\n"
    cases = {
        "clean": ({"engine/a/a.cpp": short_function}, None),
        "long function": ({"engine/a/a.cpp": short_function + long_function},
                          f"engine/a/a.cpp:7: {MAX_FUNCTION_LINES + 3}-line function"),
        "long file": ({"apps/x/m.cpp": "// x\n" * (MAX_FILE_LINES + 1)},
                      f"apps/x/m.cpp: {MAX_FILE_LINES + 1} lines"),
    }
    failures = 0
    for name, (planted, expected) in cases.items():
        with tempfile.TemporaryDirectory() as root:
            for rel, text in planted.items():
                os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
                with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                    f.write(text)
            found = problems(root)
        ok = not found if expected is None else any(expected in p for p in found)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {found or 'no problem reported'}")
        failures += not ok
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."))
    parser.add_argument("--list", type=int, default=0)
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    root = os.path.abspath(args.root)
    if args.list:
        _, funcs = measure(root)
        for rel, first, count, sig in sorted(funcs, key=lambda f: -f[2])[: args.list]:
            print(f"{count:5d}  {rel}:{first}  {sig[:80]}")
        return 0
    found = problems(root)
    for p in found:
        print(p)
    if not found:
        print(f"check_sizes: every file ≤ {MAX_FILE_LINES} lines, every function ≤ "
              f"{MAX_FUNCTION_LINES}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
