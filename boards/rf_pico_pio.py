# Raspberry Pi Pico / Pico 2 (MicroPython): pulsed time of flight counted by one PIO state
# machine, clocked from the system PLL.
#
# WIRING
# Pico   pin  signal          to
# GP2     4   TRIGGER (out)   the emitter's driver input: high fires the pulse
# GP3     5   STOP    (in)    the receiver's comparator output: rises at the echo
# GND     3   GND             both boards' ground
#
# One PIO program raises TRIGGER and counts in the same state machine, so the count starts on
# the clock edge that fires the pulse, as the paper's model assumes (Khan & Buttazzo, eq. 3).
# It takes 2 state machine clocks per count, so the counting clock is f_sys / (2k), with f_sys
# a whole-kHz PLL setting of machine.freq() (48..200 MHz: USB and flash keep working) and k the
# state machine's whole clock divider, 1..4 (a fractional divider dithers). That set holds 896
# clocks of 6..100 MHz (rangefinder.grids.rp2040_pll); the bisection searches all of it at every
# step. Every shot ends: after `timeout_counts` counts without a stop edge the program pushes
# 0xFFFFFFFF, which is reported as no echo.
#
# >>> import rf_pico_pio
# >>> rf = rf_pico_pio.make()
# >>> rf.measure(62_500_000, 10_000)
#
# The PIO inputs pass through a 2-flip-flop synchroniser: a fixed delay that rf.calibrate(...)
# at a known distance takes off, with the cable and driver delays.

import machine
import rp2
from machine import Pin

from rangefinder import device, grids

try:  # for type checkers only: rp2.asm_pio binds the PIO DSL's names while it assembles
    from typing import TYPE_CHECKING
except ImportError:
    TYPE_CHECKING = False
if TYPE_CHECKING:
    from rp2.asm_pio import *

_NO_STOP = 0xFFFFFFFF


@rp2.asm_pio(set_init=rp2.PIO.OUT_LOW)
def tof_count():
    pull(block)  # the CPU arms a shot with the timeout, in counts
    mov(x, osr)
    set(pins, 1)[1]  # TRIGGER high; the first STOP sample is 2 clocks later
    label("loop")
    jmp(pin, "stop")  # 1 clock: STOP high ends the count
    jmp(x_dec, "loop")  # 1 clock: X counts down; at 0 it falls through (X wraps: no echo)
    label("stop")
    mov(isr, x)
    push(block)
    set(pins, 0)


def pio_grid(min_hz=6_000_000, max_hz=100_000_000, sm_dividers=4):
    # Counting clocks f_sys / (2k); setting(f) gives (f_sys, 2k).
    return grids.rp2040_pll(divider=2, min_hz=min_hz, max_hz=max_hz, sm_dividers=sm_dividers,
                            sys_min_hz=48_000_000, sys_max_hz=200_000_000)  # fmt: skip


class PioCounterPort:
    def __init__(self, trigger, stop, sm_id=0, timeout_counts=1_000_000, grid=None):
        self.timeout_counts = timeout_counts
        self.max_count = timeout_counts + 1
        self.grid = grid or pio_grid()  # a grids.Divided: it says how to make each clock
        self.trigger, self.stop = trigger, stop
        self.sm_divider = 1
        self.sm = rp2.StateMachine(sm_id, tof_count, set_base=trigger, jmp_pin=stop)

    def set_clock(self, freq_hz):
        near = self.grid.near(freq_hz)
        if not near:
            raise ValueError("no PLL setting near %d Hz" % freq_hz)
        sys_hz, cycles = self.grid.setting(min(near, key=lambda f: abs(f - freq_hz)))
        machine.freq(sys_hz)
        self.sm_divider = cycles // 2
        # What the PLL and the divider really make, never what was asked.
        return machine.freq() // cycles

    def fire(self):
        # A fresh state machine each shot: one the device layer gave up on (its timeout_ms
        # shorter than the program's own) leaves no count behind to be read as a later one. Its
        # clock divider is computed from the system clock now (a whole divider: exact).
        self.sm.active(0)
        k = self.sm_divider
        self.sm.init(tof_count, freq=-1 if k == 1 else machine.freq() // k,
                     set_base=self.trigger, jmp_pin=self.stop)  # fmt: skip
        self.sm.active(1)
        self.sm.put(self.timeout_counts)

    def poll(self):
        if not self.sm.rx_fifo():
            return None
        x = self.sm.get()
        return device.NO_ECHO if x == _NO_STOP else self.timeout_counts - x


def make(trigger_pin=2, stop_pin=3, calibration_file="rf_cal.json"):
    trigger = Pin(trigger_pin, Pin.OUT, value=0)
    stop = Pin(stop_pin, Pin.IN, Pin.PULL_DOWN)
    return device.Rangefinder(PioCounterPort(trigger, stop), calibration_file=calibration_file)
