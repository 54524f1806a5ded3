"""rf_esp32 in the waveform world (host_tests/rigs/esp32.py wires it as its wiring table says):
the fake esp32.PCNT samples the clock and the window at APB_CLK and drains its IRQs as
esp32_pcnt.c does; the Si5351 is the fake chip on the world's I2C bus (its duty anywhere in
45-55 %), or LEDC is the clock; WINDOW's edges lag CLK0's falling edge by the inverter, the
flip-flop and the gate that makes WINDOW, at their maxima. Each effect the board handles is
shown twice: the board passes with its handling, and a test fails with the handling
monkeypatched out."""

import random
from fractions import Fraction

import esp32  # the fake
import machine  # the fake
import pytest
import rf_esp32
from datasheets import PART
from rigs.esp32 import Esp32, Esp32Ledc
from world import Clock, Hang, world

from rangefinder import device, pulse
from rangefinder.device import si5351

pytestmark = pytest.mark.usefixtures("world_time")

F0_HZ = 30_000_000
KNOWN_UM = 5_000_000  # the calibration target (>= c / (2 * 33 MHz) = 4.5 m)


def build(distance_um=7_500_000, seed=1, rig=None):
    rig = rig or Esp32()
    rf = rig.build(distance_um, seed)
    return rig, rf


def calibrated(seed=1, rig=None):
    # At the rig's known distance (beyond the set's minimum range: LEDC's is 7.5 m).
    rig = rig or Esp32()
    rig, rf = build(rig.calibration_um, seed, rig)
    rf.calibrate(rig.calibration_um, rig.f0_hz, sigma_um=rig.sigma_um, jitter=None)
    return rig, rf


def held(rf, rig, runs, seed, fault="ringing"):
    # (bounds held, wrong ok) over `runs` targets in 0.5-40 m, a fresh clock phase each shot.
    rng = random.Random(seed)
    good = wrong = 0
    for _ in range(runs):
        d = rng.randrange(500_000, 40_000_001)
        world.distance_um, world.fault = d, fault
        r = rf.measure(rig.f0_hz, rig.sigma_um)
        if r and r.lo_um <= d <= r.hi_um:
            good += 1
        elif r.status == pulse.OK:
            wrong += 1
    world.fault = None
    return good, wrong


# The PCNT fake against the physics: counts from edges.


def shot_at(freq_hz, gate_edge, seed, duty=None):
    # One gated shot at freq_hz (its duty: either end of the Si5351's, unless given) with the
    # PCNT counting it, wired as rf_esp32 (WINDOW a gate's output); returns (pcnt, shot).
    world.reset(7_500_000, chip="ESP32", seed=seed)
    world.front, world.gate_edge = "gated", gate_edge
    world.wiring = {"trigger": 25, "stop": 26, "count": 34, "window": 35, "window_gate": True,
                    "clock": lambda: freq_hz,
                    "duty": lambda: duty or world.duty_within(*PART["si5351.duty"])}  # fmt: skip
    p = esp32.PCNT(0, pin=machine.Pin(34), rising=esp32.PCNT.INCREMENT, falling=esp32.PCNT.IGNORE,
                   mode_pin=machine.Pin(35), mode_low=esp32.PCNT.HOLD,
                   mode_high=esp32.PCNT.NORMAL, max=32767)  # fmt: skip
    p.start()
    trig = machine.Pin(25, machine.Pin.OUT, value=0)
    trig.value(1)
    world.now += Fraction(1, 1000)  # the echo is long in: the window closed
    return p, world.shot


def brute_force(shot, sampler):
    # Rising edges of CLK whose first APB sample at or after them sees WINDOW high, one by one.
    c = shot.clock
    t = c.rising_after(shot.window_open - c.period)
    n = 0
    while t < shot.window_close + c.period:
        n += shot.window.level(sampler.rising_after(t))
        t += c.period
    return n


def test_pcnt_counts_the_whole_periods_of_a_window_opened_and_closed_on_falling_edges():
    # Window from one falling edge to another (+ the flip-flop delay): k periods, k edges,
    # whatever the clock's phase and the APB sampler's.
    rng = random.Random(3)
    for seed in range(60):
        f = rng.choice([1_000_000, 7_654_321, 25_000_000, 30_000_000, 33_000_000])
        p, shot = shot_at(f, "falling", seed)
        k = (shot.window_close - shot.window_open) * f
        assert k.denominator == 1
        assert p.value() == k == brute_force(shot, p._sampler[1])


