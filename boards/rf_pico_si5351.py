# Raspberry Pi Pico (MicroPython): pulsed time of flight with an Si5351 (I2C) as the counting
# clock, counted by a PWM slice on its B pin (DIVMODE: rising edges), through machine.mem32.
#
# WIRING
# Pico   pin  signal           to
# GP4     6   SDA              Si5351 SDA (the breakout has the pull-ups)
# GP5     7   SCL              Si5351 SCL
# GP2     4   TRIGGER (out)    D of a 74LVC74A clocked by CLK0; its Q fires the emitter and sets
#                              the window latch, so the window opens on a clock edge
# GP3     5   STOP    (in)     the window latch's reset side: high once the echo has closed it
# GP7    10   COUNT   (in)     CLK0 AND WINDOW (74LVC08A): PWM slice 3, channel B
# 3V3    36, GND 38            both boards
#
# Logic at 3.3 V rated for the clock: 74LVC74A flip-flop (CP to Q 3.6 ns, fmax 250 MHz, typical
# at 3.3 V: Philips 74LVC74A product specification, 1998) and 74LVC08A AND gate (2.6 ns typical
# at 3.3 V: Philips 74LVC08A product specification, 1997). The 74HC parts are rated far lower at
# 3.3 V. Their delays are delays in time: rf.calibrate(...) takes them off.
#
# The B pin must see less than half the system clock (62.5 MHz at 125 MHz): the grid stops at
# 60 MHz. The counter is 16 bits; the slice's wrap flag (INTR) marks a count that went past, which
# is reported as an overflow, never as a smaller distance.
#
# >>> import rf_pico_si5351
# >>> rf = rf_pico_si5351.make()
# >>> rf.measure(50_000_000, 10_000)

import sys

from machine import I2C, Pin, mem32

from rangefinder import device
from rangefinder.si5351 import Grid, Si5351

# The PWM block of each chip: its base, and the raw wrap flags INTR (one bit per slice; write 1
# to clear) after the slices' registers (RP2040-DS 4.5.3; RP2350-DS 12.5.3, table 1131).
PWM_MAPS = {"RP2040": (0x40050000, 0xA4), "RP2350": (0x400A8000, 0xF4)}


def pwm_map():
    # (PWM base, INTR address) of the chip this runs on; another chip is refused: its
    # registers at these addresses are something else (the RP2350's system PLL at 0x40050000).
    name = getattr(sys.implementation, "_machine", "")
    for chip, (base, intr) in PWM_MAPS.items():
        if chip in name:
            return base, base + intr
    raise ValueError("unknown chip %r: this board file knows the RP2040 and the RP2350" % name)


class PwmCounterPort:
    def __init__(self, clock, trigger, stop, count_gpio=7):
        if not count_gpio & 1:
            raise ValueError("count_gpio must be a PWM channel-B (odd) GPIO, got %r" % count_gpio)
        self.clock = clock
        self.trigger = trigger
        self.stop = stop
        self.grid = Grid(min_hz=1_000_000, max_hz=60_000_000)
        self.max_count = 1 << 16
        base, self.intr = pwm_map()
        self.slice = (count_gpio >> 1) & 7
        self.base = base + 0x14 * self.slice
        mem32[self.base] = 0  # CSR: off while it is set up
        mem32[self.base + 0x04] = 1 << 4  # DIV = 1.0: every edge
        mem32[self.base + 0x10] = 0xFFFF  # TOP
        Pin(count_gpio, Pin.ALT, alt=Pin.ALT_PWM)
        mem32[self.base] = (2 << 4) | 1  # DIVMODE 2 (rising edges of B) | EN

    def set_clock(self, freq_hz):
        return self.clock.set_near(0, self.grid, freq_hz)  # exact: whole Hz only

    def fire(self):
        self.trigger.value(0)
        mem32[self.base + 0x08] = 0  # CTR
        mem32[self.intr] = 1 << self.slice
        self.trigger.value(1)

    def poll(self):
        if not self.stop.value():
            return None  # the window is still open
        n = mem32[self.base + 0x08] & 0xFFFF
        wrapped = mem32[self.intr] & (1 << self.slice)
        self.trigger.value(0)
        return self.max_count if wrapped else n


def make(calibration_file="rf_cal.json", sda_pin=4, scl_pin=5, i2c_id=0, trigger_pin=2,
         stop_pin=3, count_pin=7):  # fmt: skip
    i2c = I2C(i2c_id, scl=Pin(scl_pin), sda=Pin(sda_pin), freq=400_000)
    trigger = Pin(trigger_pin, Pin.OUT, value=0)
    port = PwmCounterPort(Si5351(i2c), trigger, Pin(stop_pin, Pin.IN, Pin.PULL_DOWN), count_pin)
    return device.Rangefinder(port, calibration_file=calibration_file)
