# Raspberry Pi Pico (CircuitPython 9/10): pulsed time of flight. A PIO state machine (rp2pio)
# makes the counting clock, and countio counts its edges through the window on a PWM B pin.
#
# WIRING
# Pico   pin  signal           to
# GP6     9   CLOCK   (out)    the PIO square wave: the 74LVC74A's clock and one 74LVC08A input
# GP2     4   TRIGGER (out)    D of the 74LVC74A; its Q fires the emitter and sets the window
#                              latch, so the window opens on a clock edge (synchronous start)
# GP3     5   STOP    (in)     the window latch's reset side: high once the echo has closed it
# GP7    10   COUNT   (in)     CLOCK AND WINDOW (74LVC08A): countio on PWM slice 3, channel B
# 3V3    36, GND 38            both boards
#
# Logic at 3.3 V rated for the clock: 74LVC74A flip-flop (CP to Q 3.6 ns, fmax 250 MHz, typical
# at 3.3 V: Philips 74LVC74A product specification, 1998) and 74LVC08A AND gate (2.6 ns typical
# at 3.3 V: Philips 74LVC08A product specification, 1997). The 74HC parts are rated far lower at
# 3.3 V. Their delays are delays in time: rf.calibrate(...) takes them off.
#
# The clock is the state machine's frequency / 2 with a whole divider k in 2..8 (a fractional
# divider dithers the edges), read back from rp2pio: F/(2k) for a CPU clock F. The board also sets
# F itself (microcontroller.cpu.frequency, settable on the RP2040) to any whole-kHz PLL setting of
# 48..133 MHz, so the set holds many clocks, and the bisection searches all of it at every step;
# pass cpu_clocks_hz=(125_000_000,) to keep the CPU clock as it is (F/(2k) alone: a coarse set
# whose clock edges all fall on F/2's). make(clock="pwm") makes the clock with pwmio on GP8
# instead (PWM slice 4: slice 3 is countio's; F/k for k in 3..8, read back from .frequency);
# make(clock="si5351") takes it from an Si5351 (CLK0 in place of GP6; SDA GP4, SCL GP5 on
# busio.I2C): every exact whole Hz.
# Install: circup install adafruit_pioasm, and copy lib/rangefinder to CIRCUITPY/lib.
#
# >>> import rf_cp_pico
# >>> rf = rf_cp_pico.make()
# >>> rf.measure(31_250_000, 100_000)

import board
import countio
import digitalio
import microcontroller

from rangefinder import device, grids

# Each clock's modules are imported where that clock is made: only what make(clock=...) needs.
SQUARE = """
    set pins, 1
    set pins, 0
"""  # the PIO clock: a square wave, 2 cycles a period


def clock_grid(cpu_clocks_hz, first_k, last_k=8, cycles=1, min_hz=1_000_000):
    # Whole-Hz clocks F / (cycles k), k in first_k..last_k, for each CPU clock F; setting(f)
    # gives (F, cycles k). The B pin must see less than half the CPU clock: k >= 2 for the PIO
    # square wave (2 cycles a period), k >= 3 for the PWM.
    return grids.Divided(cpu_clocks_hz, [cycles * k for k in range(first_k, last_k + 1)],
                         min_hz=min_hz)  # fmt: skip


def pll_clocks_hz():
    # The CPU clocks set_sys_clock_khz makes, 48 MHz (USB) to 133 MHz (the RP2040's rating).
    return grids.rp2040_sys_hz(48_000_000, 133_000_000)


def set_cpu(grid, freq_hz):
    # The CPU clock for grid clock freq_hz; returns the divider to use.
    cpu, div = grid.setting(freq_hz)
    if microcontroller.cpu.frequency != cpu:
        microcontroller.cpu.frequency = cpu
    return div


class WindowCounter:
    # countio counting the gated clock through the window; the subclasses make the clock.
    def __init__(self, trigger_pin, stop_pin, count_pin):
        self.home_hz = microcontroller.cpu.frequency  # put back after each measurement (idle)
        self.max_count = 1 << 30
        self.counter = countio.Counter(count_pin, edge=countio.Edge.RISE)
        self.trigger = digitalio.DigitalInOut(trigger_pin)
        self.trigger.switch_to_output(value=False)
        self.stop = digitalio.DigitalInOut(stop_pin)
        self.stop.switch_to_input(pull=digitalio.Pull.DOWN)

    def idle(self):
        # The measurement is over: the CPU clock as it was.
        if microcontroller.cpu.frequency != self.home_hz:
            microcontroller.cpu.frequency = self.home_hz

    def fire(self):
        self.trigger.value = False
        self.counter.reset()
        self.trigger.value = True

    def poll(self):
        if not self.stop.value:
            return None  # the window is still open
        self.trigger.value = False
        return self.counter.count


