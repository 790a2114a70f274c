import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _rerun_config_in_build(tmp_path, monkeypatch):
    # The rerun SDK/CLI may write config under XDG dirs: keep it out of $HOME.
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "xdg-config"))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg-data"))


@pytest.fixture
def collect_findings():
    """For test modules whose runs compare or measure something other than validity: their
    bumps may lift a wheel or cavitate, which hl.simulate reports as a ModelValidityWarning
    (an error under filterwarnings=error). Inside, the findings stay on res.warnings and are
    not emitted; test_validity.py tests the findings and the warning themselves."""
    import hydrolink as hl

    with hl.validity.collecting():
        yield
