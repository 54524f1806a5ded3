"""The Si5351 driver against a fake Si5351 that decodes the registers written to it and keeps the
part's timing (PLL reset, relock, output enable, a duty anywhere in 45-55 %), and rf_pico_si5351
in the waveform world: the gated front end clocked by the inverted CLK0, its window's edges at
the inverter's and the flip-flop's maximum delays, the PWM slice's B input sampled at clk_sys.

Each effect the fakes model has a test that passes with the board's handling of it and a
removal test that fails without it (issue 19 item 5): the extra count of the window, the old
wiring's runts, the front's delays against CLK0's shortest low half (the 50 MHz cap), the wait
for lock, the STOP_STUCK check and the empty window, the grid's top under f_sys / 2 and the
system clock it was made for, disarm, idle, and the driver's register shadow."""

import random
from fractions import Fraction

import machine  # the fake
import pytest
import rf_pico_si5351
from datasheets import PART
from rigs.pico_si5351 import PicoSi5351Rig, bus_cost
from si5351_chip import FakeSi5351
from world import world

from rangefinder import device, pulse
from rangefinder.device import si5351

pytestmark = pytest.mark.usefixtures("world_time")

F0_HZ = 50_000_000
KNOWN_UM = 3_000_000


def chip_alone():
    world.reset()
    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    return chip, si5351.Si5351(machine.I2C(0))


def settled(s):
    world.sleep_ms(s.settle_ms)


def holds(r, truth_um):
    return bool(r) and r.lo_um <= truth_um <= r.hi_um


def calibrated(distance_um=KNOWN_UM, seed=1, edge="falling"):
    rig = PicoSi5351Rig()
    rf = rig.build(KNOWN_UM, seed)
    world.gate_edge = edge
    rf.calibrate(KNOWN_UM, F0_HZ, jitter=None)
    world.distance_um = distance_um
    return rig, rf


def random_targets(rf, runs=40, seed=19, f0_hz=F0_HZ):
    # (held, ok with the truth outside) over 0.5-40 m with ringing, a fresh clk_sys phase each
    # shot: the PWM input's sampler against CLK0.
    rng = random.Random(seed)
    held = wrong_ok = 0
    for _ in range(runs):
        d = rng.randrange(500_000, 40_000_001)
        world.distance_um = d
        world.fault = "ringing"
        r = rf.measure(f0_hz, 10_000)
        held += holds(r, d)
        wrong_ok += r.status == pulse.OK and not holds(r, d)
    world.fault = None
    return held, wrong_ok


# The driver and the chip.


def test_the_driver_programs_exactly_the_frequency_asked():
    chip, s = chip_alone()
    for f in (1_000_000, 12_345_678, si5351.Grid().near(33_333_333)[0], 40_000_000, 123_457):
        assert s.set_freq(0, f) == f
        s.enable(0)
        settled(s)
        assert chip.freq(0) == Fraction(f)


def test_the_outputs_give_no_clock_until_the_pll_has_relocked():
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 30_000_000)
    assert si5351.LOCK_MS < s.settle_ms <= si5351.LOCK_MS + 2 and chip.resets == [1, 0]
    world.sleep_ms(si5351.LOCK_MS - 1)
    assert chip.freq(0) is None  # relocking: a shot now has no clock
    settled(s)
    assert s.settle_ms == 0 and chip.freq(0) == 30_000_000


def test_a_new_multiplier_without_a_reset_gives_no_clock():
    # The data sheet's procedure resets after writing a multiplier; the fake takes none without.
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 30_000_000)
    settled(s)
    chip.write(26, bytes(8))  # PLL A's multiplier registers rewritten, no reset
    assert chip.freq(0) is None


def test_the_same_frequency_again_writes_no_register_and_resets_nothing():
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 30_000_000)
    settled(s)
    writes, resets = chip.writes, chip.reset_count
    s.set_near(0, si5351.Grid(), 30_000_000)
    assert (chip.writes, chip.reset_count, s.settle_ms) == (writes, resets, 0)


def test_without_the_register_shadow_the_same_frequency_writes_again(monkeypatch):
    def put(self, reg, data):
        self._write(reg, data)
        self._regs[reg] = data

    monkeypatch.setattr(si5351.Si5351, "_put", put)
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 30_000_000)
    writes = chip.writes
    s.set_near(0, si5351.Grid(), 30_000_000)
    assert chip.writes > writes  # the test above fails without the shadow


