"""experiments/recipe_runs/: a queue trains with its own checkout's code, every subpackage included (checkout_cli.py),
and pin.py rewrites one seed-0 pin of tests/test_train.py and nothing else."""

import subprocess
import sys
from pathlib import Path

import pytest

HELPER = Path(__file__).parents[1] / "experiments" / "recipe_runs" / "checkout_cli.py"


def _fake_checkout(root: Path, marker: str) -> Path:
    """A checkout laid out as this project is: the package's subpackages beside it (pyproject package-dir)."""
    (root / "pkgx").mkdir(parents=True)
    (root / "sub").mkdir()
    (root / "data").mkdir()   # no __init__.py: a namespace package, as models/ is
    (root / "pyproject.toml").write_text('[tool.setuptools]\npackage-dir = {"pkgx" = "pkgx", "pkgx.sub" = "sub", '
                                         '"pkgx.data" = "data"}\n')
    (root / "pkgx" / "__init__.py").write_text("")
    (root / "sub" / "__init__.py").write_text(f"WHICH = {marker!r}\n")
    return root


def _which(tmp_path: Path, code: str, **env) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                         env={"PATH": "/usr/bin:/bin", **env}, check=True)
    return out.stdout.strip()


def test_the_checkout_finder_maps_every_subpackage_onto_its_checkout_where_pythonpath_maps_only_the_top(tmp_path):
    frozen = _fake_checkout(tmp_path / "frozen", "frozen")
    working = _fake_checkout(tmp_path / "working", "working")
    # the editable install's view: every name mapped onto the working checkout (as setuptools' finder does)
    editable = ("import sys; sys.path.insert(0, %r); import checkout_cli; from pathlib import Path;"
                "sys.meta_path.append(checkout_cli.CheckoutFinder(checkout_cli.package_folders(Path(%r))));"
                % (str(HELPER.parent), str(working)))
    # PYTHONPATH=frozen: pkgx is frozen's, yet pkgx.sub (not inside pkgx/) falls through to the editable one
    assert _which(tmp_path, editable + "import pkgx.sub; print(pkgx.sub.WHICH)", PYTHONPATH=str(frozen)) == "working"
    # the helper's finder, put first, gives frozen's subpackage
    first = ("sys.meta_path.insert(0, checkout_cli.CheckoutFinder(checkout_cli.package_folders(Path(%r))));"
             % str(frozen))
    assert _which(tmp_path, editable + first + "import pkgx.sub; print(pkgx.sub.WHICH, pkgx.sub.__file__)") == \
        f"frozen {frozen / 'sub' / '__init__.py'}"
    namespace = _which(tmp_path, editable + first + "import pkgx.data; print(list(pkgx.data.__path__))")
    assert namespace == f"[{str(frozen / 'data')!r}]"


def test_checkout_cli_trains_with_the_named_checkout_and_refuses_a_folder_that_is_none(tmp_path):
    root = Path(__file__).parents[1]
    out = subprocess.run([sys.executable, str(HELPER), str(root), "train", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "--algo" in out.stdout
    bad = subprocess.run([sys.executable, str(HELPER), str(tmp_path), "train", "--help"], capture_output=True, text=True)
    assert bad.returncode != 0 and f"{tmp_path} has no pyproject.toml" in bad.stderr


def test_pin_update_rewrites_one_entry_adds_a_new_one_and_leaves_the_rest_of_the_file_as_it_was():
    sys.path.insert(0, str(HELPER.parent))
    import pin

    text = (Path(__file__).parent / "test_train.py").read_text(encoding="utf-8")
    # rewriting an entry with its own numbers gives the file back byte for byte
    assert pin.replace_pin(text, "robustarms/UArmII-PAP-v1", "ppo", (1.19164, 5.58399)) == text
    moved = pin.replace_pin(text, "robustarms/UArmII-APA-v1", "sac", (0.1234567, 2.0))
    assert '("UArmII-APA-v1", "sac"): (0.123457, 2)' in moved and '("UArmII-APA-v1", "sac"): (0.291174' not in moved
    assert len(moved.splitlines()) == len(text.splitlines())
    added = pin.replace_pin("x = 1\nSHIPPED_SEED0 = {\n    (\"A\", \"b\"): (1, 2),\n}\n", "robustarms/C-v1", "sac", (3.0, 4.0))
    assert added == 'x = 1\nSHIPPED_SEED0 = {\n    ("A", "b"): (1, 2),\n    ("C-v1", "sac"): (3, 4),\n}\n'
    from test_train import SCARA_SHORT  # the kwargs the pins were measured with, read from the file as pin.py reads them
    test_file = Path(__file__).parent / "test_train.py"
    assert pin.test_kwargs("robustarms/SCARA-v1", test_file) == SCARA_SHORT != {}
    assert pin.test_kwargs("robustarms/UArmII-AAA-v1", test_file) == {}
    with pytest.raises(ValueError, match="SHIPPED_SEED0"):
        pin.replace_pin("nothing here\n", "robustarms/C-v1", "sac", (3.0, 4.0))
