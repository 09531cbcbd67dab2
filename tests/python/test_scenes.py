# Scenes: files, builtin: strings, a loaded Scene, and polygons as NumPy arrays.
import numpy as np
import pytest

FLOOR = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)  # normal +z
WALL = np.array([[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 0]], dtype=float)  # normal +y, on the floor's edge


def test_polygons_as_a_list_and_as_one_array(ff):
    listed = ff.compute([FLOOR, WALL], surfaces=["floor", "wall"])
    stacked = ff.compute(np.stack([FLOOR, WALL]))
    assert np.array_equal(listed.F, stacked.F)
    assert listed.F[0, 1] == pytest.approx(0.2000437760754032, abs=1e-15)  # perpendicular squares, closed form
    assert listed.surfaces == ["floor", "wall"] and stacked.surfaces == ["default"]
    np.testing.assert_allclose(listed.areas, [1.0, 1.0], rtol=1e-15)


def test_polygons_of_a_builtin_scene_give_its_matrix(ff):
    cube = ff.Scene("builtin:cube?n=2")
    again = ff.compute(cube.polygons, surfaces=[cube.surfaces[s] for s in cube.patch_surface])
    np.testing.assert_allclose(again.F, ff.compute(cube).F, rtol=0, atol=1e-14)
    assert again.surfaces == cube.surfaces


def test_a_loaded_scene(ff):
    s = ff.Scene("builtin:cornell")
    assert len(s) == s.areas.shape[0] == len(s.polygons) == s.patch_surface.shape[0]
    assert s.source == "builtin:cornell" and len(s.origin) == 3
    assert all(p.shape[1] == 3 for p in s.polygons)
    assert np.array_equal(ff.compute(s).F, ff.compute("builtin:cornell").F)


@pytest.mark.filterwarnings("ignore:some patches may block others")
def test_mixed_polygon_sizes_and_per_surface_sums(ff):
    triangle = np.array([[0, 1, 0], [1, 1, 0], [0, 1, 1]], dtype=float)[[0, 2, 1]]  # normal -y, facing the wall
    r = ff.compute([FLOOR, WALL, triangle], surfaces=["a", "b", "b"], by_surface=True)
    assert r.F.shape == (2, 2) and r.surfaces == ["a", "b"]
    np.testing.assert_allclose(r.areas, [1.0, 1.5], rtol=1e-15)


def test_builtin_scenes_and_methods(ff):
    assert "builtin:cube" in ff.scenes() and "n" in ff.scenes()["builtin:cube"]["parameters"]
    assert {"exact", "contour", "quadrature", "adaptive", "auto"} <= set(ff.methods())
    assert ff.__version__


def test_a_path_object_is_a_path(ff):
    import pathlib

    from conftest import data

    path = pathlib.Path(data("two_squares_90.stl"))
    assert np.array_equal(ff.compute(path).F, ff.compute(str(path)).F)
    with pytest.raises(ValueError, match="surfaces label polygons"):
        ff.compute(path, surfaces=["a", "b"])
