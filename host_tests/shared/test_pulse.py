# The counter model, eq. (32) and the bisection stepper: the behaviours every runtime must share.

from expect import drive, raises

from rangefinder import pulse, sim


def test_count_is_whole_periods_in_the_round_trip():
    # Sound at 343 m/s = 343 000 mm/s: 0.686 m there and back takes 4 ms, 4 periods of 1 kHz.
    assert pulse.count(686_000, 1000, 343_000) == 4
    assert pulse.count(685_999, 1000, 343_000) == 3


def test_default_speed_is_light_in_standard_air():
    assert pulse.count(1_498_557, 100_000_000) == 0  # just under c / (2 * 100 MHz)
    assert pulse.count(1_498_558, 100_000_000) == 1


def test_steps_needed_at_50_mhz_for_1_cm_is_9():
    assert pulse.steps_needed(50_000_000, 10_000) == 9  # the paper's Fig. 19


def test_steps_needed_at_100_mhz_for_10_cm_is_4():
    assert pulse.steps_needed(100_000_000, 100_000) == 4  # ceil(log2 15), section 4


def test_steps_needed_is_zero_when_one_shot_is_enough():
    assert pulse.steps_needed(100_000_000, 2_000_000) == 0


def test_bisection_at_50_mhz_reaches_1_cm_in_9_steps():
    r = drive(pulse.Bisection(50_000_000, 10_000), sim.Target(12_345_678))
    assert r.status == pulse.OK
    assert r.steps == 9
    assert len(r.shots) == 10
    assert r.lo_um <= 12_345_678 <= r.hi_um
    assert r.hi_um - r.lo_um <= 10_000


def test_bisection_first_shot_is_at_f0():
    b = pulse.Bisection(50_000_000, 10_000)
    assert b.freq_hz == 50_000_000
    assert not b.done
    assert b.result is None


def test_bisection_target_closer_than_one_period():
    # N0 = 0: the frequencies grow as the edge time nears 0, and the steps stay within eq. (32).
    r = drive(pulse.Bisection(50_000_000, 10_000), sim.Target(0))
    assert r.status == pulse.OK
    assert r.lo_um == 0
    assert r.hi_um <= 10_000
    assert r.steps <= 9


def test_bisection_distance_is_the_middle_of_the_bounds():
    r = drive(pulse.Bisection(100_000_000, 100_000), sim.Target(20_000_000))
    assert r.lo_um <= r.distance_um <= r.hi_um
    assert abs(2 * r.distance_um - r.lo_um - r.hi_um) <= 2


def test_bisection_with_actual_frequency_uses_it():
    # A clock 1 kHz off: the interval is computed from the frequency really produced.
    target = sim.Target(12_345_678)
    b = pulse.Bisection(50_000_000, 10_000)
    while not b.done:
        actual = b.freq_hz + 1000
        b.feed(target.count(actual), actual)
    assert b.result.shots[0][0] == 50_001_000
    assert b.result.lo_um <= 12_345_678 <= b.result.hi_um


def test_contradicting_counts_end_inconsistent_with_what_is_known():
    b = pulse.Bisection(50_000_000, 10_000)
    b.feed(4)  # 4/50 MHz <= T < 5/50 MHz
    f = b.freq_hz
    b.feed(20)  # impossible at a frequency near 50 MHz
    r = b.result
    assert b.done
    assert r.status == pulse.INCONSISTENT
    assert r.shots == [(50_000_000, 4), (f, 20)]
    assert r.lo_um == 4 * 500 * pulse.SPEED_MM_S // 50_000_000
    assert r.hi_um == -(-5 * 500 * pulse.SPEED_MM_S // 50_000_000)


def test_intervals_that_only_touch_do_not_intersect():
    # [4/50 MHz, 5/50 MHz) and [6/60 MHz, 7/60 MHz) meet at 100 ns: no time lies in both.
    b = pulse.Bisection(50_000_000, 10_000)
    b.feed(4)
    b.feed(6, 60_000_000)
    assert b.result.status == pulse.INCONSISTENT


def test_feeding_a_finished_stepper_is_an_error():
    b = pulse.Bisection(100_000_000, 2_000_000)
    b.feed(3)
    assert b.done
    raises(ValueError, "done", b.feed, 3)


def test_negative_count_is_an_error():
    raises(ValueError, "count", pulse.Bisection(50_000_000, 10_000).feed, -1)


def test_bad_f0_sigma_speed_are_errors():
    raises(ValueError, "f0_hz", pulse.Bisection, 0, 10_000)
    raises(ValueError, "f0_hz", pulse.Bisection, -5, 10_000)
    raises(ValueError, "sigma_um", pulse.Bisection, 50_000_000, 0)
    raises(ValueError, "speed_mm_s", pulse.Bisection, 50_000_000, 10_000, 0)
    raises(ValueError, "f0_hz", pulse.steps_needed, 0, 1)
    raises(ValueError, "actual_hz", pulse.Bisection(50_000_000, 10_000).feed, 3, 0)


def test_result_repr_shows_method_status_bounds_and_shots():
    r = drive(pulse.Bisection(50_000_000, 10_000), sim.Target(12_345_678))
    text = repr(r)
    assert text.startswith("<bisection ok: ")
    assert "%d, %d" % (r.lo_um, r.hi_um) in text
    assert "10 shots" in text


def test_a_result_before_any_shot_is_an_error():
    raises(ValueError, "no shots", pulse.Result, pulse.Bisection(50_000_000, 10_000))
