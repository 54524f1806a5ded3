# Vernier lab: two phases tell a distance that one phase cannot.
#
# A light beam modulated at f comes back shifted in phase: the phase gives the distance only
# within one modulation half-wavelength (8 cm at 1.8 GHz). A second frequency f + df shifts a
# little more; the difference of the two phases counts the whole half-wavelengths N, like the
# Vernier scale of a calliper (Goncalves et al.). Noise in the phases can make N wrong.
#
# Needs the core module vernier on the micro:bit: make microbit-hex puts it in this program's
# .hex (precompiled, as vernier.mpy), or copy vernier.py on. Run it and read the table on the
# serial console.
import vernier

F_HZ = 1800000000  # 1.8 GHz
DF_HZ = 25000000  # the second frequency is 25 MHz higher
TARGETS_UM = [1000000, 1234567, 3000000, 4500000, 5900000]


def half_wavelength_um(freq_hz):
    # eq. (4): one turn of phase is c / (2 f)
    return 500 * vernier.SPEED_MM_S // freq_hz


def measure(target_um, noise_mdeg):
    # The two phases the receiver would see, with an error of noise_mdeg added to the first.
    p1 = (vernier.phase(target_um, F_HZ) + noise_mdeg) % vernier.TURN
    p2 = vernier.phase(target_um, F_HZ + DF_HZ)
    return vernier.resolve(p1, p2, F_HZ, DF_HZ, u_phase_mdeg=300)


print("One turn of phase at f:", half_wavelength_um(F_HZ), "um")
print("The two phases work up to:", half_wavelength_um(DF_HZ), "um")
print()
print("target (um)  phase 1 (mdeg)  phase 2 (mdeg)  N   distance (um)  status")
for target_um in TARGETS_UM:
    r = measure(target_um, 0)
    p1 = vernier.phase(target_um, F_HZ)
    p2 = vernier.phase(target_um, F_HZ + DF_HZ)
    print("%11d  %14d  %14d  %2d  %13d  %s" % (target_um, p1, p2, r.n, r.distance_um, r.status))
print()
print("A phase error at 1.234567 m: what happens to N?")
print("error (mdeg)  N   distance (um)  status")
for noise_mdeg in [0, 1000, 3000, 5000, 7000, 9000]:
    r = measure(1234567, noise_mdeg)
    print("%12d  %2d  %13d  %s" % (noise_mdeg, r.n, r.distance_um, r.status))
