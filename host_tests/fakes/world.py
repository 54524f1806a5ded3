"""What the fake peripherals are wired to: one simulated target, and the faults to inject.

The fakes (machine, rp2, ...) answer from here, so a board file under test sees a target exactly
as its real peripherals would.
"""

import math
import sys
from fractions import Fraction

from rangefinder import sim


class World:
    def __init__(self):
        self.reset()

    def reset(self, distance_um=7_500_000, chip="RP2040", **target_kw):
        self.target = sim.Target(distance_um, **target_kw)
        # The chip the firmware says it runs on (sys.implementation._machine, as MicroPython's).
        sys.implementation._machine = "Raspberry Pi Pico with %s" % chip
        self.chip = chip
        # Delays of the board around the counter, in ps, off until a test switches them on
        # (real_effects): each is a delay in time, the same at every clock.
        self.delays_ps = {}
        self.echo = True  # False: the stop edge never comes
        self.stop_stuck_high = False  # the receiver output stuck high
        self.i2c_devices = {}  # address -> fake device, for busio/machine.I2C
        self.wiring = {}  # "trigger", "stop": pin ids; "clock": a function giving the clock (Hz)
        self.fired = False
        self.counted = 0
        self.slices = {}  # RP2040 PWM slice -> who holds it
        self.clock_sources = {}  # GPIO -> a function giving the square wave it carries (Hz)
        # The RP2040's GPIO input synchroniser: a PIO input is seen this many system clocks late
        # (RP2040/RP2350 datasheets, PIO INPUT_SYNC_BYPASS: 2 flip-flops unless bypassed).
        self.sync_clocks = 2

    def real_effects(self):
        # The departures from the counter model a real board has, from the parts' datasheets.
        self.delays_ps = {
            "flip-flop": 3600,  # 74LVC74A CP to Q at 3.3 V, typical (Philips, 1998)
            "cable": 5000,  # 1 m of RG-58 coax at a velocity factor of 0.66
            "driver": 2000,  # an emitter driver and a comparator, say
        }

    def claim_slice(self, n, who):
        if n in self.slices:
            raise ValueError("All timers for this pin are in use")  # CircuitPython's words
        self.slices[n] = who

    def fire(self):
        # TRIGGER rose: the window opens on the clock edge (a flip-flop clocked by the clock
        # makes the start synchronous) and closes at the echo; the gated counter sees
        # floor(T * f_clock) rising edges (the model). No echo: it counts on, past any counter.
        self.fired = True
        clock_hz = self.wiring["clock"]()
        if clock_hz is None:
            self.counted = 0  # no clock running: nothing to count
        elif self.echo:
            self.counted = self.count_at(clock_hz)
        else:
            self.counted = 1 << 40

    def count_at(self, clock_hz, late_cycles=0):
        # floor(T * f + late_cycles) for an int or rational clock: the clock edges counted before
        # the stop edge is seen, late_cycles of that clock after it comes (a synchroniser).
        t = self.target
        stop = t.stop_time() + sum(self.delays_ps.values()) * t.speed_mm_s
        units = Fraction(stop * clock_hz, 1_000_000_000_000 * t.speed_mm_s)
        return max(0, math.floor(units + late_cycles))

    def stop_level(self):
        if self.stop_stuck_high:
            return 1
        return 1 if self.fired and self.echo else 0


world = World()
