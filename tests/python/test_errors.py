# Bad input raises ValueError with the message the CLI prints (InputError); wrong types TypeError.
import numpy as np
import pytest

from conftest import cli_error, data


@pytest.mark.parametrize("kwargs, flags", [
    (dict(scene="/no/such/file.obj"), ["/no/such/file.obj"]),
    (dict(scene="builtin:no-such-scene"), ["builtin:no-such-scene"]),
    (dict(scene="builtin:cube?n=0"), ["builtin:cube?n=0"]),
    (dict(scene="builtin:cube", method="exact", tolerance=1e-3), ["builtin:cube", "--tolerance", "1e-3"]),
    (dict(scene="builtin:cube", method="adaptive", tolerance=1.0), ["builtin:cube", "--method", "adaptive",
                                                                     "--tolerance", "1"]),
    (dict(scene="builtin:cube", sparse=True), ["builtin:cube", "--sparse"]),
    (dict(scene="builtin:cube", rows=(5, 2)), ["builtin:cube", "--rows", "5:2"]),
    (dict(scene="builtin:cube", drop_below=1e-3, by_surface=True), ["builtin:cube", "--drop-below", "1e-3",
                                                                     "--by-surface"]),
    (dict(scene="builtin:cube", order=0), ["builtin:cube", "--order", "0"]),
    (dict(scene="builtin:cube", resolution=4097), ["builtin:cube", "--resolution", "4097"]),
    (dict(scene="builtin:cube", backend="vulkan"), ["builtin:cube", "--backend", "vulkan"]),
    (dict(scene="builtin:cube", seed=-1), ["builtin:cube", "--seed", "-1"]),
])
def test_compute_raises_the_cli_message(ff, kwargs, flags):
    scene = kwargs.pop("scene")
    with pytest.raises(ValueError) as e:
        ff.compute(scene, **kwargs)
    assert str(e.value) == cli_error("compute", *flags)


def test_method_errors(ff):
    if "montecarlo" in ff.methods():
        with pytest.raises(ValueError) as e:
            ff.compute("builtin:cube", method="montecarlo", receivers="gauss:99")
        assert str(e.value) == cli_error("compute", "builtin:cube", "--method", "montecarlo", "--receivers", "gauss:99")
    with pytest.raises(ValueError, match="--method: unknown method 'radiosity'"):
        ff.compute("builtin:cube", method="radiosity")


def test_point_errors(ff):
    with pytest.raises(ValueError) as e:
        ff.point("builtin:cube", [0, 0, 0], [0, 0, 0])
    assert str(e.value) == cli_error("point", "builtin:cube", "--at", "0,0,0", "--normal", "0,0,0")
    with pytest.raises(ValueError, match="^--method: adaptive not in"):
        ff.point("builtin:cube", [0, 0, 0], [0, 0, 1], method="adaptive")
    with pytest.raises(ValueError, match="^--at: expected X, Y, Z"):
        ff.point("builtin:cube", [0, 0], [0, 0, 1])
    with pytest.raises(ValueError, match="^--normal: coordinates must be finite"):
        ff.point("builtin:cube", [0, 0, 0], [0, np.nan, 1])


def test_malformed_polygons_name_the_polygon(ff):
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    with pytest.raises(ValueError, match=r"^polygons:2: expected a \(k, 3\) array of vertices, got shape \(4, 2\)"):
        ff.compute([square, square[:, :2]])
    with pytest.raises(ValueError, match=r"^polygons:2: "):
        ff.compute([square, np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], dtype=float)])
    with pytest.raises(ValueError, match=r"^polygons:1: vertex has a non-finite coordinate"):
        ff.compute([np.array([[0, 0, np.inf], [1, 0, 0], [1, 1, 0]])])
    with pytest.raises(ValueError, match=r"^polygons: no polygons"):
        ff.compute([])
    with pytest.raises(ValueError, match=r"^polygons: 1 surface labels for 2 polygons"):
        ff.compute([square, square + 2], surfaces=["a"])
    with pytest.raises(ValueError, match=r"^polygons: expected an \(m, k, 3\) array"):
        ff.compute(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"^scene: expected a path"):
        ff.compute(42)


def test_wrong_types_and_unknown_options(ff):
    with pytest.raises(TypeError):
        ff.compute("builtin:cube", order="eight")
    with pytest.raises(TypeError):
        ff.compute("builtin:cube", no_such_option=1)


def test_strict_planarity(ff):
    warped = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 1e-3], [0, 1, 0]], dtype=float)
    with pytest.warns(UserWarning, match="projected"):
        ff.compute([warped])
    with pytest.raises(ValueError, match="^polygons:1: "):
        ff.compute([warped], strict_planarity=True)
    assert data("cornell_box.obj")
