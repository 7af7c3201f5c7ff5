"""examples/formation_containment.py runs and draws the report's Sim 3 figure."""

import struct
import subprocess
import sys

from conftest import SOURCE_DIR


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    width, height = struct.unpack(">II", data[16:24])
    return width, height, len(data)


def test_formation_containment_example_writes_the_figure(out_dir):
    png = out_dir / "formation_containment.png"
    png.unlink(missing_ok=True)
    done = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "formation_containment.py"),
                           "--out", str(png)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr  # 1 = followers not inside the hull
    assert "followers inside the hull 2/2 (summary: 2)" in done.stdout
    width, height, size = png_size(png)
    assert (width, height) == (13 * 120, 5 * 120)
    assert size > 50_000  # two panels of curves, not a blank canvas
