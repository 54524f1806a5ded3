"""The CircuitPython board file under CPython, in the waveform world: fake rp2pio, pwmio, countio,
busio, digitalio, microcontroller and board, a gated front end (both 74LVC74A flip-flops on the
clock's falling edge, the window's edges at the inverter's and the flip-flop's maximum delays,
COUNT = (CLK AND START) AND NOT STOP), free-running clocks with a random phase per shot and
their duty (the PIO wave's half, pwmio's CC of TOP + 1, the Si5351's 45-55 %), and countio
sampling its B pin at the CPU clock. Each effect the board handles has a test that takes the
handling out and shows the board then fails."""

import math
import os
import random
import sys
from fractions import Fraction

import board  # the fake
import countio
import microcontroller
import pytest
import rf_cp_pico
from datasheets import PART
from rigs.cp_pico import CpPicoPio, CpPicoPwm, CpPicoSi5351
from support.paths import ROOT
from support.relock import without_the_relock_wait
from world import SPEED_MM_S, world

from rangefinder import device, pulse
from rangefinder.device import ticks
from rangefinder.device.si5351 import Grid

pytestmark = pytest.mark.usefixtures("world_time")

RIGS = {"pio": CpPicoPio(), "pwm": CpPicoPwm(), "si5351": CpPicoSi5351()}
KNOWN_UM = 5_000_000  # where each board is calibrated


@pytest.fixture(autouse=True)
def cpu_at_power_up():
    microcontroller.cpu.power_on()


def built(clock, distance_um=12_000_000, seed=1):
    return RIGS[clock].build(distance_um, seed)


def calibrated(clock, seed=1):
    rig = RIGS[clock]
    rf = rig.build(KNOWN_UM, seed)
    rf.calibrate(KNOWN_UM, rig.f0_hz)
    return rf


def missed(rf, clock, runs, seed=7, **calibrate):
    # Of `runs` targets at random over 0.5-40 m, each ringing, the results whose bounds miss
    # the truth, and the statuses seen.
    rng = random.Random(seed)
    misses, statuses = [], set()
    for _ in range(runs):
        d = rng.randrange(500_000, 40_000_000)
        world.distance_um = d
        world.fault = "ringing"
        r = rf.measure(RIGS[clock].f0_hz, RIGS[clock].sigma_um)
        statuses.add(r.status)
        if not r or not r.lo_um <= d <= r.hi_um:
            misses.append((d, r))
    world.fault = None
    return misses, statuses


def window_halves(distance_um, freq_hz):
    # The oracle, exact, from the parts' figures: the flip-flops' clock is CLK's falling edge
    # plus the inverter; the window opens CP-to-Q after the one that took TRIGGER (the emitter
    # fires then) and closes CP-to-Q after the first at least tsu after the echo, so it passes
    # ceil(T f) whole high halves, T from the emitter's trigger to the echo plus tsu (the
    # inverter's delay is at both ends: it drops out).
    t = (
        PART["74LVC74A.tpd_max_s"]
        + PART["emitter.delay_s"]
        + Fraction(2 * distance_um, 1000 * SPEED_MM_S)
        + 2 * world.cable_m * PART["rg58.delay_s_per_m"]
        + PART["receiver.delay_s"]
        + PART["74LVC74A.tsu_s"]
    )
    return math.ceil(t * freq_hz)


# The clock and its read-back.


def test_the_clock_is_read_back_from_the_state_machine():
    port = built("pio").pulse_port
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
    grid = built("pio").pulse_port.grid
    assert set(grid.freqs_hz) == every_cpu_clock_over([2 * k for k in range(2, 9)])


def test_the_pwm_set_is_every_cpu_clock_over_every_whole_top():
    # pwmio at divider 1: f = F / (TOP + 1), TOP + 1 = k in 4..8 (each half 2 CPU clocks or more
    # for the B pin).
    grid = built("pwm").pulse_port.grid
    assert set(grid.freqs_hz) == every_cpu_clock_over(range(4, 9))


