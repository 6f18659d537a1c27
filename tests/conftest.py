# SPDX-License-Identifier: MIT
"""pytest under ctest: a run that skipped any test is not a pass. It exits 77 (ctest's skip, with the
skipped tests named), or 1 where GOOD_NO_SKIP is set (.ci/run), so a skip can never hide inside a
passing ctest line."""
import os


def pytest_sessionfinish(session, exitstatus):
    tr = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = tr.stats.get("skipped", []) if tr is not None else []
    if not skipped or exitstatus != 0:
        return
    names = ", ".join(getattr(r, "nodeid", "?") for r in skipped)
    if os.environ.get("GOOD_NO_SKIP"):
        print(f"\nFAIL: {len(skipped)} skipped and GOOD_NO_SKIP is set: {names}")
        session.exitstatus = 1
    else:
        print(f"\nSKIPPED (exit 77): {len(skipped)} of the tests skipped: {names}")
        session.exitstatus = 77
