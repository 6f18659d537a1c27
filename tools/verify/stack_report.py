#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Worst-case stack of every public entry point of the library, from gcc's
-fstack-usage / -fcallgraph-info=su output (.ci files next to the objects).

    stack_report.py BUILD_DIR [--max-bytes N] [--out FILE]

For each public function (good_*, defined in lib/) it walks the call graph
and adds the frames of the deepest path. Calls into other libraries (libm,
libc, NLopt, ...) are listed as such: their frames are not in the figure.
Fails (exit 1) on recursion, on a frame of dynamic size in a path, or when a
figure exceeds --max-bytes.
"""
import argparse
import os
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r"\\n(\d+) bytes \(([^)]*)\)")


def load(build_dir):
    frames, kinds, edges = {}, {}, {}
    for root, _, files in os.walk(build_dir):
        if "/lib/" not in root.replace(os.sep, "/") + "/":
            continue
        for f in files:
            if not f.endswith(".ci"):
                continue
            for line in open(os.path.join(root, f), errors="replace"):
                m = NODE.search(line)
                if m:
                    b = BYTES.search(m.group(2))
                    if b:
                        frames[m.group(1)] = int(b.group(1))
                        kinds[m.group(1)] = b.group(2)
                    continue
                m = EDGE.search(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, kinds, edges


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build_dir")
    ap.add_argument("--max-bytes", type=int, default=0)
    ap.add_argument("--out")
    args = ap.parse_args()
    frames, kinds, edges = load(args.build_dir)
    if not frames:
        print(f"no .ci files under {args.build_dir}/lib: build with gcc (-fcallgraph-info=su)")
        return 1
    memo, problems, externals = {}, [], set()

    def worst(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            problems.append("recursion: " + " -> ".join(stack + [fn]))
            return 0, [fn]
        if fn not in frames:
            externals.add(fn)
            return 0, [fn + " (external)"]
        if kinds[fn] not in ("static", "dynamic,bounded"):
            problems.append(f"{fn}: frame is {kinds[fn]}")
        best, path = 0, []
        for callee in sorted(edges.get(fn, ())):
            b, p = worst(callee, stack + [fn])
            if b > best:
                best, path = b, p
        memo[fn] = (frames[fn] + best, [fn] + path)
        return memo[fn]

    public = sorted(f for f in frames if ":" not in f and f.startswith("good_"))
    rows = [(worst(f, [])[0], f, worst(f, [])[1]) for f in public]
    rows.sort(key=lambda r: (-r[0], r[1]))
    lines = ["| public entry point | worst-case stack (bytes) | deepest path |", "|---|---:|---|"]
    for b, f, p in rows:
        short = " > ".join(x.split(":")[-1] for x in p)
        lines.append(f"| `{f}` | {b} | {short} |")
    ext = sorted(e for e in externals)
    lines.append("")
    lines.append("Calls into other libraries (frames not included): " + (", ".join(ext) if ext else "none"))
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text + "\n")
    top = rows[0] if rows else (0, "none", [])
    print(f"\ndeepest public entry point: {top[1]}, {top[0]} bytes")
    for p in problems:
        print("PROBLEM:", p)
    if args.max_bytes and top[0] > args.max_bytes:
        print(f"FAIL: {top[0]} bytes > --max-bytes {args.max_bytes}")
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
