"""The pyboard board file under CPython, against the fake pyb in the waveform world: TIM2's
output compare fires TRIGGER on a counter edge, its input capture takes STOP at CK_INT edges and
latches the counter a resynchroniser later (host_tests/fakes/pyb.py, figures in datasheets.py).
Wired as the board's table says, STOP is the Q of a 74LVC74A that the receiver's first edge sets
and TRIGGER low clears (world.front "latched"); tests of what the latch is for wire STOP to the
receiver directly ("direct"). Counts are checked against the world's own edges (the exact time
from the trigger's edge to STOP's first rise), never against a count made from the distance.
The resynchroniser's clocks have no datasheet figure: the tests set the fake's to 1, 2 and 3,
and the board must hold its bounds whatever it is (the default), or measure it (the option)."""

import math
import os
import random
from fractions import Fraction

import pyb  # the fake
import pytest
import rf_pyboard
import stm  # the fake
from datasheets import PART
from support.paths import ROOT
from world import NS, Waveform, world

from rangefinder import device, pulse
from rangefinder.pulsed import grids

pytestmark = pytest.mark.usefixtures("world_time")

HOME = 168_000_000
OPTION = (168_000_000, 144_000_000, 120_000_000)  # make()'s option, as the fault matrix's rig


def wire(front):
    # A board just powered up. "latched", the board's wiring table: TRIGGER X3 to the emitter
    # and the latch's nRD, STOP X2 its Q. "direct": STOP is the receiver's comparator output.
    world.reset(30_000_000, chip="STM32F405")
    world.front = front
    world.wiring = {"trigger": "X3", "stop": "X2"}
    pyb._reset(HOME)


@pytest.fixture(autouse=True)
def wired():
    wire("latched")
    yield
    world.fault = None


def wired_direct():
    wire("direct")


def make(**kw):
    rf = rf_pyboard.make(calibration_file=None, **kw)
    rf.timeout_ms = 20
    return rf


def a_moment():
    # A loop on the board takes time; the fake world's moves only by calls into the fakes (the
    # device layer's loop sleeps 0 ms between polls), and the board's poll() makes none while
    # it waits: TIM2's interrupts set what it reads.
    world.sleep_ms(0)


def one_shot(rf, f_hz=84_000_000):
    actual = rf.start(f_hz)
    for _ in range(1000):
        if rf.ready():
            return rf.result(), actual
        a_moment()
    raise AssertionError("the shot never ended")


def whole_periods(f_hz):
    # The physics: whole periods of the counting clock from the trigger's counter edge to the
    # first rise of STOP at the pin (both from the world's shot).
    shot = world.shot
    return math.floor((shot.stop.rises()[0] - shot.t_trigger) * f_hz)


def holds(r, d_um):
    return bool(r) and r.lo_um <= d_um <= r.hi_um


def calibrated(**kw):
    # At 3 m: the option's latency measured first (a still target), then the delay calibration.
    world.distance_um = 3_000_000
    rf = make(**kw)
    if kw.get("sysclks_hz") and kw.get("latency") is None:
        rf_pyboard.measure_latency(rf)
    rf.calibrate(3_000_000, 84_000_000, jitter=None)
    return rf


def misses(rf, runs=100, seed=19, ringing=True):
    # Targets over 0.5-40 m (with ringing): the results whose bounds miss the truth, and any
    # status other than ok or coarse.
    rng = random.Random(seed)
    out = []
    for _ in range(runs):
        d = rng.randrange(500_000, 40_000_001)
        world.distance_um = d
        world.fault = "ringing" if ringing else None
        r = rf.measure(84_000_000, 10_000)
        if r.status not in (pulse.OK, pulse.COARSE) or not holds(r, d):
            out.append((d, r))
    world.fault = None
    return out


# One clock per sysclk, counted exactly.


