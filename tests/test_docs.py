"""The documentation: docs/ builds as a site with every link resolving, and the README stays a front page."""

import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def test_the_docs_build_strictly_with_every_page_in_the_navigation(tmp_path):
    """``mkdocs build --strict`` fails on a broken link, a missing image or a page left out of the nav."""
    site = tmp_path / "site"
    out = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(site)], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    nav = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))["nav"]
    pages = {next(iter(item.values())) for item in nav}
    assert pages == {p.name for p in (ROOT / "docs").glob("*.md")}, "every docs/ page is in mkdocs.yml's nav, once"
    for page in pages - {"index.md"}:
        assert (site / page.removesuffix(".md") / "index.html").is_file(), page
    assert (site / "index.html").is_file()
    shutil.rmtree(site)


def test_the_readme_is_a_front_page():
    """What it is, a picture, set-up, a quick start, the findings, where things are: at most 300 lines; the
    reference lives in docs/ and the whole table in leaderboard.md."""
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 300, f"README.md has {len(lines)} lines"
    for link in ("docs/environments.md", "docs/evaluation.md", "docs/seeds.md", "docs/training.md", "leaderboard.md"):
        assert f"]({link})" in "\n".join(lines), link