def test_pcnt_counts_a_window_opened_on_a_rising_edge_as_its_sample_falls():
    # Opened on CLK's rising edge, the window's first edge is counted only if PCNT samples it
    # after WINDOW has risen, and closed by the echo at once, its last one only if sampled
    # before WINDOW falls: the count against the window's length moves by the APB phase (the
    # fake's count against brute force, edge by edge).
    seen = set()
    for seed in range(60):
        p, shot = shot_at(25_000_000, "rising", seed)
        n = p.value()
        assert n == brute_force(shot, p._sampler[1])
        seen.add(n - (shot.window_close - shot.window_open) * 25_000_000 // 1)
    assert len(seen) > 1


def test_pcnt_value_loops_while_the_handler_leaves_the_irq_flags_set():
    p, _ = shot_at(1_000_000, "falling", 1)
    p.irq(lambda pcnt: None, trigger=esp32.PCNT.IRQ_MAX)
    p.init(max=10)  # a 10-count limit
    world.fault = "no_echo"  # the window stays open: 1000 counts in 1 ms
    trig = machine.Pin(25, machine.Pin.OUT)
    trig.value(0)
    trig.value(1)
    world.now += Fraction(1, 1000)
    with pytest.raises(Hang, match=r"irq\(\)\.flags\(\)"):
        p.value()
    trig.value(0)  # the window closes: no more events while the handler runs
    calls = []
    p.irq(lambda pcnt: calls.append(pcnt.irq().flags()), trigger=esp32.PCNT.IRQ_MAX)
    p.value()
    assert calls and calls[0] == esp32.PCNT.IRQ_MAX and p.irq().flags() == 0


def test_pcnt_resets_at_max_and_flags_irq_max_as_the_count_grows_with_time():
    # No echo: the window stays open while TRIGGER is high and the count runs on.
    world.reset(7_500_000, chip="ESP32", seed=2, fault="no_echo")
    world.front = "gated"
    world.wiring = {"trigger": 25, "stop": 26, "count": 34, "window": 35,
                    "clock": lambda: 10_000_000}  # fmt: skip
    p = esp32.PCNT(0, pin=34, rising=esp32.PCNT.INCREMENT, mode_pin=35,
                   mode_low=esp32.PCNT.HOLD, max=32767)  # fmt: skip
    flags = []
    p.irq(lambda pcnt: flags.append(pcnt.irq().flags()), trigger=esp32.PCNT.IRQ_MAX)
    p.start()
    machine.Pin(25, machine.Pin.OUT).value(1)
    world.now += Fraction(1, 1000)
    a = p.value()
    opened = world.shot.window_open
    assert abs(a - (world.now - opened) * 10_000_000) <= 1 and not flags  # about 10 000
    world.now += Fraction(3, 1000)
    b = p.value()  # about 40 000 in all: past 32767 once, which reset the counter
    assert abs(b + 32_767 - (world.now - opened) * 10_000_000) <= 1
    assert flags == [esp32.PCNT.IRQ_MAX]


def test_pcnt_refuses_a_clock_with_a_half_of_exactly_one_apb_cycle():
    # 40 MHz at half duty: halves of exactly 12.5 ns, no margin for a sample.
    p, _ = shot_at(40_000_000, "falling", 1, Fraction(1, 2))
    with pytest.raises(AssertionError, match="not longer than one APB_CLK"):
        p.value()


@pytest.mark.parametrize("duty", [Fraction(45, 100), Fraction(55, 100)])
def test_pcnt_loses_edges_of_a_clock_with_a_half_under_one_apb_cycle(duty):
    # 40 MHz at 45/55 %: one half 11.25 ns, which two samples 12.5 ns apart can both miss. The
    # window's whole periods at 33 MHz are all counted; at 40 MHz some shots count fewer.
    short = set()
    for seed in range(40):
        p, shot = shot_at(40_000_000, "falling", seed, duty)
        k = (shot.window_close - shot.window_open) * 40_000_000
        short.add(p.value() < k)
        p, shot = shot_at(33_000_000, "falling", seed, duty)
        assert p.value() == (shot.window_close - shot.window_open) * 33_000_000
    assert short == {True, False}


# The board against the world.


def test_measures_ok_with_the_truth_in_bounds_at_random_phases_and_ringing():
    rig, rf = calibrated(seed=4)
    good, wrong = held(rf, rig, 40, seed=4)
    assert (good, wrong) == (40, 0)


def test_the_front_s_worst_case_ends_inside_the_top_clock_s_shortest_halves():
    # The budget TOP_HZ keeps: inverter + flip-flop + WINDOW's gate (maxima) before the next
    # rising edge, and one APB_CLK sample, each under 45 % of the top's period.
    lag = (PART["74LVC1G04.tpd_max_s"] + PART["74LVC74A.tpd_max_s"]
           + PART["74LVC08A.tpd_max_s"])  # fmt: skip
    rig, rf = build()
    half = min(PART["si5351.duty"]) / rf.pulse_port.grid.top_hz
    assert lag < half and Fraction(1, PART["esp32.apb_hz"]) < half
    assert max(rf_esp32.ledc_grid().freqs_hz) <= rf.pulse_port.grid.top_hz


@pytest.mark.parametrize("short_half", ["low", "high"])
def test_the_bounds_hold_at_either_end_of_the_si5351_duty(short_half):
    rig, rf = calibrated(seed=13)
    world.short_half = short_half
    assert held(rf, rig, 20, seed=13) == (20, 0)


def test_with_the_old_40_mhz_top_the_worst_case_world_gives_ok_with_the_truth_outside():
    # Removal of the cap (calibrated at 33 MHz, then measuring on the old 40 MHz grid): the
    # shorter half (45 % of 25 ns, 11.25 ns) is under one APB_CLK cycle, so the PCNT loses edges
    # at some phases (all of them at some: stop_stuck); and the short low half ends before
    # WINDOW's edge (12.6 ns after the falling edge): runts at the window's ends.
    rig, rf = calibrated(seed=14)
    world.short_half = "low"
    rf.pulse_port.grid = si5351.Grid(min_hz=1_000_000, max_hz=40_000_000)
    rig.f0_hz = 40_000_000
    good, wrong = held(rf, rig, 100, seed=14)
    print("40 MHz top, the short low half: %d of 100 held, %d ok with the truth outside"
          % (good, wrong))  # fmt: skip
    assert wrong > 0 and good < 100


def test_without_the_extra_edge_taken_off_the_bounds_fail(monkeypatch):
    # Removal: poll() returns ceil((T + delays) f) as the count; calibration takes off one
    # period at f0 only, not 1/f at the bisection's other frequencies.
    monkeypatch.setattr(rf_esp32.PcntPort, "_EXTRA", 0)
    rig, rf = calibrated(seed=6)
    good, wrong = held(rf, rig, 20, seed=6)
    assert wrong > 0


def test_a_no_echo_shot_then_a_measurement_does_not_hang_and_trigger_is_low():
    rig, rf = build(seed=7)
    world.fault = "no_echo"
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_NO_ECHO
    assert not world.trigger_high()  # disarm()
    assert rig.unsafe(rf) == []
    world.fault = None
    r = rf.measure(F0_HZ, 10_000)  # the 20 ms window overflowed: IRQ_MAX pending
    assert r.status == pulse.OK  # uncalibrated: the bounds hold the delays too


def test_without_the_flags_cleared_the_next_measurement_hangs(monkeypatch):
    # Removal: a handler that only records the overflow (rf_esp32 before issue 19).
    def records_only(self, pcnt):
        self._over = True

    monkeypatch.setattr(rf_esp32.PcntPort, "_overflow", records_only)
    rig, rf = build(seed=7)
    world.fault = "no_echo"
    rf.measure(F0_HZ, 10_000)
    assert "PCNT IRQ flags still set" in " ".join(rig.unsafe(rf))
    world.fault = None
    with pytest.raises(Hang, match="esp32.PCNT"):
        rf.measure(F0_HZ, 10_000)


def test_without_disarm_trigger_stays_high_after_no_echo(monkeypatch):
    monkeypatch.setattr(rf_esp32.PcntPort, "disarm", lambda self: None)
    rig, rf = build(seed=7)
    world.fault = "no_echo"
    rf.measure(F0_HZ, 10_000)
    assert world.trigger_high()


def test_a_stop_high_before_the_trigger_is_stop_stuck_and_fires_nothing():
    rig, rf = build(seed=8)
    world.fault = "stuck_high"
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_STOP_STUCK
    assert world.shots == 0  # no laser pulse into a stuck receiver


def test_without_the_stop_check_a_stuck_stop_fires_the_emitter(monkeypatch):
    # Removal: the check before the trigger. The shot is fired, and only the empty count
    # (STOP set before the window opened) still says stop_stuck.
    monkeypatch.setattr(rf_esp32.PcntPort, "_stop_high", lambda self: 0)
    rig, rf = build(seed=8)
    world.fault = "stuck_high"
    r = rf.measure(F0_HZ, 10_000)
    assert world.shots > 0
    assert r.status == device.STATUS_STOP_STUCK


def test_counter_overflow_is_reported_not_wrapped():
    rig, rf = build(Esp32.overflow_um)
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_OVERFLOW
    assert rig.unsafe(rf) == []


def test_without_the_irq_max_flag_a_wrapped_count_is_a_count(monkeypatch):
    # Removal: a handler that clears the flags (value() would hang otherwise) and notes nothing.
    # The PCNT reset at its max (the fake counts as the TRM says), and the rest is read as a
    # count: never an overflow.
    monkeypatch.setattr(rf_esp32.PcntPort, "_overflow", lambda self, pcnt: pcnt.irq().flags())
    rig, rf = build(Esp32.overflow_um)
    r = rf.measure(F0_HZ, 10_000)
    assert r.status != device.STATUS_OVERFLOW
    assert all(n is None or n < rf.pulse_port.max_count for _, n in r.shots)


def test_the_shot_waits_for_the_si5351_to_relock():
    rig, rf = build(seed=9)
    port = rf.pulse_port
    port.set_clock(12_345_678)
    assert port.settle_ms == port.clock.settle_ms > 0  # a new PLL multiplier: a reset
    port.set_clock(12_345_678)
    assert 0 < port.settle_ms <= port.clock.settle_ms  # nothing changed, the relock still owed
    world.sleep_ms(port.settle_ms)
    port.set_clock(12_345_678)
    assert port.settle_ms == 0  # relocked: nothing to wait for
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == pulse.OK


def test_without_the_settle_wait_the_shot_fires_on_an_unlocked_pll(monkeypatch):
    # Removal: settle_ms never read from the driver.
    never = property(lambda s: 0, lambda s, v: None)
    monkeypatch.setattr(rf_esp32.PcntPort, "settle_ms", never, raising=False)
    rig, rf = build(seed=9)
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_NO_ECHO


def test_idle_switches_the_si5351_outputs_off():
    rig, rf = build(seed=10)
    rf.measure(F0_HZ, 10_000)
    assert rig.chip.regs[3] == 0xFF
    rf.pulse_port.set_clock(F0_HZ)
    assert rig.chip.regs[3] != 0xFF
    rf.pulse_port.idle()
    assert rig.unsafe(rf) == []


def test_without_idle_the_si5351_outputs_stay_on(monkeypatch):
    monkeypatch.setattr(rf_esp32.PcntPort, "idle", lambda self: None)
    rig, rf = build(seed=10)
    rf.measure(F0_HZ, 10_000)
    assert "Si5351 outputs on" in " ".join(rig.unsafe(rf))


def test_each_shot_is_made_at_a_frequency_the_chip_really_makes():
    rig, rf = build(seed=11)
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == pulse.OK and r.width_um <= 10_000
    for f, _ in r.shots:
        assert si5351.settings(f) is not None


def test_an_i2c_device_that_does_not_answer_is_a_clear_error():
    Esp32().wire(7_500_000)
    world.i2c_devices = {}
    with pytest.raises(OSError, match="Si5351 at 0x60 did not answer"):
        rf_esp32.make(calibration_file=None)


def test_an_unknown_clock_is_refused():
    with pytest.raises(ValueError, match="clock must be"):
        rf_esp32.make(calibration_file=None, clock="rmt")


# LEDC as the clock.


def test_ledc_reads_back_what_it_makes():
    rig, rf = build(rig=Esp32Ledc())
    pwm = rf.pulse_port.clock.pwm
    got = rf.pulse_port.set_clock(12_000_000)
    assert got == pwm.freq() == pwm.true_hz()  # a whole divider: exact, read back
    assert got == 10_000_000


def test_ledc_rounds_a_frequency_it_cannot_make_exactly():
    world.reset(chip="ESP32")
    pwm = machine.PWM(machine.Pin(18), freq=1000)
    assert pwm.freq() == 998  # 998.4 Hz really (MicroPython's esp32 PWM docs)


def test_ledc_measures_with_the_truth_in_bounds():
    rig, rf = calibrated(seed=12, rig=Esp32Ledc())
    good, wrong = held(rf, rig, 20, seed=12)
    assert (good, wrong) == (20, 0)


def test_ledc_idle_stops_the_square_wave_and_keeps_its_frequency():
    rig, rf = build(rig=Esp32Ledc())
    r = rf.measure(rig.f0_hz, rig.sigma_um)
    assert r.status == pulse.OK
    pwm = rf.pulse_port.clock.pwm
    assert pwm.wave_hz() is None and pwm.true_hz() == 20_000_000
    assert rig.unsafe(rf) == []


def test_ledc_trigger_low_after_no_echo():
    rig, rf = build(rig=Esp32Ledc())
    world.fault = "no_echo"
    r = rf.measure(rig.f0_hz, rig.sigma_um)
    assert r.status == device.STATUS_NO_ECHO
    assert rig.unsafe(rf) == []


def test_ledc_grid_is_what_ledc_makes_with_a_whole_divider():
    # Up to TOP_HZ: LEDC's 40 MHz (halves of exactly one APB_CLK cycle) is left out.
    grid = rf_esp32.ledc_grid()
    assert grid.freqs_hz == [1_250_000, 2_500_000, 5_000_000, 10_000_000, 20_000_000]
    for f in grid.freqs_hz + [40_000_000]:
        assert machine._ledc(f) == f


def test_with_ledc_at_40_mhz_the_pcnt_loses_edges(monkeypatch):
    # Removal of the cap for LEDC: its 40 MHz, exactly half duty, has halves of one APB_CLK
    # cycle, which the PCNT cannot be sure to sample (the fake refuses it).
    full = rf_esp32.ledc_grid(max_hz=40_000_000)
    monkeypatch.setattr(rf_esp32, "ledc_grid", lambda: full)
    rig, rf = build(rig=Esp32Ledc())
    assert rf.f0_hz == 40_000_000
    with pytest.raises(AssertionError, match="not longer than one APB_CLK"):
        rf.measure(40_000_000, rig.sigma_um)


@pytest.mark.parametrize("rig", [Esp32(), Esp32Ledc()], ids=["si5351", "ledc"])
def test_distance_mm_after_calibration_is_a_number_within_the_bounds(rig):
    # make()'s default sigma is one the clock's set reaches: distance_mm() gives a number.
    rig, rf = calibrated(seed=15, rig=rig)
    cal = rf.calibration.delay_um[1] - rf.calibration.delay_um[0]
    rng = random.Random(15)
    for _ in range(5):
        d = rng.randrange(rig.calibration_um, 40_000_001)
        world.distance_um = d
        mm = rf.distance_mm()
        assert abs(mm * 1000 - d) <= rf.sigma_um + cal + 500, (d, mm)


def test_with_the_1_cm_default_ledc_s_distance_mm_always_raises():
    # Removal of LEDC's default sigma: the Rangefinder's 1 cm, which 5 clocks cannot reach.
    rig, rf = calibrated(seed=15, rig=Esp32Ledc())
    rf.sigma_um = 10_000
    world.distance_um = 23_456_789
    with pytest.raises(ValueError, match="status coarse"):
        rf.distance_mm()


def test_the_apb_rows_name_their_source():
    assert PART["esp32.apb_hz"] == 80_000_000
    assert Clock(PART["esp32.apb_hz"]).period == Fraction(1, 80_000_000)
