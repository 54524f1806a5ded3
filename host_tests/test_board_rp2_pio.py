"""The rp2 PIO board file under CPython, against the fake machine and rp2 (whose StateMachine
runs the assembled program in the PIO emulator), and the program itself in the emulator."""

import math
import os
import sys
from fractions import Fraction

import pioemu
import pytest
from conftest import ROOT

sys.path[:0] = [os.path.join(ROOT, "host_tests", "fakes"), os.path.join(ROOT, "boards")]

import machine  # noqa: E402  (the fake)
import rf_pico_pio  # noqa: E402
from world import world  # noqa: E402

from rangefinder import device, pulse  # noqa: E402

TRIG, STOP = 2, 3


@pytest.fixture(autouse=True)
def fresh_world():
    world.reset()
    machine.freq(125_000_000)
    yield


def run_program(stop_after_cycles, timeout_counts=1000):
    # The program as the board file assembles it, against a stop edge that comes
    # stop_after_cycles (a fraction) after TRIGGER rises; returns what it pushes.
    opcodes, _, _, _ = rf_pico_pio.tof_count
    fired = []

    def pins(state: pioemu.State) -> int:
        if stop_after_cycles is not None and fired and state.clock - fired[0] > stop_after_cycles:
            return 1 << STOP
        return 0

    from collections import deque

    pushed = []
    for before, after in pioemu.emulate(
        list(opcodes),
        stop_when=lambda op, s: bool(pushed) or s.clock > 10 * timeout_counts + 100,
        initial_state=pioemu.State(
            pin_directions=1 << TRIG, transmit_fifo=deque([timeout_counts])
        ),
        input_source=pins,
        set_base=TRIG,
        set_count=1,
        jmp_pin=STOP,
    ):
        # TRIGGER rises at the clock its set instruction runs.
        if not fired and after.pin_values & (1 << TRIG) and not before.pin_values & (1 << TRIG):
            fired.append(before.clock)
        pushed.extend(after.receive_fifo)
    return pushed


def test_program_counts_whole_periods_of_half_the_clock():
    # The stop edge at e + 1/2 system clocks: the model's count is floor((e + 1/2) / 2).
    for e in range(400):
        pushed = run_program(e + 0.5)
        assert pushed, e
        assert 1000 - pushed[0] == (2 * e + 1) // 4, e


def test_program_without_a_stop_edge_ends_in_its_timeout():
    pushed = run_program(None, timeout_counts=300)
    assert pushed == [0xFFFFFFFF]


def test_board_measures_through_the_pio_program():
    rf = rf_pico_pio.make(calibration_file=None)
    r = rf.measure(62_500_000, 100_000)
    assert r.status == pulse.OK
    assert r.lo_um <= 7_500_000 <= r.hi_um
    for f, _ in r.shots:
        assert 2 * f in {2 * g for g in rf.pulse_port.grid.freqs_hz}


def test_board_reports_the_frequency_the_pll_made():
    port = rf_pico_pio.make(calibration_file=None).pulse_port
    got = port.set_clock(62_345_678)
    assert got == machine.freq() // 2
    assert got != 62_345_678
    assert got in port.grid.freqs_hz


def test_no_stop_edge_is_no_echo():
    world.echo = False
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=500)
    r = device.Rangefinder(port).measure(62_500_000, 100_000)
    assert r.status == device.STATUS_NO_ECHO


def test_stop_stuck_high_reads_zero_counts():
    world.stop_stuck_high = True
    r = rf_pico_pio.make(calibration_file=None).measure(62_500_000, 100_000)
    assert r.shots[0][1] == 0
    assert r.lo_um == 0


def test_a_clock_the_pll_cannot_make_is_an_error_through_the_board():
    # A grid that offers 65.75 MHz of counting clock: 131.5 MHz of system clock, which no PLL
    # setting makes; the board passes machine.freq()'s refusal on.
    from rangefinder import grids

    port = rf_pico_pio.PioCounterPort(
        machine.Pin(TRIG), machine.Pin(STOP), grid=grids.Divided([131_500_000], [2])
    )
    with pytest.raises(ValueError, match="cannot change frequency"):
        port.set_clock(65_750_000)


