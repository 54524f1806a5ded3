"""The mip packages install the way a user installs them, `mpremote mip install
github:OWNER/rangefinder/package-rf_sim.json`: mpremote's own installer (mpremote.mip, pinned in
requirements-test.txt) runs against a board whose file system is a dict, and its downloads are
served from this repository as GitHub would serve them. A board package holds its board file and
depends on the library package, and what lands on the board then measures on the MicroPython
unix port."""

import io
import json
import os
import subprocess
import sys
import urllib.error
import urllib.request

import pytest
from conftest import ROOT
from mpremote import mip
from test_micropython import MICROPYTHON

PACKAGES = sorted(
    f for f in os.listdir(ROOT) if f.startswith("package-rf_") and f.endswith(".json")
)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import packages  # noqa: E402

SLUG = packages.repository()  # where the library is published, in mip's form (pyproject.toml)
RAW = "https://raw.githubusercontent.com/%s/" % SLUG[len("github:") :]


class Board:
    # The part of mpremote's transport (mpremote/transport.py) that mip.py uses; no more.
    def __init__(self):
        self.files = {}
        self.dirs = set()

    def fs_exists(self, src):
        return src in self.files or src in self.dirs

    def fs_mkdir(self, path):
        assert path not in self.dirs and path not in self.files, path
        self.dirs.add(path)

    def fs_writefile(self, dest, data, chunk_size=256, progress_callback=None):
        assert os.path.dirname(dest) in self.dirs, "no directory for " + dest
        self.files[dest] = data

    def fs_hashfile(self, path, algo, chunk_size=256):
        raise FileNotFoundError(path)


def github(url, *args, **kwargs):
    # raw.githubusercontent.com/OWNER/rangefinder/<ref>/<path>, from this working tree.
    if not url.startswith(RAW):
        raise urllib.error.URLError("not this repository: " + url)
    ref, _, path = url[len(RAW) :].partition("/")
    assert ref == "HEAD", url  # a user's install without @ref, and the library dependency
    full = os.path.join(ROOT, path)
    if not os.path.isfile(full):
        raise urllib.error.HTTPError(url, 404, "Not Found", {}, None)
    with open(full, "rb") as f:
        return io.BytesIO(f.read())


def install(monkeypatch, package):
    monkeypatch.setattr(urllib.request, "urlopen", github)
    board = Board()
    board.dirs.add("/lib")
    mip._install_package(board, SLUG + "/" + package, mip._PACKAGE_INDEX, "/lib", None, True)
    return board


def lib_files():
    return sorted(
        "/lib/rangefinder/" + f
        for f in os.listdir(os.path.join(ROOT, "lib", "rangefinder"))
        if f.endswith(".py")
    )


@pytest.mark.parametrize("package", PACKAGES)
def test_a_board_package_lists_its_board_file_and_depends_on_the_library(package):
    with open(os.path.join(ROOT, package)) as f:
        content = json.load(f)
    board_file = package[len("package-") : -len(".json")] + ".py"
    assert content["urls"] == [[board_file, "boards/" + board_file]]
    assert content["deps"] == [[SLUG + "/package.json", "HEAD"]]


@pytest.mark.parametrize("package", PACKAGES)
def test_installing_a_board_package_puts_the_board_file_and_the_whole_library_on_the_board(
    monkeypatch, package
):
    board = install(monkeypatch, package)
    board_file = "/lib/" + package[len("package-") : -len(".json")] + ".py"
    assert sorted(board.files) == sorted([board_file] + lib_files())
    for dest, data in board.files.items():
        src = "boards" + dest[4:] if dest == board_file else "lib" + dest[4:]
        with open(os.path.join(ROOT, src), "rb") as f:
            assert data == f.read(), dest


def test_what_the_simulated_board_package_installs_measures_on_micropython(monkeypatch, tmp_path):
    board = install(monkeypatch, "package-rf_sim.json")
    for dest, data in board.files.items():
        path = tmp_path / dest.lstrip("/")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    code = (
        "import rf_sim\nrf = rf_sim.make(1234567)\nprint(rf.measure())\nprint(rf.distance_mm())\n"
    )
    env = dict(os.environ, MICROPYPATH=str(tmp_path / "lib"))
    p = subprocess.run([MICROPYTHON, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [
        "<bisection ok: 1232212 um in [1229285, 1235140], 10 shots>",
        "1232",
    ]
