"""What the board files take: each constructor and make() refuses, with a ValueError naming the
parameter as the caller wrote it and its range, a value it cannot use; a bool is never a number
(True is not GPIO 1, nor state machine 1); None, never 0 or an empty list, says "the default";
whatever sizes work (a list of divisors) is bounded before any work is done. Each board in the
world its fault-matrix rig wires (host_tests/rigs/)."""

import board  # the fake
import machine  # the fake
import pytest
import rf_cp_pico
import rf_esp32
import rf_pico_phase
import rf_pico_pio
import rf_pico_si5351
import rf_pyboard
from rigs.cp_pico import CpPicoPio
from rigs.esp32 import Esp32
from rigs.pico_phase import PicoPhaseRig
from rigs.pico_pio import PicoPioRig
from rigs.pico_si5351 import PicoSi5351Rig
from rigs.pyboard import PyboardRig
from world import world

from rangefinder.device.si5351 import Si5351

pytestmark = pytest.mark.usefixtures("world_time")


def refused(words, fn, *args, **kw):
    with pytest.raises(ValueError, match=words):
        fn(*args, **kw)


# rf_pico_pio


def pio_port(**kw):
    PicoPioRig().wire(7_500_000)
    return rf_pico_pio.PioCounterPort(machine.Pin(2, machine.Pin.OUT), machine.Pin(3), **kw)


@pytest.mark.parametrize("bad", [1, 0, None, "yes"])
def test_overclock_is_true_or_false_only(bad):
    refused(r"overclock must be True or False, got %r" % (bad,), pio_port, overclock=bad)


def test_overclock_true_lifts_the_set_to_200_mhz():
    assert pio_port(overclock=True).grid.top_hz == 100_000_000  # 200 MHz / 2
    assert pio_port(overclock=False).grid.top_hz == 66_500_000  # the RP2040's 133 MHz / 2


@pytest.mark.parametrize("bad", [True, -1, 8, 10**30])
def test_a_state_machine_the_rp2040_has_not_is_refused(bad):
    refused(r"sm_id must be an int in \[0, 7\]", pio_port, sm_id=bad)


def test_home_hz_0_is_refused_and_none_is_the_boot_clock():
    refused(r"home_hz must be an int in \[48000000, 133000000\]", pio_port, home_hz=0)
    assert pio_port(home_hz=None).home_hz == 125_000_000  # the RP2040's boot clock
    assert pio_port(home_hz=48_000_000).home_hz == 48_000_000


@pytest.mark.parametrize("bad", ["x", 1, rf_pico_pio.pio_grid(133_000_000).freqs_hz])
def test_a_grid_that_is_no_divided_set_is_refused(bad):
    refused("grid must be a grids.Divided", pio_port, grid=bad)


@pytest.mark.parametrize("bad", [1, None, "GP2"])
def test_the_port_s_pins_are_pins(bad):
    PicoPioRig().wire(7_500_000)
    refused("trigger must be a machine.Pin", rf_pico_pio.PioCounterPort, bad, machine.Pin(3))


def test_make_refuses_a_bool_for_a_pin():
    PicoPioRig().wire(7_500_000)
    refused(r"trigger_pin must be an int in \[0, 47\], got True", rf_pico_pio.make,
            calibration_file=None, trigger_pin=True)  # fmt: skip


def test_pio_grid_states_its_top():
    refused(r"max_sys_hz must be an int in \[48000000, 200000000\]", rf_pico_pio.pio_grid, 10**30)


# rf_pico_si5351


def pwm_port(**kw):
    PicoSi5351Rig().wire(7_500_000)
    si = Si5351(machine.I2C(0))
    return rf_pico_si5351.PwmCounterPort(si, machine.Pin(2, machine.Pin.OUT), machine.Pin(3), **kw)


@pytest.mark.parametrize("bad", [True, 31, 10**30 + 1, -1])
def test_the_count_gpio_is_a_gpio_of_the_chip_not_a_bool(bad):
    # True & 1 is 1, and (10**30 + 1 >> 1) & 7 a slice: both were taken as a channel B.
    refused(r"count_gpio must be an int in \[1, 29\]", pwm_port, count_gpio=bad)


def test_an_even_count_pin_is_refused_by_the_name_make_has():
    PicoSi5351Rig().wire(7_500_000)
    refused("count_pin must be a PWM channel-B", rf_pico_si5351.make, calibration_file=None,
            count_pin=6)  # fmt: skip


