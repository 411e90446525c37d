"""The progress line: what it says as the stages end and backtracks happen, on a terminal only."""

from __future__ import annotations

import io

import fake_plugin
import pytest
import rich.console
from fake_plugin import FAKE_OVERRIDES
from tampkit_plugins.progress import ProgressDisplay

from tampkit import hookimpl, testing


@pytest.mark.parametrize("terminal", [True, False], ids=["terminal", "pipe"])
def test_the_line_follows_stages_failures_and_backtracks(monkeypatch, terminal):
    shown: list[str] = []
    display = ProgressDisplay()

    class Watcher:
        """Reads the line after each event the display heard (pluggy calls the plugin
        registered last first: the watcher is registered before the display)."""

        @hookimpl
        def tampkit_on_stage_end(self, report):
            shown.append(str(display._status.renderable.text) if display._status else "")

        @hookimpl
        def tampkit_on_backtrack(self, event):
            shown.append(str(display._status.renderable.text) if display._status else "")

    real = rich.console.Console

    def console(**kwargs):
        return real(file=io.StringIO(), force_terminal=terminal)

    monkeypatch.setattr(rich.console, "Console", console)
    overrides = [*FAKE_OVERRIDES, "++motion.params.fail_first=1"]
    testing.run(overrides, plugins={"fake": fake_plugin, "watcher": Watcher(), "display": display})
    if not terminal:
        assert set(shown) == {""}
        return
    title = "tray_a with kuka"
    assert shown == [
        f"{title}: planning symbolically (backtracks: 0 geometric, 0 symbolic)",
        f"{title}: generating geometry (backtracks: 0 geometric, 0 symbolic)",
        f"{title}: planning motions (backtracks: 0 geometric, 0 symbolic)",
        shown[3],
        f"{title}: backtracking geometrically (backtracks: 1 geometric, 0 symbolic)",
        f"{title}: planning motions (backtracks: 1 geometric, 0 symbolic)",
        f"{title}: simulating (backtracks: 1 geometric, 0 symbolic)",
        f"{title}: the plan passed the physics check (backtracks: 1 geometric, 0 symbolic)",
    ]
    assert shown[3].startswith(f"{title}: motion failed (no_path) after ") and "1 geometric" not in shown[3]
