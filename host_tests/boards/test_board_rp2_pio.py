"""The rp2 PIO board file under CPython, in the waveform world: the fake rp2.StateMachine runs the
assembled program in the PIO emulator in virtual time, and the program sees STOP through the
2-flip-flop input synchroniser at clk_sys. STOP is the Q of a 74LVC74A that the receiver's output
clocks and TRIGGER low resets (world.front "latched", the board's wiring table). Counts are
checked against an exact oracle of the physics (the delays of datasheets.py, in Fractions), and
each effect the board handles is shown to matter: with its handling taken out, a test fails."""

import math
import random
from collections import deque
from fractions import Fraction

import machine  # the fake
import pioemu
import pytest
import rf_pico_pio
import rp2  # the fake
from datasheets import PART
from world import world

from rangefinder import device, pulse
from rangefinder.pulsed import grids

pytestmark = pytest.mark.usefixtures("world_time")

TRIG, STOP = 2, 3
KNOWN_UM = 3_000_000


def wire(distance_um=7_500_000, front="latched", chip="RP2040", seed=1):
    world.reset(distance_um, chip=chip, seed=seed)
    world.front = front
    world.wiring = {"trigger": TRIG, "stop": STOP}
    machine._boot(chip)


@pytest.fixture(autouse=True)
def fresh_world():
    wire()
    yield
    world.interrupt_at = None


def make(**kw):
    rf = rf_pico_pio.make(calibration_file=None, **kw)
    rf.timeout_ms = 20
    return rf


def calibrated(sigma_um=50_000):
    world.distance_um = KNOWN_UM
    rf = make()
    rf.calibrate(KNOWN_UM, 62_500_000, sigma_um=sigma_um, jitter=None)
    return rf


def holds(r, d):
    return bool(r) and r.lo_um <= d <= r.hi_um


def flight_s(d_um):
    # Trigger (the set instruction's clock) to the STOP pad: every delay of the chain, exactly.
    cable = 2 * world.cable_m * PART["rg58.delay_s_per_m"]
    return (PART["rp2.gpio_out_s"] + PART["emitter.delay_s"] + cable + PART["receiver.delay_s"]
            + PART["74LVC74A.tpd_s"] + Fraction(2 * d_um, 1000 * world.speed_mm_s))  # fmt: skip


# The program alone, in the emulator (no synchroniser, no world).


def run_program(stop_after_cycles, timeout_counts=1000, stuck=False):
    # The program as the board file assembles it, against a stop edge that comes
    # stop_after_cycles (a fraction) after TRIGGER rises; returns (pushed, TRIGGER rose).
    opcodes, _, wrap, _ = rf_pico_pio.tof_count
    fired = []

    def pins(clock: int) -> int:
        if stuck or (stop_after_cycles is not None and fired and
                     clock - fired[0] > stop_after_cycles):  # fmt: skip
            return 1 << STOP
        return 0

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
        wrap_top=wrap,
    ):
        if not fired and after.pin_values & (1 << TRIG) and not before.pin_values & (1 << TRIG):
            fired.append(before.clock)
        pushed.extend(after.receive_fifo)
    return pushed, bool(fired)


def test_program_counts_whole_periods_of_half_the_clock():
    # The stop edge at e + 1/2 clocks after the trigger's: the loop sees it at its next 2-clock
    # sample, floor((e + 1/2) / 2) turns on.
    for e in range(0, 120, 3):
        pushed, _ = run_program(e + 0.5)
        assert 1000 - pushed[0] == (2 * e + 1) // 4, e


def test_program_without_a_stop_edge_ends_in_its_timeout():
    assert run_program(None, timeout_counts=300)[0] == [0xFFFFFFFF]


def test_program_marks_a_stop_high_before_the_trigger_and_does_not_fire():
    pushed, fired = run_program(None, timeout_counts=300, stuck=True)
    assert pushed == [0xFFFFFFFF ^ 300] and not fired


def test_disarm_s_instruction_is_set_pins_0():
    # What sm.exec() is given is what MicroPython's asm_pio_encode makes of "set(pins, 0)".
    assert rf_pico_pio._SET_PINS_0 == rp2.asm_pio_encode("set(pins, 0)", 0) == 0xE000


# The board in the world.


def test_counts_are_the_physics_at_every_clock_of_the_set():
    # floor(T f) with T the whole chain from the trigger's clock to the STOP pad, at every clock
    # of the set: the synchroniser's count is off (poll), the rest is a delay in time.
    wire(KNOWN_UM)
    rf = make()
    for f in rf.pulse_port.grid.freqs_hz:
        assert rf.start(f) == f
        while not rf.ready():
            pass
        n = math.floor(flight_s(KNOWN_UM) * f)
        assert rf.result() == (n, f), f