def test_a_new_multisynth_alone_resets_no_pll():
    # 50 MHz and 25 MHz both divide a 600 MHz VCO: only the MultiSynth changes (glitchless).
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 50_000_000)
    settled(s)
    log = len(chip.log)
    s.set_near(0, si5351.Grid(), 25_000_000)
    assert [reg for _, reg, _ in chip.log[log:]] == [42]  # MultiSynth 0's block, nothing else
    assert s.settle_ms == 0 and chip.resets == [1, 0]
    world.sleep_ms(1)  # t_FREQ, 10 us
    assert chip.freq(0) == 25_000_000


def test_a_new_multiplier_resets_only_its_own_pll():
    chip, s = chip_alone()
    s.set_freq(0, 30_000_000)
    s.set_freq(1, 20_000_000)
    s.enable(0, 1)
    assert chip.resets == [1, 1]
    settled(s)
    s.set_freq(1, 21_000_000)
    s.enable(0, 1)
    assert chip.resets == [1, 2] and s.settle_ms > si5351.LOCK_MS


def test_the_wait_is_owed_until_the_pll_has_relocked():
    # settle_ms counts from the reset on the device layer's ticks: a wait cut short (Ctrl-C in
    # the sleep, or another setting in between) is still owed, whatever was set since.
    chip, s = chip_alone()
    s.set_freq(0, 30_000_000)
    left = s.settle_ms
    world.sleep_ms(4)
    s.set_freq(0, 30_000_000)  # nothing new: no reset, and the first one's wait still owed
    s.set_freq(1, 20_000_000)  # PLL B: a reset now
    s.enable(0, 1)
    assert s.settle_ms >= left and chip.resets == [1, 1]
    world.sleep_ms(5)
    assert 0 < s.settle_ms <= si5351.LOCK_MS + 2 - 5
    settled(s)
    assert chip.freq(0) == 30_000_000 and chip.freq(1) == 20_000_000
    s.set_freq(0, 30_000_000)
    s.set_freq(1, 20_000_000)
    s.enable(0, 1)
    assert s.settle_ms == 0


def test_turning_all_outputs_off_when_they_are_off_writes_nothing():
    chip, s = chip_alone()
    writes = chip.writes
    s.enable()
    s.enable()
    assert chip.writes == writes and chip.regs[3] == 0xFF


def test_an_interrupted_reset_is_done_again():
    chip, s = chip_alone()
    world.interrupt_at = world.calls + 3  # MultiSynth, control, PLL, then the reset: Ctrl-C
    with pytest.raises(KeyboardInterrupt):
        s.set_freq(0, 30_000_000)
    world.interrupt_at = None
    assert chip.resets == [0, 0]
    s.set_near(0, si5351.Grid(), 30_000_000)
    assert chip.resets == [1, 0] and s.settle_ms > si5351.LOCK_MS
    settled(s)
    assert chip.freq(0) == 30_000_000


def test_a_bus_error_forgets_what_the_chip_holds():
    # A chip that stopped answering may have lost power: all is written again once it answers.
    chip, s = chip_alone()
    s.set_near(0, si5351.Grid(), 30_000_000)
    chip.refuse = True
    with pytest.raises(OSError):
        s.set_near(0, si5351.Grid(), 31_000_000)
    chip.refuse = False
    fresh = FakeSi5351()  # power-cycled: the registers of power-up
    world.i2c_devices[0x60] = fresh
    s.set_near(0, si5351.Grid(), 30_000_000)
    settled(s)
    assert fresh.freq(0) == 30_000_000


def test_an_i2c_device_that_does_not_answer_is_a_clear_error():
    world.reset()
    with pytest.raises(OSError, match="Si5351 at 0x60 did not answer"):
        rf_pico_si5351.make(calibration_file=None)


def test_an_i2c_device_that_does_not_answer_keeps_its_errno():
    world.reset()
    with pytest.raises(OSError) as e:
        rf_pico_si5351.make(calibration_file=None)
    assert e.value.errno == e.value.args[0] == 5