def test_the_board_set_is_one_clock_per_measurement():
    # TIM2 at PSC 0 counts CK_INT = 2 PCLK1 = sysclk / 2 (pyb.freq()'s default buses); the
    # prescaler would add no edge. The option: each measurement's own sysclk / 2, in turn.
    assert make().pulse_port.grid.freqs_hz == [84_000_000]
    rf = make(sysclks_hz=OPTION, latency=3)
    seen = []
    for _ in OPTION:
        seen.append(rf.pulse_port.grid.freqs_hz)
        r = rf.measure(84_000_000, 10_000_000)
        assert [f for f, _ in r.shots] == seen[-1]
    assert seen == [[s // 2] for s in OPTION]


BUSES = [
    # pyb.freq(sysclk, hclk, pclk1, pclk2) as boot.py might set it, and what TIM2 then counts at
    # (timer_get_source_freq: PCLK1, doubled when the APB1 divider is not 1).
    ((168_000_000, 84_000_000, 10_500_000, 42_000_000), 21_000_000),  # APB1 / 8: 2 x 10.5 MHz
    ((168_000_000, 168_000_000, 21_000_000, 84_000_000), 42_000_000),  # APB1 / 8
    ((42_000_000, 42_000_000, 42_000_000, 42_000_000), 42_000_000),  # APB1 / 1: not doubled
]


@pytest.mark.parametrize("buses, ck_int", BUSES)
def test_the_fake_sets_the_buses_as_micropython_does(buses, ck_int):
    pyb.freq(*buses)
    s, h, p1, p2 = pyb.freq()
    assert (s, h, p1, p2) == buses
    assert pyb.Timer(2, prescaler=0, period=0x3FFFFFFF).source_freq() == ck_int
    n = len(pyb.freq_sets)
    pyb.freq(*buses)  # already so: powerctrl_set_sysclk returns at once
    pyb.freq(s)  # one argument: the default buses again
    assert len(pyb.freq_sets) == n + 2 and pyb.freq() == (s, s, s // 4, s // 2)


@pytest.mark.parametrize("buses, ck_int", BUSES)
def test_the_grid_is_what_tim2_counts_at_whatever_boot_py_set(buses, ck_int):
    # boot.py set pclk1 as well: the grid, the minimum range and the default sigma follow TIM2's
    # own clock, and the shots count whole periods of it.
    pyb.freq(*buses)
    rf = make()
    assert rf.pulse_port.grid.freqs_hz == [ck_int]
    assert rf.min_range_um() == -(-500 * pulse.SPEED_MM_S // ck_int)
    world.distance_um = 30_000_000
    shot, actual = one_shot(rf, ck_int)
    assert actual == ck_int and shot[0] == whole_periods(ck_int)
    rf.calibrate(30_000_000, ck_int, jitter=None)
    world.distance_um = 37_000_000
    mm = rf.distance_mm()
    r = rf.measure()
    assert r.status == pulse.OK and holds(r, 37_000_000) and r.lo_um <= mm * 1000 <= r.hi_um


def sysclk_over_2_grid(self):
    # The grid as the board built it before: from sysclk, not from what TIM2 counts at.
    self.grid = grids.Table((pyb.freq()[0] // 2,))


def test_a_grid_from_sysclk_is_wrong_when_boot_py_set_pclk1(monkeypatch):
    # TIM2 counts 21 MHz (7.1 m a count); a grid of sysclk / 2 says 84 MHz: the default sigma
    # (two counts) is then a quarter of what a shot gives, and distance_mm() refuses (coarse).
    monkeypatch.setattr(rf_pyboard.TimerPort, "_next", sysclk_over_2_grid)
    pyb.freq(*BUSES[0][0])
    rf = make()
    assert rf.pulse_port.grid.freqs_hz == [84_000_000]
    rf.calibrate(30_000_000, 84_000_000, jitter=None)
    with pytest.raises(ValueError, match="coarse"):
        rf.distance_mm()


@pytest.mark.parametrize("sysclk", OPTION)
def test_a_shot_counts_whole_periods_from_the_trigger_edge_to_stop(sysclk):
    # The resynchroniser's clocks taken off, the count is floor(T f) for the STOP edge's own
    # time T after the trigger, at the sysclk the board found.
    pyb.freq(sysclk)
    rf = make()
    f = sysclk // 2
    rng = random.Random(sysclk)
    for _ in range(25):
        world.distance_um = rng.randrange(500_000, 40_000_001)
        shot, actual = one_shot(rf, f)
        assert actual == f
        assert shot == (whole_periods(f), f)


def short_pulses_missed(rf):
    missed = 0
    for d in range(1_000_000, 1_000_000 + 40 * 150_000, 150_000):
        world.distance_um = d
        shot, _ = one_shot(rf, 24_000_000)
        missed += not shot.echo
        assert not shot.echo or shot[0] == whole_periods(24_000_000)
    return missed


def test_wired_direct_a_stop_pulse_shorter_than_a_ck_int_may_be_missed_latched_never():
    # At 48 MHz sysclk CK_INT is 24 MHz (41.7 ns apart): the receiver's 20 ns pulse can fall
    # between two samples. The latch holds STOP high from the echo to disarm(): none is missed.
    wired_direct()
    pyb.freq(48_000_000)
    assert 5 < short_pulses_missed(make()) < 35
    wire("latched")
    pyb.freq(48_000_000)
    assert short_pulses_missed(make()) == 0


def test_the_count_survives_the_timer_wrapping():
    rf = make()
    port = rf.pulse_port
    # The trigger lands a few counts before the wrap (fire() reads the counter 3 calls, 60 us,
    # after this, and arms it _LEAD later), the capture after it.
    port.tim.counter(0x3FFFFFFF - 5_040 - rf_pyboard._LEAD - 5)
    shot, _ = one_shot(rf)
    assert port._start > 0x3FFFFFFF - 40 and port._stop < 100
    assert shot[0] == whole_periods(84_000_000)


def test_a_prescaled_count_is_no_whole_number_of_its_periods():
    # Why PSC stays 0: with PSC = 1 the capture still lands on a CK_INT edge, so the count minus
    # floor(T f) at f = CK_INT / 2 is not one constant: no count correction makes it exact.
    rf = make()
    port = rf.pulse_port
    port.tim.prescaler(1)
    stm.mem32[stm.TIM2 + stm.TIM_EGR] = 1  # UG: PSC taken now
    f = 42_000_000
    offsets = set()
    for d in range(2_000_000, 2_000_000 + 3_600_000, 90_000):
        world.distance_um = d
        port.set_clock(f)
        port.fire()
        for _ in range(100):
            n = port.poll()
            if n is not None:
                break
            a_moment()
        port.disarm()
        offsets.add(n + rf_pyboard._RESYNC - whole_periods(f))
    assert len(offsets) == 2, offsets


# Calibrated bounds: true at every target, with ringing.


def test_the_calibrated_bounds_hold_with_ringing():
    # The default: one sysclk (168 MHz), one clock, one count per shot; the trigger is locked to
    # TIM2's clock, so no phase is drawn per shot: what varies is the target.
    rf = calibrated()
    assert misses(rf) == []
    assert pyb.freq_sets == []  # and nothing changed pyb.freq()


def test_the_option_s_calibrated_bounds_hold_with_ringing():
    # One sysclk per measurement, each in turn: a new CK_INT phase at every change.
    rf = calibrated(sysclks_hz=OPTION)
    assert misses(rf) == []


def test_the_option_s_results_at_several_sysclks_intersect():
    # Each measurement's bounds are true, so their intersection is: narrower, as the clocks'
    # edges fall elsewhere (the calibration's own count stays in every one of them).
    rf = calibrated(sysclks_hz=OPTION)
    rng = random.Random(5)
    for _ in range(20):
        d = rng.randrange(500_000, 40_000_001)
        world.distance_um = d
        rs = [rf.measure(84_000_000, 10_000) for _ in OPTION]
        lo, hi = max(r.lo_um for r in rs), min(r.hi_um for r in rs)
        assert lo <= d <= hi and hi - lo <= min(r.width_um for r in rs)


def test_ringing_breaks_the_bounds_wired_direct_and_they_hold_latched():
    # TIM2 takes STOP once a CK_INT (11.9 ns): wired direct, a sample that lands in a gap of the
    # ringing (edges 3 ns apart) misses the first edge, the capture comes at a later one, and the
    # bounds miss. Latched, the first edge is STOP's only one.
    wired_direct()
    rf = calibrated()
    assert misses(rf, ringing=False) == []
    assert len(misses(rf)) > 10
    wire("latched")
    rf = calibrated()
    assert misses(rf) == []


# The capture's latency L: RM0090 gives no figure for the resynchroniser, so the fake's 2 is a
# model; the tests set it to 1, 2 and 3 kernel clocks (the fake, never the board).

RESYNCS = (1, 2, 3)


@pytest.mark.parametrize("resync", RESYNCS)
def test_one_sysclk_holds_its_bounds_whatever_the_resync_is(monkeypatch, resync):
    # The default: one clock, so the board's L (3, the model's) off by k is k counts at the one
    # clock, a fixed time: the calibration takes it off with the other delays.
    monkeypatch.setitem(PART, "stm32.ic_resync_clocks", resync)
    rf = calibrated()
    assert rf.pulse_port.latency is None  # nothing measured: the model's 3 taken
    assert misses(rf, runs=60) == []


@pytest.mark.parametrize("resync", RESYNCS)
def test_measure_latency_finds_the_latency_and_the_option_holds_its_bounds(monkeypatch, resync):
    # One sample edge and the resynchroniser's: found from counts at 15 sysclks of a still
    # target, whatever the fake's figure; then bounds hold at every sysclk of the option.
    monkeypatch.setitem(PART, "stm32.ic_resync_clocks", resync)
    world.distance_um = 3_000_000
    rf = make(sysclks_hz=OPTION)
    assert rf_pyboard.measure_latency(rf) == resync + 1 == rf.pulse_port.latency
    assert pyb.freq() == (HOME, HOME, HOME // 4, HOME // 2)
    rf.calibrate(3_000_000, 84_000_000, jitter=None)
    assert misses(rf, runs=60) == []


@pytest.mark.parametrize("resync", (1, 3))
def test_a_wrong_latency_breaks_the_option(monkeypatch, resync):
    # The model's figure (3) where the part has another: one count, 1/f, off: 11.9 ns at
    # 168 MHz, 41.7 ns at 48 MHz. The calibration (at 168 MHz) takes off its own, and the 30 ns
    # left at 48 MHz is more than its count's slack: bounds miss. (Between 168 and 120 MHz it is
    # 4.8 ns: bounds miss less often, at some calibration distances only, but they do.)
    monkeypatch.setitem(PART, "stm32.ic_resync_clocks", resync)
    wide = (168_000_000, 48_000_000)
    assert misses(calibrated(sysclks_hz=wide), runs=40, ringing=False) == []
    assert len(misses(calibrated(sysclks_hz=wide, latency=3), runs=40, ringing=False)) > 5


def test_the_option_refuses_to_measure_without_a_latency():
    rf = make(sysclks_hz=OPTION)
    with pytest.raises(ValueError, match="measure_latency"):
        rf.measure(84_000_000, 10_000_000)
    assert world.shots == 0 and pyb.freq_sets == []


def test_measure_latency_refuses_what_one_sysclk_cannot_tell(monkeypatch):
    # At one sysclk every L fits (any L is a time there): it raises, and nothing changes.
    rf = make(sysclks_hz=OPTION)
    with pytest.raises(ValueError, match="fit"):
        rf_pyboard.measure_latency(rf, sysclks_mhz=(168,))
    port = rf.pulse_port
    assert port.latency is None and port.sysclks_hz == OPTION
    assert rf.calibration.latency_counts is None
    assert pyb.freq()[0] == HOME and port.grid.freqs_hz == [84_000_000]


def test_measure_latency_refuses_a_moving_target(monkeypatch):
    # The target moves 1.7 m between shots: each sysclk's counts spread, every L fits, and
    # none is taken.
    real = world.receiver

    def moving(t_emit):
        world.distance_um += 1_700_000
        return real(t_emit)

    monkeypatch.setattr(world, "receiver", moving)
    rf = make(sysclks_hz=OPTION)
    with pytest.raises(ValueError, match="fit"):
        rf_pyboard.measure_latency(rf)
    assert rf.pulse_port.latency is None


def test_the_latency_is_saved_with_the_calibration_and_read_by_make(tmp_path):
    path = str(tmp_path / "rf_cal.json")
    world.distance_um = 3_000_000
    rf = rf_pyboard.make(calibration_file=path, sysclks_hz=OPTION)
    assert rf_pyboard.measure_latency(rf) == 3
    rf.calibrate(3_000_000, 84_000_000, jitter=None)
    again = rf_pyboard.make(calibration_file=path, sysclks_hz=OPTION)
    assert again.pulse_port.latency == 3 and again.calibration.delay_um is not None
    # Measured again, the delay calibration (made with the L before) is dropped.
    rf_pyboard.measure_latency(again)
    assert rf_pyboard.make(calibration_file=path).calibration.delay_um is None


def test_measure_latency_goes_home_after_ctrl_c():
    rf = make(sysclks_hz=OPTION)
    c0 = world.calls
    rf_pyboard.measure_latency(rf)
    calls = world.calls - c0
    rf = make(sysclks_hz=OPTION)
    for i in range(1, calls, 97):
        world.interrupt_at = world.calls + i
        with pytest.raises(KeyboardInterrupt):
            rf_pyboard.measure_latency(rf)
        world.interrupt_at = None
        port = rf.pulse_port
        assert pyb.freq()[0] == HOME and not world.trigger_high(), i
        assert port.latency is None and port.sysclks_hz == OPTION, i
    assert rf_pyboard.measure_latency(rf) == 3


# The first edge only.


def with_a_second_stop_pulse(monkeypatch, after_s=Fraction(10, 1_000_000)):
    # The receiver fires again 10 us after the echo (an afterpulse, a strong far reflector):
    # late enough to come to its own interrupt.
    real = world.receiver

    def receiver(t_emit):
        w = real(t_emit)
        if not w.transitions:
            return w
        t = w.transitions[0][0] + after_s
        return Waveform(0, w.transitions + [(t, 1), (t + PART["receiver.pulse_s"], 0)])

    monkeypatch.setattr(world, "receiver", receiver)


def test_only_the_first_capture_after_the_trigger_counts(monkeypatch):
    # Wired direct, the second pulse reaches TIM2 as a second capture.
    wired_direct()
    rf = calibrated()
    with_a_second_stop_pulse(monkeypatch)
    assert misses(rf, runs=30, ringing=False) == []


def last_edge(self, tim):
    self._stop = self.ic.capture()  # every capture, as the board did before


def test_keeping_the_last_capture_takes_the_second_pulse_wired_direct(monkeypatch):
    monkeypatch.setattr(rf_pyboard.TimerPort, "_echo", last_edge)
    wired_direct()
    rf = calibrated()
    with_a_second_stop_pulse(monkeypatch)
    assert len(misses(rf, runs=30, ringing=False)) == 30


def test_latched_the_second_pulse_never_reaches_tim2(monkeypatch):
    # The latch is already set by the first pulse (and held reset once TRIGGER falls): one
    # capture a shot, so even the last-capture rule gets the first edge.
    monkeypatch.setattr(rf_pyboard.TimerPort, "_echo", last_edge)
    rf = calibrated()
    with_a_second_stop_pulse(monkeypatch)
    assert misses(rf, runs=30, ringing=False) == []


def test_ringing_faster_than_an_interrupt_comes_to_one_callback(monkeypatch):
    # The chatter's edges all land within ns, long before the IRQ runs: CCR2 holds the last
    # one sampled, and the callback runs once (the first-edge rule cannot see the others).
    calls = []
    real = rf_pyboard.TimerPort._echo

    def counted(self, tim):
        calls.append(tim)
        real(self, tim)

    monkeypatch.setattr(rf_pyboard.TimerPort, "_echo", counted)
    wired_direct()
    rf = make()
    world.fault = "ringing"
    for d in range(1_000_000, 1_000_000 + 20 * 89_000, 89_000):
        world.distance_um = d
        del calls[:]
        one_shot(rf)
        assert len(calls) == 1 and calls[0] is rf.pulse_port.tim  # MicroPython passes the timer


# distance_mm(): a number, at the default sigma.


def test_the_default_sigma_is_two_counts_of_the_slowest_clock():
    # One count at 84 MHz is 1.78 m; calibrated, a result is about two wide.
    assert make().sigma_um == 1000 * pulse.SPEED_MM_S // 84_000_000 + 1 == 3_567_995
    assert make(sysclks_hz=OPTION, latency=3).sigma_um == 1000 * pulse.SPEED_MM_S // 60_000_000 + 1


@pytest.mark.parametrize("kw", ({}, {"sysclks_hz": OPTION}))
def test_distance_mm_after_calibrate_is_a_number_inside_the_bounds(kw):
    rf = calibrated(**kw)
    rng = random.Random(4)
    for _ in range(20):
        d = rng.randrange(500_000, 40_000_001)
        world.distance_um = d
        mm = rf.distance_mm()
        r = rf.measure()  # the same target, the same defaults (and, with the option, sysclk)
        for _ in range(len(kw.get("sysclks_hz", ())) - 1):
            r = rf.measure()
        assert r.status == pulse.OK and holds(r, d), r
        assert r.lo_um - 500 <= mm * 1000 <= r.hi_um + 500


def test_at_the_old_default_sigma_distance_mm_refuses_a_coarse_result():
    # Rangefinder's own default (10 mm) is finer than any count the board makes.
    rf = calibrated()
    rf.sigma_um = 10_000
    with pytest.raises(ValueError, match="coarse"):
        rf.distance_mm()


# Faults: stuck STOP, no echo, overflow.


def test_a_stop_stuck_high_is_stop_stuck_and_nothing_is_fired():
    world.fault = "stuck_high"
    rf = make()
    r = rf.measure(84_000_000, 10_000)
    assert r.status == device.STATUS_STOP_STUCK
    assert world.shots == 0 and not world.trigger_high()


def test_without_the_stop_check_a_stuck_stop_is_no_echo(monkeypatch):
    monkeypatch.setattr(rf_pyboard.TimerPort, "_stop_high", lambda self: False)
    world.fault = "stuck_high"
    r = make().measure(84_000_000, 10_000)
    assert r.status == device.STATUS_NO_ECHO


def test_a_stop_line_that_sticks_after_the_check_is_stuck_not_a_count(monkeypatch):
    # The STOP line goes high between fire()'s check and the trigger and stays high: no rising
    # edge after the trigger, so the board says stuck when its range has passed.
    real = rf_pyboard.TimerPort._stop_high

    def check_then_stick(self):
        high = real(self)
        world.fault = "stuck_high"
        return high

    monkeypatch.setattr(rf_pyboard.TimerPort, "_stop_high", check_then_stick)
    r = make().measure(84_000_000, 10_000)
    assert r.status == device.STATUS_STOP_STUCK


def test_a_receiver_high_before_the_trigger_is_stuck_direct_and_no_echo_latched(monkeypatch):
    # The comparator rises after the check, before the trigger, and stays high. Wired direct that
    # is STOP itself: stuck. Latched, the flip-flop is held reset until TRIGGER rises and then
    # gets no edge: STOP stays low, no echo. Never a count.
    monkeypatch.setattr(world, "receiver", lambda t_emit: Waveform(0, [(t_emit - 100 * NS, 1)]))
    wired_direct()
    assert make().measure(84_000_000, 10_000).status == device.STATUS_STOP_STUCK
    wire("latched")
    assert make().measure(84_000_000, 10_000).status == device.STATUS_NO_ECHO


def stop_rises_at_the_trigger(monkeypatch, before_s):
    # Wired direct, the receiver's output rises `before_s` before the trigger's edge (after
    # fire()'s check: a receiver that switches on with the trigger, crosstalk) and stays high.
    wired_direct()
    monkeypatch.setattr(world, "receiver",
                        lambda t_emit: Waveform(0, [(t_emit - PART["rp2.gpio_out_s"] - before_s,
                                                     1)]))  # fmt: skip


@pytest.mark.parametrize("before_ns", (1, 5, 15, 20))
def test_a_stop_that_rises_at_the_trigger_is_stuck_not_overflow(monkeypatch, before_ns):
    # Sampled high at the trigger's own edge, or at one or two before it (at 84 MHz a CK_INT is
    # 11.9 ns), the capture comes 0 to L - 1 counts after the trigger's: not a count. (Rising
    # exactly at the trigger's edge, it misses that edge's setup time: count 0, as a target
    # there would give.)
    stop_rises_at_the_trigger(monkeypatch, before_ns * NS)
    rf = make()
    port = rf.pulse_port
    r = rf.measure(84_000_000, 10_000)
    assert r.status == device.STATUS_STOP_STUCK
    assert (port._stop - port._start) & 0x3FFFFFFF < rf_pyboard._RESYNC


def poll_without_the_stuck_rule(self):
    # poll() as it was: the capture minus L, whatever it is (fewer than L wraps to ~2**30).
    if self._stuck:
        return device.STOP_STUCK
    if self._stop is not None:
        return (self._stop - self._start - self._l) & 0x3FFFFFFF
    gone = (self.tim.counter() - self._start) & 0x3FFFFFFF
    if self._armed and 2 * (1 << 16) < gone < 0x20000000:
        return device.STOP_STUCK if self._stop_high() else device.NO_ECHO
    return None


def test_without_the_rule_a_stop_at_the_trigger_is_overflow(monkeypatch):
    stop_rises_at_the_trigger(monkeypatch, 5 * NS)
    monkeypatch.setattr(rf_pyboard.TimerPort, "poll", poll_without_the_stuck_rule)
    assert make().measure(84_000_000, 10_000).status == device.STATUS_OVERFLOW


@pytest.mark.parametrize("after_ns", (0, 1, 6, 11))
def test_a_stop_within_a_count_after_the_trigger_is_count_0(monkeypatch, after_ns):
    # From the trigger's edge on (at it exactly: its setup time missed) the count is floor(T f).
    stop_rises_at_the_trigger(monkeypatch, -after_ns * NS)
    shot, _ = one_shot(make())
    assert shot[0] == 0 == whole_periods(84_000_000)


def test_the_latch_holds_stop_high_until_disarm_clears_it_for_the_next_check():
    # Latched, STOP stays high after the echo until disarm() lowers TRIGGER; TRIGGER is low
    # before every fire(), so its check sees the latch clear and every shot counts.
    rf = make()
    port = rf.pulse_port
    port.set_clock(84_000_000)
    port.fire()
    for _ in range(100):
        n = port.poll()
        if n is not None:
            break
        a_moment()
    assert n == whole_periods(84_000_000) and port._stop_high()
    port.disarm()
    assert not port._stop_high()  # 3.5 ns (nRD to Q) later: the next call's read
    rs = [rf.measure(84_000_000, 10_000) for _ in range(3)]
    assert all(r.status in (pulse.OK, pulse.COARSE) and holds_raw(r) for r in rs), rs


def test_without_disarm_the_latch_stays_set_and_the_next_shot_is_stop_stuck(monkeypatch):
    # TRIGGER never lowered: the latch keeps STOP high from the first echo on, and the next
    # shot's check finds it high (nothing fired, never a count).
    monkeypatch.setattr(rf_pyboard.TimerPort, "disarm", lambda self: None)
    rf = make()
    assert rf.measure(84_000_000, 10_000).status == pulse.COARSE  # one shot: one count wide
    assert world.shots == 1 and world.trigger_high()
    assert rf.measure(84_000_000, 10_000).status == device.STATUS_STOP_STUCK
    assert world.shots == 1


def late_echo_after_disarm(monkeypatch):
    # The echo 500 us after the light left (42 000 counts: inside the board's range), and the
    # first shot disarmed 20 us after its trigger, before its echo; then a second shot.
    monkeypatch.setattr(world, "receiver",
                        lambda t_emit: Waveform(0, [(t_emit + 500 * 1000 * NS, 1),
                                                    (t_emit + 501 * 1000 * NS, 0)]))  # fmt: skip
    port = make().pulse_port
    port.set_clock(84_000_000)
    port.fire()
    while world.shots == 0:
        assert port.poll() is None
        a_moment()
    port.disarm()
    port.fire()
    for _ in range(1000):
        n = port.poll()
        if n is not None:
            return n
        a_moment()
    raise AssertionError("the shot never ended")


def test_trigger_low_holds_the_latch_reset_so_a_late_echo_is_not_the_next_shot_s(monkeypatch):
    # The first shot's echo comes while TRIGGER is low: the latch ignores it, and the second
    # shot counts its own echo.
    assert late_echo_after_disarm(monkeypatch) == whole_periods(84_000_000)


def test_without_the_latch_s_reset_in_the_fake_the_late_echo_is_counted(monkeypatch):
    # The fake's half of it: TIM2's captures taken again when TRIGGER falls (pyb.py
    # _recapture). Without that, the first shot's echo lands in the second shot as its capture.
    monkeypatch.setattr(pyb.TimerChannel, "_recapture", lambda self: None)
    assert late_echo_after_disarm(monkeypatch) != whole_periods(84_000_000)


def test_no_echo_leaves_trigger_low_and_ends_within_the_board_s_range():
    world.fault = "no_echo"
    rf = make()
    rf.timeout_ms = 200
    t0 = world.now
    r = rf.measure(84_000_000, 10_000)
    assert r.status == device.STATUS_NO_ECHO
    assert not world.trigger_high()
    assert world.now - t0 < Fraction(3, 1000)  # 2**17 counts, not the 200 ms timeout


def test_without_disarm_trigger_stays_high_after_no_echo(monkeypatch):
    monkeypatch.setattr(rf_pyboard.TimerPort, "disarm", lambda self: None)
    world.fault = "no_echo"
    make().measure(84_000_000, 10_000)
    assert world.trigger_high()


def test_every_shot_gets_its_own_trigger_edge():
    rf = make()
    for _ in range(3):  # a TRIGGER left high would make no edge, and no shot, next time
        shots = world.shots
        shot, _ = one_shot(rf)
        assert world.shots == shots + 1 and shot[0] == whole_periods(84_000_000)


def test_a_target_beyond_the_range_is_overflow():
    world.distance_um = 150_000_000_000  # 150 km: past 2**16 counts at 84 MHz
    r = make().measure(84_000_000, 10_000)
    assert r.status == device.STATUS_OVERFLOW


def echo_past_the_capture_s_wrap(rf):
    # A measurement whose one shot is read 13 s after its trigger (a loop held up, a REPL
    # stepping by hand), its STOP edge 2**30 + 10 000 counts at 84 MHz after it: TIM2 counts
    # to its period 0x3FFFFFFF and wraps (pyb.Timer's docs: TIM2's period is 30 bits), so the
    # capture reads about 10 000 counts after the trigger's. Returns the result.
    flight = Fraction(2**30 + 10_000, 84_000_000)
    world.distance_um = int(flight * pulse.SPEED_MM_S * 1000 / 2)
    steps = rf.measure_steps(84_000_000, 10_000)
    next(steps)  # the shot is fired and under way
    world.now += 13
    pyb._sync()  # TIM2's interrupts meanwhile
    try:
        while True:
            next(steps)
    except StopIteration as e:
        return e.value


def test_a_stop_edge_past_the_capture_s_wrap_is_overflow_never_a_count():
    r = echo_past_the_capture_s_wrap(make())
    assert r.status == device.STATUS_OVERFLOW


def test_without_the_range_s_end_the_wrapped_capture_is_a_count(monkeypatch):
    monkeypatch.setattr(rf_pyboard.TimerPort, "_range_over", lambda self, tim: None)
    r = echo_past_the_capture_s_wrap(make())
    assert r.status == pulse.COARSE and r.shots[0][1] < 20_000  # 17 km: the truth far outside


# pyb.freq(): never by default; with the option one sysclk per measurement, home after.


def test_by_default_nothing_calls_pyb_freq_x():
    rf = make()
    rf.calibrate(3_000_000, 84_000_000)  # with the jitter sweep: hundreds of shots
    rf.measure(84_000_000, 10_000)
    one_shot(rf)
    assert pyb.freq_sets == []


def test_the_default_measures_at_the_sysclk_it_finds():
    pyb.freq(120_000_000)  # as boot.py might
    del pyb.freq_sets[:]
    rf = make()
    r = rf.measure(84_000_000, 10_000)
    assert r.shots[0][0] == 60_000_000 and holds_raw(r)
    assert pyb.freq_sets == [] and pyb.freq()[0] == 120_000_000


def holds_raw(r):
    # Uncalibrated, the bounds hold the distance plus the delays: the STOP edge's own time.
    t = world.shot.stop.rises()[0] - world.shot.t_trigger
    d_um = t * world.speed_mm_s * 1000 / 2
    return r.lo_um <= d_um <= r.hi_um


def test_the_option_takes_one_sysclk_per_measurement_and_goes_home(monkeypatch):
    log = []
    real_fire, real_idle = world.fire, rf_pyboard.TimerPort.idle

    def fire(t, clock=None):
        log.append(pyb._clocks["sysclk"])
        return real_fire(t, clock)

    def idle(self):
        real_idle(self)
        log.append("idle")

    monkeypatch.setattr(world, "fire", fire)
    monkeypatch.setattr(rf_pyboard.TimerPort, "idle", idle)
    rf = make(sysclks_hz=OPTION, latency=3)  # as measure_latency finds it in this world
    rf.calibrate(3_000_000, 84_000_000)  # a measurement, the jitter sweep, ...
    for _ in range(4):
        rf.measure(84_000_000, 10_000)
        assert pyb.freq()[0] == HOME
    runs, run = [], []
    for x in log:
        if x == "idle":
            runs.append(run)
            run = []
        else:
            run.append(x)
    runs = [r for r in runs if r]
    assert all(len(set(r)) == 1 for r in runs)  # never two sysclks in one measurement
    assert [r[0] for r in runs][:3] == list(OPTION)  # each in turn
    assert max(len(r) for r in runs) > 50  # the sweep's shots, all at one sysclk


def test_the_option_goes_home_after_a_refused_clock_and_after_ctrl_c():
    rf = make(sysclks_hz=(120_000_000,), latency=3)
    pyb._refuse_next_freq[0] = True
    with pytest.raises(ValueError):
        rf.measure(84_000_000, 10_000)
    assert pyb.freq()[0] == HOME and not world.trigger_high()
    points = world.calls_of(lambda: rf.measure(84_000_000, 10_000))
    for i, _, _, _ in world.ctrl_c_sweep(lambda: rf.measure(84_000_000, 10_000), points):
        assert pyb.freq()[0] == HOME and not world.trigger_high(), i
        assert rf.measure(84_000_000, 10_000).shots[0][0] == 60_000_000


def test_the_option_s_steps_in_docs_boards_md_run_as_written(tmp_path, monkeypatch):
    # The pyboard section's second block: make with sysclks_hz, measure_latency, calibrate.
    import re

    with open(os.path.join(ROOT, "docs", "boards.md")) as f:
        text = f.read()
    section = text[text.index("### Pyboard") :]
    section = section[: section.index("\n### ", 5)]
    code = re.search(r"```\n(rf = .*?)```", section, re.S).group(1)
    world.distance_um = 3_000_000
    monkeypatch.chdir(tmp_path)
    names = {"rf_pyboard": rf_pyboard}
    exec(compile(code, "docs/boards.md: rf_pyboard option", "exec"), names)
    rf = names["rf"]
    assert rf.pulse_port.latency == 3 and rf.calibration.delay_um is not None
    world.distance_um = 12_345_678
    assert holds(rf.measure(), 12_345_678)
    # The next boot's make() reads L from rf_cal.json (TIM2 made again: the old rf is gone).
    assert rf_pyboard.make(sysclks_hz=OPTION).pulse_port.latency == 3
