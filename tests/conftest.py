"""Shared fixtures: a seeded random generator per test, a C compiler with a private cache."""

import numpy as np
import pytest

from symoro.runtime.cbackend import CompilerNotFoundError, find_compiler


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture
def c_compiler(tmp_path, monkeypatch):
    """Skip without a C compiler; else the C libraries of the test go to a cache of its own
    (the user's cache is never touched)."""
    try:
        compiler = find_compiler()
    except CompilerNotFoundError as error:
        pytest.skip(str(error))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return compiler
