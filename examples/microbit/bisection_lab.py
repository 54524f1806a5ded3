# Bisection lab: how a counter and a few clock frequencies find a distance.
#
# A light pulse goes to a target and back. A counter counts clock ticks until the echo comes:
# the count alone says the distance only to within one tick (3 m at 50 MHz). Measuring again at
# well-chosen clock frequencies halves that interval each time (Khan & Buttazzo, 2017).
#
# Needs the core module pulse on the micro:bit: make microbit-hex puts it in this program's .hex
# (precompiled, as pulse.mpy), or copy pulse.py on. Run it and read the table on the serial
# console.
import pulse

F0_HZ = 50000000  # the first clock: 50 MHz
SIGMA_UM = 10000  # stop when the interval is 1 cm wide
TARGETS_UM = [500000, 1234567, 5000000, 12345678, 20000000]


def measure(target_um):
    # One bisection: each shot counts ticks at the frequency the stepper asks for.
    stepper = pulse.Bisection(F0_HZ, SIGMA_UM)
    while not stepper.done:
        ticks = pulse.count(target_um, stepper.freq_hz)
        stepper.feed(ticks)
    return stepper.result


def show_shots(result):
    print("shot  clock (Hz)  ticks")
    number = 1
    for freq_hz, ticks in result.shots:
        print("%4d  %10d  %5d" % (number, freq_hz, ticks))
        number = number + 1


print("Steps the paper predicts (eq. 32):", pulse.steps_needed(F0_HZ, SIGMA_UM))
print()
print("target (mm)  measured (mm)  error (um)  width (um)  steps")
for target_um in TARGETS_UM:
    r = measure(target_um)
    error_um = r.distance_um - target_um
    print(
        "%11d  %13d  %10d  %10d  %5d"
        % (target_um // 1000, r.distance_um // 1000, error_um, r.width_um, r.steps)
    )
print()
print("The shots for the target at 1.234567 m:")
show_shots(measure(1234567))