@pytest.mark.parametrize("name", ["sda_pin", "scl_pin", "trigger_pin", "stop_pin"])
def test_the_pico_si5351_make_refuses_a_bool_pin(name):
    PicoSi5351Rig().wire(7_500_000)
    refused(name + r" must be an int in \[0, 47\]", rf_pico_si5351.make, calibration_file=None,
            **{name: True})  # fmt: skip


@pytest.mark.parametrize("bad", [True, 2, -1])
def test_the_i2c_bus_is_0_or_1(bad):
    PicoSi5351Rig().wire(7_500_000)
    refused(r"i2c_id must be an int in \[0, 1\]", rf_pico_si5351.make, calibration_file=None,
            i2c_id=bad)  # fmt: skip


# rf_pico_phase


def phase_port(**kw):
    PicoPhaseRig().wire(7_500_000)
    return rf_pico_phase.PhasePort(Si5351(machine.I2C(0)), machine.Pin(8), machine.Pin(9), **kw)


@pytest.mark.parametrize("bad", [True, -1, 180_001, 10**30, 1.5, None])
def test_the_phase_noise_is_a_whole_mdeg_up_to_half_a_turn(bad):
    refused(r"u_phase_mdeg must be an int in \[0, 180000\]", phase_port, u_phase_mdeg=bad)


def test_the_phase_port_s_state_machine_is_no_bool():
    refused(r"sm_id must be an int in \[0, 11\]", phase_port, sm_id=True)


def test_the_phase_port_s_clock_is_an_si5351():
    PicoPhaseRig().wire(7_500_000)
    refused(r"clock must have set_freq\(\)", rf_pico_phase.PhasePort, None, machine.Pin(8),
            machine.Pin(9))  # fmt: skip


# rf_esp32


def esp32_port(**kw):
    Esp32().wire(7_500_000)
    pins = [machine.Pin(n) for n in (25, 26, 34, 35)]
    return rf_esp32.PcntPort(Si5351(machine.I2C(0)), *pins, **kw)


@pytest.mark.parametrize("bad", [True, 8, -1])
def test_a_pcnt_unit_the_esp32_has_not_is_refused(bad):
    refused(r"^unit must be an int in \[0, 7\]", esp32_port, unit=bad)
    Esp32().wire(7_500_000)
    refused(r"^pcnt_unit must be an int in \[0, 7\]", rf_esp32.make, calibration_file=None,
            pcnt_unit=bad)  # fmt: skip


def test_the_esp32_make_refuses_a_bool_pin_and_bus():
    for name in ("sda_pin", "trigger_pin", "ledc_pin", "i2c_id"):
        Esp32().wire(7_500_000)
        refused(name + " must be an int in", rf_esp32.make, calibration_file=None, **{name: True})


@pytest.mark.parametrize("kw, words", [
    ({"width": 0}, r"width must be an int in \[1, 20\]"),
    ({"width": True}, r"width must be an int in \[1, 20\]"),
    ({"src_hz": 10**30}, r"src_hz must be an int in \[1000000, 80000000\]"),
    ({"min_hz": 0}, r"min_hz must be an int in \[1, 40000000\]"),
    ({"max_hz": 10**30}, r"max_hz must be an int in \[1000000, 40000000\]"),
])  # fmt: skip
def test_ledc_grid_states_its_ranges(kw, words):
    refused(words, rf_esp32.ledc_grid, **kw)


def test_ledc_has_one_output():
    Esp32().wire(7_500_000)
    clock = rf_esp32.LedcClock(machine.Pin(18))
    refused(r"output must be an int in \[0, 0\]", clock.set_near, 1, rf_esp32.ledc_grid(),
            20_000_000)  # fmt: skip


# rf_cp_pico


@pytest.fixture
def cp_world():
    CpPicoPio().wire(7_500_000)


@pytest.mark.parametrize("kw, words", [
    ({"last_k": 10**6}, r"last_k must be an int in \[2, 256\]"),  # was a list of 10**6 first
    ({"first_k": True}, r"first_k must be an int in \[1, 256\]"),
    ({"cycles": 3}, r"cycles must be an int in \[1, 2\]"),
    ({"cpu_clocks_hz": [10**30]}, r"cpu_clocks_hz must be an int in \[48000000, 200000000\]"),
    ({"cpu_clocks_hz": []}, "cpu_clocks_hz must be a list or tuple of at least 1"),
])  # fmt: skip
def test_clock_grid_states_its_ranges(cp_world, kw, words):
    args = {"cpu_clocks_hz": [125_000_000], "first_k": 2, **kw}
    refused(words, rf_cp_pico.clock_grid, **args)


