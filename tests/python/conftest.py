"""Shared fixtures of the Python binding tests: the CLI, a small spec and tables made by the CLI."""
import os
import subprocess

import pytest


CLI = os.environ.get("HJTAB_CLI", "")
SOURCE_DIR = os.environ.get("HJTAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

# Minimum time to a disk for x' = u, |u| <= vmax: T = max(|x| - r, 0) / vmax (a fraction of a second).
SPEC = """title = "disk"
[model]
name = "integrator2d"
vmax = 1.0
[grid]
axes = [ { name = "x", lo = -1.0, hi = 1.0, n = 31 }, { name = "y", lo = -1.0, hi = 1.0, n = 25 } ]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.25 }
[solver_options]
controls = [2, 16]
tolerance = 1e-8
[[sweep]]
key = "model.vmax"
name = "speed"
values = [0.5, 1.0]
"""


def run_cli(*args, check=True):
    if not CLI:
        pytest.skip("HJTAB_CLI is not set (run through ctest)")
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"hjtab {' '.join(map(str, args))} failed: {r.stderr}")
    return r


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("hjtab")


@pytest.fixture(scope="session")
def spec_file(workdir):
    p = workdir / "disk.toml"
    p.write_text(SPEC)
    return p


@pytest.fixture(scope="session")
def built_hjt(workdir, spec_file):
    """`hjtab build` of SPEC: 2 situations on a 31 x 25 grid."""
    out = workdir / "disk.hjt"
    run_cli("build", spec_file, "-o", out, "-q")
    return out


@pytest.fixture(scope="session")
def clouded_hjt(workdir, built_hjt):
    """The built table with an integrator2d cloud (`hjtab cloud`): 2 speeds x 9 headings."""
    out = workdir / "disk_cloud.hjt"
    run_cli("cloud", built_hjt, "-o", out, "--situation", "1", "--horizon", "0.2", "--levels", "2,9")
    return out
