"""Grids, tables and sets: numpy views without copies, bit-exact round trips through every format,
situation lookup, and bad arrays refused by name."""
import gc

import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
from conftest import run_cli


def make_grid():
    return hjtab.Grid([hjtab.Axis("x", -1.0, 2.0, 7, unit="m"),
                       hjtab.Axis("psi", -np.pi, np.pi, 8, periodic=True, unit="rad")])


def field(grid):
    X = grid.states
    return np.sin(3 * X[..., 0]) * np.cos(X[..., 1]) + 0.1 * X[..., 0]


def test_grid_coordinates_and_states_follow_indexing_ij():
    g = make_grid()
    x, psi = g.coordinate_vectors
    assert g.shape == (7, 8) and g.ndim == 2 and g.size == 56
    assert g.periodic == (False, True)
    np.testing.assert_array_equal(x, np.linspace(-1.0, 2.0, 7))
    # A periodic axis excludes hi: spacing (hi - lo) / n.
    np.testing.assert_allclose(psi, -np.pi + np.arange(8) * (2 * np.pi / 8), rtol=0, atol=1e-15)
    X, P = np.meshgrid(x, psi, indexing="ij")
    assert g.states.shape == (7, 8, 2)
    np.testing.assert_array_equal(g.states[..., 0], X)
    np.testing.assert_array_equal(g.states[..., 1], P)
    assert g.spacing[1] == pytest.approx(2 * np.pi / 8)


def test_values_are_a_view_not_a_copy():
    g = make_grid()
    v = field(g)
    t = hjtab.Table(g, v)
    a, b = t.values, t.values
    assert np.shares_memory(a, b)  # both views of hjtab's one buffer
    assert a.flags.writeable and a.dtype == np.float64 and a.shape == g.shape
    np.testing.assert_array_equal(a, v)  # numpy -> hjtab -> numpy, bit for bit
    assert a.tobytes() == v.tobytes()
    a[3, 4] = 42.0  # a write through the view is what hjtab queries
    x = g.states[3, 4]
    assert t(x) == 42.0
    del t
    gc.collect()
    assert b[3, 4] == 42.0  # the view keeps its owner alive


def test_round_trip_every_format_bit_exact(tmp_path):
    g = make_grid()
    s = hjtab.TableSet(g, ["speed"], metadata_json='{"note": "x"}')
    v0, v1 = field(g), field(g) ** 2 - 1 / 3
    s.add([0.5], v0)
    s.add([1.5], v1)
    for ext in [".hjt", ".npz", ".h5", ".mat", ".xml", ".txt", ".bin"]:
        p = tmp_path / f"set{ext}"
        hjtab.save(s, p)
        back = hjtab.load(p)
        assert back.grid == g, ext
        assert back.parameter_names == ["speed"], ext
        np.testing.assert_array_equal(back.parameters, [[0.5], [1.5]])
        assert back[0].values.tobytes() == v0.tobytes(), ext
        assert back[1].values.tobytes() == v1.tobytes(), ext
    hjtab.save(s, tmp_path / "one.npy", situation=1)  # .npy holds one situation
    assert hjtab.load(tmp_path / "one.npy")[0].values.tobytes() == v1.tobytes()
    hjtab.save(s, tmp_path / "f32.hjt", value_type="float32")
    np.testing.assert_array_equal(hjtab.load(tmp_path / "f32.hjt")[1].values, v1.astype(np.float32))


def test_loaded_hjt_is_mapped_read_only(tmp_path):
    g = make_grid()
    t = hjtab.Table(g, field(g))
    hjtab.save(t, tmp_path / "t.hjt")
    s = hjtab.load(tmp_path / "t.hjt")
    a, b = s[0].values, s[0].values
    assert np.shares_memory(a, b) and not a.flags.writeable and s.read_only
    with pytest.raises(ValueError, match="read-only"):
        a[0, 0] = 1.0
    with pytest.raises(ValueError, match="WRITEABLE"):
        a.flags.writeable = True  # numpy refuses too: the mapping is PROT_READ
    with pytest.raises(ValueError, match="read-only.*copy"):
        s[0].values = field(g)
    c = s[0].copy()
    assert not np.shares_memory(c.values, a) and c.values.flags.writeable
    del s
    gc.collect()
    assert a.tobytes() == field(g).tobytes()  # the mapping lives as long as the view


def test_set_indexed_by_parameters():
    g = make_grid()
    s = hjtab.TableSet(g, ["speed", "current"])
    for k, (sp, cu) in enumerate([(0.5, 0.0), (0.5, 0.2), (1.0, 0.0)]):
        s.add([sp, cu], field(g) + k)
    assert len(s) == 3
    assert s[(0.5, 0.2)].situation == 1
    assert s[{"speed": 1.0, "current": 0.0}].situation == 2
    assert s[-1].situation == 2 and s[np.int64(1)].situation == 1
    assert s[[1.0, np.float32(0.0)]].situation == 2
    assert s.nearest([0.9, 0.05]).situation == 2
    assert s[1].parameters == {"speed": 0.5, "current": 0.2}
    assert [t.values[0, 0] - field(g)[0, 0] for t in s] == [0.0, 1.0, 2.0]
    with pytest.raises(KeyError, match="no situation with parameters"):
        s[(0.7, 0.0)]
    with pytest.raises(IndexError, match="out of range, the set has 3"):
        s[3]
    with pytest.raises(TypeError, match="expected a situation index, parameter values or a dict"):
        s["fast"]


def test_bad_arrays_refused_by_name():
    g = make_grid()
    v = field(g)
    with pytest.raises(ValueError, match=r"values: dtype int64 is not floating point"):
        hjtab.Table(g, v.astype(np.int64))
    with pytest.raises(ValueError, match=r"values: shape \(8, 7\), expected \(7, 8\)"):
        hjtab.Table(g, v.T.copy())
    bad = v.copy()
    bad[2, 5] = np.nan
    bad[4, 1] = np.inf
    with pytest.raises(ValueError, match=r"values: 2 NaN or infinite entries, the first at index \(2, 5\)"):
        hjtab.Table(g, bad)
    f = hjtab.Table(g, np.asfortranarray(v))  # any memory order: copied into C order
    assert f.values.tobytes() == v.tobytes() and f.values.flags.c_contiguous
    t = hjtab.Table(g, v.astype(np.float32))  # float32 converts exactly
    np.testing.assert_array_equal(t.values, v.astype(np.float32).astype(np.float64))
    with pytest.raises(ValueError, match=r"points: shape \(4, 3\), expected \(n, 2\)"):
        t(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"points: row 1 column 0 is nan"):
        t(np.array([[0.0, 0.0], [np.nan, 0.0]]))
    with pytest.raises(ValueError, match=r"points: dtype complex128 is not a real number type"):
        t(np.zeros((2, 2), dtype=complex))


def test_errors_carry_the_cli_message(tmp_path):
    bad = tmp_path / "bad.hjt"
    bad.write_bytes(b"not a table at all, just bytes" * 10)
    with pytest.raises(hjtab.Error) as e:
        hjtab.load(bad)
    r = run_cli("info", bad, check=False)
    assert r.returncode == 3  # bad input (docs/cli.md)
    assert r.stderr.strip() == f"hjtab: error: {e.value}"
    assert e.value.code == "format"
    with pytest.raises(hjtab.Error, match=r"unknown extension '.foo'"):
        hjtab.save(hjtab.Table(make_grid(), field(make_grid())), tmp_path / "x.foo")
    with pytest.raises(hjtab.Error, match=r"axis"):
        hjtab.Grid([hjtab.Axis("x", 0.0, 1.0, 1)])