@pytest.mark.parametrize("clock", ["pio", "pwm"])
def test_an_empty_list_of_cpu_clocks_is_refused_not_the_default(cp_world, clock):
    refused("cpu_clocks_hz must be a list or tuple of at least 1", rf_cp_pico.make,
            calibration_file=None, clock=clock, cpu_clocks_hz=[])  # fmt: skip


def test_clock_pin_0_is_refused_not_the_default(cp_world):
    refused("clock_pin must be a board pin", rf_cp_pico.make, calibration_file=None, clock_pin=0)


@pytest.mark.parametrize("name", ["trigger_pin", "stop_pin", "count_pin", "sda_pin"])
def test_the_circuitpython_pins_are_board_pins(cp_world, name):
    refused(name + r" must be a board pin \(board.GPn\), got 7", rf_cp_pico.make,
            calibration_file=None, **{name: 7})  # fmt: skip
    assert rf_cp_pico.make(calibration_file=None, **{name: getattr(board, "GP%d" % {
        "trigger_pin": 2, "stop_pin": 3, "count_pin": 7, "sda_pin": 4}[name])})  # fmt: skip


def test_the_locked_i2c_refuses_what_busio_cannot_send(cp_world):
    import busio

    bus = rf_cp_pico.LockedI2C(busio.I2C(board.GP5, board.GP4))
    refused(r"addr must be an int in \[8, 119\]", bus.writeto_mem, True, 3, b"\xff")
    refused(r"memaddr must be an int in \[0, 255\]", bus.writeto_mem, 0x60, 256, b"\xff")
    refused("buf must be bytes", bus.writeto_mem, 0x60, 3, 1)  # bytes(1) is b"\x00"
    refused(r"i2c must have try_lock\(\)", rf_cp_pico.LockedI2C, None)


# rf_pyboard


@pytest.fixture
def pyboard_world():
    PyboardRig().wire(7_500_000)


@pytest.mark.parametrize("bad, words", [
    ((), "sysclks_hz must be a list or tuple of at least 1"),  # was taken for None
    ([10**30], r"sysclks_hz must be an int in \[8000000, 168000000\]"),
    ([True], r"sysclks_hz must be an int in \[8000000, 168000000\]"),
    ([168_000_000] * 21, "sysclks_hz must hold at most 20 sysclks"),
])  # fmt: skip
def test_the_pyboard_s_sysclks_are_stated(pyboard_world, bad, words):
    refused(words, rf_pyboard.TimerPort, sysclks_hz=bad)


@pytest.mark.parametrize("bad", [True, 8, -1, 1.0])
def test_the_pyboard_s_latency_is_what_measure_latency_can_find(pyboard_world, bad):
    refused(r"latency must be an int in \[0, 7\]", rf_pyboard.TimerPort, latency=bad)


@pytest.mark.parametrize("name", ["trigger_pin", "stop_pin"])
@pytest.mark.parametrize("bad", ["Q9", None, 3.5, [1]])
def test_a_pin_the_pyboard_has_not_is_refused_by_the_name_the_caller_wrote(
    pyboard_world, name, bad
):
    # pyb.Pin's own "Pin('Q9') doesn't exist" named no parameter (a list: "unhashable").
    refused(r"^%s must be a pyboard pin" % name, rf_pyboard.TimerPort, **{name: bad})
    refused(r"^%s must be a pyboard pin" % name, rf_pyboard.make, calibration_file=None,
            **{name: bad})  # fmt: skip


def test_the_pyboard_s_pins_are_names_or_pin_objects(pyboard_world):
    import pyb  # the fake

    port = rf_pyboard.TimerPort(trigger_pin=pyb.Pin("X3"), stop_pin="X2")
    assert (port.trigger_pin.name(), port.stop_pin.name()) == ("X3", "X2")


def test_a_make_in_each_world_still_works():
    # The checks refuse nothing a board's make() passes as it is documented.
    for rig in (PicoPioRig(), PicoSi5351Rig(), PicoPhaseRig(), Esp32(), CpPicoPio(), PyboardRig()):
        rig.wire(7_500_000)
        assert rig.make() is not None
    assert world.shots == 0
