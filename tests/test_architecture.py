"""The layering of DESIGN.md, checked by import-linter (contracts in pyproject.toml)."""

import shutil
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_import_contracts_are_kept():
    # import-linter comes with the dev extra: a missing one is a failure, not a skip
    assert shutil.which("lint-imports"), "install the dev extra: pip install -e '.[dev]'"
    res = subprocess.run(["lint-imports"], cwd=REPO, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout[-2000:]
    assert "3 kept, 0 broken" in res.stdout
