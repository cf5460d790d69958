"""hjtab.compress: the bound holds at every node, the measured error is the true one, the result
equals `hjtab compress` of the same file, and a saved compressed table reopens as the same values."""
import json

import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
from conftest import run_cli


@pytest.mark.parametrize("codec", ["tiled", "blockq", "auto"])
def test_compress_meets_the_bound_and_matches_cli(built_hjt, tmp_path, codec):
    s = hjtab.load(built_hjt)
    tol = 1e-3
    c, err = hjtab.compress(s, tol, codec=codec)
    assert isinstance(c, hjtab.TableSet) and len(c) == 2
    measured = max(np.abs(c[k].values - s[k].values).max() for k in range(2))
    assert 0 < err <= tol and err == measured
    assert c[0].codec in ("tiled", "blockq", "tt") and c.read_only
    out = tmp_path / f"py_{codec}.hjt"
    hjtab.save(c, out)
    back = hjtab.load(out)
    for k in range(2):
        assert back[k].values.tobytes() == c[k].values.tobytes()
    cli_out = tmp_path / f"cli_{codec}.hjt"
    run_cli("compress", built_hjt, "-o", cli_out, "--tol", tol, "--codec", codec)
    cli = hjtab.load(cli_out)
    for k in range(2):
        assert cli[k].values.tobytes() == c[k].values.tobytes()
    # Queries on the compressed file (the runtime's codec path) stay within the bound of the raw one.
    pts = np.random.default_rng(2).uniform(-1, 1, (300, 2))
    assert np.abs(back[1](pts) - s[1](pts)).max() <= tol * (1 + 1e-12)


def test_compress_one_table_relative_and_errors():
    g = hjtab.Grid([hjtab.Axis("x", 0.0, 1.0, 33), hjtab.Axis("y", 0.0, 2.0, 40)])
    X = g.states
    t = hjtab.Table(g, 10.0 * np.exp(-X[..., 0]) * np.cos(2 * X[..., 1]))
    c, err = hjtab.compress(t, 1e-4, relative=True)
    span = t.values.max() - t.values.min()
    assert isinstance(c, hjtab.Table)
    assert err <= 1e-4 * span and err == np.abs(c.values - t.values).max()
    lossless, e0 = hjtab.compress(t, 0.0, codec="lossless")
    assert e0 == 0.0 and lossless.values.tobytes() == t.values.tobytes()
    with pytest.raises(hjtab.Error, match="tol must be > 0"):
        hjtab.compress(t, 0.0)
    with pytest.raises(hjtab.Error, match="codec"):
        hjtab.compress(t, 1e-3, codec="gzip")
    with pytest.raises(TypeError, match="expected a hjtab.Table or hjtab.TableSet"):
        hjtab.compress(np.zeros(3), 1e-3)
    # Both TILED layouts meet the bound; an unknown layout is one clear error.
    for layout in ("plain", "layered"):
        lc, le = hjtab.compress(t, 1e-4, relative=True, codec="tiled", layout=layout)
        assert le <= 1e-4 * span and le == np.abs(lc.values - t.values).max()
    with pytest.raises(hjtab.Error, match="layout must be auto, plain or layered"):
        hjtab.compress(t, 1e-3, layout="bricks")


@pytest.mark.parametrize("codec", ["zfp", "lossless"])
def test_archival_codecs_load_back(built_hjt, tmp_path, codec):
    s = hjtab.load(built_hjt)
    c, err = hjtab.compress(s, 1e-3, codec=codec)
    out = tmp_path / f"{codec}.hjt"
    hjtab.save(c, out)
    back = hjtab.load(out)  # the runtime does not decode these: hjtab.compress's decoder does
    pts = np.random.default_rng(4).uniform(-1.2, 1.2, (200, 2))
    for k in range(2):
        assert back[k].values.tobytes() == c[k].values.tobytes()
        assert np.abs(back[k](pts) - s[k](pts)).max() <= err * (1 + 1e-12)
    assert err <= 1e-3 and (codec != "lossless" or err == 0.0)
