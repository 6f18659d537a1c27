#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The house rules of tools/ (docs/tools.md, "Where things go"), checked on the tree:

  - tools/ holds only its six folders, its CMakeLists.txt and the two requirements files;
  - cli/ and bench/: one C/C++ file per program, named as the program its CMakeLists.txt builds
    (bench/: good-bench-*), plus Python/shell drivers in bench/; no program without its file;
  - common/: libraries only (no main()); eval/: Python only; scripts/: shell (and the MISRA baseline);
  - no tool includes a header from tests/ or puts tests/ on Python's sys.path.

    check_house.py REPO_ROOT
Prints one line per violation and exits 1 when there is any.
"""
import os
import re
import sys

FOLDERS = {"common", "cli", "bench", "eval", "verify", "scripts"}
TOP_FILES = {"CMakeLists.txt", "requirements.txt", "requirements-nodeps.txt"}


def files(d):
    return sorted(f for f in os.listdir(d) if os.path.isfile(os.path.join(d, f)))


def programs(cmake_text):
    """Executables a tools/ CMakeLists.txt builds: add_executable(NAME ...), good_cli(NAME ...), good_bench(...)."""
    return set(re.findall(r"^\s*(?:add_executable|good_cli|good_bench)\(\s*([\w.-]+)", cmake_text, re.M))


def main():
    root = sys.argv[1]
    tools = os.path.join(root, "tools")
    bad = []
    for e in sorted(os.listdir(tools)):
        p = os.path.join(tools, e)
        if os.path.isdir(p) and e not in FOLDERS and e != "__pycache__":
            bad.append(f"tools/{e}/: not one of the folders {sorted(FOLDERS)}")
        if os.path.isfile(p) and e not in TOP_FILES:
            bad.append(f"tools/{e}: a file at the top of tools/ (it goes into one of its folders)")
    for d in ("cli", "bench", "verify"):
        cm = os.path.join(tools, d, "CMakeLists.txt")
        progs = programs(open(cm).read()) if os.path.exists(cm) else set()
        srcs = {os.path.splitext(f)[0] for f in files(os.path.join(tools, d)) if f.endswith((".c", ".cpp"))}
        for s in sorted(srcs - progs):
            if d == "verify" and s == "qemu_insn":  # a qemu plugin that worst_case.py builds, not a program of ours
                continue
            bad.append(f"tools/{d}/{s}: a source file that is not named as a program of tools/{d}/CMakeLists.txt")
        for p in sorted(progs - srcs):
            bad.append(f"tools/{d}: the program {p} has no file named after it")
        if d == "bench":
            for s in sorted(srcs):
                if not s.startswith("good-bench-"):
                    bad.append(f"tools/bench/{s}: a benchmark program is named good-bench-*")
    for f in files(os.path.join(tools, "common")):
        if f.endswith((".c", ".cpp")) and re.search(r"\bint\s+main\s*\(", open(os.path.join(tools, "common", f)).read()):
            bad.append(f"tools/common/{f}: has a main(): programs go into cli/, bench/ or verify/")
    for f in files(os.path.join(tools, "eval")):
        if not f.endswith(".py"):
            bad.append(f"tools/eval/{f}: eval/ holds the Python evaluators only")
    for f in files(os.path.join(tools, "scripts")):
        if not f.endswith((".sh", ".txt")):
            bad.append(f"tools/scripts/{f}: scripts/ holds shell scripts (and the MISRA baseline) only")
    test_headers = set()
    for dp, _, fs in os.walk(os.path.join(root, "tests")):
        test_headers |= {f for f in fs if f.endswith(".h")}
    for dp, _, fs in os.walk(tools):
        for f in fs:
            p = os.path.join(dp, f)
            rel = os.path.relpath(p, root)
            if f.endswith((".c", ".cpp", ".h")):
                for inc in re.findall(r'^\s*#\s*include\s+"([^"]+)"', open(p).read(), re.M):
                    if os.path.basename(inc) in test_headers or "tests/" in inc:
                        bad.append(f"{rel}: includes {inc} from tests/")
            elif f.endswith(".py"):
                for ln in open(p):
                    if "sys.path" in ln and "tests" in ln:
                        bad.append(f"{rel}: puts tests/ on sys.path: {ln.strip()}")
            elif f == "CMakeLists.txt":
                if re.search(r"\btests/", re.sub(r"#.*", "", open(p).read())):
                    bad.append(f"{rel}: reaches into tests/")
    for b in bad:
        print("FAIL", b)
    print(f"house: {len(bad)} violations")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
