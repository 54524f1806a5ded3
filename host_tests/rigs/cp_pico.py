"""rf_cp_pico in the waveform world, one rig per clock: the PIO square wave (rp2pio, the default),
pwmio, and an Si5351 on busio.I2C.

The wiring, re-typed from the board file's table: TRIGGER GP2, STOP GP3, COUNT GP7 (countio on
PWM slice 3, channel B), the clock on GP6 (PIO), GP8 (pwmio) or the Si5351's CLK0 (I2C 0x60 on
GP4/GP5); a gated front end, both 74LVC74A flip-flops on CLK's falling edge, COUNT = (CLK AND
START) AND NOT STOP (no gate of its own makes the window). Each clock with its duty: the PIO
wave's exact half, pwmio's CC of TOP + 1 (world.clock_duties), the Si5351's anywhere in 45-55 %.
The CPU clock the board must leave is the chip's boot clock, CircuitPython's default (125 MHz
on the RP2040, 150 MHz on the RP2350), read from the fake microcontroller.
"""

import microcontroller
import rf_cp_pico
from si5351_chip import FakeSi5351

from rigs import FAULTS, Rig, Si5351Rig, world

HOME_HZ = {"RP2040": 125_000_000, "RP2350": 150_000_000}  # CircuitPython's clk_sys at power-up

# countio's count is extended past its 16-bit counter by CircuitPython (a wrap interrupt) into a
# 32-bit mp_int_t, which no distance fills within the rig's timeout: "overflow" does not apply
# here (a shot read too late to tell is: test_board_circuitpython.py). "i2c_gone" only where
# there is I2C.
NO_I2C = tuple(f for f in FAULTS if f not in ("overflow", "i2c_gone"))


class CpPicoPio(Rig):
    name = "cp_pico_pio"
    clock = "pio"
    clock_gpio = 6
    f0_hz = 31_250_000
    calibration_um = 5_000_000  # beyond c / (2 f_max) of every clock here (4.5 m for the PIO's)
    sigma_um = 100_000  # make()'s default: the PIO and PWM sets reach it at 9 targets in 10
    faults = NO_I2C
    mcu = "RP2040"  # the Pico's chip ("RP2350": a Pico 2)

    @property
    def home_hz(self):
        return HOME_HZ[self.mcu]

    def wire(self, distance_um, seed=1):
        world.reset(distance_um, chip=self.mcu, seed=seed)
        microcontroller.cpu.power_on(self.mcu)
        world.front = "gated"
        world.gate_edge = "falling"
        world.wiring = {"trigger": 2, "stop": 3, "count": 7, "clock": self._clock_hz,
                        "duty": self._duty}  # fmt: skip

    def _clock_hz(self):
        # The square wave on the clock pin, None if nothing drives it.
        source = world.clock_sources.get(self.clock_gpio)
        return None if source is None else source()

    def _duty(self):
        # Its duty (the PIO wave's: exactly half).
        duty = world.clock_duties.get(self.clock_gpio)
        return None if duty is None else duty()

    def make(self):
        return rf_cp_pico.make(calibration_file=None, clock=self.clock)

    def refuse_clock(self, rf):
        # The fakes of rp2pio and pwmio refuse every frequency while the fault is set.
        world.fault = "clock_refused"

        def undo():
            world.fault = None

        return undo

    def unsafe(self, rf):
        problems = super().unsafe(rf)
        if microcontroller.cpu.hz() != self.home_hz:
            problems.append("CPU clock %d Hz, not home" % microcontroller.cpu.hz())
        for bus in world.buses:
            if bus._locked:
                problems.append("busio.I2C locked")
        return problems


class CpPicoPwm(CpPicoPio):
    name = "cp_pico_pwm"
    clock = "pwm"
    clock_gpio = 8
    f0_hz = 33_000_000  # F/4 at 132 MHz: pwmio's TOP + 1 >= 4


class CpPicoSi5351(Si5351Rig, CpPicoPio):
    name = "cp_pico_si5351"
    clock = "si5351"
    f0_hz = 50_000_000
    sigma_um = 10_000  # every whole Hz
    faults = tuple(f for f in FAULTS if f != "overflow")
    chip = None

    def wire(self, distance_um, seed=1):
        CpPicoPio.wire(self, distance_um, seed)
        self.chip = FakeSi5351()
        world.i2c_devices = {0x60: self.chip}

    def _clock_hz(self):
        return self.chip.freq(0)

    def _duty(self):
        return self.chip.duty(0)