def test_a_chip_lost_during_set_freq_says_so_and_keeps_the_errno():
    chip, s = chip_alone()
    world.fault, world.i2c_gone_after = "i2c_gone", 1  # the MultiSynth's block goes through
    with pytest.raises(OSError) as e:
        s.set_freq(0, 30_000_000)
    assert e.value.errno == e.value.args[0] == 5
    assert "Si5351 at 0x60 stopped answering during set_freq(0, 30000000 Hz)" in str(e.value)


def test_a_chip_lost_during_enable_says_so():
    chip, s = chip_alone()
    s.set_freq(0, 30_000_000)
    chip.refuse = True
    with pytest.raises(OSError, match=r"stopped answering during enable\(0, 1\)") as e:
        s.enable(0, 1)
    assert e.value.errno == 5


def test_a_bus_error_without_an_errno_keeps_its_words():
    # rf_cp_pico's LockedI2C raises this when busio's lock is never given back.
    class LocksUp:
        writes = 0

        def writeto_mem(self, addr, memaddr, buf):
            self.writes += 1
            if self.writes > 1:  # the driver's first write (outputs off) went through
                raise OSError("the I2C bus stayed locked")

    s = si5351.Si5351(LocksUp())
    with pytest.raises(OSError, match="during set_freq.*the I2C bus stayed locked"):
        s.set_freq(0, 30_000_000)


@pytest.mark.parametrize("bad", [True, 3, -1, 10**30, 0.0])
def test_an_output_the_driver_has_not_is_refused(bad):
    _, s = chip_alone()
    with pytest.raises(ValueError, match=r"output must be an int in \[0, 2\]"):
        s.set_freq(bad, 30_000_000)
    with pytest.raises(ValueError, match=r"outputs must be an int in \[0, 2\]"):
        s.enable(bad)


@pytest.mark.parametrize("kw", [{"address": True}, {"address": 0x80}, {"address": 0},
                                {"xtal_hz": 0}, {"xtal_hz": 10**30},
                                {"xtal_hz": True}])  # fmt: skip
def test_an_address_or_crystal_out_of_range_is_refused(kw):
    world.reset()
    world.i2c_devices = {0x60: FakeSi5351()}
    with pytest.raises(ValueError, match=list(kw)[0]):
        si5351.Si5351(machine.I2C(0), **kw)


@pytest.mark.parametrize("bad", [None, 1, "i2c"])
def test_a_bus_that_cannot_write_is_refused(bad):
    with pytest.raises(ValueError, match=r"i2c must have writeto_mem\(\)"):
        si5351.Si5351(bad)


@pytest.mark.parametrize("kw, words", [
    ({"max_hz": 10**30}, r"max_hz must be an int in \[2500, 150000000\]"),  # was 150 MHz
    ({"min_hz": 200_000_000}, r"min_hz must be an int in \[1, 150000000\]"),
])  # fmt: skip
def test_a_grid_past_the_chip_s_top_is_refused_not_cut(kw, words):
    with pytest.raises(ValueError, match=words):
        si5351.Grid(**kw)


@pytest.mark.parametrize("bad", [30e6, True, 2_499, 150_000_001])
def test_a_frequency_that_is_no_whole_hz_in_range_is_refused(bad):
    with pytest.raises(ValueError, match=r"freq_hz must be an int in \[2500, 150000000\]"):
        si5351.settings(bad)


def test_a_frequency_the_clock_cannot_make_is_an_error():
    _, s = chip_alone()
    with pytest.raises(ValueError, match="cannot make exactly"):
        s.set_freq(0, 2_501)


# The board in the waveform world.


def test_the_board_measures_ok_with_the_truth_in_bounds_after_calibration():
    _, rf = calibrated()
    held, wrong_ok = random_targets(rf)
    assert (held, wrong_ok) == (40, 0)


def test_with_the_extra_count_kept_the_bounds_fail():
    # Removal: the window's ceil count fed as if it were the floor.
    rig, rf = calibrated()
    rf.pulse_port.EXTRA_COUNTS = 0
    rf.calibrate(KNOWN_UM, F0_HZ, jitter=None)
    held, wrong_ok = random_targets(rf, runs=10)
    assert held < 10 and wrong_ok > 0


def test_with_the_old_wiring_results_are_ok_with_the_truth_outside():
    # Removal of the fixed wiring: the start flip-flop on CLK0's rising edge and the echo closing
    # the window at once make runts that the clk_sys sampler sees at some phases and not at
    # others (issue 19: "30 of 30 results ok with truth outside bounds").
    _, rf = calibrated(edge="rising")
    held, wrong_ok = random_targets(rf, runs=30)
    print("old wiring: %d of 30 held, %d ok with the truth outside" % (held, wrong_ok))
    assert wrong_ok >= 10


