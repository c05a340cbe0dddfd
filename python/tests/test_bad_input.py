"""Bad input never crashes the interpreter: a ValueError / TypeError naming the argument, what
it got and what is expected. Non-contiguous arrays are accepted (copied)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import ftc

ROBOTS = {name: ftc.Robot.builtin(name) for name in ("puma560-akb", "puma560")}


def test_shapes_dtypes_nan_are_named():
    r = ROBOTS["puma560"]
    z = np.zeros(6)
    with pytest.raises(ValueError, match=r"qd: got shape \(5,\); expected \(6,\) or \(n, 6\) for this 6-joint robot"):
        r.rnea(z, np.zeros(5), z)
    with pytest.raises(ValueError, match=r"q: got shape \(2, 3, 6\)"):
        r.gravity(np.zeros((2, 3, 6)))
    with pytest.raises(ValueError, match=r"qdd: got shape \(4, 6\) but q has shape \(6,\)"):
        r.rnea(z, z, np.zeros((4, 6)))
    with pytest.raises(ValueError, match=r"qd\[3\] = NaN: values must be finite"):
        r.bias(z, np.array([0, 0, 0, np.nan, 0, 0]))
    with pytest.raises(ValueError, match=r"q\[1, 2\] = inf"):
        r.mass_matrix(np.array([z, [0, 0, np.inf, 0, 0, 0]]))
    with pytest.raises(TypeError, match=r"q: got an array of complex values \(dtype complex128\)"):
        r.gravity(z.astype(complex))
    with pytest.raises(TypeError, match="q: got an array of Python objects"):
        r.gravity(np.array([object()] * 6))
    with pytest.raises(TypeError, match="strings"):
        r.gravity(["a"] * 6)
    with pytest.raises(ValueError, match="q: cannot read it as an array"):
        r.gravity([[1, 2], [3]])
    with pytest.raises(ValueError, match=r"q: got shape \(\)"):
        r.gravity(1.0)


def test_ints_lists_and_non_contiguous_arrays_are_converted():
    r = ROBOTS["puma560"]
    q = np.arange(6) * 0.1
    want = r.gravity(q)
    assert np.array_equal(r.gravity(list(q)), want)
    assert np.array_equal(r.gravity(np.arange(6)), r.gravity(np.arange(6).astype(float)))
    assert np.array_equal(r.gravity(np.arange(6, dtype=np.int32)), r.gravity(np.arange(6).astype(float)))
    strided = np.zeros(12)
    strided[::2] = q
    assert not strided[::2].flags.c_contiguous
    assert np.array_equal(r.gravity(strided[::2]), want)
    batch = np.asfortranarray(np.tile(q, (50, 1)))
    assert np.array_equal(r.gravity(batch), np.tile(want, (50, 1)))
    assert np.array_equal(r.gravity(q.astype(np.float32)), r.gravity(q.astype(np.float32).astype(float)))
    assert np.array_equal(r.gravity(q.astype(">f8")), want)
    assert r.gravity(np.zeros((0, 6))).shape == (0, 6)


finite = st.floats(-10, 10, allow_nan=False)
anything = st.floats(allow_nan=True, allow_infinity=True)
dtypes = st.sampled_from([np.float64, np.float32, np.int64, np.int8, np.bool_, np.complex128, np.uint16, object])


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    name=st.sampled_from(sorted(ROBOTS)),
    shape=hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=8),
    dtype=dtypes,
    values=st.lists(anything, min_size=1, max_size=4),
    method=st.sampled_from(["rnea", "mass_matrix", "bias", "gravity", "forward_dynamics", "tool_position", "jacobian"]),
)
def test_any_array_is_an_answer_or_a_clear_error(name, shape, dtype, values, method):
    r = ROBOTS[name]
    n = int(np.prod(shape))
    data = np.resize(np.array(values, dtype=float), n).reshape(shape) if n else np.zeros(shape)
    with np.errstate(all="ignore"):
        arr = data.astype(dtype) if dtype is not object else data.astype(object)
    f = getattr(r, method)
    nargs = {"rnea": 3, "bias": 2, "forward_dynamics": 3}.get(method, 1)
    try:
        out = f(*[arr] * nargs)
    except TypeError as e:
        assert dtype in (np.complex128, object), e
        assert "q: got an array of" in str(e) and "expected real numbers" in str(e)
        return
    except ValueError as e:
        msg = str(e)
        assert msg.startswith("q") and ("expected" in msg or "must be finite" in msg), msg
        return
    # accepted: a real dtype, the robot's joint count last, finite values
    assert dtype not in (np.complex128, object)
    assert arr.shape[-1] == r.dof and arr.ndim in (1, 2)
    assert np.all(np.isfinite(arr.astype(float)))
    assert out.shape[: arr.ndim - 1] == arr.shape[:-1]


@settings(max_examples=60, deadline=None)
@given(ret=st.one_of(
    hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=2, max_side=5), elements=finite),
    st.lists(finite, max_size=5),
    st.text(max_size=3),
    st.none(),
))
def test_any_controller_return_is_a_torque_or_a_clear_error(ret):
    s = ftc.Scenario.builtin("paper-fault")
    s["timing.duration"] = 0.003
    try:
        r = ftc.run(s, controller=lambda t, q, qd, ref, nom: ret)
    except (TypeError, ValueError) as e:
        assert "controller returned" in str(e) and "expected" in str(e)
        assert isinstance(e.result, ftc.Result)
        return
    assert np.shape(ret) == (3,)
    assert len(r) == 4
