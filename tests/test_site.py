"""The static site: built from a small leaderboard, loaded in headless Chromium (sorting, links, images,
videos, no console errors), and its refusals."""

import csv
import io
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from robustarms.cli import main
from robustarms.eval import results

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_browser = pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)")


def _two_rows(tmp_path) -> Path:
    """A leaderboard of two rows of the shipped one: an analytic law and a shipped agent on AAA-v1."""
    keep = {("robustarms/UArmII-AAA-v1", "pid"), ("robustarms/UArmII-AAA-v1", "ppo")}
    rows = [r for r in results.read(str(ROOT / "leaderboard.csv")) if (r["env_id"], r["policy"]) in keep]
    path = tmp_path / "lb.csv"
    results.atomic_write(str(path), results.to_csv(rows))
    return path


def _browser(url: str, *extra: str) -> tuple[str, str]:
    """(DOM after the page's load handlers ran, Chromium's log) of ``url``."""
    p = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
                        "--virtual-time-budget=5000", *extra, "--dump-dom", url],
                       capture_output=True, text=True, timeout=120)
    return p.stdout, p.stderr


def _body(dom: str) -> dict:
    tag = re.search(r"<body([^>]*)>", dom).group(1)
    return dict(re.findall(r'data-([\w-]+)="([^"]*)"', tag))


def _console_errors(log: str) -> list[str]:
    return [line for line in log.splitlines() if "CONSOLE" in line or "Uncaught" in line]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("site")
    compare = tmp / "compare" / "UArmII-AAA-v1"
    compare.mkdir(parents=True)
    from PIL import Image

    Image.new("RGB", (40, 30), (200, 30, 30)).save(compare / "pid.png")
    assert main(["site", "--out", str(tmp / "out"), "--leaderboard", str(_two_rows(tmp)),
                 "--compare", str(tmp / "compare")]) == 0
    return tmp / "out"


def test_every_link_and_image_of_every_page_resolves(site):
    pages = list(site.rglob("*.html"))
    assert {p.relative_to(site).as_posix() for p in pages} == {"index.html", "ids/UArmII-AAA-v1.html",
                                                               "agents/UArmII-AAA-v1/ppo.html"}
    for page in pages:
        for ref in re.findall(r"(?:href|src)='([^'#]+)'", page.read_text()):
            assert (page.parent / ref).resolve().exists(), f"{page.relative_to(site)} links {ref}"


@needs_browser
def test_the_table_has_one_row_per_leaderboard_row_and_sorts(site):
    url = (site / "index.html").as_uri()
    asc, log = _browser(url + "#sort=rms_error_deg")
    desc, _ = _browser(url + "#sort=-rms_error_deg")
    a, d = _body(asc), _body(desc)
    assert a["checked"] == "yes" and a["rows"] == "2" and asc.count("<tr class=") == 2
    # pid 0.083° RMS before ppo 0.145°; descending reverses it
    assert a["order"] == "UArmII-AAA-v1/pid|UArmII-AAA-v1/ppo" and d["order"] == "UArmII-AAA-v1/ppo|UArmII-AAA-v1/pid"
    assert a["broken-images"] == "0" and not _console_errors(log)
    # a screenshot of the index, for a person to look at (docs/site_index.png is the full leaderboard's)
    shot = site / "index.png"
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--window-size=1200,600",
                    f"--screenshot={shot}", url], capture_output=True, timeout=120)
    import numpy as np
    from PIL import Image

    image = Image.open(shot)
    assert image.size == (1200, 600) and len(np.unique(np.asarray(image.convert("L")))) > 10  # not a blank page


@needs_browser
def test_id_page_images_load_and_an_agent_page_shows_its_curve(site):
    dom, log = _browser((site / "ids" / "UArmII-AAA-v1.html").as_uri())
    assert _body(dom)["broken-images"] == "0" and "pid.png" in dom and not _console_errors(log)
    dom, log = _browser((site / "agents" / "UArmII-AAA-v1" / "ppo.html").as_uri())
    assert _body(dom)["broken-images"] == "0" and "learning_curve.png" in dom and "robustarms train" in dom


@needs_browser
def test_the_browser_checks_see_a_broken_image_and_a_script_error(tmp_path):
    # the checks above can fail: a missing image is counted and an uncaught error reaches the log
    from robustarms.eval.site import ASSETS

    (tmp_path / "site.js").write_text(ASSETS["site.js"])
    (tmp_path / "bad.html").write_text("<html><head><script src='site.js'></script></head><body>"
                                       "<img src='missing.png'><script>notAFunction();</script></body></html>")
    dom, log = _browser((tmp_path / "bad.html").as_uri())
    assert _body(dom)["broken-images"] == "1" and any("notAFunction" in line for line in _console_errors(log))


@needs_browser
def test_a_compare_video_plays_in_chromium(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import numpy as np

    from robustarms.eval.video import write_mp4

    frames = np.zeros((10, 64, 96, 3), np.uint8)
    frames[:, :, :, 0] = np.arange(10)[:, None, None] * 20
    (tmp_path / "compare" / "UArmII-AAA-v1").mkdir(parents=True)
    write_mp4(str(tmp_path / "compare" / "UArmII-AAA-v1" / "pid.mp4"), frames, fps=10)
    assert main(["site", "--out", str(tmp_path / "out"), "--leaderboard", str(_two_rows(tmp_path)),
                 "--compare", str(tmp_path / "compare")]) == 0
    body = _body(_browser((tmp_path / "out" / "ids" / "UArmII-AAA-v1.html").as_uri())[0])
    assert body["videos"] == "1" and body["videos-playable"] == "1"


@pytest.mark.parametrize("argv, message", [
    (["site", "--out", "/proc/site"], r"--out '/proc/site' cannot be created"),
    (["site", "--out", "s", "--leaderboard", "nope.csv"], r"--leaderboard 'nope.csv' is not a file"),
    (["site", "--out", "s", "--compare", "nope"], r"--compare 'nope' is not a folder"),
])
def test_bad_site_options_are_refused_before_any_work(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if "--leaderboard" not in argv:
        argv = argv + ["--leaderboard", str(ROOT / "leaderboard.csv")]
    assert main(argv) == 2
    assert re.search(message, capsys.readouterr().err)
    assert not (tmp_path / "s").exists()


def test_the_index_holds_every_row_of_the_full_leaderboard(tmp_path):
    assert main(["site", "--out", str(tmp_path), "--leaderboard", str(ROOT / "leaderboard.csv")]) == 0
    index = (tmp_path / "index.html").read_text()
    rows = list(csv.DictReader(io.StringIO((ROOT / "leaderboard.csv").read_text())))
    assert index.count("<tr class=") == len(rows)
    assert os.path.getsize(tmp_path / "index.html") < 2_000_000
    # a recipe's per-seed RMS range, shown and sorted by its highest seed
    recipe = next(r for r in rows if r["n_seeds"] not in ("0", "1"))
    low, high = float(recipe["rms_error_deg_seed_min"]), float(recipe["rms_error_deg_seed_max"])
    assert f"<td data-v='{recipe['rms_error_deg_seed_max']}'>{low:.3g}–{high:.3g}</td>" in index