def test_the_same_frequency_twice_writes_no_register():
    rig = PicoSi5351Rig()
    rf = rig.build(KNOWN_UM)
    port = rf.pulse_port
    assert port.set_clock(F0_HZ) == F0_HZ and port.settle_ms > si5351.LOCK_MS
    world.sleep_ms(port.settle_ms)
    writes = rig.chip.writes
    assert port.set_clock(F0_HZ) == F0_HZ
    assert rig.chip.writes == writes and port.settle_ms == 0


def test_measure_with_average_4_writes_only_what_changes():
    rig, rf, r, shots, n_freqs, writes, resets = bus_cost(7_500_000, F0_HZ, 10_000, 4)
    print("measure(average=4): %d shots at %d frequencies, %d I2C writes, %d PLL resets "
          "(issue 19: 200 writes and 40 resets for 10 shots before)"
          % (shots, n_freqs, writes, resets))  # fmt: skip
    assert r.status == pulse.OK and shots == 4 * len(r.shots)
    # Per new frequency at most MultiSynth, control, PLL and its reset; one enable, one idle.
    assert writes <= 4 * n_freqs + 2
    assert resets <= n_freqs  # never a reset for a repeated frequency
    # Between the shots at one frequency, nothing is written.
    fired = []
    real_fire = world.fire

    def fire(t, clock=None):
        fired.append(len(rig.chip.log))
        return real_fire(t, clock)

    world.fire = fire
    try:
        rf.measure(F0_HZ, 10_000, average=4)
    finally:
        del world.fire
    for k in range(0, len(fired), 4):
        assert fired[k] == fired[k + 1] == fired[k + 2] == fired[k + 3]


def test_no_shot_is_fired_before_the_pll_has_locked():
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    clocks = []
    real_fire = world.fire

    def fire(t, clock=None):
        shot = real_fire(t, clock)
        clocks.append(shot.clock)
        return shot

    world.fire = fire
    try:
        r = rf.measure(F0_HZ, 10_000)
    finally:
        del world.fire
    assert r.status == pulse.OK and clocks and None not in clocks
    assert rig.chip.reset_count >= 1


def test_without_the_lock_wait_a_shot_has_no_clock(monkeypatch):
    # Removal: the shot right after a PLL reset finds no valid clock; the front end never takes
    # TRIGGER and no echo comes.
    monkeypatch.setattr(si5351, "LOCK_MS", 0)
    rig = PicoSi5351Rig()
    r = rig.build(7_500_000).measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_NO_ECHO


@pytest.mark.parametrize("fault", [None, "no_echo"])
def test_trigger_low_and_outputs_off_after_a_measurement(fault):
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault = fault
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == (pulse.OK if fault is None else device.STATUS_NO_ECHO)
    assert rig.unsafe(rf) == [] and rig.chip.regs[3] == 0xFF and not world.trigger_high()


def test_without_idle_the_outputs_stay_on(monkeypatch):
    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "idle", lambda self: None)
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    rf.measure(F0_HZ, 10_000)
    assert rig.unsafe(rf) == ["Si5351 outputs on (register 3 = 0xfe)"]


def test_without_disarm_trigger_stays_high_after_no_echo(monkeypatch):
    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "disarm", lambda self: None)
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault = "no_echo"
    rf.measure(F0_HZ, 10_000)
    assert "TRIGGER high" in rig.unsafe(rf)


def test_a_stop_stuck_high_is_stop_stuck_never_a_count():
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault = "stuck_high"
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_STOP_STUCK and rig.unsafe(rf) == []
    assert world.shots == 0  # never fired into it
    world.fault = None
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == pulse.OK


def fire_unchecked(self):
    # PwmCounterPort.fire without its STOP check: TRIGGER rises with STOP already high.
    self.trigger.value(0)
    rf_pico_si5351.mem32[self.base + 0x08] = 0
    rf_pico_si5351.mem32[self.intr] = 1 << self.slice
    self.trigger.value(1)