@pytest.mark.parametrize("k, high", [(3, 1), (4, 2), (5, 2), (6, 3), (7, 3), (8, 4)])
def test_pwmio_is_high_cc_cycles_of_top_plus_one(k, high):
    # CircuitPython's CC = (duty_cycle * TOP + 32767) // 65534 at duty_cycle 32768: half only
    # for an even TOP + 1.
    import pwmio

    world.reset()
    microcontroller.cpu.power_on()
    pwm = pwmio.PWMOut(board.GP8, duty_cycle=32768, frequency=125_000_000 // k)
    assert pwm.true_hz() == Fraction(125_000_000, k)  # TOP + 1 = k
    assert pwm.duty() == Fraction(high, k)


def test_with_the_pwm_at_top_plus_one_3_the_counter_loses_edges():
    # Removal of k >= 4: at k = 3 pwmio's high half is one CPU clock, not "strictly greater"
    # than it (RP2040 datasheet 4.5.2.5): the B input loses edges (the fake says so).
    rf = built("pwm")
    port = rf.pulse_port
    port.grid = rf_cp_pico.clock_grid(rf_cp_pico.pll_clocks_hz(), 3)
    with pytest.raises(AssertionError, match="not longer than a sample period"):
        rf.measure(40_000_000, 100_000)


def test_with_the_pwm_clock_the_frequency_is_read_back():
    port = built("pwm").pulse_port
    got = port.set_clock(30_000_000)
    assert got == port.pwm.frequency == port.pwm.true_hz()  # a whole divider: exact


def test_the_clock_is_set_after_the_cpu_clock(monkeypatch):
    # rp2pio takes its divider from the CPU clock of the moment: set before the CPU clock, the
    # frequency read back is not the one the state machine then runs at, and the bounds miss.
    rf = calibrated("pio")
    assert missed(rf, "pio", 40)[0] == []

    def set_clock_first(self, freq_hz):
        f = rf_cp_pico.grids.nearest(self.grid, freq_hz, "a whole divider")
        self.sm.frequency = 2 * f
        rf_cp_pico.set_cpu(self.grid, f)
        return self.sm.frequency // 2

    monkeypatch.setattr(rf_cp_pico.CountioPort, "set_clock", set_clock_first)
    try:
        misses = missed(rf, "pio", 40)[0]
    except ValueError:  # or a divider made for the last CPU clock cannot make it at all
        return
    assert len(misses) > 10


# What the window passes, and the count.


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_each_count_is_the_whole_high_halves_the_window_passed_less_one(clock):
    rf = built(clock)
    r = rf.measure(RIGS[clock].f0_hz, RIGS[clock].sigma_um)
    assert len(r.shots) > 3
    for f, n in r.shots:
        assert n == window_halves(12_000_000, f) - 1, (f, n)


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_calibrated_bounds_hold_at_random_phases_with_ringing(clock):
    # 200 of 200 over 0.5-40 m: the clock's phase against the trigger, and countio's clk_sys
    # against the clock, drawn afresh for every shot.
    rf = calibrated(clock)
    # A falling-edge window: the count does not depend on the phase.
    assert rf.calibration.jitter_ps == 0
    misses, statuses = missed(rf, clock, 200)
    assert misses == []
    assert statuses <= {pulse.OK, pulse.COARSE}


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_without_the_one_count_off_the_bounds_miss(clock, monkeypatch):
    monkeypatch.setattr(rf_cp_pico, "EXTRA", 0)
    rig = RIGS[clock]
    rf = rig.build(KNOWN_UM)
    rf.calibrate(KNOWN_UM, rig.f0_hz, jitter=None)
    assert len(missed(rf, clock, 20)[0]) > 10


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_a_window_on_the_rising_edge_passes_runts_and_the_bounds_miss(clock):
    # The wiring before the fix: the start flip-flop on CLK's rising edge (the window opens
    # while CLK is high: a runt) and the echo shutting the window at once (a runt of any width,
    # seen or not as countio's sampling falls). The count is then floor(T f) + 1 or + 2 as the
    # clock's frequency (and the sampling's phase) fall, which no calibration takes off: the
    # bounds miss. (A calibration that sweeps for a jitter may widen the bounds enough to hold
    # it: on the PIO clock to more than a metre; on the others it fails.)
    rig = RIGS[clock]
    rf = rig.build(KNOWN_UM)
    world.gate_edge = "rising"
    rf.calibrate(KNOWN_UM, rig.f0_hz, jitter=None)
    assert len(missed(rf, clock, 20)[0]) > 10


def test_countio_samples_at_the_cpu_clock_a_clock_above_half_of_it_fails():
    # The Si5351 port keeps its clocks at 2/5 of the CPU clock it is made at (each half, 45 %
    # at worst, 1.125 CPU clocks); without that cap a half shorter than a CPU clock reaches the
    # B pin, whose sampling at clk_sys loses edges: the fake says so.
    rig = RIGS["si5351"]
    rig.wire(12_000_000)
    microcontroller.cpu.frequency = 100_000_000
    rf = rig.make()
    assert rf.pulse_port.grid.max_hz == 40_000_000
    r = rf.measure(40_000_000, 10_000)
    assert r.lo_um > 0
    rf.pulse_port.grid = Grid(min_hz=1_000_000, max_hz=48_000_000)  # the old 48 %
    with pytest.raises(AssertionError, match="not longer than a sample period"):
        rf.measure(48_000_000, 10_000)


def test_a_cpu_clock_changed_since_make_is_refused_by_the_si5351_port():
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    microcontroller.cpu.frequency = 100_000_000
    with pytest.raises(ValueError, match="CPU clock is 100000000 Hz, not the 125000000 Hz"):
        rf.measure(rig.f0_hz, rig.sigma_um)
    microcontroller.cpu.frequency = 125_000_000
    assert rf.measure(rig.f0_hz, rig.sigma_um).status == pulse.OK


def test_without_the_cpu_clock_check_the_counter_loses_edges(monkeypatch):
    # Removal: set_clock as before the check; a 50 MHz CLK0 made for 125 MHz, counted at 100 MHz
    # (a half of 9 ns under a 10 ns CPU clock).
    def set_clock_unchecked(self, freq_hz):
        made = self.clock.set_near(0, self.grid, freq_hz)
        self.settle_ms = getattr(self.clock, "settle_ms", 0)
        return made

    monkeypatch.setattr(rf_cp_pico.Si5351Port, "set_clock", set_clock_unchecked)
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    microcontroller.cpu.frequency = 100_000_000
    with pytest.raises(AssertionError, match="not longer than a sample period"):
        rf.measure(rig.f0_hz, rig.sigma_um)


# The front's worst case against each clock's shortest low half.


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_the_front_s_worst_case_ends_inside_each_clock_s_shortest_low_half(clock):
    # Inverter + flip-flop (maxima; no gate of its own makes the window) before the next rising
    # edge, at the top of each set: the PIO's and PWM's low halves are 2 CPU clocks or more at
    # 133 MHz, the Si5351's 45 % of 20 ns.
    lag = PART["74LVC1G04.tpd_max_s"] + PART["74LVC74A.tpd_max_s"]
    top = built(clock).pulse_port.grid.top_hz
    low = {"pio": Fraction(1, 2), "pwm": Fraction(1, 2), "si5351": min(PART["si5351.duty"])}
    assert lag < low[clock] / top


@pytest.mark.parametrize("short_half", ["low", "high"])
def test_the_si5351_at_50_mhz_holds_the_bounds_at_either_end_of_its_duty(short_half):
    rf = calibrated("si5351")
    world.short_half = short_half
    misses, statuses = missed(rf, "si5351", 15)
    assert misses == [] and statuses <= {pulse.OK, pulse.COARSE}


def test_with_the_old_wiring_the_si5351_at_50_mhz_gives_ok_with_the_truth_outside():
    # Removal of the rewiring: WINDOW = Q1 AND NOT Q2 made by a gate of its own, and COUNT = CLK
    # AND WINDOW. The window's edges then come 3.3 + 5.2 + 3.8 = 12.3 ns after the falling
    # edge, past the 9 ns low half (45 % of 20 ns): runts at both ends, seen or not as
    # countio's sample falls.
    # (Calibrated on the new wiring: on the old one the calibration itself fails, inconsistent.)
    rf = calibrated("si5351")
    world.wiring["window_gate"] = True
    world.short_half = "low"
    misses, _ = missed(rf, "si5351", 30)
    wrong = [(d, r) for d, r in misses if r.status == pulse.OK]
    print("old wiring at 50 MHz: %d of 30 missed, %d of them ok" % (len(misses), len(wrong)))
    assert wrong


def test_countio_counts_past_its_16_bit_counter():
    # CircuitPython extends CTR with a wrap interrupt: a window of 3 ms at 31.25 MHz counts its
    # 93 750 whole halves, not that modulo 65536.
    world.reset()
    world.front = "gated"
    world.fault = "stuck_low"  # the window stays open
    world.wiring = {"trigger": 2, "stop": 3, "count": 7, "clock": lambda: 31_250_000}
    counter = countio.Counter(board.GP7, edge=countio.Edge.RISE)
    counter.reset()
    world.write_pin(2, 1)
    opened = world.shot.window_open
    world.now += 3 * Fraction(1, 1000)
    n = counter.count
    assert n > 65536
    assert abs(n - (world.now - opened) * 31_250_000) <= 2


def window_open_for(seconds):
    # countio on a window left open `seconds` at 31.25 MHz: its count then.
    world.reset()
    world.front = "gated"
    world.fault = "stuck_low"
    world.wiring = {"trigger": 2, "stop": 3, "count": 7, "clock": lambda: 31_250_000}
    counter = countio.Counter(board.GP7, edge=countio.Edge.RISE)
    counter.reset()
    world.write_pin(2, 1)
    world.now += seconds
    return counter.count


def test_countio_s_count_wraps_as_its_32_bit_mp_int_t():
    # 2**31 counts take 68.7 s at 31.25 MHz: past that the count reads negative, past 2**32
    # (137.4 s) small again.
    assert window_open_for(60) > 1 << 30
    assert window_open_for(70) < 0
    assert 0 < window_open_for(138) < 20_000_000  # 0.6 s of counts


def shot_read_late(clock):
    # One shot at the clock's f0, its echo 2**32 + 5000 periods after the trigger, read after
    # that: countio's count has wrapped to about 5000. Returns the reading and max_count.
    rig = RIGS[clock]
    rf = rig.build(12_000_000)
    flight = Fraction(2**32 + 5_000, rig.f0_hz)
    world.distance_um = int(flight * SPEED_MM_S * 1000 / 2)
    f = rf.start(rig.f0_hz)
    world.now += flight + 1
    assert rf.ready()
    return rf.result()[0], rf.pulse_port.max_count, f


@pytest.mark.parametrize("clock", RIGS)
def test_a_shot_read_after_the_count_could_wrap_is_overflow_never_a_count(clock):
    reading, max_count, _ = shot_read_late(clock)
    assert reading >= max_count


def poll_without_the_read_time_rule(self):
    # poll() as it was: the count as countio gives it, whenever it is read.
    if self.stuck:
        return device.STOP_STUCK
    if not self.stop.value:
        return None
    n = self.counter.count
    return device.STOP_STUCK if n < rf_cp_pico.EXTRA else n - rf_cp_pico.EXTRA


def test_without_the_read_time_rule_a_wrapped_count_is_a_near_target(monkeypatch):
    monkeypatch.setattr(rf_cp_pico.WindowCounter, "poll", poll_without_the_read_time_rule)
    reading, _, f = shot_read_late("pio")
    assert 0 <= reading < 10_000  # 48 m, for a target 20 million km away


def test_countio_needs_a_free_channel_b_pin():
    world.reset()
    with pytest.raises(RuntimeError, match="Channel B"):
        countio.Counter(board.GP6, edge=countio.Edge.RISE)
    countio.Counter(board.GP7, edge=countio.Edge.RISE)
    with pytest.raises(RuntimeError, match="in use"):
        countio.Counter(board.GP7, edge=countio.Edge.RISE)


# Faults, and what the board leaves behind.


def test_no_stop_edge_is_no_echo_and_trigger_low_after():
    rf = built("pio")
    world.fault = "no_echo"
    assert rf.measure(31_250_000, 100_000).status == device.STATUS_NO_ECHO
    assert not world.trigger_high()


def test_without_disarm_trigger_stays_high_after_no_echo(monkeypatch):
    monkeypatch.setattr(rf_cp_pico.WindowCounter, "disarm", lambda self: None)
    rf = built("pio")
    world.fault = "no_echo"
    assert rf.measure(31_250_000, 100_000).status == device.STATUS_NO_ECHO
    assert world.trigger_high()


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_a_stuck_stop_is_a_fault_never_a_count(clock):
    rf = built(clock)
    world.fault = "stuck_high"
    r = rf.measure(RIGS[clock].f0_hz, RIGS[clock].sigma_um)
    assert r.status == device.STATUS_STOP_STUCK
    assert not r


def test_a_stop_high_before_the_trigger_is_stop_stuck():
    rf = built("pio", seed=3)
    world.shot = None
    world.fault = "stuck_high"  # STOP reads high before any shot
    port = rf.pulse_port
    port.set_clock(31_250_000)
    port.fire()
    assert port.poll() == device.STOP_STUCK
    assert not world.trigger_high()  # nothing was fired


def fire_unchecked(self):
    # rf_cp_pico's fire() without its STOP check.
    self.trigger.value = False
    self.counter.reset()
    self.stuck = False
    self.trigger.value = True


def poll_unchecked(self):
    # rf_cp_pico's poll() without its STOP_STUCK answers.
    if not self.stop.value:
        return None
    return max(self.counter.count - rf_cp_pico.EXTRA, 0)


@pytest.mark.parametrize("clock", ["pio", "si5351"])
def test_without_the_stuck_stop_check_a_stuck_stop_measures_a_distance(clock, monkeypatch):
    monkeypatch.setattr(rf_cp_pico.WindowCounter, "fire", fire_unchecked)
    monkeypatch.setattr(rf_cp_pico.WindowCounter, "poll", poll_unchecked)
    rf = built(clock)
    world.fault = "stuck_high"
    r = rf.measure(RIGS[clock].f0_hz, RIGS[clock].sigma_um)
    assert r.status != device.STATUS_STOP_STUCK
    assert r.lo_um == 0  # the near target the issue found: a stuck receiver read as 0 m


def test_the_cpu_clock_goes_home_after_each_measurement():
    # Home is 125 MHz, CircuitPython's default, not the clock found at make().
    microcontroller.cpu.frequency = 100_000_000
    rf = built("pio")
    microcontroller.cpu.frequency = 100_000_000
    rf.measure(31_250_000, 10_000)
    assert microcontroller.cpu.frequency == 125_000_000


def pico2(clock="pio"):
    # A Pico 2 (RP2350) wired as the rig says: CircuitPython starts it at 150 MHz.
    rig = type(RIGS[clock])()
    rig.mcu = "RP2350"
    return rig


@pytest.mark.parametrize("clock", ["pio", "pwm"])
def test_on_an_rp2350_the_cpu_clock_goes_home_to_150_mhz(clock):
    rig = pico2(clock)
    rf = rig.build(KNOWN_UM)
    assert microcontroller.cpu.frequency == 150_000_000 == rig.home_hz
    rf.calibrate(KNOWN_UM, rig.f0_hz, jitter=None)
    world.distance_um = 12_000_000
    r = rf.measure(rig.f0_hz, rig.sigma_um)
    assert r.lo_um <= 12_000_000 <= r.hi_um
    assert microcontroller.cpu.frequency == 150_000_000 and rig.unsafe(rf) == []


def test_with_the_rp2040_home_on_an_rp2350_the_cpu_clock_is_left_changed(monkeypatch):
    # Removal: HOME 125 MHz whatever the chip (the board before the review).
    monkeypatch.setattr(rf_cp_pico, "home_hz", lambda: 125_000_000)
    rig = pico2()
    rf = rig.build(12_000_000)
    rf.measure(rig.f0_hz, rig.sigma_um)
    assert rig.unsafe(rf) == ["CPU clock 125000000 Hz, not home"]


def test_an_unknown_chip_is_refused():
    import sys as _sys

    RIGS["pio"].wire(12_000_000)
    _sys.implementation._machine = "Some board with samd51"
    with pytest.raises(ValueError, match="unknown chip"):
        rf_cp_pico.make(calibration_file=None)


def distance_mm_over(rf, runs=10, seed=21):
    # (numbers, coarse) of rf.distance_mm() over targets beyond the minimum range; each number
    # within sigma and the calibration's own interval of the truth.
    cal = rf.calibration.delay_um[1] - rf.calibration.delay_um[0]
    rng = random.Random(seed)
    numbers = coarse = 0
    for _ in range(runs):
        d = rng.randrange(KNOWN_UM, 40_000_001)
        world.distance_um = d
        try:
            mm = rf.distance_mm()
        except ValueError as e:
            assert "status coarse" in str(e)
            coarse += 1
            continue
        assert abs(mm * 1000 - d) <= rf.sigma_um + cal + 500, (d, mm)
        numbers += 1
    return numbers, coarse


@pytest.mark.parametrize("clock", sorted(RIGS))
def test_distance_mm_after_calibration_is_a_number_within_the_bounds(clock):
    # make()'s default sigma is one the clock's set reaches: 10 cm for the PIO and PWM sets (at
    # 9 targets in 10), 1 cm for the Si5351 (every one).
    rf = calibrated(clock)
    assert rf.sigma_um == {"pio": 100_000, "pwm": 100_000, "si5351": 10_000}[clock]
    numbers, coarse = distance_mm_over(rf)
    assert numbers >= {"si5351": 10}.get(clock, 8), (numbers, coarse)


@pytest.mark.parametrize("clock", ["pio", "pwm"])
def test_with_the_1_cm_default_distance_mm_is_mostly_coarse(clock):
    # Removal of the board's default sigma: the Rangefinder's 1 cm, which the PIO and PWM sets
    # cannot reach, so distance_mm() raises "coarse" nearly always.
    rf = calibrated(clock)
    rf.sigma_um = 10_000
    numbers, coarse = distance_mm_over(rf)
    assert coarse >= 8, (numbers, coarse)


def test_with_the_cpu_clock_fixed_the_set_is_coarse():
    # F/(2k) of one F: every edge falls on one of F/2's, 2.4 m apart at 125 MHz.
    RIGS["pio"].wire(KNOWN_UM)
    rf = rf_cp_pico.make(calibration_file=None, cpu_clocks_hz=(125_000_000,))
    rf.calibrate(KNOWN_UM, 31_250_000, sigma_um=3_000_000)
    world.distance_um = 12_000_000
    res = rf.measure(31_250_000, 10_000)
    assert res.status == pulse.COARSE
    assert res.width_um >= 2_390_000
    assert res.lo_um <= 12_000_000 <= res.hi_um
    assert microcontroller.cpu.frequency == 125_000_000


@pytest.mark.parametrize("clock", ["pio", "pwm"])
def test_a_refused_clock_is_an_error_and_leaves_the_cpu_clock_home(clock):
    rig = RIGS[clock]
    rf = rig.build(12_000_000)
    rig.refuse_clock(rf)
    with pytest.raises(ValueError):
        rf.measure(rig.f0_hz, rig.sigma_um)
    assert rig.unsafe(rf) == []
    world.fault = None
    assert rf.measure(rig.f0_hz, rig.sigma_um)


def calls_of_one_measurement(clock):
    rig = RIGS[clock]
    rf = rig.build(12_000_000)
    first = world.calls
    rf.measure(rig.f0_hz, rig.sigma_um)
    return world.call_log[first:]


def ctrl_c_on_a_fresh_board(clock, calls, every):
    # A board built afresh for each of one measurement's calls in turn (every `every`-th),
    # Ctrl-C at that call: (i, the call, the board) once the KeyboardInterrupt has reached here
    # and the board is safe.
    rig = RIGS[clock]
    for i in range(1, len(calls) + 1, every):
        rf = rig.build(12_000_000)
        world.interrupt_at = world.calls + i
        with pytest.raises(KeyboardInterrupt):
            rf.measure(rig.f0_hz, rig.sigma_um)
        world.interrupt_at = None
        assert rig.unsafe(rf) == [], (i, calls[i - 1])
        yield i, calls[i - 1], rf


@pytest.mark.parametrize("clock", ["pio", "pwm"])
def test_ctrl_c_at_any_call_leaves_the_board_safe_and_usable(clock):
    # TRIGGER low, the CPU clock home, and the next measurement as good as ever.
    rig = RIGS[clock]
    calls = calls_of_one_measurement(clock)
    assert "microcontroller.cpu.frequency=" in calls
    clean = None
    for i, call, rf in ctrl_c_on_a_fresh_board(clock, calls, 2):
        r = rf.measure(rig.f0_hz, rig.sigma_um)
        clean = clean or r
        assert (r.lo_um, r.hi_um) == (clean.lo_um, clean.hi_um), (i, call)


# The Si5351 on busio.I2C.


def test_with_an_si5351_on_busio_the_grid_is_fine():
    rf = calibrated("si5351")
    world.distance_um = 12_000_000
    r = rf.measure(31_250_000, 10_000)
    assert r.status == pulse.OK
    lo, hi = rf.calibration.delay_um[:2]
    assert r.width_um <= 10_000 + hi - lo  # sigma, and the calibration's own interval
    assert r.lo_um <= 12_000_000 <= r.hi_um
    assert RIGS["si5351"].unsafe(rf) == []  # outputs off, bus unlocked


def test_an_si5351_that_does_not_answer_on_busio_is_a_clear_error():
    RIGS["si5351"].wire(12_000_000)
    world.i2c_devices = {}
    with pytest.raises(OSError, match="did not answer"):
        rf_cp_pico.make(calibration_file=None, clock="si5351")
    assert not world.buses[0]._locked


def test_the_si5351_outputs_go_off_after_each_measurement(monkeypatch):
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    rf.measure(rig.f0_hz, rig.sigma_um)
    assert rig.chip.regs[3] == 0xFF
    monkeypatch.setattr(rf_cp_pico.Si5351Port, "idle", rf_cp_pico.WindowCounter.idle)
    rf.measure(rig.f0_hz, rig.sigma_um)
    assert rig.unsafe(rf) == ["Si5351 outputs on (register 3 = 0xfe)"]


def test_the_shot_waits_for_the_pll_to_relock(monkeypatch):
    # The driver's settle_ms after a PLL reset; fired at once, the shot has no clock yet.
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    assert rf.measure(rig.f0_hz, rig.sigma_um).status == pulse.OK
    without_the_relock_wait(monkeypatch, rf_cp_pico.Si5351Port)
    assert rf.measure(rig.f0_hz, rig.sigma_um).status == device.STATUS_NO_ECHO


def test_an_i2c_device_gone_is_an_error_and_the_bus_is_unlocked():
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    rf.measure(rig.f0_hz, rig.sigma_um)
    world.fault = "i2c_gone"
    with pytest.raises(OSError):
        rf.measure(31_000_000, rig.sigma_um)
    assert rig.unsafe(rf) == []
    world.fault = None
    assert rf.measure(rig.f0_hz, rig.sigma_um).status == pulse.OK


def test_an_i2c_device_gone_on_busio_keeps_circuitpython_s_errno_and_says_what_was_done():
    rig = RIGS["si5351"]
    rf = rig.build(12_000_000)
    world.fault, world.i2c_gone_after = "i2c_gone", 2
    with pytest.raises(OSError) as e:
        rf.measure(rig.f0_hz, rig.sigma_um)
    assert e.value.errno == e.value.args[0] == 19  # ENODEV, as busio raises it
    # Where it went, not idle()'s enable() that found it gone after.
    assert "Si5351 at 0x60 stopped answering during set_freq(0, " in str(e.value)
    assert rig.unsafe(rf) == []


def measure_with_ctrl_c_at_each_unlock():
    # Ctrl-C at each busio.I2C.unlock of a measurement in turn: (rig, rf, what it raised).
    rig = RIGS["si5351"]
    calls = calls_of_one_measurement("si5351")
    unlocks = [i + 1 for i, name in enumerate(calls) if name == "busio.I2C.unlock"]
    assert len(unlocks) > 3
    for i in unlocks:
        rf = rig.build(12_000_000)
        world.interrupt_at = world.calls + i
        with pytest.raises((KeyboardInterrupt, OSError)) as e:
            rf.measure(rig.f0_hz, rig.sigma_um)
        world.interrupt_at = None
        yield rig, rf, e.value


def test_ctrl_c_in_the_i2c_unlock_leaves_the_bus_unlocked():
    for rig, rf, e in measure_with_ctrl_c_at_each_unlock():
        assert isinstance(e, KeyboardInterrupt)
        assert rig.unsafe(rf) == []
        assert rf.measure(rig.f0_hz, rig.sigma_um).status == pulse.OK


def test_without_the_unlock_retry_ctrl_c_there_leaves_the_bus_locked(monkeypatch):
    def unlock_once(self):
        self.i2c.unlock()
        self.held = False

    monkeypatch.setattr(rf_cp_pico.LockedI2C, "unlock", unlock_once)
    for rig, rf, _ in measure_with_ctrl_c_at_each_unlock():
        assert "busio.I2C locked" in rig.unsafe(rf)
        with pytest.raises(OSError, match="stayed locked"):
            rf.measure(rig.f0_hz, rig.sigma_um)


def test_ctrl_c_at_any_call_leaves_the_si5351_board_safe_and_usable():
    rig = RIGS["si5351"]
    calls = calls_of_one_measurement("si5351")
    for i, call, rf in ctrl_c_on_a_fresh_board("si5351", calls, 3):
        assert rf.measure(rig.f0_hz, rig.sigma_um).status == pulse.OK, (i, call)


# The module itself.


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
    assert ticks.supervisor_ticks_diff(5, (1 << 29) - 5) == 10
    assert ticks.supervisor_ticks_diff((1 << 29) - 5, 5) == -10
    assert ticks.supervisor_ticks_diff(1200, 1000) == 200
