"""pip installs the package from the source tree offline (no index, no build isolation), as README.md says."""

import os
import shutil
import subprocess
import sys

from conftest import PYTHON_DIR

SOURCE_ONLY = shutil.ignore_patterns("tests", "__pycache__", "*.egg-info", "build")


def test_pip_installs_it_offline_from_the_source_tree(tmp_path):
    source = tmp_path / "python"  # a copy: pip builds in the tree it is given
    shutil.copytree(PYTHON_DIR, source, ignore=SOURCE_ONLY)
    target = tmp_path / "site"
    environment = dict(os.environ, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1",
                       PYTHONNOUSERSITE="1")
    installed = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps",
                                "--target", str(target), str(source)],
                               capture_output=True, text=True, env=environment, timeout=180)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    for name in ("__init__.py", "client.py", "errors.py", "events.py", "py.typed"):
        assert (target / "fsidoe" / name).is_file(), name
    assert any(p.name.startswith("fsidoe-0.1.0") and p.suffix == ".dist-info" for p in target.iterdir())

    code = "import fsidoe; print(fsidoe.__file__, fsidoe.__version__)"
    environment = dict(os.environ, PYTHONPATH=str(target), PYTHONDONTWRITEBYTECODE="1")
    imported = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                              timeout=60, env=environment)
    assert imported.returncode == 0, imported.stderr
    assert imported.stdout.split() == [str(target / "fsidoe" / "__init__.py"), "0.1.0"]


def test_pip_installs_it_offline_into_a_virtual_environment(tmp_path):
    source = tmp_path / "python"
    shutil.copytree(PYTHON_DIR, source, ignore=SOURCE_ONLY)
    # The system's pip, setuptools and wheel (Debian's python3-pip) build it: --system-site-packages.
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)],
                   check=True, timeout=60)
    python = str(venv / "bin" / "python")
    environment = dict(os.environ, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1",
                       PYTHONNOUSERSITE="1", PYTHONDONTWRITEBYTECODE="1")
    environment.pop("PYTHONPATH", None)
    installed = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-deps",
                                str(source)], capture_output=True, text=True, env=environment, timeout=180)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    imported = subprocess.run([python, "-c", "import fsidoe; print(fsidoe.__file__)"], capture_output=True,
                              text=True, cwd=tmp_path, env=environment, timeout=60)
    assert imported.returncode == 0, imported.stderr
    assert imported.stdout.strip().startswith(str(venv / "lib"))
