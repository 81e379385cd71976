"""Run the ``robustarms`` command with the code of one checkout, whatever the environment has installed:
``python experiments/recipe_runs/checkout_cli.py CHECKOUT train --algo ...``.

Why not ``PYTHONPATH=CHECKOUT``: the package's subpackages live beside it, not in it (pyproject's
``package-dir``: ``robustarms.train`` is ``train/``, ``robustarms.envs`` is ``envs/``), so PYTHONPATH finds only
``CHECKOUT/robustarms`` and every subpackage still comes from the editable install's checkout. Measured
2026-12-21: queue.sh's runs, meant to train with a frozen clone, imported ``train/train.py`` from the working
checkout. This maps every name in ``package-dir`` onto CHECKOUT ahead of every other finder, then checks it.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
import tomllib
from pathlib import Path


class CheckoutFinder:
    """A meta-path finder that resolves ``robustarms`` and its mapped subpackages inside one checkout."""

    def __init__(self, folders: dict[str, Path]):
        self.folders = folders

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in self.folders:
            return None
        folder = self.folders[fullname]
        if not (folder / "__init__.py").is_file():   # robustarms.models: data only, a namespace package
            spec = importlib.machinery.ModuleSpec(fullname, None, is_package=True)
            spec.submodule_search_locations = [str(folder)]
            return spec
        return importlib.util.spec_from_file_location(fullname, folder / "__init__.py",
                                                      submodule_search_locations=[str(folder)])


def package_folders(checkout: Path) -> dict[str, Path]:
    """``{package: folder}`` from the checkout's own pyproject ``[tool.setuptools] package-dir``."""
    pyproject = checkout / "pyproject.toml"
    if not pyproject.is_file():
        raise SystemExit(f"checkout_cli: {checkout} has no pyproject.toml; want the root of a robustarms checkout")
    mapping = tomllib.loads(pyproject.read_text(encoding="utf-8"))["tool"]["setuptools"]["package-dir"]
    return {name: (checkout / folder).resolve() for name, folder in mapping.items()}


def use_checkout(checkout: Path) -> None:
    """Import ``robustarms`` from ``checkout`` from here on; refuses once any of it was imported already."""
    checkout = checkout.resolve()
    if any(name == "robustarms" or name.startswith("robustarms.") for name in sys.modules):
        raise SystemExit("checkout_cli: robustarms was imported before use_checkout; call it first")
    sys.meta_path.insert(0, CheckoutFinder(package_folders(checkout)))
    import robustarms.cli
    import robustarms.train.train
    for module in (robustarms.cli, robustarms.train.train):   # the check the PYTHONPATH way failed
        if not Path(module.__file__).resolve().is_relative_to(checkout):
            raise SystemExit(f"checkout_cli: {module.__name__} came from {module.__file__}, not from {checkout}")


def main(argv: list[str]) -> int:
    if not argv:
        raise SystemExit("usage: checkout_cli.py CHECKOUT [robustarms arguments ...]")
    use_checkout(Path(argv[0]))
    import robustarms.cli
    return robustarms.cli.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
