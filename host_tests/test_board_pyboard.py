"""The pyboard board file under CPython, against the fake pyb."""

import os
import sys

import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards")]

import pyb  # noqa: E402  (the fake)
import reference  # noqa: E402
import rf_pyboard  # noqa: E402
from world import world  # noqa: E402

from rangefinder import device, pulse  # noqa: E402


@pytest.fixture(autouse=True)
def wired():
    world.reset(30_000_000)
    world.wiring = {}
    pyb.freq(168_000_000)


def test_the_first_shot_counts_whole_periods_of_84_mhz():
    rf = rf_pyboard.make(calibration_file=None)
    r = rf.measure(84_000_000, 10_000)
    assert r.shots[0] == (84_000_000, pulse.count(30_000_000, 84_000_000))
    assert r.lo_um <= 30_000_000 <= r.hi_um


def test_the_board_set_is_every_sysclk_behind_every_prescaler():
    # f = sysclk / (2 (PSC + 1)): the timer's clock is twice PCLK1 = sysclk / 4.
    grid = rf_pyboard.timer_grid()
    expected = set()
    for mhz in pyb.SYSCLKS_MHZ:
        if mhz < 48:
            continue
        pyb.freq(mhz * 1_000_000)
        tim = pyb.Timer(2, prescaler=0, period=0x3FFFFFFF)
        for psc in range(0x10000):
            f = tim.source_freq() / (psc + 1)
            if f < 1_000_000:
                break
            if f == int(f):
                expected.add(int(f))
    assert set(grid.freqs_hz) == expected


def test_the_bisection_reaches_the_best_the_set_allows():
    # sigma = 1 cm is finer than any mix of the pyboard's clocks allows at 30 m: the run ends
    # coarse at exactly the width of a shot at every clock of the set, intersected.
    rf = rf_pyboard.make(calibration_file=None)
    r = rf.measure(84_000_000, 10_000)
    grid = rf.pulse_port.grid
    assert all(f in grid.freqs_hz for f, _ in r.shots)
    lo, hi = reference.best_interval_um(30_000_000, grid.freqs_hz, pulse.SPEED_MM_S)
    assert r.status == pulse.COARSE
    assert (r.lo_um, r.hi_um) == (lo.__floor__(), hi.__ceil__())
    assert r.width_um < 1_000_000  # finer than the 1.78 m of 84 MHz alone
    assert r.steps <= 10


def test_a_shot_at_another_sysclk_counts_at_that_clock():
    port = rf_pyboard.TimerPort()
    f = 60_000_000 // 2 // 3  # sysclk 60 MHz, PSC 2
    assert port.set_clock(f) == f
    assert pyb.freq()[0] == port.grid.setting(f)[0]
    rf = device.Rangefinder(port)
    rf.start(f)
    while not rf.ready():
        pass
    assert rf.result() == (pulse.count(30_000_000, f), f)


def test_the_count_survives_the_timer_wrapping():
    port = rf_pyboard.TimerPort()
    port.tim.counter(0x3FFFFFFF - 20982)  # the trigger lands 5 counts before the wrap
    rf = device.Rangefinder(port)
    assert rf.start(84_000_000) == 84_000_000
    while not rf.ready():
        pass
    assert port._start > port._stop  # the capture came after the wrap
    assert rf.result() == (pulse.count(30_000_000, 84_000_000), 84_000_000)


def test_every_shot_gets_its_own_trigger_edge():
    rf = rf_pyboard.make(calibration_file=None)
    for _ in range(3):  # a trigger left high would give no edge, and no capture, next time
        assert rf.start(84_000_000) == 84_000_000
        while not rf.ready():
            pass
        assert rf.result()[0] == pulse.count(30_000_000, 84_000_000)


def test_no_stop_edge_is_no_echo():
    world.echo = False
    rf = rf_pyboard.make(calibration_file=None)
    rf.timeout_ms = 20
    assert rf.measure(84_000_000, 10_000).status == device.STATUS_NO_ECHO


def test_sysclk_is_put_back_after_each_measurement():
    rf = rf_pyboard.make(calibration_file=None)
    rf.measure(84_000_000, 10_000)
    assert pyb.freq()[0] == 168_000_000


def test_a_new_prescaler_takes_effect_at_once():
    # PSC is preloaded on STM32: without an update event the timer would count on at the old
    # rate while the board reported the new one (the fake keeps it pending the same way).
    port = rf_pyboard.TimerPort()
    f = 168_000_000 // 2 // 4  # PSC 3 at 168 MHz
    assert port.set_clock(f) == f
    assert port.tim._tick_hz() == f