def test_without_the_stuck_check_a_stuck_stop_fires_the_emitter(monkeypatch):
    # Removal: the check before the trigger. The shot is fired into the stuck receiver, and only
    # the empty window (STOP set before it opened) still says stop_stuck.
    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "fire", fire_unchecked)
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault = "stuck_high"
    r = rf.measure(F0_HZ, 10_000)
    assert world.shots > 0
    assert r.status == device.STATUS_STOP_STUCK


def test_without_the_empty_window_rule_a_stuck_stop_is_no_echo(monkeypatch):
    # Removal of both: the empty window read as "nothing reached the counter" (the board before
    # issue 19's review), while rf_esp32 and rf_cp_pico say stop_stuck for the same.
    real_poll = rf_pico_si5351.PwmCounterPort.poll

    def poll(self):
        n = real_poll(self)
        return device.NO_ECHO if n == device.STOP_STUCK else n

    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "fire", fire_unchecked)
    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "poll", poll)
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault = "stuck_high"
    assert rf.measure(F0_HZ, 10_000).status == device.STATUS_NO_ECHO


def test_counter_overflow_is_reported_not_wrapped():
    rig = PicoSi5351Rig()
    r = rig.build(rig.overflow_um).measure(F0_HZ, 10_000)
    assert r.status == device.STATUS_OVERFLOW


def test_without_the_wrap_flag_a_wrapped_count_is_a_count(monkeypatch):
    # Removal: poll() reading CTR alone. The slice's 16-bit counter wrapped (the fake counts as
    # RP2040-DS 4.5 says), and what is left is read as a count: never an overflow.
    def poll(self):
        if not self.stop.value():
            return None
        return machine.mem32[self.base + 0x08] & 0xFFFF

    monkeypatch.setattr(rf_pico_si5351.PwmCounterPort, "poll", poll)
    rig = PicoSi5351Rig()
    rf = rig.build(rig.overflow_um)
    r = rf.measure(F0_HZ, 10_000)
    assert r.status != device.STATUS_OVERFLOW
    assert all(n is None or n < rf.pulse_port.max_count for _, n in r.shots)


@pytest.mark.parametrize("chip, sys_hz, top_hz", [("RP2040", 125_000_000, 50_000_000),
                                                 ("RP2040", 100_000_000, 40_000_000),
                                                 ("RP2350", 150_000_000, 50_000_000)])  # fmt: skip
def test_the_grid_top_follows_the_system_clock(chip, sys_hz, top_hz):
    # 2/5 of the system clock (the B input), and never over 50 MHz (the gated front).
    rig = PicoSi5351Rig()
    rig.wire(7_500_000, chip=chip)
    machine.freq(sys_hz)
    try:
        rf = rig.make()
        assert rf.pulse_port.grid.top_hz == top_hz == rf.f0_hz
        r = rf.measure(top_hz, 10_000)
        assert r.status == pulse.OK
    finally:
        machine.freq(rig.home_hz)


def test_with_a_fixed_60_mhz_top_at_100_mhz_the_counter_loses_edges():
    # Removal of the top from machine.freq(): CLK0's halves shorter than a system clock.
    rig = PicoSi5351Rig()
    rig.wire(7_500_000)
    machine.freq(100_000_000)
    try:
        rf = rig.make()
        rf.pulse_port.grid = si5351.Grid(min_hz=1_000_000, max_hz=60_000_000)
        with pytest.raises(AssertionError, match="not longer than a sample period"):
            rf.measure(60_000_000, 10_000)
    finally:
        machine.freq(rig.home_hz)


def test_a_system_clock_changed_since_make_is_refused():
    # The grid's top was made for machine.freq() at make(): at another clock set_clock says so.
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    machine.freq(100_000_000)
    try:
        with pytest.raises(ValueError, match="machine.freq.. is 100000000 Hz, not the 125000000"):
            rf.measure(F0_HZ, 10_000)
        assert rig.unsafe(rf) == ["MCU clock 100000000 Hz, not 125000000"]  # the user's
    finally:
        machine.freq(rig.home_hz)
    assert rf.measure(F0_HZ, 10_000).status == pulse.OK


