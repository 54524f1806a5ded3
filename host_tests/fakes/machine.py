"""A fake `machine` (MicroPython 1.29) for CPython: the real signatures, and the real frequency
arithmetic of the rp2 port (research/board-peripherals.md 1.1-1.2). Pins and I2C are wired to the
fake world: the STOP input rises after a shot is fired (unless the world loses the echo), and
I2C devices are the world's.

Only what the board files use is here; anything else raises AttributeError, like a misspelling.
"""

from fractions import Fraction

import rp2040_pll
from world import world

_state = {"freq_hz": 125_000_000}


def _sys_clock_khz_ok(khz):
    return rp2040_pll.sys_clock_khz_ok(khz)


def freq(hz=None, peri_hz=None, /):
    if hz is None:
        return _state["freq_hz"]
    if peri_hz is not None and peri_hz not in (48_000_000, hz):
        raise ValueError("peripheral freq must be 48_000_000 or the same as cpu freq")
    khz = hz // 1000  # MicroPython drops anything below 1 kHz
    if not _sys_clock_khz_ok(khz):
        raise ValueError("cannot change frequency")
    _state["freq_hz"] = khz * 1000
    return None


class Pin:
    IN = 0
    OUT = 1
    OPEN_DRAIN = 2
    ALT = 3
    PULL_UP = 1
    PULL_DOWN = 2
    IRQ_RISING = 8
    IRQ_FALLING = 4
    ALT_PWM = 4

    def __init__(self, id, mode=-1, pull=-1, *, value=None, drive=None, alt=None):
        if not isinstance(id, int) or not 0 <= id <= 47:
            raise ValueError("invalid pin")
        self.id = id
        self.mode = mode
        self.pull = pull
        self._value = 0 if value is None else value

    def value(self, x=None, /):
        if x is None:
            if self.id == world.wiring.get("stop"):
                return world.stop_level()
            return self._value
        self._value = 1 if x else 0
        if self.id == world.wiring.get("trigger") and self._value:
            world.fire()
        return None

    def __repr__(self):
        return "Pin(GPIO%d)" % self.id


class I2C:
    def __init__(self, id, *, scl=None, sda=None, freq=400_000, timeout=50_000):
        self.id = id
        self.freq = freq

    def scan(self):
        return sorted(world.i2c_devices)

    def writeto_mem(self, addr, memaddr, buf, *, addrsize=8):
        device = world.i2c_devices.get(addr)
        if device is None:
            raise OSError(5)  # EIO: nobody acknowledged the address
        device.write(memaddr, bytes(buf))


class _Mem32:
    # The rp2 PWM slice registers (CSR, DIV, CTR, CC, TOP; stride 0x14) and INTR that the board
    # files touch through machine.mem32, at the address map of the chip the world runs on
    # (RP2040-DS 4.5.3; RP2350-DS 12.5.3). CTR counts the clock's rising edges on the B pin while
    # the window is open (DIVMODE 2), 16 bits. Any other address is a fault: on an RP2350,
    # 0x40050000 is not the PWM block.
    MAPS = {"RP2040": (0x40050000, 8, 0xA4), "RP2350": (0x400A8000, 12, 0xF4)}

    def __init__(self):
        self.regs = {}

    def _map(self):
        return self.MAPS[world.chip]

    def _slot(self, addr):
        base, slices, intr = self._map()
        if base <= addr < base + slices * 0x14:
            return (addr - base) // 0x14, (addr - base) % 0x14
        if addr == base + intr:  # raw wrap flags
            return None, "INTR"
        raise ValueError("fake mem32: 0x%08x is not a PWM register on the %s" % (addr, world.chip))

    def __setitem__(self, addr, value):
        _, reg = self._slot(addr)
        if reg == "INTR":
            self.cleared = True  # write 1 to clear (the flag is recomputed from the count)
            return
        self.regs[addr] = value & 0xFFFFFFFF
        if reg == 0x08:
            world.counted = 0  # CTR written: the count starts again

    def __getitem__(self, addr):
        s, reg = self._slot(addr)
        if reg == "INTR":
            return sum(1 << n for n in range(self._map()[1]) if self._edges(n) > self._top(n))
        if reg == 0x08:
            return self._edges(s) % (self._top(s) + 1) if self._counting(s) else 0
        return self.regs.get(addr, 0)

    def _reg(self, n, offset, default):
        return self.regs.get(self._map()[0] + 0x14 * n + offset, default)

    def _wired(self, n):
        # The slice whose channel B the counted signal enters (world.wiring["count"], a GPIO).
        gpio = world.wiring.get("count")
        return gpio is not None and gpio & 1 and (gpio >> 1) & 7 == n

    def _edges(self, n):
        # Rising edges counted: those of the window on the slice wired to it, divided by DIV.
        if not (self._counting(n) and self._wired(n)):
            return 0
        div16 = self._reg(n, 0x04, 0x10) or 4096
        return world.counted * 16 // div16

    def _top(self, n):
        return self._reg(n, 0x10, 0xFFFF)

    def _counting(self, n):
        csr = self._reg(n, 0x00, 0)
        return csr & 1 and (csr >> 4) & 3 == 2


mem32 = _Mem32()


_PORT = {"name": "rp2"}  # which port's arithmetic PWM follows: "rp2" or "esp32"


class PWM:
    # machine.PWM(dest, *, freq, duty_u16, duty_ns, invert) with the frequency arithmetic of the
    # port (research/board-peripherals.md 1.2 for rp2, 2.1 for ESP32 LEDC, v1.26+).
    def __init__(self, dest, *, freq=None, duty_u16=None, duty_ns=None, invert=False):
        self.dest = dest
        self._true = None
        self._duty = duty_u16 or 0
        if freq is not None:
            self.freq(freq)

    def freq(self, value=None, /):
        if value is None:
            return 0 if self._true is None else int(self._true + Fraction(1, 2))
        self._true = (_ledc if _PORT["name"] == "esp32" else _rp2_pwm)(value)
        return None

    def true_hz(self):
        # The exact frequency (a fake's window on the hardware), for the fake world's counter.
        return self._true

    def duty_u16(self, value=None, /):
        if value is None:
            return self._duty
        self._duty = value
        return None

    def deinit(self):
        self._true = None


def _rp2_pwm(f):
    big = _state["freq_hz"]
    n = (big + f // 2) // f
    if n < 65534:
        return Fraction(big, n)
    div16 = -(-16 * big // (65534 * f))
    if div16 >= 4096:
        raise ValueError("freq too small")
    top = (16 * big + div16 * f // 2) // (div16 * f) - 1
    return Fraction(16 * big, div16 * (top + 1))


def _ledc(f, src=80_000_000, width=20):
    if not 1 <= f <= min(40_000_000, src // 2):
        raise ValueError("frequency must be from 1Hz to 40MHz")
    r = min(len(bin((2 * src + f) // (2 * f))) - 3, width)  # floor(log2(round(src / f)))
    r = min(r, 16)
    if r >= width:
        r -= 1
    div = (2 * 256 * src + f * 2**r) // (2 * f * 2**r)  # C's round(): halves away from 0
    if not 256 <= div <= 0x3FFFF:
        raise ValueError("cannot make frequency %d" % f)
    return Fraction(256 * src, div * 2**r)
