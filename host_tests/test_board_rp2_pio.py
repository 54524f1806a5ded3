"""The rp2 PIO board file under CPython, against the fake machine and rp2 (whose StateMachine
runs the assembled program in the PIO emulator), and the program itself in the emulator."""

import os
import sys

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


def test_the_board_set_is_every_pll_clock_behind_every_whole_divider():
    # f = f_sys / (2k): f_sys a whole-kHz PLL setting of 48..200 MHz, k the state machine's whole
    # clock divider 1..4 (research/board-peripherals.md 1.1, 1.3).
    grid = rf_pico_pio.pio_grid()
    expected = set()
    for khz in range(48_000, 200_001):
        if machine._sys_clock_khz_ok(khz):
            for k in (1, 2, 3, 4):
                f, rem = divmod(khz * 1000, 2 * k)
                if not rem and 6_000_000 <= f <= 100_000_000:
                    expected.add(f)
    assert set(grid.freqs_hz) == expected


def test_a_clock_behind_a_divider_counts_at_the_divided_clock():
    # A counting clock below 24 MHz needs k > 1 at any f_sys >= 48 MHz.
    port = rf_pico_pio.make(calibration_file=None).pulse_port
    f = min(port.grid.freqs_hz)
    got = port.set_clock(f)
    assert got == f and port.sm_divider > 1
    assert machine.freq() == 2 * port.sm_divider * f
    rf = device.Rangefinder(port)
    rf.start(f)
    while not rf.ready():
        pass
    assert rf.result() == (pulse.count(7_500_000, f), f)
