"""docs/python.md: every ```python block of the walk-through runs, in order, in a fresh folder."""
import os
import re

import matplotlib
import pytest

matplotlib.use("Agg")

from conftest import SOURCE_DIR  # noqa: E402

pytest.importorskip("hjtab", reason="the hjtab module is not built")


def test_walkthrough_runs(tmp_path, monkeypatch, capsys):
    text = open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8").read()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 6
    monkeypatch.chdir(tmp_path)
    scope = {"__name__": "walkthrough"}
    for k, code in enumerate(blocks):
        exec(compile(code, f"docs/python.md block {k + 1}", "exec"), scope)
    out = capsys.readouterr().out
    assert "[0. 2.]" in out and ("converged" in out or "policy_stable" in out)
    assert "invalid_spec <dict>: field 'problem.kind': found \"min_time\"" in out
    for png in ("value.png", "paths.png"):
        assert (tmp_path / png).stat().st_size > 2000
    assert (tmp_path / "small.hjt").stat().st_size < (tmp_path / "cloud.hjt").stat().st_size
