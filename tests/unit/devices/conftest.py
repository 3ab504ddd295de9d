"""Fixtures for the device tests (helpers live in device_helpers.py: a module named
``conftest`` is not safe to import from, since every test folder may have one)."""

import pytest

from device_helpers import Collector, Pty


@pytest.fixture
def pty():
    p = Pty()
    yield p
    p.close()


@pytest.fixture
def collector():
    return Collector()