def test_the_fake_s_fast_forward_changes_no_reading(monkeypatch):
    # The fake steps over loops that repeat with nothing they read changing; emulated cycle by
    # cycle instead, every reading is the same (ringing, no echo and a stuck STOP included).
    def readings():
        wire(KNOWN_UM, front="direct")
        port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP),
                                          timeout_counts=300)  # fmt: skip
        rf = device.Rangefinder(port)
        got = []
        for f, fault in ((62_500_000, None), (24_000_000, "ringing"), (33_000_000, "ringing"),
                         (50_000_000, "no_echo"), (40_000_000, "stuck_high")):  # fmt: skip
            world.fault = fault
            rf.start(f)
            while not rf.ready():
                pass
            got.append(rf.result().reading)
        return got

    fast = readings()
    monkeypatch.setattr(rp2.StateMachine, "_skip", lambda self, before, k_end: None)
    assert readings() == fast
    assert device.NO_ECHO in fast and device.STOP_STUCK in fast


def test_without_the_synchroniser_s_count_the_counts_are_one_too_many(monkeypatch):
    # The removal: SYNC_COUNTS taken out, every count is floor(T f) + 1.
    monkeypatch.setattr(rf_pico_pio, "SYNC_COUNTS", 0)
    wire(KNOWN_UM)
    rf = make()
    for f in rf.pulse_port.grid.freqs_hz[::31]:
        rf.start(f)
        while not rf.ready():
            pass
        assert rf.result().reading == math.floor(flight_s(KNOWN_UM) * f) + 1, f


def targets(n, seed=19):
    rng = random.Random(seed)
    return [rng.randrange(500_000, 40_000_001) for _ in range(n)]


def test_calibrated_bounds_hold_over_0_5_to_40_m_with_ringing():
    # 200 targets, the receiver ringing (two extra edges after the first): the latch takes the
    # first edge, the program stops at STOP's first high sample. Never a wrong ok.
    rf = calibrated()
    statuses = set()
    for d in targets(200):
        world.distance_um = d
        world.fault = "ringing"
        r = rf.measure(62_500_000, 50_000)
        assert r.status in (pulse.OK, pulse.COARSE) and holds(r, d), (d, r)
        statuses.add(r.status)
    assert pulse.OK in statuses


def test_ringing_makes_extra_edges_and_changes_no_count():
    # The receiver's output rises three times; STOP (the latch) once; the counts are those of
    # the same target without ringing.
    rf = make()
    world.fault = "ringing"
    rf.start(62_500_000)
    while not rf.ready():
        pass
    assert len(world.receiver(0).rises()) == 3
    assert len(world.shot.stop.rises()) == 1
    for f in rf.pulse_port.grid.freqs_hz[::23]:
        got = []
        for fault in ("ringing", None):
            world.fault = fault
            rf.start(f)
            while not rf.ready():
                pass
            got.append(rf.result().reading)
        assert got[0] == got[1] == math.floor(flight_s(world.distance_um) * f), f


def test_without_the_synchroniser_s_count_the_bounds_fail(monkeypatch):
    # The removal, end to end: a calibration at one clock cannot take off 1/f at the others.
    monkeypatch.setattr(rf_pico_pio, "SYNC_COUNTS", 0)
    rf = calibrated()
    missed = 0
    for d in targets(20):
        world.distance_um = d
        missed += not holds(rf.measure(62_500_000, 50_000), d)
    assert missed >= 5


def test_without_the_stop_latch_the_board_misses_echoes_and_ringing_moves_counts():
    # The latch removed from the wiring (STOP straight from the receiver): the program samples
    # STOP every 2 system clocks, so a 20 ns echo falls between samples below 100 MHz, and a
    # ringing edge's gap delays the count by one. What the latch in the wiring table is for.
    wire(KNOWN_UM, front="direct")
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=2000)
    rf = device.Rangefinder(port)
    lost = late = 0
    for f in port.grid.freqs_hz[::7]:
        n = math.floor((flight_s(KNOWN_UM) - PART["74LVC74A.tpd_s"]) * f)
        for fault in (None, "ringing"):
            world.fault = fault
            rf.start(f)
            while not rf.ready():
                pass
            got = rf.result().reading
            lost += got == device.NO_ECHO
            late += fault == "ringing" and got == n + 1
    assert lost > 0 and late > 0


