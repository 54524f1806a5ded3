# Two methods, one target: a counter's clock edges and two phases of a modulated beam.
#
# The bisection re-measures the echo's time with the counter at clocks it picks, halving the
# interval each time (Khan & Buttazzo, 2017). The Vernier rule reads the phases at two
# modulation frequencies and counts the whole half-wavelengths from their difference
# (Goncalves et al.). Both measure the same targets here: which is nearer, and at what cost?
#
# Needs the core modules pulse and vernier on the micro:bit, precompiled: make microbit-hex puts
# them in this program's .hex (pulse.mpy, vernier.mpy). As source (pulse.py, vernier.py) a V1
# has no room for both beside this program. Run it and read the table on the serial console.
import pulse
import vernier

F0_HZ = 50000000  # the counter's first clock: 50 MHz
SIGMA_UM = 10000  # the bisection stops when the interval is 1 cm wide
F_HZ = 1800000000  # the phases: at 1.8 GHz and 25 MHz higher
DF_HZ = 25000000
TARGETS_UM = [500000, 1234567, 3000000, 4500000, 5900000]


def by_pulses(target_um):
    # One bisection: each shot counts ticks at the clock the stepper asks for.
    stepper = pulse.Bisection(F0_HZ, SIGMA_UM)
    while not stepper.done:
        stepper.feed(pulse.count(target_um, stepper.freq_hz))
    return stepper.result


def by_phases(target_um):
    # The two phases the receiver would see, and the whole turns N they tell.
    p1 = vernier.phase(target_um, F_HZ)
    p2 = vernier.phase(target_um, F_HZ + DF_HZ)
    return vernier.resolve(p1, p2, F_HZ, DF_HZ)


print("Half a wavelength at 1.8 GHz:", 500 * vernier.SPEED_MM_S // F_HZ, "um")
print("Steps the bisection needs (eq. 32):", pulse.steps_needed(F0_HZ, SIGMA_UM))
print()
print("target (um)  pulses off by  shots  phases off by   N  status")
for target_um in TARGETS_UM:
    p = by_pulses(target_um)
    v = by_phases(target_um)
    off_p = p.distance_um - target_um
    off_v = v.distance_um - target_um
    row = "%11d  %10d um  %5d  %10d um  %2d  %s"
    print(row % (target_um, off_p, len(p.shots), off_v, v.n, v.status))
print()
print("The bisection stops within 1 cm; how near are the phases, and why?")
