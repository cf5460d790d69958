"""hjtab.plot: figures saved to PNG (non-empty, not blank) whose drawn data are the table's."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

import pytest  # noqa: E402

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")
import hjtab.plot  # noqa: E402


def saved_png(fig, path):
    fig.savefig(path, dpi=60)
    assert path.stat().st_size > 2000
    img = matplotlib.image.imread(path)
    assert img.std() > 0.05  # not a blank canvas
    return img


def test_value_slice_with_attainable_set(clouded_hjt, tmp_path):
    s = hjtab.load(clouded_hjt)
    ctrl = hjtab.Controller(s[1])
    x = [0.5, -0.3]
    fig = hjtab.plot.value_slice(s[1], state=x, controller=ctrl)
    ax = fig.axes[0]
    lines = {l.get_label(): l for l in ax.get_lines()}
    cloud = np.column_stack(lines["attainable set"].get_data())
    np.testing.assert_array_equal(cloud, ctrl.attainable(x))
    np.testing.assert_array_equal(np.column_stack(lines["z*"].get_data())[0], ctrl.step(x).predicted)
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "y"
    # The filled contours span the table's value range over the slice (all nodes, 2-D grid).
    assert len(ax.collections) >= 2  # filled levels + the zero-level line
    saved_png(fig, tmp_path / "slice.png")


def test_value_slice_of_a_3d_table(tmp_path):
    g = hjtab.Grid([hjtab.Axis("x", -2, 2, 21), hjtab.Axis("y", -2, 2, 21),
                    hjtab.Axis("psi", -np.pi, np.pi, 8, periodic=True)])
    X = g.states
    t = hjtab.Table(g, np.hypot(X[..., 0], X[..., 1]) - 1.0 + 0.1 * np.cos(X[..., 2]))
    fig = hjtab.plot.value_slice(t, axes=(0, 1), at=[0, 0, 0.0], level=0.0)
    zero = fig.axes[0].collections[-1]  # the V = 0 contour: a circle of radius 0.9 (cos 0 = 1)
    verts = np.concatenate([p.vertices for p in zero.get_paths()])
    np.testing.assert_allclose(np.hypot(verts[:, 0], verts[:, 1]), 0.9, atol=0.02)
    saved_png(fig, tmp_path / "slice3.png")


def test_trajectories_and_simulation_folder(tmp_path):
    t = np.linspace(0, 1, 50)
    paths = {"leader": np.column_stack([np.cos(t), np.sin(t)]), "follower": np.column_stack([t, t ** 2])}
    fig = hjtab.plot.trajectories(paths, obstacles=[(0.5, 0.5, 0.1)], safety_distance=0.2, targets=[(1, 1)])
    ax = fig.axes[0]
    got = {l.get_label(): np.column_stack(l.get_data()) for l in ax.get_lines() if not l.get_label().startswith("_")}
    np.testing.assert_array_equal(got["leader"], paths["leader"])
    radii = sorted(p.get_radius() for p in ax.patches)
    np.testing.assert_allclose(radii, [0.1, 0.3])
    saved_png(fig, tmp_path / "paths.png")
    d = tmp_path / "sim"
    d.mkdir()
    (d / "trajectory.csv").write_text("time,vehicle,x,y,psi,u,r,mode,ref_x,ref_y\n" + "".join(
        f"{k * 0.1:.4f},auv,{np.cos(k / 10):.5f},{k / 10:.5f},0,1,0,tracking,0,0\n" for k in range(30)))
    (d / "obstacles.csv").write_text("kind,vehicle,name,x,y,r\ntrue,,A,1,1.5,0.3\nestimated,auv,E0,1,1.5,0.32\n"
                                     "penalty,auv,P0,1,1.5,0.8\n")
    (d / "detections.csv").write_text("vehicle,x,y\nauv,0.75,1.4\nauv,0.8,1.6\n")
    fig = hjtab.plot.simulation(d)
    ax = fig.axes[0]
    np.testing.assert_allclose(sorted(p.get_radius() for p in ax.patches), [0.3, 0.32, 0.8])
    auv = [l for l in ax.get_lines() if l.get_label() == "auv"][0]
    assert len(auv.get_xdata()) == 30
    saved_png(fig, tmp_path / "sim.png")
