# SPDX-License-Identifier: MIT
"""The rule for tests on ../shared/data: run where it is, skip with a clear message (exit 77) in a
user's clone without it, and fail in CI (CI set), where it is always present."""
import os


def missing(path):
    """None when path exists; else the exit code to return (77 skipped, 1 in CI), after a message."""
    if os.path.exists(path):
        return None
    if os.environ.get("CI"):
        print(f"{path} is missing, and CI must have it")
        return 1
    print(f"SKIPPED: {path} not found (the real-data tests need ../shared/data beside the clone)")
    return 77
