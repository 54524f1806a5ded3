"""The CircuitPython board file under CPython, against fake rp2pio, countio, digitalio, board."""

import os
import sys

import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards")]

import board  # noqa: E402  (the fake)
import countio  # noqa: E402
import microcontroller  # noqa: E402
import reference  # noqa: E402
import rf_cp_pico  # noqa: E402
from world import world  # noqa: E402

from rangefinder import device, pulse  # noqa: E402


@pytest.fixture(autouse=True)
def cpu_at_its_default():
    microcontroller.cpu.frequency = 125_000_000


@pytest.fixture
def rf():
    world.reset(12_000_000)
    r = rf_cp_pico.make(calibration_file=None)
    world.wiring = {"trigger": 2, "stop": 3, "clock": lambda: r.pulse_port.sm.true_hz() / 2}
    return r


def test_the_clock_is_read_back_from_the_state_machine(rf):
    port = rf.pulse_port
    got = port.set_clock(30_000_000)
    assert got == port.sm.frequency // 2 == port.sm.true_hz() / 2
    assert got in port.grid.freqs_hz
    assert microcontroller.cpu.frequency % (2 * got) == 0  # a whole divider


def every_cpu_clock_over(divisors):
    # Whole-Hz F / k >= 1 MHz for every k of divisors and every CPU clock F of 48..133 MHz the
    # fake accepts, as the RP2040 does.
    expected = set()
    for khz in range(48_000, 133_001):
        try:
            microcontroller.cpu.frequency = khz * 1000
        except ValueError:
            continue
        for k in divisors:
            f, rem = divmod(microcontroller.cpu.frequency, k)
            if not rem and f >= 1_000_000:
                expected.add(f)
    return expected


def test_the_pio_set_is_every_cpu_clock_behind_every_whole_divider():
    # f = F / (2k), k in 2..8: the square wave takes 2 state machine cycles.
    world.reset()
    grid = rf_cp_pico.make(calibration_file=None).pulse_port.grid
    assert set(grid.freqs_hz) == every_cpu_clock_over([2 * k for k in range(2, 9)])


def test_board_measures_to_the_best_the_set_allows(rf):
    r = rf.measure(31_250_000, 10_000)
    assert r.lo_um <= 12_000_000 <= r.hi_um
    for f, n in r.shots:
        assert n == pulse.count(12_000_000, f)
    lo, hi = reference.best_interval_um(12_000_000, rf.pulse_port.grid.freqs_hz, pulse.SPEED_MM_S)
    best_um = hi.__ceil__() - lo.__floor__()
    assert r.width_um <= max(10_000, best_um)


def test_with_the_cpu_clock_fixed_the_set_is_coarse():
    # F/(2k) of one F: every edge falls on one of F/2's, 2.4 m apart at 125 MHz.
    world.reset(12_000_000)
    r = rf_cp_pico.make(calibration_file=None, cpu_clocks_hz=(125_000_000,))
    world.wiring = {"trigger": 2, "stop": 3, "clock": lambda: r.pulse_port.sm.true_hz() / 2}
    res = r.measure(31_250_000, 10_000)
    assert res.status == pulse.COARSE
    assert res.width_um >= 2_390_000
    assert microcontroller.cpu.frequency == 125_000_000


def test_no_stop_edge_is_no_echo(rf):
    world.echo = False
    rf.timeout_ms = 20
    assert rf.measure(31_250_000, 100_000).status == device.STATUS_NO_ECHO


def test_with_an_si5351_on_busio_the_grid_is_fine():
    from si5351_chip import FakeSi5351

    world.reset(12_000_000)
    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    world.wiring = {"trigger": 2, "stop": 3, "clock": lambda: chip.freq(0)}
    r = rf_cp_pico.make(calibration_file=None, clock="si5351").measure(31_250_000, 10_000)
    assert r.status == pulse.OK
    assert r.width_um <= 10_000
    assert r.lo_um <= 12_000_000 <= r.hi_um


def test_an_si5351_that_does_not_answer_on_busio_is_a_clear_error():
    world.reset()
    world.i2c_devices = {}
    with pytest.raises(OSError, match="did not answer"):
        rf_cp_pico.make(calibration_file=None, clock="si5351")


def test_with_the_pwm_clock_the_frequency_is_read_back():
    world.reset(12_000_000)
    rf = rf_cp_pico.make(calibration_file=None, clock="pwm")
    pwm = rf.pulse_port.pwm
    world.wiring = {"trigger": 2, "stop": 3, "clock": pwm.true_hz}
    got = rf.pulse_port.set_clock(30_000_000)
    assert got == pwm.frequency == pwm.true_hz()  # a whole divider: exact
    r = rf.measure(31_250_000, 100_000)
    assert r.lo_um <= 12_000_000 <= r.hi_um
    for f, n in r.shots:
        assert n == pulse.count(12_000_000, f)


def test_countio_needs_a_channel_b_pin():
    with pytest.raises(ValueError, match="channel B"):
        countio.Counter(board.GP6, edge=countio.Edge.RISE)


def test_the_pwm_set_is_every_cpu_clock_over_every_whole_top():
    # pwmio at divider 1: f = F / (TOP + 1), TOP + 1 = k in 3..8 (below F / 2 for the B pin).
    world.reset()
    grid = rf_cp_pico.make(calibration_file=None, clock="pwm").pulse_port.grid
    assert set(grid.freqs_hz) == every_cpu_clock_over(range(3, 9))


def test_the_cpu_clock_is_put_back_after_each_measurement(rf):
    rf.measure(31_250_000, 10_000)
    assert microcontroller.cpu.frequency == 125_000_000


def test_make_imports_only_what_the_chosen_clock_needs():
    import subprocess

    code = (
        "import sys; sys.path[:0] = %r\n"
        "import rf_cp_pico\n"
        "from world import world\n"
        "world.reset()\n"
        "rf_cp_pico.make(calibration_file=None, clock='pwm')\n"
        "print(sorted(m for m in ('rp2pio', 'adafruit_pioasm', 'busio') if m in sys.modules))\n"
    ) % ([os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards"),
          os.path.join(ROOT, "lib")],)  # fmt: skip
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "[]"


def test_ticks_from_the_supervisor_wrap_safely():
    # supervisor.ticks_ms() wraps at 2**29 ms: a difference across the wrap stays small.
    assert device.supervisor_ticks_diff(5, (1 << 29) - 5) == 10
    assert device.supervisor_ticks_diff((1 << 29) - 5, 5) == -10
    assert device.supervisor_ticks_diff(1200, 1000) == 200
