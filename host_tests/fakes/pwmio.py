"""A fake `pwmio` (CircuitPython 10, RP2040) for CPython: PWMOut with CircuitPython's rp2
frequency arithmetic (research/board-peripherals.md 5.1): above F/65536 the divider is 1 and
TOP = F // f - 1, so the frequency is F / (TOP + 1), reported rounded down."""

from fractions import Fraction

import microcontroller
from world import world


class PWMOut:
    def __init__(self, pin, *, duty_cycle=0, frequency=500, variable_frequency=False):
        self.pin = pin
        world.claim_slice((pin.number >> 1) & 7, "pwmio")
        self.duty_cycle = duty_cycle
        self._variable = variable_frequency
        self._set(frequency)
        world.clock_sources[pin.number] = self.true_hz  # the square wave on that pin

    def _set(self, f):
        big = microcontroller.cpu.frequency
        if f == 0 or f > big // 2:
            raise ValueError("Invalid frequency")
        # The divider (in 1/16ths) and TOP stay as set: a later CPU clock change moves the clock.
        if f <= big // 65536:
            f16 = big // 4096
            self._div16 = min((f16 + f // 2) // f, 4095)
            self._periods = 65535
            self._reported = (f16 + self._div16 // 2) // self._div16
        else:
            self._div16 = 16
            self._periods = min(big // f - 1, 65534) + 1
            self._reported = big // self._periods

    @property
    def frequency(self):
        return self._reported

    @frequency.setter
    def frequency(self, f):
        if not self._variable:
            raise AttributeError("Cannot change frequency unless variable_frequency is True")
        self._set(f)

    def true_hz(self):
        # The exact frequency (a fake's window on the hardware), for the fake world's counter.
        return Fraction(16 * microcontroller.cpu.frequency, self._div16 * self._periods)

    def deinit(self):
        pass