def test_without_the_system_clock_check_the_counter_loses_edges(monkeypatch):
    # Removal: set_clock believes the clock of make(); at 100 MHz a 50 MHz CLK0 has halves of
    # 9-11 ns, one of them under a 10 ns system clock.
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    port = rf.pulse_port
    machine.freq(100_000_000)
    monkeypatch.setattr(rf_pico_si5351, "freq", lambda: port.sys_hz)
    try:
        with pytest.raises(AssertionError, match="not longer than a sample period"):
            rf.measure(F0_HZ, 10_000)
    finally:
        machine.freq(rig.home_hz)


# The gated front's worst case against CLK0's shortest half.


def gated_shot(freq_hz, duty, window_gate=False, seed=1):
    # One shot of the gated front at freq_hz with that duty: the shot, its clock.
    world.reset(7_500_000, seed=seed)
    world.front, world.gate_edge = "gated", "falling"
    world.wiring = {"trigger": 2, "stop": 3, "clock": lambda: freq_hz, "duty": lambda: duty,
                    "window_gate": window_gate}  # fmt: skip
    world.write_pin(2, 1)
    return world.shot, world.shot.clock


@pytest.mark.parametrize("window_gate", [False, True])
def test_the_window_opens_and_closes_the_front_s_maximum_delays_after_a_falling_edge(window_gate):
    # 74LVC1G04 + 74LVC74A (+ the 74LVC08A that makes WINDOW, where the wiring has one), maxima.
    lag = PART["74LVC1G04.tpd_max_s"] + PART["74LVC74A.tpd_max_s"]
    lag += PART["74LVC08A.tpd_max_s"] if window_gate else 0
    for seed in range(20):
        shot, c = gated_shot(25_000_000, Fraction(55, 100), window_gate, seed)
        for edge in (shot.window_open, shot.window_close):
            fall = c.falling_after(edge - lag)
            assert edge - fall == lag and c.level(fall + lag / 2) == 0


def test_the_si5351_duty_is_either_end_of_its_range_for_each_shot():
    world.reset()
    world.i2c_devices = {0x60: FakeSi5351()}
    seen = {world.i2c_devices[0x60].duty(0) for _ in range(40)}
    assert seen == set(PART["si5351.duty"]) == {Fraction(45, 100), Fraction(55, 100)}
    world.short_half = "low"
    assert world.i2c_devices[0x60].duty(0) == Fraction(55, 100)  # the low half 45 %


def test_the_front_s_worst_case_ends_inside_clk0_s_shortest_low_half_at_every_top():
    # The budget the board's cap keeps: 8.5 ns under 45 % of the top's period, at 125 and
    # 150 MHz (the RP2350, where 2/5 of the system clock alone would be 60 MHz).
    lag = PART["74LVC1G04.tpd_max_s"] + PART["74LVC74A.tpd_max_s"]
    clocks = (("RP2040", 125_000_000), ("RP2040", 133_000_000), ("RP2350", 150_000_000))
    for chip, sys_hz in clocks:
        rig = PicoSi5351Rig()
        rig.wire(7_500_000, chip=chip)
        machine.freq(sys_hz)
        try:
            top = rig.make().pulse_port.grid.top_hz
        finally:
            machine.freq(rig.home_hz)
        assert lag < min(PART["si5351.duty"]) / top


def rp2350_at_150_mhz(short_half):
    # A Pico 2 at its boot clock, calibrated at its top; the worse low half in every shot.
    rig = PicoSi5351Rig()
    rig.wire(KNOWN_UM, chip="RP2350")
    machine.freq(150_000_000)
    rf = rig.make()
    world.short_half = short_half
    rf.calibrate(KNOWN_UM, rf.f0_hz, jitter=None)
    return rf


@pytest.mark.parametrize("short_half", ["low", "high"])
def test_on_an_rp2350_at_150_mhz_the_bounds_hold_at_either_end_of_the_duty(short_half):
    try:
        rf = rp2350_at_150_mhz(short_half)
        assert rf.f0_hz == 50_000_000
        assert random_targets(rf, runs=30, f0_hz=rf.f0_hz) == (30, 0)
    finally:
        machine.freq(125_000_000)


