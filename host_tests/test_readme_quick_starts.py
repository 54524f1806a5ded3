"""Every board section of docs/boards.md: its quick start runs as written against that board's
fakes, with the board's real effects on (the fakes' delays, the PIO synchroniser), and the
result's bounds hold the truth. The calibration distance is read from the code itself."""

import contextlib
import io
import os
import re
import sys

import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards"),
                os.path.join(ROOT, "tools")]  # fmt: skip

import machine  # noqa: E402  (the fakes)
import microcontroller  # noqa: E402
import pyb  # noqa: E402
from si5351_chip import FakeSi5351, wire_phase_meter  # noqa: E402
from world import world  # noqa: E402

from rangefinder import pulse, vernier  # noqa: E402


def quick_starts():
    # {board module: the first python block of its section in docs/boards.md}.
    with open(os.path.join(ROOT, "docs", "boards.md")) as f:
        text = f.read() + "\n## end\n"
    out = {}
    for m in re.finditer(r"^### [^\n]*\(`(rf_\w+)\.py`\)(.*?)(?=^### |^## )", text, re.S | re.M):
        block = re.search(r"```python\n(.*?)```", m.group(2), re.S)
        if block and ">>>" not in block.group(1):
            out[m.group(1)] = block.group(1)
    return out


def si5351_wired(pins):
    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    world.wiring = dict(pins, clock=lambda: chip.freq(0))


WIRING = {
    "rf_pico_pio": lambda: None,
    "rf_pico_si5351": lambda: si5351_wired({"trigger": 2, "stop": 3, "count": 7}),
    "rf_esp32": lambda: si5351_wired({"trigger": 25, "stop": 26}),
    "rf_pyboard": lambda: None,
    "rf_cp_pico": lambda: world.wiring.update(
        {"trigger": 2, "stop": 3, "clock": lambda: world.clock_sources[6]()}
    ),
}


def test_every_board_has_a_quick_start():
    assert set(quick_starts()) == set(WIRING) | {"rf_pico_phase"}


@pytest.mark.parametrize("board", sorted(WIRING))
def test_the_quick_start_runs_as_written(board, tmp_path, monkeypatch):
    code = quick_starts()[board]
    known_um = int(re.search(r"calibrate\(([\d_]+)", code).group(1).replace("_", ""))
    world.reset(known_um)
    world.real_effects()
    machine.freq(125_000_000)
    pyb.freq(168_000_000)
    microcontroller.cpu.frequency = 125_000_000
    WIRING[board]()
    monkeypatch.chdir(tmp_path)  # the calibration file is written here
    sys.modules.pop(board, None)
    names = {}
    with contextlib.redirect_stdout(io.StringIO()) as out:
        exec(compile(code, "docs/boards.md: " + board, "exec"), names)
    r = names["r"]
    assert out.getvalue().startswith("<bisection")
    assert r.status in (pulse.OK, pulse.COARSE)
    assert r.lo_um <= known_um <= r.hi_um, r


def test_the_phase_quick_start_runs_as_written(tmp_path, monkeypatch):
    code = quick_starts()["rf_pico_phase"]
    world.reset(1_000_000)
    machine.freq(125_000_000)
    wire_phase_meter()
    monkeypatch.chdir(tmp_path)
    names = {}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(compile(code, "docs/boards.md: rf_pico_phase", "exec"), names)
    r = names["r"]
    assert r.status == vernier.OK and abs(r.distance_um - 1_000_000) < 5_000


def test_the_board_table_is_what_tools_boards_prints():
    import boards

    with open(os.path.join(ROOT, "docs", "boards.md")) as f:
        assert boards.table() in f.read()
