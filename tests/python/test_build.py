"""hjtab.build from a dict equals `hjtab build` of the TOML file; progress is reported; the GIL is
released while solving; spec errors carry the CLI's message."""
import io
import sys
import threading
import time
import tomllib
import types

import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
from conftest import SPEC, run_cli


def assert_same_sets(a, b):
    assert a.grid == b.grid
    assert a.parameter_names == b.parameter_names
    np.testing.assert_array_equal(a.parameters, b.parameters)
    assert a.outside_slope == b.outside_slope
    for k in range(len(a)):
        assert a[k].values.tobytes() == b[k].values.tobytes(), k
        ma, mb = a[k].metadata, b[k].metadata
        for key in ("wall_seconds", "spec_hash"):  # the dict's TOML text is laid out differently
            ma.pop(key), mb.pop(key)
        assert ma == mb
    ma, mb = a.metadata, b.metadata
    assert ma.pop("source") == "<dict>"
    mb.pop("source")
    assert ma == mb


def test_build_from_dict_equals_cli_build(built_hjt):
    spec = tomllib.loads(SPEC)
    s = hjtab.build(spec, progress=False, threads=2)
    f = hjtab.load(built_hjt)
    assert len(s) == 2 and s.parameter_names == ["speed"]
    assert_same_sets(s, f)
    # And the closed form T = max(|x| - 0.25, 0) / speed within the scheme's first-order error.
    r = np.linalg.norm(s.grid.states, axis=-1)
    for k, speed in enumerate([0.5, 1.0]):
        exact = np.maximum(r - 0.25, 0.0) / speed
        assert np.abs(s[k].values - exact).max() < 0.15 / speed


def test_build_from_path_with_overrides(spec_file, built_hjt, tmp_path):
    s = hjtab.build(spec_file, overrides=["sweep[0].values=[1.0]"], progress=False)
    assert len(s) == 1 and s.parameters[0, 0] == 1.0
    assert s[0].values.tobytes() == hjtab.load(built_hjt)[1.0].values.tobytes()
    out = tmp_path / "o.hjt"
    run_cli("build", spec_file, "-o", out, "-q", "--set", "sweep[0].values=[1.0]")
    assert hjtab.load(out)[0].values.tobytes() == s[0].values.tobytes()


def test_progress_callback_and_text_line(monkeypatch):
    calls = []
    spec = tomllib.loads(SPEC)
    spec["solver_options"]["tolerance"] = 1e-12
    spec["solver_options"]["scheme"] = "value_iteration"  # many sweeps
    hjtab.build(spec, progress=lambda k, total, it, res: calls.append((k, total, it, res)))
    assert calls, "no progress reported"
    assert {c[1] for c in calls} == {2} and {c[0] for c in calls} <= {0, 1}
    assert all(c[2] >= 1 and c[3] >= 0 for c in calls)
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setitem(sys.modules, "tqdm", None)  # no tqdm: the text line
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    hjtab.build(tomllib.loads(SPEC), progress=True)
    lines = err.getvalue().splitlines()
    # Both terminations mean the stop rule's bound holds (docs/spec.md, "Stop rule").
    done = ("converged after", "policy_stable after")
    assert any(l.startswith("situation 1/2: " + d) for l in lines for d in done), lines
    assert any(l.startswith("situation 2/2: " + d) for l in lines for d in done), lines


def test_progress_uses_tqdm_when_installed(monkeypatch):
    bars = []

    class FakeTqdm:  # records what hjtab.build tells a tqdm bar
        def __init__(self, total, desc, unit):
            self.total, self.n, self.postfix, self.closed = total, 0, {}, False
            bars.append(self)

        def set_postfix(self, refresh=True, **kw):
            self.postfix = kw

        def refresh(self):
            pass

        def update(self, n):
            self.n += n

        def close(self):
            self.closed = True

    fake = types.ModuleType("tqdm.auto")
    fake.tqdm = FakeTqdm
    monkeypatch.setitem(sys.modules, "tqdm", types.ModuleType("tqdm"))
    monkeypatch.setitem(sys.modules, "tqdm.auto", fake)
    hjtab.build(tomllib.loads(SPEC), progress=True)
    assert len(bars) == 1 and bars[0].total == 2 and bars[0].n == 2 and bars[0].closed


def test_gil_released_while_solving():
    spec = tomllib.loads(SPEC)
    spec["solver_options"]["tolerance"] = 1e-13
    spec["solver_options"]["scheme"] = "value_iteration"
    spec["solver_options"]["sweeps"] = "jacobi"  # Gauss-Seidel converges too fast to watch
    spec["grid"]["axes"][0]["n"] = 161
    spec["grid"]["axes"][1]["n"] = 161
    done = threading.Event()
    ticks = 0

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    t0 = time.monotonic()
    try:
        hjtab.build(spec, progress=False, threads=1)
    finally:
        done.set()
        th.join()
    elapsed = time.monotonic() - t0
    # With the GIL held for the whole solve the counter would run only before and after it (a few
    # ticks); released, it ticks about once a millisecond.
    assert elapsed > 0.2 and ticks > 50, (ticks, elapsed)


def test_spec_errors_carry_the_cli_message(tmp_path):
    spec = tomllib.loads(SPEC)
    spec["problem"]["kind"] = "min_time"
    with pytest.raises(hjtab.Error) as e:
        hjtab.build(spec, progress=False)
    assert e.value.code == "invalid_spec"
    assert "field 'problem.kind': found \"min_time\"" in str(e.value)
    p = tmp_path / "bad.toml"
    p.write_text(SPEC.replace('"minimum_time"', '"min_time"'))
    with pytest.raises(hjtab.Error) as e2:
        hjtab.build(p, progress=False)
    r = run_cli("build", p, "-o", tmp_path / "x.hjt", check=False)
    assert r.returncode == 3 and r.stderr.strip() == f"hjtab: error: {e2.value}"  # bad input
    with pytest.raises(ValueError, match=r"spec 'model.vmax': .*has no TOML form"):
        hjtab.build({"model": {"name": "integrator2d", "vmax": object()}})
