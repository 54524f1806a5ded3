"""The Pico phase meter board under CPython: its PIO program runs in the emulator against IF
square waves delayed by the target's phase, and the device layer resolves the distance."""

import os
import sys

import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards")]

import machine  # noqa: E402  (the fake)
import rf_pico_phase  # noqa: E402
from si5351_chip import wire_phase_meter  # noqa: E402
from world import world  # noqa: E402

from rangefinder import device, vernier  # noqa: E402

F, DF = 140_000_000, 5_000_000  # D_max = 30 m, Lambda = 1.07 m


@pytest.fixture
def rf():
    world.reset(7_654_321)
    machine.freq(125_000_000)
    wire_phase_meter()
    return rf_pico_phase.make(calibration_file=None)


def reading(rf, f):
    rf.start(f)
    while not rf.ready():
        pass
    return rf.result()


def wrapped(mdeg):
    return (mdeg + 180_000) % 360_000 - 180_000


def test_phase_readings_follow_the_model_but_for_a_fixed_offset(rf):
    # One count is 2 clocks of 125 MHz at a 50 kHz IF: 0.29 deg = 288 mdeg. The program's own
    # few clocks between the edges and the counting are a fixed offset, like the squarers'.
    errs = []
    for d in (7_654_321, 1_234_567, 20_000_000):
        world.target.distance_um = d
        p, actual = reading(rf, F)
        errs.append(wrapped(p - vernier.phase(d, actual)))
    assert max(errs) - min(errs) <= 2 * 288 + 1
    assert all(abs(e) < 3 * 288 for e in errs)


def test_the_board_resolves_the_distance_once_calibrated(rf):
    world.target.distance_um = 1_000_000
    rf.calibrate(1_000_000, freqs_hz=(F, F + DF), average=1)
    world.target.distance_um = 7_654_321
    r = rf.measure_phase(F, DF, u_phase_mdeg=150)
    assert r.status == vernier.OK
    assert abs(r.distance_um - 7_654_321) < 1000  # 2 counts at 140 MHz: 1.7 mm / 2


def test_no_received_signal_is_no_echo(rf):
    world.echo = False
    assert isinstance(rf.measure_phase(F, DF), device.Failed)