def test_board_reports_the_frequency_the_pll_made():
    port = make().pulse_port
    got = port.set_clock(62_345_678)
    assert got == machine.freq() // 2
    assert got != 62_345_678
    assert got in port.grid.freqs_hz


def test_no_stop_edge_is_no_echo_and_trigger_is_low():
    world.fault = "no_echo"
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=500)
    r = device.Rangefinder(port).measure(62_500_000, 100_000)
    assert r.status == device.STATUS_NO_ECHO
    assert not world.trigger_high() and not port.sm.active()


def test_a_stop_past_the_timeout_is_no_echo_never_a_wrapped_count():
    # X counts down from timeout_counts and the program stops at 0 (its jmp falls through, X
    # 0xFFFFFFFF): no count wraps, and an echo past the board's range is no echo. At 62.5 MHz
    # a count is 16 ns: 500 counts are 8 us, the echo here comes at 12 us.
    world.distance_um = 1_800_000_000  # 1.8 km
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=500)
    r = device.Rangefinder(port).measure(62_500_000, 100_000)
    assert r.status == device.STATUS_NO_ECHO and r.shots[0][1] is None


def test_stop_stuck_high_is_stop_stuck_and_the_emitter_stays_dark():
    world.fault = "stuck_high"
    rf = make()
    r = rf.measure(62_500_000, 50_000)
    assert r.status == device.STATUS_STOP_STUCK
    assert world.shots == 0  # the program looked at STOP first and never raised TRIGGER
    with pytest.raises(ValueError, match="stop_stuck"):
        rf.distance_mm()


def test_without_the_stuck_check_a_stuck_stop_is_a_near_target(monkeypatch):
    # The removal: poll() as it was (no STOP_STUCK): the stuck line becomes count 0, a number.
    def poll(self):
        if not self.sm.rx_fifo():
            return None
        x = self.sm.get()
        if x == rf_pico_pio._NO_STOP:
            return device.NO_ECHO
        return max(0, self.timeout_counts - x - rf_pico_pio.SYNC_COUNTS)

    monkeypatch.setattr(rf_pico_pio.PioCounterPort, "poll", poll)
    world.fault = "stuck_high"
    r = make().measure(62_500_000, 50_000)
    assert r.status != device.STATUS_STOP_STUCK and r.lo_um == 0


def test_without_the_program_s_check_the_emitter_fires_into_a_stuck_stop(monkeypatch):
    # The removal: the program without its look at STOP before the trigger. poll() still says
    # stop_stuck (STOP high at the trigger's own clock), but every shot fired the laser.
    @rp2.asm_pio(set_init=rp2.PIO.OUT_LOW)
    def unchecked():
        pull(block)  # noqa: F821 - the DSL's names
        mov(x, osr)  # noqa: F821
        set(pins, 1)[1]  # noqa: F821
        label("loop")  # noqa: F821
        jmp(pin, "stop")  # noqa: F821
        jmp(x_dec, "loop")  # noqa: F821
        label("stop")  # noqa: F821
        mov(isr, x)  # noqa: F821
        push(block)  # noqa: F821
        set(pins, 0)  # noqa: F821

    monkeypatch.setattr(rf_pico_pio, "tof_count", unchecked)
    world.fault = "stuck_high"
    r = make().measure(62_500_000, 50_000)
    assert r.status == device.STATUS_STOP_STUCK
    assert world.shots > 0


def test_a_timeout_past_the_x_register_is_refused():
    says = r"timeout_counts must be an int in \[1, 2147483647\]"
    for bad in (10**30, 2**31, 0, -1, True, 1.5):
        with pytest.raises(ValueError, match=says):
            rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=bad)


def test_a_clock_the_pll_cannot_make_is_an_error_through_the_board():
    # A grid that offers 65.75 MHz of counting clock: 131.5 MHz of system clock, which no PLL
    # setting makes; the board passes machine.freq()'s refusal on.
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
        wire(chip=chip)
        grid = make(overclock=overclock).pulse_port.grid
        expected = {khz * 500 for khz in range(48_000, top * 1000 + 1)
                    if machine._sys_clock_khz_ok(khz)}  # fmt: skip
        assert set(grid.freqs_hz) == expected, chip


def test_an_unknown_chip_is_refused():
    world.reset(chip="ESP32")
    with pytest.raises(ValueError, match="unknown chip"):
        make()


# Safe after every shot and every measurement.


