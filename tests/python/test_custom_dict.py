"""hjtab.build with a dict holding a custom model ([model] name = "custom") equals `hjtab build` of
the same spec as TOML, and the table it saves gets clouds from `hjtab cloud` (the model recompiled
from the stored spec, a family over the car's speed)."""
import tomllib

import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
from conftest import run_cli

# examples/car4d.toml on a small grid, with a swept parameter (psi' = k omega).
CAR = """title = "car4d, small"
solver = "semi_lagrangian"
[model]
name = "custom"
states = ["x", "y", "psi", "v"]
controls = [ { name = "a", lo = -0.5, hi = 0.5 }, { name = "omega", lo = -1.0, hi = 1.0 } ]
parameters = { k = 1.0 }
dynamics = { x = "v*cos(psi)", y = "v*sin(psi)", psi = "k*omega", v = "a" }
se2 = ["x", "y", "psi"]
[grid]
axes = [
  { name = "x", lo = -3.0, hi = 3.0, n = 9 },
  { name = "y", lo = -3.0, hi = 3.0, n = 9 },
  { name = "psi", lo = -3.141592653589793, hi = 3.141592653589793, n = 8, periodic = true },
  { name = "v", lo = 0.0, hi = 1.0, n = 3 },
]
[problem]
kind = "minimum_time"
target = { center = [0.0, 0.0], radius = 0.5 }
[solver_options]
scheme = "value_iteration"
controls = [3, 5]
tolerance = 1e-3
[[sweep]]
key = "model.parameters.k"
name = "k"
values = [1.0, 0.5]
"""


def test_custom_model_from_dict_equals_toml_build(tmp_path):
    spec_file = tmp_path / "car.toml"
    spec_file.write_text(CAR)
    toml_hjt = tmp_path / "car.hjt"
    run_cli("build", spec_file, "-o", toml_hjt, "-q")
    s = hjtab.build(tomllib.loads(CAR), progress=False, threads=2)
    f = hjtab.load(toml_hjt)
    assert s.grid == f.grid
    assert s.parameter_names == f.parameter_names == ["k"]
    np.testing.assert_array_equal(s.parameters, f.parameters)
    for k in range(len(f)):
        assert s[k].values.tobytes() == f[k].values.tobytes(), k
    assert s.metadata["model"]["name"] == "custom"
    # The swept parameter reaches the compiled model: a slower turn gives other times.
    assert np.abs(s[0].values - s[1].values).max() > 0.1

    # The dict-built table, saved, gets clouds of its own model (situation 1: k = 0.5).
    saved = tmp_path / "dict.hjt"
    hjtab.save(s, saved)
    r = run_cli("cloud", saved, "-o", tmp_path / "c.hjt", "--situation", "1", "--horizon", "0.5",
                "--levels", "3,5")
    assert "cloud: model custom, family v (3 on [0, 1]) (the table's axes)" in r.stdout
    assert "x 3 clouds" in r.stdout