def test_the_board_set_is_every_pll_clock_up_to_the_chip_s_rating():
    # f = f_sys / 2, f_sys a whole-kHz PLL setting from 48 MHz to 133 MHz (RP2040), 150 MHz
    # (RP2350) or, asked for, 200 MHz (research/board-peripherals.md 1.1).
    for chip, top, overclock in (("RP2040", 133, False), ("RP2350", 150, False),
                                 ("RP2040", 200, True)):  # fmt: skip
        world.reset(chip=chip)
        grid = rf_pico_pio.make(calibration_file=None, overclock=overclock).pulse_port.grid
        expected = {khz * 500 for khz in range(48_000, top * 1000 + 1)
                    if machine._sys_clock_khz_ok(khz)}  # fmt: skip
        assert set(grid.freqs_hz) == expected, chip


def test_an_unknown_chip_is_refused():
    world.reset(chip="ESP32")
    with pytest.raises(ValueError, match="unknown chip"):
        rf_pico_pio.make(calibration_file=None)


def true_count(d_um, f_hz):
    # floor((T + the board's delays in time) f), exactly.
    t = Fraction(2 * d_um, 1000 * pulse.SPEED_MM_S) + Fraction(
        sum(world.delays_ps.values()), 10**12
    )
    return math.floor(t * f_hz)


def test_counts_are_unbiased_at_every_clock_of_the_set():
    # The synchroniser's one count comes off in poll(); what is left is a delay in time, the same
    # at every clock: the calibration's.
    world.reset(3_000_000)
    world.real_effects()
    rf = rf_pico_pio.make(calibration_file=None)
    for f in rf.pulse_port.grid.freqs_hz:
        assert rf.start(f) == f
        while not rf.ready():
            pass
        assert rf.result() == (true_count(3_000_000, f), f), f


def test_the_synchroniser_is_in_the_fake():
    # Without the board's correction the count is one too many: the fake models the hardware.
    world.reset(3_000_000)
    port = rf_pico_pio.make(calibration_file=None).pulse_port
    port.set_clock(62_500_000)
    port.fire()
    raw = port.timeout_counts - port.sm.get()
    assert raw == pulse.count(3_000_000, 62_500_000) + 1


def test_the_system_clock_is_put_back_after_each_measurement():
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=500)
    rf = device.Rangefinder(port)
    rf.measure(62_500_000, 10_000)
    assert machine.freq() == 125_000_000
    world.echo = False
    rf.timeout_ms = 20
    assert rf.measure(62_500_000, 10_000).status == device.STATUS_NO_ECHO
    assert machine.freq() == 125_000_000
    world.echo = True
    rf.start(66_500_000)  # one shot on its own is a measurement too
    assert machine.freq() == 133_000_000
    while not rf.ready():
        pass
    rf.result()
    assert machine.freq() == 125_000_000


def test_after_calibration_the_bounds_hold_with_every_real_effect_on():
    world.reset(3_000_000)
    world.real_effects()
    rf = rf_pico_pio.make(calibration_file=None)
    rf.calibrate(3_000_000, 62_500_000)
    for d in (2_500_000, 5_000_000, 12_000_000, 30_000_000):
        world.target.distance_um = d
        r = rf.measure(62_500_000, 10_000)
        assert r.lo_um <= d <= r.hi_um, (d, r)


def test_the_system_clock_is_put_back_after_an_error_too():
    rf = rf_pico_pio.make(calibration_file=None)

    def broken():
        raise RuntimeError("a wire came loose")

    rf.pulse_port.poll = broken
    with pytest.raises(RuntimeError):
        rf.measure(66_500_000, 10_000)
    assert machine.freq() == 125_000_000
