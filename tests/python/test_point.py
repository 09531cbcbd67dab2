# point(): one receiving point's row, as `formfactor point` prints it.
import numpy as np

from conftest import cli, gl_or_skip


def cli_row(*args):
    _, out, _ = cli("point", *args)
    return np.array([float(x) for x in out.strip().split(",")])


def test_exact_point_is_the_cli_row(ff):
    row = ff.point("builtin:cube?n=2", at=[0.3, 0.6, 0.0], normal=[0, 0, 1])
    expected = cli_row("builtin:cube?n=2", "--at", "0.3,0.6,0", "--normal", "0,0,1")
    assert row.shape == (24,) and np.array_equal(row, expected)
    assert abs(row.sum() - 1.0) < 1e-13


def test_quadrature_and_an_unnormalised_normal(ff):
    row = ff.point("builtin:cornell", (0.2, 0.3, 0.1), (0, 0, 2.0), method="quadrature", order=5)
    expected = cli_row("builtin:cornell", "--at", "0.2,0.3,0.1", "--normal", "0,0,2", "--method", "quadrature",
                       "--order", "5")
    assert np.array_equal(row, expected)


def test_montecarlo_point_with_its_errors(ff):
    if "montecarlo" not in ff.methods():
        import pytest

        pytest.skip("built without Embree: no montecarlo")
    row, sigma = ff.point("builtin:cube", [0.5, 0.5, 0.0], [0, 0, 1], method="montecarlo", rays=1024,
                          with_error=True)
    assert np.array_equal(row, cli_row("builtin:cube", "--at", "0.5,0.5,0", "--normal", "0,0,1", "--method",
                                       "montecarlo", "--rays", "1024"))
    assert sigma.shape == row.shape and (sigma >= 0).all()
    _, none = ff.point("builtin:cube", [0.5, 0.5, 0.0], [0, 0, 1], with_error=True)
    assert none is None


def test_hemicube_point_is_the_cli_row(ff):
    row = gl_or_skip(lambda: ff.point("builtin:cube", [0.3, 0.6, 0.0], [0, 0, 1], method="hemicube", resolution=32))
    expected = cli_row("builtin:cube", "--at", "0.3,0.6,0", "--normal", "0,0,1", "--method", "hemicube",
                       "--resolution", "32")
    assert np.array_equal(row, expected)
