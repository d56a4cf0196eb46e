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
    contracts = (REPO / "pyproject.toml").read_text().count("[[tool.importlinter.contracts]]")
    assert contracts >= 5
    assert f"{contracts} kept, 0 broken" in res.stdout


def test_no_name_shadows_a_module():
    """``import pkg.x`` is always a module: no function or class takes a module's name."""
    import importlib
    import pkgutil
    import types

    for root in ("growmorph", "mesh3d", "gui"):
        pkg = importlib.import_module(root)
        for info in pkgutil.walk_packages(pkg.__path__, root + "."):
            if info.name.endswith(".__main__") or (
                    info.name.startswith("gui.") and info.name != "gui.model"):
                continue  # entry points run on import; the widgets import Qt
            parent, _, name = info.name.rpartition(".")
            mod = importlib.import_module(parent)
            importlib.import_module(info.name)
            value = getattr(mod, name, None)
            assert isinstance(value, types.ModuleType), (
                f"{parent}.{name} is a {type(value).__name__}, not the module {info.name}")
