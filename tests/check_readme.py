#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The README's quick start must be examples/quickstart.c, byte for byte
(the example is compiled and run by the build and the tests).

    check_readme.py README.md examples/quickstart.c
"""
import re
import sys


def main():
    readme, example = open(sys.argv[1]).read(), open(sys.argv[2]).read()
    blocks = re.findall(r"```c\n(.*?)```", readme, flags=re.S)
    if not blocks:
        print(f"{sys.argv[1]}: no ```c block")
        return 1
    if blocks[0] != example:
        print(f"{sys.argv[1]}: the first ```c block differs from {sys.argv[2]}; paste the example in")
        return 1
    print(f"README quick start == {sys.argv[2]} ({len(example.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
