"""Take docs/studio.png: the studio in headless Chromium after building, saving and learning a castle.

    PYTHONPATH=. python docs/studio_screenshot.py        # needs chromium, chromium-driver, selenium

The library learns `tower` and `castle` from demonstrations made through the API (no program
written anywhere); the page then shows a castle of size 3 placed by clicking and the learned program.
"""

from __future__ import annotations

import io
import sys
import tempfile
from pathlib import Path

from PIL import Image

from spg.studio.api import Studio, StudioConfig
from spg.studio.server import StudioServer
from tests.studio.browser import chromium_driver, click_cell, quit_driver, status_after, wait_for
from tests.studio.conftest import call


def main(out: Path) -> None:
    """Serve a fresh studio, drive the page, save a palette PNG of the window."""
    work = Path(tempfile.mkdtemp(prefix="spg-studio-shot-"))
    with StudioServer(Studio(StudioConfig(work, work / "library.json")), port=0) as server:
        url = server.url
        for n in (2, 3):
            cells = [{"cell": [0, 0, z], "color": "blue", "shape": "dice"} for z in range(n)]
            call(
                url + "api/demos",
                "POST",
                {"instruction": f"build a tower of size {n} using blue dice", "placements": cells},
            )
        call(url + "api/learn", "POST", {"concept": "tower"})
        for n in (2, 3, 4):
            cells = [{"cell": [x, 0, z], "color": "red", "shape": "lego"} for x in range(n) for z in range(2)]
            call(
                url + "api/demos",
                "POST",
                {"instruction": f"build a castle of size {n} using red lego", "placements": cells},
            )
        d = chromium_driver()
        try:
            d.get(url)
            wait_for(d, "window.studio && window.studio.ready", 30)
            d.execute_script(
                "document.getElementById('color').value = 'red'; document.getElementById('shape').value = 'lego'"
            )
            for x in range(3):
                for z in range(2):
                    click_cell(d, [x, 0, z])
            d.find_element("id", "instruction").send_keys("build a castle of size 3 using red lego")
            d.find_element("id", "concept").send_keys("castle")
            print(status_after(d, "learn"))
            d.find_element("id", "run-instruction").send_keys("build a castle of size 6 using green cubes")
            png = d.get_screenshot_as_png()
        finally:
            quit_driver(d)
    image = Image.open(io.BytesIO(png)).convert("RGB").crop((0, 0, 1400, 680)).quantize(colors=96)
    image.save(out, optimize=True)
    print(f"{out}: {out.stat().st_size // 1024} KiB")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("studio.png"))
