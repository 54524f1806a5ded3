"""A fake `microcontroller` (CircuitPython 10, RP2040) for CPython: Pin objects and the CPU clock,
which can be set on the RP2040 to what set_sys_clock_khz accepts (common-hal Processor.c)."""

import rp2040_pll


class Pin:
    def __init__(self, number):
        self.number = number

    def __repr__(self):
        return "board.GP%d" % self.number


class _Processor:
    def __init__(self):
        self._hz = 125_000_000

    @property
    def frequency(self):
        return self._hz

    @frequency.setter
    def frequency(self, hz):
        if not rp2040_pll.sys_clock_khz_ok(hz // 1000):
            raise ValueError("Invalid frequency")
        self._hz = hz // 1000 * 1000


cpu = _Processor()
