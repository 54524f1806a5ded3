"""The Si5351-clocked board files (ESP32 PCNT, Pico PWM counter) under CPython, against the fake
machine / esp32 and a fake Si5351 that decodes the registers the driver writes."""

import os
import sys
from fractions import Fraction

import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards")]

import machine  # noqa: E402  (the fake)
import rf_esp32  # noqa: E402
import rf_pico_si5351  # noqa: E402
from si5351_chip import FakeSi5351  # noqa: E402
from world import world  # noqa: E402

from rangefinder import device, pulse, si5351  # noqa: E402

BOARDS = {
    "esp32": (rf_esp32, {"trigger": 25, "stop": 26}),
    "pico_si5351": (rf_pico_si5351, {"trigger": 2, "stop": 3, "count": 7}),
}


@pytest.fixture(params=sorted(BOARDS))
def board(request):
    module, pins = BOARDS[request.param]
    world.reset()
    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    world.wiring = dict(pins, clock=lambda: chip.freq(0))
    return module, chip


def test_the_driver_programs_exactly_the_frequency_asked(board):
    _, chip = board
    s = si5351.Si5351(machine.I2C(0))
    for f in (1_000_000, 12_345_678, si5351.Grid().near(33_333_333)[0], 40_000_000, 123_457):
        assert s.set_freq(0, f) == f
        s.enable(0)
        assert chip.freq(0) == Fraction(f)


def test_board_measures_through_the_clock_chip(board):
    module, chip = board
    rf = module.make(calibration_file=None)
    r = rf.measure(30_000_000, 10_000)
    assert r.status == pulse.OK
    assert r.lo_um <= 7_500_000 <= r.hi_um
    assert r.width_um <= 10_000
    for f, _ in r.shots:  # each shot's frequency is what the chip was really making
        assert si5351.settings(f) is not None


def test_an_i2c_device_that_does_not_answer_is_a_clear_error(board):
    module, _ = board
    world.i2c_devices = {}
    with pytest.raises(OSError, match="Si5351 at 0x60 did not answer"):
        module.make(calibration_file=None)


def test_a_frequency_the_clock_cannot_make_is_an_error(board):
    with pytest.raises(ValueError, match="cannot make exactly"):
        si5351.Si5351(machine.I2C(0)).set_freq(0, 2_501)


def test_no_stop_edge_is_no_echo(board):
    module, _ = board
    world.echo = False
    rf = module.make(calibration_file=None)
    rf.timeout_ms = 20
    r = rf.measure(30_000_000, 10_000)
    assert r.status == device.STATUS_NO_ECHO


def test_counter_overflow_is_reported_not_wrapped(board):
    module, _ = board
    world.reset(400_000_000_000)  # 400 km: 80 000 counts at 30 MHz, past both 16-bit counters
    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    world.wiring = dict(BOARDS[module.__name__[3:]][1], clock=lambda: chip.freq(0))
    r = module.make(calibration_file=None).measure(30_000_000, 10_000)
    assert r.status == device.STATUS_OVERFLOW


def test_esp32_with_the_ledc_clock_reads_back_what_ledc_makes():
    world.reset(7_500_000)
    machine._PORT["name"] = "esp32"
    try:
        rf = rf_esp32.make(calibration_file=None, clock="ledc")
        pwm = rf.pulse_port.clock.pwm
        world.wiring = {"trigger": 25, "stop": 26, "clock": pwm.true_hz}
        got = rf.pulse_port.set_clock(30_000_000)
        assert got == pwm.freq() == pwm.true_hz()  # an exact setting: read back, whole Hz
        assert got in (20_000_000, 40_000_000)
        r = rf.measure(30_000_000, 100_000)
        assert r.lo_um <= 7_500_000 <= r.hi_um
        assert r.status in (pulse.OK, pulse.COARSE)
    finally:
        machine._PORT["name"] = "rp2"


def test_ledc_rounds_a_frequency_it_cannot_make_exactly():
    machine._PORT["name"] = "esp32"
    try:
        pwm = machine.PWM(machine.Pin(18), freq=1000)
        assert pwm.freq() == 998  # 998.4 Hz really (MicroPython's esp32 PWM docs)
    finally:
        machine._PORT["name"] = "rp2"


@pytest.mark.parametrize("chip", ["RP2040", "RP2350"])
def test_the_pico_counter_uses_its_own_chip_s_registers(chip):
    # The fake's mem32 holds only that chip's PWM block: the other's addresses are a fault.
    world.reset(chip=chip)
    fake = FakeSi5351()
    world.i2c_devices = {0x60: fake}
    world.wiring = {"trigger": 2, "stop": 3, "count": 7, "clock": lambda: fake.freq(0)}
    r = rf_pico_si5351.make(calibration_file=None).measure(30_000_000, 10_000)
    assert r.status == pulse.OK and r.lo_um <= 7_500_000 <= r.hi_um


def test_writing_the_rp2040_map_on_an_rp2350_is_a_fault_of_the_fake():
    world.reset(chip="RP2350")
    with pytest.raises(ValueError, match="not a PWM register on the RP2350"):
        machine.mem32[0x40050000] = 0


def test_the_pico_counter_refuses_an_unknown_chip():
    world.reset(chip="STM32F405")
    world.i2c_devices = {0x60: FakeSi5351()}
    with pytest.raises(ValueError, match="unknown chip"):
        rf_pico_si5351.make(calibration_file=None)
