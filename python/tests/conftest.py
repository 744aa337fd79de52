"""Real `fsidoe serve` processes on free ports for the client's tests, each on a store of its own.

The binaries come from the environment ctest sets (FSIDOE_TEST_FSIDOE, FSIDOE_TEST_FAULT_SOLVER,
FSIDOE_TEST_FSI_SOLVE), else from the repository's build/ directory.
"""

import copy
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional

import pytest

PYTHON_DIR = Path(__file__).resolve().parents[1]
REPOSITORY = PYTHON_DIR.parent
sys.path.insert(0, str(PYTHON_DIR))  # the package from the source tree, installed or not

from fsidoe import Client  # noqa: E402


def binary(variable: str, default: str) -> str:
    path = os.environ.get(variable) or str(REPOSITORY / "build" / default)
    if not os.access(path, os.X_OK):
        pytest.exit(f"{path} is not an executable: build it, or set {variable}", returncode=2)
    return path


FSIDOE = binary("FSIDOE_TEST_FSIDOE", "fsidoe")
FAULT_SOLVER = binary("FSIDOE_TEST_FAULT_SOLVER", "tests/tools/fsidoe-fault-solver")
FSI_SOLVE = binary("FSIDOE_TEST_FSI_SOLVE", "fsi-solve")

# The fault solver's objectives are formulas of the point (tests/tools/fault_solver.cpp): thrust =
# St * h_s_star * 1e3, bending_deg = 100 St, twist_deg = 1e4 h_s_star, n_fsi = 4 + St.
VARIABLES = [
    {"name": "St", "min": 0.075, "max": 0.4, "scale": "linear"},
    {"name": "h_s_star", "min": 5.6e-4, "max": 4.23e-3, "scale": "log"},
]


def fault_campaign(name: str, training: int = 10, test: int = 3, slots: int = 2) -> Dict:
    return {
        "name": name,
        "case": "plunging_airfoil",
        "fixed": {"Re": 9000, "rho_star": 7.8, "h_a_star": 0.194, "nu": 0.3, "E_star": 2.1e10},
        "variables": copy.deepcopy(VARIABLES),
        "design": {"method": "fccd", "training_points": training, "test_points": test, "seed": 1},
        "solver": {"fluid": {"model": "panel2d"}, "ranks": 1, "timeout_s": 60},
        "objectives": ["thrust", "bending_deg", "twist_deg", "n_fsi"],
        "executor": {"backend": "local", "slots": slots, "retries": 0},
    }


class Served:
    """A running `fsidoe serve`: its URL, token and store, and the runners it started."""

    def __init__(self, directory: Path, solver: str, env: Optional[Dict[str, str]] = None) -> None:
        self.directory = directory
        self.db = directory / "fsidoe.db"
        self.solver = solver
        self.runner_pids: List[int] = []
        environment = dict(os.environ, FSIDOE_SOLVER=solver, **(env or {}))
        self.process = subprocess.Popen([FSIDOE, "serve", "--db", str(self.db), "--port", "0"],
                                        cwd=directory, env=environment, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, text=True)
        line = self.process.stdout.readline()  # "serving http://127.0.0.1:PORT (...)"
        found = re.search(r"serving (http://\S+)", line)
        if not found:
            self.process.kill()
            raise RuntimeError(f"fsidoe serve did not start: {line}{self.process.stdout.read()}")
        self.url = found.group(1)
        self.token = fsidoe("token", "--db", str(self.db)).strip()

    def client(self, **options) -> Client:
        return Client(self.url, token=self.token, **options)

    def stop(self) -> None:
        """Cancels what still runs (the runners outlive the server), waits for the runners, stops the
        server."""
        client = self.client()
        for c in client.campaigns():
            if c["counts"]["pending"] + c["counts"]["running"] > 0:
                client.cancel(c["name"])
        for pid in self.runner_pids:
            wait_gone(pid, 30)
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(10)
        finally:
            if self.process.poll() is None:
                self.process.kill()
            self.process.stdout.close()


def fsidoe(*args: str, env: Optional[Dict[str, str]] = None, cwd: Optional[Path] = None) -> str:
    done = subprocess.run([FSIDOE, *args], capture_output=True, text=True, timeout=120, cwd=cwd,
                          env=dict(os.environ, **(env or {})))
    if done.returncode != 0:
        raise RuntimeError(f"fsidoe {' '.join(args)} exited {done.returncode}:\n{done.stdout}{done.stderr}")
    return done.stdout


def wait_gone(pid: int, seconds: float) -> None:
    """Waits until the process has ended (a zombie counts: the runners are nobody's children)."""
    end = time.monotonic() + seconds
    stat = Path(f"/proc/{pid}/stat")
    while time.monotonic() < end:
        try:
            if stat.read_text().rsplit(")", 1)[1].split()[0] == "Z":
                return
        except (FileNotFoundError, ProcessLookupError):
            return
        time.sleep(0.05)
    raise AssertionError(f"process {pid} still runs after {seconds} s")


def seeded_store(directory: Path, campaign: Dict) -> None:
    """A store holding `campaign` run to its end by the fault solver (`fsidoe serve` wants a store that
    exists)."""
    spec = directory / f"{campaign['name']}.json"
    spec.write_text(json.dumps(campaign))
    fsidoe("run", str(spec), "--db", str(directory / "fsidoe.db"), "--solver", FAULT_SOLVER, "--no-serve",
           cwd=directory)


@pytest.fixture(scope="session")
def fault_server(tmp_path_factory):
    """A server whose runners use the fault solver; every point it starts waits until the file
    `release` beside the plan exists (`served.directory / "release"`)."""
    directory = tmp_path_factory.mktemp("fault-server")
    seeded_store(directory, fault_campaign("py-done"))
    plan = directory / "plan.json"
    plan.write_text(json.dumps({"default": {"do": "succeed", "wait_for": "release"}}))
    served = Served(directory, FAULT_SOLVER, env={"FSIDOE_FAULT_PLAN": str(plan)})
    yield served
    (directory / "release").touch()
    served.stop()


@pytest.fixture(scope="session")
def real_server(tmp_path_factory):
    """A server whose runners use the real fsi-solve."""
    directory = tmp_path_factory.mktemp("real-server")
    seeded_store(directory, fault_campaign("py-seed", training=9, test=0, slots=4))
    served = Served(directory, FSI_SOLVE)
    yield served
    served.stop()
