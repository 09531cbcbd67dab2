# Shared by the Python module's tests: the CLI to compare against, the repository's data, and the one GL
# policy of the C++ tests (tests/support/test_support.h FF_GL_SKIP): a test that cannot get a GL context
# is skipped with the reason, and fails instead under CI=true.
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("FF_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FORMFACTOR = os.environ.get("FF_FORMFACTOR_EXE", os.path.join(SOURCE_DIR, "build", "src", "formfactor"))


def data(name):
    return os.path.join(SOURCE_DIR, "data", name)


def cli(*args, check=True):
    """Runs the formfactor executable; returns (exit code, stdout, stderr)."""
    r = subprocess.run([FORMFACTOR, *args], capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if check and r.returncode != 0:
        raise AssertionError(f"formfactor {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return r.returncode, r.stdout, r.stderr


def cli_error(*args):
    """The message the CLI prints for bad input (exit 2), without its 'formfactor: error: ' prefix."""
    code, _, err = cli(*args, check=False)
    assert code == 2, err
    first = err.splitlines()[0]
    prefix = "formfactor: error: "
    return first[len(prefix):] if first.startswith(prefix) else first


def cli_matrix(tmp_path, *args, name="F.csv"):
    """The matrix the CLI writes as CSV for `compute ARGS`."""
    path = tmp_path / name
    cli("compute", *args, "--quiet", "--output", str(path))
    return np.loadtxt(path, delimiter=",", ndmin=2)


def no_gl(message):
    return "no headless OpenGL" in message or "built without the GL rasterizers" in message


def gl_or_skip(run):
    """run() when a GL context can be had; else skip with the reason (fail under CI=true)."""
    try:
        return run()
    except ValueError as e:
        if not no_gl(str(e)):
            raise
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI must run the GL tests: {e}")
        pytest.skip(str(e))


@pytest.fixture
def ff():
    import formfactor

    return formfactor
