"""hjtab.Controller equals the C API's AS-MPC step (called through ctypes on libhjtab_runtime.so),
its attainable set holds the chosen point, and misuse is refused with a message."""
import ctypes
import os

import numpy as np
import pytest

hjtab = pytest.importorskip("hjtab", reason="the hjtab module is not built")

MAX_DIMS, MAX_CONTROLS, MAX_SEGMENTS = 8, 4, 8


class AsmpcOut(ctypes.Structure):  # hjt_asmpc_out (runtime/include/hjtab/hjt_controller.h)
    _fields_ = [("control", ctypes.c_double * MAX_CONTROLS),
                ("controls", ctypes.c_double * (MAX_SEGMENTS * MAX_CONTROLS)),
                ("control_dim", ctypes.c_uint32), ("segment_count", ctypes.c_uint32),
                ("predicted", ctypes.c_double * MAX_DIMS), ("value", ctypes.c_double),
                ("running_cost", ctypes.c_double), ("table_value", ctypes.c_double),
                ("penalty", ctypes.c_double), ("point", ctypes.c_uint32), ("cloud", ctypes.c_uint32),
                ("start", ctypes.c_double * MAX_DIMS), ("status", ctypes.c_int)]


class Obstacle(ctypes.Structure):
    _fields_ = [("x", ctypes.c_double), ("y", ctypes.c_double), ("radius", ctypes.c_double)]


@pytest.fixture(scope="module")
def capi():
    path = os.environ.get("HJTAB_RUNTIME_LIB")
    if not path:
        pytest.skip("HJTAB_RUNTIME_LIB is not set (run through ctest)")
    lib = ctypes.CDLL(path)
    lib.hjt_open.restype = ctypes.c_void_p
    lib.hjt_open.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_int)]
    lib.hjt_close.argtypes = [ctypes.c_void_p]
    lib.hjt_controller_create.restype = ctypes.c_void_p
    lib.hjt_controller_create.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(ctypes.c_int)]
    lib.hjt_controller_destroy.argtypes = [ctypes.c_void_p]
    lib.hjt_asmpc_step.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.POINTER(AsmpcOut)]
    lib.hjt_controller_set_situation.argtypes = [ctypes.c_void_p, ctypes.c_uint32]
    lib.hjt_controller_set_obstacles.argtypes = [ctypes.c_void_p, ctypes.POINTER(Obstacle), ctypes.c_uint32]
    return lib


def c_steps(lib, path, states, situation=0, obstacles=()):
    st = ctypes.c_int(0)
    t = lib.hjt_open(str(path).encode(), ctypes.byref(st))
    assert t, st.value
    c = lib.hjt_controller_create(t, None, ctypes.byref(st))  # NULL options: the defaults
    assert c, st.value
    try:
        assert lib.hjt_controller_set_situation(c, situation) == 0
        if obstacles:
            arr = (Obstacle * len(obstacles))(*[Obstacle(*o) for o in obstacles])
            assert lib.hjt_controller_set_obstacles(c, arr, len(obstacles)) == 0
        outs = []
        for s in states:
            x = (ctypes.c_double * 2)(*s)
            out = AsmpcOut()
            assert lib.hjt_asmpc_step(c, x, ctypes.byref(out)) >= 0
            outs.append(out)
        return outs
    finally:
        lib.hjt_controller_destroy(c)
        lib.hjt_close(t)


def test_step_equals_c_api(capi, clouded_hjt):
    s = hjtab.load(clouded_hjt)
    rng = np.random.default_rng(5)
    states = rng.uniform(-0.9, 0.9, (40, 2))
    obstacles = [(0.3, -0.2, 0.15), (-0.5, 0.4, 0.2)]
    for situation in (0, 1):
        ctrl = hjtab.Controller(s[situation], obstacles=obstacles)
        ref = c_steps(capi, clouded_hjt, states, situation, obstacles)
        for x, r in zip(states, ref):
            step = ctrl.step(x)
            assert step.value == r.value and step.point == r.point
            assert np.array_equal(step.control, np.array(r.control[: r.control_dim]))
            assert np.array_equal(step.predicted, np.array(r.predicted[:2]))
            assert step.table_value == r.table_value and step.penalty == r.penalty
            assert step.running_cost == r.running_cost and step.outside == (r.status == 1)


def test_attainable_set_holds_the_chosen_point(clouded_hjt):
    s = hjtab.load(clouded_hjt)
    ctrl = hjtab.Controller(s, value_weight=1.0)
    info = ctrl.info
    assert info["state_dim"] == 2 and info["point_count"] == 18 and info["horizon"] == 0.2
    x = np.array([0.6, -0.4])
    cloud = ctrl.attainable(x)
    assert cloud.shape == (18, 2)
    step = ctrl.step(x)
    np.testing.assert_array_equal(cloud[step.point], step.predicted)
    # integrator2d: speed levels {0, 1} x 9 headings -> points at distance 0 or 0.2 from x.
    d = np.sort(np.linalg.norm(cloud - x, axis=1))
    np.testing.assert_allclose(d, [0.0] * 9 + [0.2] * 9, atol=1e-12)
    # From (0.6, -0.4) the best move heads toward the target at the origin: V drops by ~0.2 x speed.
    assert step.table_value < s[0](x) - 0.15 * 0.5
    assert ctrl.value(x) == s[0](x)


def test_controller_misuse_refused(clouded_hjt, built_hjt):
    with pytest.raises(hjtab.Error, match="no CLOUD|CLOUD|missing"):
        hjtab.Controller(hjtab.load(built_hjt))
    g = hjtab.Grid([hjtab.Axis("x", 0, 1, 3), hjtab.Axis("y", 0, 1, 3)])
    with pytest.raises(hjtab.Error, match="not a loaded .hjt"):
        hjtab.Controller(hjtab.Table(g, np.zeros((3, 3))))
    ctrl = hjtab.Controller(hjtab.load(clouded_hjt), max_obstacles=1)
    with pytest.raises(ValueError, match=r"state: shape \(3,\), expected"):
        ctrl.step([0.0, 0.0, 0.0])
    with pytest.raises(hjtab.Error, match="set_obstacles"):
        ctrl.set_obstacles([(0, 0, 0.1), (1, 1, 0.1)])
    with pytest.raises(ValueError, match="interpolation"):
        hjtab.Controller(hjtab.load(clouded_hjt), interpolation="cubic")


def test_add_cloud_equals_cli_cloud(built_hjt, clouded_hjt, tmp_path):
    s = hjtab.load(built_hjt)
    # The two situations sweep vmax: one cloud cannot serve both, as `hjtab cloud` refuses too.
    with pytest.raises(hjtab.Error, match="situation 1 differs from situation 0 in more than its current"):
        hjtab.add_cloud(s, tmp_path / "c.hjt", horizon=0.2, levels=[2, 9])
    with pytest.raises(hjtab.Error, match="model .unicycle. but"):
        hjtab.add_cloud(s[1], tmp_path / "c.hjt", model="unicycle", horizon=0.2, levels=[2, 9])
    # Situation 1 alone, from its stored model (vmax 1.0), equals `hjtab cloud --situation 1`.
    mine = hjtab.add_cloud(s[1], tmp_path / "c.hjt", horizon=0.2, levels=[2, 9])
    a, b = hjtab.Controller(mine[0]), hjtab.Controller(hjtab.load(clouded_hjt)[1])
    for x in np.random.default_rng(9).uniform(-1, 1, (20, 2)):
        sa, sb = a.step(x), b.step(x)
        assert sa.value == sb.value and np.array_equal(sa.predicted, sb.predicted)
