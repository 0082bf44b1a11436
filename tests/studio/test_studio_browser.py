"""The studio in a real headless Chromium: place blocks by clicking, save, learn, see the program, run
(the agent of `spg do`) and watch the replay."""

from __future__ import annotations

from pathlib import Path

from spg.demos.schema import load_demonstration
from tests.studio.browser import chromium_driver, click_cell, quit_driver, status_after, wait_for


def test_build_save_learn_and_run_in_the_browser(studio_url: str, tmp_path: Path) -> None:
    d = chromium_driver(str(tmp_path / "profile"))  # skips (fails when CI=true) without a browser
    from selenium.webdriver.support.ui import Select

    try:
        d.get(studio_url)
        wait_for(d, "window.studio && window.studio.ready", 30)
        Select(d.find_element("id", "color")).select_by_value("green")
        Select(d.find_element("id", "shape")).select_by_value("lego")
        saved = []
        for n in (2, 3):
            d.find_element("id", "clear").click()
            for z in range(n):
                click_cell(d, [0, 0, z])
            click_cell(d, [0, 0, n])  # one too many: undo it
            d.find_element("id", "undo").click()
            placed = d.execute_script("return window.studio.placements()")
            assert placed == [{"cell": [0, 0, z], "color": "green", "shape": "lego"} for z in range(n)]
            box = d.find_element("id", "instruction")
            box.clear()
            box.send_keys(f"build a tower of size {n} using green lego")
            text = status_after(d, "save")
            assert text.startswith("saved "), text
            saved.append(text.split()[1])
        demo = load_demonstration(saved[-1])
        assert demo.instruction == "build a tower of size 3 using green lego" and len(demo.keyframes) == 4
        assert d.find_element("id", "concept").get_attribute("value") == "tower"
        assert "tower: 2 demonstrations" in d.find_element("id", "demos").text

        text = status_after(d, "learn")
        assert text.startswith("learned tower from 2 demonstration(s)"), text
        program = d.find_element("id", "program").text
        assert program.startswith("def tower(") and "for " in program and "keep_at_head" in program

        # run through the agent of `spg do`: the instruction as read, every check on the final scene
        d.find_element("id", "run-instruction").send_keys(
            "build a tower of size 5 such that no block has the same color as the block on top of it"
        )
        text = status_after(d, "run")
        assert text == "tower(5, filter('any', 'any')): 5 blocks placed, all checks satisfied", text
        understood = d.find_element("id", "understood").text
        assert understood.startswith("understood: Build a tower of size 5"), understood
        checks = [li.text for li in d.find_elements("css selector", "#checks li")]
        assert len(checks) == 2 and all(c.startswith("ok: ") for c in checks), checks
        wait_for(d, "window.studio.replayDone", 30)
    finally:
        quit_driver(d)
