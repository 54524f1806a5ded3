"""A fake Si5351 on a fake I2C bus: it keeps the registers written to it and decodes them back
into output frequencies by AN619, independently of the driver that wrote them."""

from fractions import Fraction


class FakeSi5351:
    def __init__(self, xtal_hz=25_000_000):
        self.xtal_hz = xtal_hz
        self.regs = bytearray(256)
        self.regs[3] = 0xFF  # outputs off at power-up

    def write(self, reg, data):
        self.regs[reg : reg + len(data)] = data

    def _ratio(self, base):
        # a + b/c from P1, P2, P3: (P1 + 512 + P2/P3) / 128.
        r = self.regs
        p3 = (r[base + 5] >> 4) << 16 | r[base] << 8 | r[base + 1]
        p1 = (r[base + 2] & 3) << 16 | r[base + 3] << 8 | r[base + 4]
        p2 = (r[base + 5] & 15) << 16 | r[base + 6] << 8 | r[base + 7]
        return (p1 + 512 + Fraction(p2, p3)) / 128

    def freq(self, output):
        # The exact output frequency, or None while the output is off.
        if self.regs[3] & (1 << output):
            return None
        pll = (self.regs[16 + output] >> 5) & 1
        vco = self.xtal_hz * self._ratio(26 + 8 * pll)
        ms = 42 + 8 * output
        r_div = 1 << ((self.regs[ms + 2] >> 4) & 7)
        return vco / (self._ratio(ms) * r_div)


def wire_phase_meter():
    # The Pico phase board's wiring in the fake world: an Si5351 at 0x60 whose CLK0 modulates
    # (the target's phase is taken at its frequency) and CLK0 - CLK1 is the IF.
    from world import world

    chip = FakeSi5351()
    world.i2c_devices = {0x60: chip}
    world.wiring = {
        "clock": lambda: int(chip.freq(0)),
        "if_hz": lambda: chip.freq(0) - chip.freq(1),
    }
    return chip
