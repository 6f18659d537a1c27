#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fails when the generated block of docs/MEMORY.md differs from what
good-memreport prints, so the document follows the code.

    check_memory_doc.py GOOD_MEMREPORT docs/MEMORY.md [--update] [--block NAME]

--block NAME checks the block between <!-- memreport-NAME:begin --> and <!-- memreport-NAME:end -->
(good-memreport-nusc: NAME nusc, the nuScenes capacities).
"""
import subprocess
import sys


def main():
    exe, doc = sys.argv[1], sys.argv[2]
    name = sys.argv[sys.argv.index("--block") + 1] if "--block" in sys.argv else ""
    tag = "memreport" + ("-" + name if name else "")
    BEGIN, END = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    fresh = subprocess.run([exe], capture_output=True, text=True, check=True).stdout.strip()
    text = open(doc).read()
    head, rest = text.split(BEGIN, 1)
    body, tail = rest.split(END, 1)
    if "--update" in sys.argv:
        open(doc, "w").write(head + BEGIN + "\n" + fresh + "\n" + END + tail)
        print(f"updated {doc}")
        return 0
    if body.strip() != fresh:
        print(f"{doc} is out of date with good-memreport; run:\n  {sys.argv[0]} {exe} {doc} --update"
              + (f" --block {name}" if name else ""))
        print("--- generated ---\n" + fresh)
        return 1
    print(f"{doc}: generated block matches good-memreport ({len(fresh.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
