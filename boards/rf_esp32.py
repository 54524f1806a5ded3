# ESP32 (MicroPython 1.26+): pulsed time of flight counted by the pulse counter (esp32.PCNT), its
# control pin as the gate, clocked by an Si5351 (I2C) that the bisection retunes exactly.
#
# WIRING
# ESP32    signal            to
# GPIO21   SDA               Si5351 SDA (the breakout has the pull-ups)
# GPIO22   SCL               Si5351 SCL
# GPIO25   TRIGGER (out)     D of a 74LVC74A clocked by CLK0; its Q fires the emitter and sets the
#                            window latch, so the window opens on a clock edge (synchronous start)
# GPIO26   STOP    (in)      the window latch's reset side: high once the echo has closed it
# GPIO34   CLOCK   (in)      Si5351 CLK0: the edges counted (PCNT samples at 80 MHz: f <= 40 MHz)
# GPIO35   WINDOW  (in)      the window latch's Q: PCNT counts only while it is high
# 3V3, GND                   both boards
#
# Logic at 3.3 V rated for the clock: 74LVC74A flip-flop (CP to Q 3.6 ns, fmax 250 MHz, typical
# at 3.3 V: Philips 74LVC74A product specification, 1998) and 74LVC08A AND gate (2.6 ns typical
# at 3.3 V: Philips 74LVC08A product specification, 1997). The 74HC parts are rated far lower at
# 3.3 V. Their delays are delays in time: rf.calibrate(...) takes them off.
#
# The PCNT is 16-bit (it resets at 32767): its IRQ_MAX flags a count that went past, which is
# reported as an overflow, never as a smaller distance.
#
# Without an Si5351, make(clock="ledc") takes the clock from machine.PWM (LEDC) on GPIO18 (wire
# it to GPIO34 and the 74LVC74A's clock). With a whole divider (a fractional one dithers the edges)
# LEDC makes only 80 MHz / 2**r: 6 frequencies between 1 and 40 MHz, a coarse grid.
#
# >>> import rf_esp32
# >>> rf = rf_esp32.make()
# >>> rf.measure(30_000_000, 10_000)

import esp32
from machine import I2C, PWM, Pin

from rangefinder import device, grids
from rangefinder.si5351 import Grid, Si5351

_MAX = 32767


def ledc_grid(src_hz=80_000_000, width=20, min_hz=1_000_000, max_hz=40_000_000):
    # The whole-Hz frequencies LEDC makes exactly with a whole divider: src * 256 / (div * 2**r),
    # div a multiple of 256, for the r MicroPython 1.26+ picks (min(floor(log2(src / f)), 16)).
    freqs = []
    for r in range(1, 17):
        for k in range(1, 1024):
            div = 256 * k  # a whole divider: no fractional dithering
            num = 256 * src_hz
            if num % (div << r):
                continue
            f = num // (div << r)
            if min_hz <= f <= max_hz and min(len(bin(round(src_hz / f))) - 3, 16) == r:
                freqs.append(f)
    return grids.Table(freqs)


class LedcClock:
    # machine.PWM as the counting clock, with the Si5351 driver's set_near; it reports the
    # frequency LEDC really makes, read back from the PWM.
    def __init__(self, pin):
        self.pwm = PWM(pin, freq=1_000_000, duty_u16=32768)

    def set_near(self, output, grid, freq_hz):
        self.pwm.freq(grids.nearest(grid, freq_hz, "LEDC"))
        return self.pwm.freq()


class PcntPort:
    def __init__(self, clock, trigger, stop, clock_pin, window_pin, unit=0, grid=None):
        self.clock = clock  # an Si5351 (output 0 is the counting clock) or a LedcClock
        self.trigger = trigger
        self.stop = stop
        self.grid = grid or Grid(min_hz=1_000_000, max_hz=40_000_000)
        self.max_count = _MAX + 1
        self._over = False
        self.pcnt = esp32.PCNT(unit, channel=0, pin=clock_pin, rising=esp32.PCNT.INCREMENT,
                               falling=esp32.PCNT.IGNORE, mode_pin=window_pin,
                               mode_low=esp32.PCNT.HOLD, mode_high=esp32.PCNT.NORMAL,
                               min=-32768, max=_MAX, filter=0)  # fmt: skip
        self.pcnt.irq(self._overflow, trigger=esp32.PCNT.IRQ_MAX)
        self.pcnt.start()

    def _overflow(self, pcnt):
        self._over = True

    def set_clock(self, freq_hz):
        return self.clock.set_near(0, self.grid, freq_hz)  # exact: whole Hz only

    def fire(self):
        self.trigger.value(0)
        self.pcnt.value(0)
        self._over = False
        self.trigger.value(1)

    def poll(self):
        if not self.stop.value():
            return None  # the window is still open
        n = self.pcnt.value()
        self.trigger.value(0)
        return self.max_count if self._over else n


def make(calibration_file="rf_cal.json", clock="si5351", sda_pin=21, scl_pin=22, i2c_id=0,
         trigger_pin=25, stop_pin=26, clock_pin=34, window_pin=35, ledc_pin=18,
         pcnt_unit=0):  # fmt: skip
    if clock == "si5351":
        i2c = I2C(i2c_id, scl=Pin(scl_pin), sda=Pin(sda_pin), freq=400_000)
        source, grid = Si5351(i2c), None
    elif clock == "ledc":
        source, grid = LedcClock(Pin(ledc_pin)), ledc_grid()
    else:
        raise ValueError("clock must be 'si5351' or 'ledc', got %r" % (clock,))
    port = PcntPort(source, Pin(trigger_pin, Pin.OUT, value=0), Pin(stop_pin, Pin.IN),
                    Pin(clock_pin, Pin.IN), Pin(window_pin, Pin.IN), unit=pcnt_unit,
                    grid=grid)  # fmt: skip
    return device.Rangefinder(port, calibration_file=calibration_file)