def test_without_the_50_mhz_cap_an_rp2350_at_150_mhz_gives_ok_with_the_truth_outside(monkeypatch):
    # Removal: the top at 2/5 of 150 MHz, 60 MHz: CLK0's low half (45 % of 16.7 ns, 7.5 ns) ends
    # before the window's edge (8.5 ns after the falling edge): a runt at the close, seen or not
    # as the clk_sys sample falls.
    monkeypatch.setattr(rf_pico_si5351, "TOP_HZ", 10**9)
    try:
        rf = rp2350_at_150_mhz("low")
        assert rf.f0_hz == 60_000_000
        held, wrong_ok = random_targets(rf, runs=30, f0_hz=rf.f0_hz)
    finally:
        machine.freq(125_000_000)
    print("no cap at 150 MHz: %d of 30 held, %d ok with the truth outside" % (held, wrong_ok))
    assert wrong_ok > 0


def test_distance_mm_after_calibration_is_a_number_within_the_bounds():
    # The default sigma (1 cm) is reached: distance_mm() gives a number, never "coarse".
    rig, rf = calibrated()
    cal = rf.calibration.delay_um[1] - rf.calibration.delay_um[0]
    for d in (4_000_000, 12_345_678, 37_000_000):
        world.distance_um = d
        mm = rf.distance_mm()
        assert abs(mm * 1000 - d) <= rf.sigma_um + cal + 500, (d, mm)


def test_a_clock_that_cannot_be_set_is_an_error_then_the_next_measurement_is_ok():
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    undo = rig.refuse_clock(rf)
    with pytest.raises(OSError):
        rf.measure(F0_HZ, 10_000)
    undo()
    assert rig.unsafe(rf) == []
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == pulse.OK and rig.unsafe(rf) == []


def test_the_i2c_device_gone_mid_measurement_is_an_error_then_ok():
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault, world.i2c_gone_after = "i2c_gone", 2
    with pytest.raises(OSError):
        rf.measure(F0_HZ, 10_000)
    assert not world.trigger_high()
    world.fault = None
    r = rf.measure(F0_HZ, 10_000)
    assert r.status == pulse.OK and rig.unsafe(rf) == []


def test_the_i2c_device_gone_mid_measurement_says_what_was_being_done():
    rig = PicoSi5351Rig()
    rf = rig.build(7_500_000)
    world.fault, world.i2c_gone_after = "i2c_gone", 2
    with pytest.raises(OSError) as e:
        rf.measure(F0_HZ, 10_000)
    # The chip went in set_freq; idle()'s enable() (all outputs off), in the device layer's
    # cleanup, finds it gone too: the first error, set_freq's, is what reaches the caller.
    assert e.value.errno == 5
    assert "Si5351 at 0x60 stopped answering during set_freq(0, 50000000 Hz)" in str(e.value)


def test_ctrl_c_at_any_call_leaves_the_board_safe_and_usable():
    rig, rf = calibrated(7_500_000)
    points = world.calls_of(lambda: rf.measure(F0_HZ, 10_000))
    for i, _, r, _ in world.ctrl_c_sweep(lambda: rf.measure(F0_HZ, 10_000), points, every=3):
        assert r is None or r.status != pulse.OK or holds(r, 7_500_000)
        assert rig.unsafe(rf) == [], i
        r = rf.measure(F0_HZ, 10_000)
        assert r.status == pulse.OK and holds(r, 7_500_000), i


@pytest.mark.parametrize("chip, sys_hz", [("RP2040", 125_000_000), ("RP2350", 150_000_000)])
def test_the_pico_counter_uses_its_own_chip_s_registers(chip, sys_hz):
    # The fake's mem32 holds only that chip's PWM block: the other's addresses are a fault.
    rig = PicoSi5351Rig()
    rig.wire(KNOWN_UM, chip=chip)
    machine.freq(sys_hz)
    try:
        rf = rig.make()
        rf.calibrate(KNOWN_UM, rf.f0_hz, jitter=None)
        r = rf.measure(rf.f0_hz, 10_000)
        assert r.status == pulse.OK and holds(r, KNOWN_UM)
    finally:
        machine.freq(rig.home_hz)


def test_writing_the_rp2040_map_on_an_rp2350_is_a_fault_of_the_fake():
    world.reset(chip="RP2350")
    with pytest.raises(ValueError, match="not a PWM register on the RP2350"):
        machine.mem32[0x40050000] = 0


def test_the_pico_counter_refuses_an_unknown_chip():
    world.reset(chip="STM32F405")
    world.i2c_devices = {0x60: FakeSi5351()}
    with pytest.raises(ValueError, match="unknown chip"):
        rf_pico_si5351.make(calibration_file=None)
