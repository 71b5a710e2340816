"""The browser test needs Debian's Chromium; without it the test is skipped, unless
``SYMORO_REQUIRE_BROWSER=1`` (CI), in which case its absence is a failure."""

import os
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")


def pytest_configure(config):
    config.addinivalue_line("markers", "browser: drives JupyterLab in headless Chromium "
                                       "(needs /usr/bin/chromium)")


@pytest.fixture(scope="session")
def chromium() -> Path:
    if not CHROMIUM.exists():
        if os.environ.get("SYMORO_REQUIRE_BROWSER") == "1":
            pytest.fail(f"SYMORO_REQUIRE_BROWSER=1 but {CHROMIUM} is missing "
                        "(apt-get install -y chromium)")
        pytest.skip(f"{CHROMIUM} not installed (apt-get install -y chromium)")
    return CHROMIUM