class CountioPort(WindowCounter):
    # The clock from a PIO square wave.
    def __init__(self, clock_pin, trigger_pin, stop_pin, count_pin, cpu_clocks=None):
        WindowCounter.__init__(self, trigger_pin, stop_pin, count_pin)
        import adafruit_pioasm
        import rp2pio

        self.grid = clock_grid(cpu_clocks or pll_clocks_hz(), 2, cycles=2)
        self.sm = rp2pio.StateMachine(adafruit_pioasm.assemble(SQUARE), 2 * self.grid.freqs_hz[0],
                                      first_set_pin=clock_pin)  # fmt: skip

    def set_clock(self, freq_hz):
        f = grids.nearest(self.grid, freq_hz, "a whole divider")
        set_cpu(self.grid, f)
        self.sm.frequency = 2 * f  # set after the CPU clock: its divider comes from it
        return self.sm.frequency // 2  # read back: what the divider really makes


class LockedI2C:
    # busio.I2C with the MicroPython call the Si5351 driver makes: writeto_mem. The lock is
    # CircuitPython's; taking it is bounded.
    def __init__(self, i2c):
        self.i2c = i2c

    def writeto_mem(self, addr, memaddr, buf):
        for _ in range(1000):
            if self.i2c.try_lock():
                break
        else:
            raise OSError("the I2C bus stayed locked")
        try:
            self.i2c.writeto(addr, bytes([memaddr]) + bytes(buf))
        finally:
            self.i2c.unlock()


class Si5351Port(WindowCounter):
    # The clock from an Si5351's CLK0: every exact whole-Hz frequency.
    def __init__(self, clock, trigger_pin, stop_pin, count_pin):
        WindowCounter.__init__(self, trigger_pin, stop_pin, count_pin)
        from rangefinder.si5351 import Grid

        self.clock = clock
        self.grid = Grid(min_hz=1_000_000, max_hz=60_000_000)

    def set_clock(self, freq_hz):
        return self.clock.set_near(0, self.grid, freq_hz)


class PwmPort(WindowCounter):
    # The clock from pwmio: F/k with a whole divider 1 and TOP = k - 1.
    def __init__(self, clock_pin, trigger_pin, stop_pin, count_pin, cpu_clocks=None):
        WindowCounter.__init__(self, trigger_pin, stop_pin, count_pin)
        import pwmio

        self.grid = clock_grid(cpu_clocks or pll_clocks_hz(), 3)
        self.pwm = pwmio.PWMOut(clock_pin, duty_cycle=32768, frequency=self.grid.freqs_hz[0],
                                variable_frequency=True)  # fmt: skip

    def set_clock(self, freq_hz):
        f = grids.nearest(self.grid, freq_hz, "a whole divider")
        set_cpu(self.grid, f)
        self.pwm.frequency = f  # set after the CPU clock: TOP comes from it
        return self.pwm.frequency  # read back: what the PWM really makes


def make(calibration_file="/rf_cal.json", clock="pio", cpu_clocks_hz=None, trigger_pin=board.GP2,
         stop_pin=board.GP3, count_pin=board.GP7, clock_pin=None, sda_pin=board.GP4,
         scl_pin=board.GP5):  # fmt: skip
    # clock_pin: the PIO clock's pin (GP6) or the PWM clock's (GP8: slice 4, off countio's 3).
    pins = (trigger_pin, stop_pin, count_pin)
    if clock == "pio":
        port = CountioPort(clock_pin or board.GP6, *pins, cpu_clocks=cpu_clocks_hz)
    elif clock == "pwm":
        port = PwmPort(clock_pin or board.GP8, *pins, cpu_clocks=cpu_clocks_hz)
    elif clock == "si5351":
        import busio

        from rangefinder.si5351 import Si5351

        i2c = LockedI2C(busio.I2C(scl_pin, sda_pin, frequency=400_000))
        port = Si5351Port(Si5351(i2c), *pins)
    else:
        raise ValueError("clock must be 'pio', 'pwm' or 'si5351', got %r" % (clock,))
    return device.Rangefinder(port, calibration_file=calibration_file)