def test_trigger_low_and_the_machine_stopped_after_every_shot(monkeypatch):
    # Shots the program ends and shots the device gives up on (its timeout_ms shorter than the
    # program's 10**7 counts: TRIGGER still high then), no echo among them.
    seen = []
    disarm = rf_pico_pio.PioCounterPort.disarm

    def watched(self):
        disarm(self)
        seen.append((world.trigger_high(), self.sm.active()))

    monkeypatch.setattr(rf_pico_pio.PioCounterPort, "disarm", watched)
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP),
                                      timeout_counts=10**7)  # fmt: skip
    rf = device.Rangefinder(port, timeout_ms=20)
    assert rf.measure(62_500_000, 50_000).status in (pulse.OK, pulse.COARSE)
    world.fault = "no_echo"
    assert rf.measure(62_500_000, 50_000).status == device.STATUS_NO_ECHO
    assert len(seen) > 2 and set(seen) == {(False, False)}


def test_without_the_set_low_a_shot_cut_short_leaves_trigger_high(monkeypatch):
    # The removal: disarm() only stops the machine; its SET pin keeps the high.
    monkeypatch.setattr(rf_pico_pio.PioCounterPort, "disarm", lambda self: self.sm.active(0))
    world.fault = "no_echo"
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP),
                                      timeout_counts=10**7)  # fmt: skip
    device.Rangefinder(port, timeout_ms=20).measure(62_500_000, 50_000)
    assert world.trigger_high()


def test_the_system_clock_goes_home_after_each_measurement():
    port = rf_pico_pio.PioCounterPort(machine.Pin(TRIG), machine.Pin(STOP), timeout_counts=500)
    rf = device.Rangefinder(port, timeout_ms=20)
    rf.measure(62_500_000, 50_000)
    assert machine.freq() == 125_000_000
    world.fault = "no_echo"
    assert rf.measure(62_500_000, 50_000).status == device.STATUS_NO_ECHO
    assert machine.freq() == 125_000_000
    world.fault = None
    rf.start(66_500_000)  # one shot on its own is a measurement too
    assert machine.freq() == 133_000_000
    while not rf.ready():
        pass
    rf.result()
    assert machine.freq() == 125_000_000


def test_home_is_the_boot_clock_not_the_clock_found_at_make():
    # A clock some earlier measurement (or the user) left: the board goes home to 125 MHz, the
    # RP2040's boot clock, and on an RP2350 to its 150 MHz.
    machine.freq(100_000_000)
    rf = make()
    rf.measure(62_500_000, 50_000)
    assert machine.freq() == 125_000_000
    wire(chip="RP2350")
    machine.freq(120_000_000)
    rf = make()
    rf.measure(62_500_000, 50_000)
    assert machine.freq() == 150_000_000


def test_the_system_clock_goes_home_after_an_error_and_a_refused_clock():
    rf = make()

    def broken():
        raise RuntimeError("a wire came loose")

    rf.pulse_port.poll = broken
    with pytest.raises(RuntimeError):
        rf.measure(66_500_000, 10_000)
    assert machine.freq() == 125_000_000
    rf = make()
    machine._refuse(after=1)  # the clock moves once, then the next setting is refused
    with pytest.raises(ValueError, match="cannot change frequency"):
        rf.measure(62_500_000, 50_000)
    assert machine.freq() == 125_000_000


def test_ctrl_c_at_any_call_leaves_the_board_safe_and_the_next_measurement_true():
    rf = calibrated()
    world.distance_um = 7_500_000
    points = world.calls_of(lambda: rf.measure(62_500_000, 50_000))
    assert points > 30
    for i, _, _, _ in world.ctrl_c_sweep(lambda: rf.measure(62_500_000, 50_000), points):
        assert not world.trigger_high(), i
        assert not rf.pulse_port.sm.active(), i
        assert machine.freq() == 125_000_000, i
    assert holds(rf.measure(62_500_000, 50_000), 7_500_000)


def test_distance_mm_answers_with_the_board_s_default_sigma():
    # The default sigma (20 cm) is one the PIO set reaches: distance_mm() gives a number (it
    # raises for anything but status ok), within sigma of the truth.
    from rigs import pico_pio

    rig = pico_pio.PicoPioRig()
    rf = rig.build(3_000_000)
    rf.calibrate(3_000_000, rig.f0_hz, jitter=None)
    for d in (2_500_000, 7_500_000, 21_000_000, 39_000_000):
        world.distance_um = d
        assert abs(rf.distance_mm() * 1000 - d) <= 200_000, d
