"""Vectorised queries equal `hjtab query` digit for digit (loaded and in-memory tables, inside and
outside the grid, across the periodic seam); gradients equal the slope of the interpolant."""
import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
from conftest import run_cli


def cli_query(path, points, tmp_path, situation=0):
    csv = tmp_path / "points.csv"
    np.savetxt(csv, points, delimiter=",", fmt="%.17g")
    out = run_cli("query", path, "--points", csv, "--situation", situation).stdout
    return np.array([float(line) for line in out.split()])


def sample_points(grid, n, rng, margin=0.3):
    lo, hi = grid.lo - margin, grid.hi + margin
    return lo + (hi - lo) * rng.random((n, grid.ndim))


def test_queries_equal_cli_query_output(built_hjt, tmp_path):
    s = hjtab.load(built_hjt)
    rng = np.random.default_rng(7)
    pts = sample_points(s.grid, 500, rng)
    pts[:10] = s.grid.states.reshape(-1, 2)[:10]  # nodes too
    for k in range(len(s)):
        expect = cli_query(built_hjt, pts, tmp_path, k)
        got = s[k](pts)
        assert got.shape == (500,)
        assert np.array_equal(got, expect), np.abs(got - expect).max()
        mem = s[k].copy()  # in memory: the same arithmetic as the runtime, not the runtime
        assert np.array_equal(mem(pts), expect)
    assert s[0](pts[3]) == s[0](pts[3:4])[0]  # one state -> a float


def test_periodic_and_outside_policy_equal_cli(tmp_path):
    g = hjtab.Grid([hjtab.Axis("x", 0.0, 4.0, 9), hjtab.Axis("y", -1.0, 1.0, 5),
                    hjtab.Axis("psi", -np.pi, np.pi, 12, periodic=True)])
    X = g.states
    v = X[..., 0] * 0.5 - X[..., 1] ** 2 + np.sin(X[..., 2])
    t = hjtab.Table(g, v, outside_slope=2.5)
    path = tmp_path / "t.hjt"
    hjtab.save(t, path)
    rng = np.random.default_rng(3)
    pts = np.column_stack([rng.uniform(-1, 5, 400), rng.uniform(-2, 2, 400), rng.uniform(-10, 10, 400)])
    expect = cli_query(path, pts, tmp_path)
    assert np.array_equal(t(pts), expect)
    assert np.array_equal(hjtab.load(path)[0](pts), expect)
    # The outside policy: clamp to the box, add outside_slope x distance to it.
    inside = t(np.array([4.0, 1.0, 0.3]))
    assert t(np.array([7.0, 5.0, 0.3])) == pytest.approx(inside + 2.5 * 5.0, rel=1e-14)


def test_gradient_is_the_interpolant_slope():
    g = hjtab.Grid([hjtab.Axis("x", 0.0, 2.0, 5), hjtab.Axis("y", -1.0, 1.0, 9)])
    X = g.states
    t = hjtab.Table(g, 2.0 * X[..., 0] - 3.0 * X[..., 1] + 1.0, outside_slope=4.0)
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(0.01, 1.99, 200), rng.uniform(-0.99, 0.99, 200)])
    np.testing.assert_allclose(t.grad(pts), np.tile([2.0, -3.0], (200, 1)), rtol=0, atol=1e-12)
    # Bilinear field: dV/dx = y inside a cell, and central differences agree.
    q = hjtab.Table(g, X[..., 0] * X[..., 1])
    pts = np.array([[0.3, 0.35], [1.7, -0.6]])
    np.testing.assert_allclose(q.grad(pts), [[0.35, 0.3], [-0.6, 1.7]], rtol=0, atol=1e-12)
    # Outside along x only: the clamped axis has no slope of its own, the penalty adds 4.
    np.testing.assert_allclose(t.grad(np.array([3.0, 0.1])), [4.0, -3.0], rtol=0, atol=1e-12)
