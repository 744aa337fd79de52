"""examples/notebook.py run as a script against a real server whose solver is the real fsi-solve: the
campaign it submits runs, and the plot it writes is a real image."""

import os
import subprocess
import sys

import numpy
from matplotlib import image

from conftest import PYTHON_DIR, REPOSITORY


def test_the_notebook_runs_a_campaign_and_plots_the_thrust_map(real_server, tmp_path):
    plot = tmp_path / "thrust-map.png"
    environment = dict(os.environ, FSIDOE_URL=real_server.url, FSIDOE_TOKEN=real_server.token,
                       FSIDOE_PLOT=str(plot), PYTHONPATH=str(PYTHON_DIR), PYTHONDONTWRITEBYTECODE="1")
    done = subprocess.run([sys.executable, str(REPOSITORY / "examples" / "notebook.py")], cwd=tmp_path,
                          env=environment, capture_output=True, text=True, timeout=200)
    assert done.returncode == 0, done.stdout + done.stderr
    runner = real_server.client().campaign("notebook-airfoil")
    assert runner["counts"]["done"] == runner["counts"]["total"] == 15, done.stdout
    assert "notebook-airfoil: 15 done, 0 failed, 0 timed out" in done.stdout
    assert done.stdout.count(" done ") >= 1  # points watched as they finished
    assert f"wrote {plot}" in done.stdout

    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = image.imread(str(plot))
    assert pixels.shape[:2] == (450, 1100)
    # Two filled contour maps: many colours, not a blank or one-colour page.
    colours = numpy.unique((pixels[..., :3] * 255).astype(numpy.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 200, len(colours)
