# Grids: what near() offers, and the RP2040 PLL's real settings.

from expect import drive, raises

from rangefinder import pulse, sim
from rangefinder.pulsed import grids


def test_continuous_offers_the_neighbouring_whole_hertz():
    assert grids.Continuous().near(1000) == [999, 1000, 1001]
    assert grids.Continuous().near(1) == [1, 2]


def test_continuous_stops_at_its_ends():
    g = grids.Continuous(min_hz=100, max_hz=200)
    assert g.near(200) == [199, 200]
    assert g.near(5000) == [200]
    assert g.near(3) == [100]


def test_continuous_bad_range_is_an_error():
    raises(ValueError, "min_hz", grids.Continuous, 0)
    raises(ValueError, "max_hz", grids.Continuous, 10, 5)


def test_table_offers_neighbours_on_each_side_ascending():
    g = grids.Table([50, 10, 40, 20, 30], span=1)
    assert g.near(25) == [20, 30]
    assert g.near(30) == [20, 30]
    assert g.near(1) == [10]
    assert g.near(99) == [50]


def test_pll_frequencies_are_real_settings_in_whole_khz():
    g = grids.rp2040_pll()
    for f in g.freqs_hz:
        assert f % 1000 == 0
        assert 18_000_000 <= f <= 200_000_000
    assert 125_000_000 in g.freqs_hz  # the RP2040 default: 1500 MHz / (6 * 2)
    assert 133_000_000 in g.freqs_hz  # 1596 MHz / (6 * 2)
    # 199.9 MHz = 12 MHz * FBDIV / (PD1 * PD2) needs 120 | 1999 * PD1 * PD2: no divider does.
    assert 199_900_000 not in g.freqs_hz


def test_pll_with_a_divider_counts_at_a_fraction_of_the_clock():
    g = grids.rp2040_pll(divider=2)
    assert 62_500_000 in g.freqs_hz
    raises(ValueError, "divider", grids.rp2040_pll, 0)


def test_bisection_on_the_pll_grid_asks_only_for_its_frequencies():
    g = grids.rp2040_pll()
    r = drive(grids.Bisection(50_000_000, 10_000, grid=g), sim.Target(12_345_678))
    for f, _ in r.shots:
        assert f in g.freqs_hz
    assert r.lo_um <= 12_345_678 <= r.hi_um


def test_bisection_on_a_too_coarse_grid_reports_how_close_it_got():
    g = grids.Table([50_000_000, 60_000_000])
    r = drive(grids.Bisection(50_000_000, 10_000, grid=g), sim.Target(12_345_678))
    assert r.status == pulse.COARSE
    assert r.width_um > 10_000  # sigma
    assert r.lo_um <= 12_345_678 <= r.hi_um


def test_grids_refuse_what_no_clock_makes():
    raises(ValueError, "freq_hz", grids.Continuous().near, 0)
    raises(ValueError, "freq_hz", grids.Table([10, 20]).near, -1)
    raises(ValueError, "ints", grids.Table, [1.5, 2])
    raises(ValueError, "divider", grids.rp2040_pll, 1.5)


def interval(d_um, shots):
    # The exact interval of some shots at a target, as the stepper keeps it.
    b = grids.Bisection(shots[0], 1, grid=grids.Table(shots))
    t = sim.Target(d_um)
    for f in shots:
        b.freq_hz = f
        b.feed(t.count(f))
    return b.iv


def test_table_split_takes_the_edge_nearest_the_middle_of_any_frequency_and_count():
    # 12 m: at 50 MHz the count is 4, T in [80, 100) ns, middle 90 ns. Of the set, 100 MHz has
    # its 9th edge at 90 ns exactly; the aim (5/90 ns = 55.6 MHz) is far from every frequency.
    g = grids.Table([30_000_000, 41_000_000, 50_000_000, 100_000_000])
    iv = interval(12_000_000, [50_000_000])
    assert g.split(iv, 55_555_556) == [100_000_000]
    assert g.near(55_555_556) == g.freqs_hz  # near() offers all four, ascending


def test_split_offers_nothing_where_no_edge_of_the_set_is_inside():
    g = grids.Table([50_000_000, 100_000_000])
    iv = interval(12_000_000, [50_000_000, 100_000_000])
    assert g.split(iv, 50_000_000) == []


def test_a_near_target_counts_zero_everywhere_and_stops_coarse_at_c_over_2_f_max():
    g = grids.Table([40_000_000, 50_000_000, 100_000_000])
    r = drive(grids.Bisection(50_000_000, 10_000, grid=g), sim.Target(1_000_000))
    assert r.status == pulse.COARSE
    assert [n for _, n in r.shots] == [0, 0]
    assert r.hi_um == -(-500 * pulse.SPEED_MM_S // 100_000_000)  # c / (2 f_max): 1.5 m


def test_continuous_with_a_top_splits_with_any_count_below_it():
    g = grids.Continuous(max_hz=150_000_000)
    iv = interval(12_000_000, [50_000_000])
    offered = g.split(iv, 55_555_556)
    assert offered and all(f <= 150_000_000 for f in offered)
    assert g.looked_at > 1  # more counts than the paper's N0 + 1
    assert grids.Continuous().split(iv, 55_555_556) == [55_555_555, 55_555_556, 55_555_557]


def test_divided_says_how_to_make_each_clock():
    g = grids.Divided([84_000_000, 100_000_000], [1, 2, 3])
    assert g.freqs_hz == [28_000_000, 42_000_000, 50_000_000, 84_000_000, 100_000_000]
    assert g.setting(28_000_000) == (84_000_000, 3)
    assert g.setting(50_000_000) == (100_000_000, 2)
    raises(ValueError, "not a clock", g.setting, 12_345)
    raises(ValueError, "dividers", grids.Divided, [84_000_000], [])
    raises(ValueError, "min_hz", grids.Divided, [84_000_000], [1], 90_000_000)


def test_the_pll_behind_state_machine_dividers_makes_the_slow_clocks():
    g = grids.rp2040_pll(divider=2, min_hz=6_000_000, max_hz=100_000_000, sm_dividers=4,
                         sys_min_hz=48_000_000)  # fmt: skip
    assert g.setting(62_500_000) == (125_000_000, 2)
    # 15.625 MHz: 31.25 MHz of system clock is below 48 MHz; 62.5 MHz (1500 MHz / 24) is not.
    assert g.setting(15_625_000) == (62_500_000, 4)
    assert min(g.freqs_hz) >= 6_000_000


class NearOnly:
    # A grid of someone else's, with near() and nothing more.
    def __init__(self, freqs_hz):
        self.table = grids.Table(freqs_hz)

    def near(self, freq_hz):
        return self.table.near(freq_hz)


def test_a_grid_with_near_alone_still_works_and_keeps_true_bounds():
    freqs = [30_000_000, 41_000_000, 50_000_000, 100_000_000]
    r = drive(grids.Bisection(50_000_000, 10_000, grid=NearOnly(freqs)), sim.Target(12_000_000))
    assert r.lo_um <= 12_000_000 <= r.hi_um
    assert all(f in freqs for f, _ in r.shots)
    whole = drive(grids.Bisection(50_000_000, 10_000, grid=grids.Table(freqs)),
                  sim.Target(12_000_000))  # fmt: skip
    assert whole.width_um <= r.width_um


class Offers:
    # A grid whose near() offers the same frequencies, in the same order, whatever it is asked.
    def __init__(self, freqs_hz):
        self.freqs_hz = freqs_hz

    def near(self, freq_hz):
        return list(self.freqs_hz)


def test_the_bisection_starts_at_the_grid_frequency_nearest_f0_the_first_of_two():
    assert grids.Bisection(50, 10_000, grid=Offers([30, 49, 51, 60])).freq_hz == 49
    assert grids.Bisection(50, 10_000, grid=Offers([0, 200])).freq_hz == 200  # 0 passed over


def test_a_grid_with_nothing_near_f0_is_an_error_naming_it():
    raises(ValueError, "grid near f0_hz", grids.Bisection, 50, 10_000, grid=Offers([]))
    raises(ValueError, "grid near f0_hz", grids.Bisection, 50, 10_000, grid=Offers([-5, 0]))


def test_with_no_grid_it_is_the_bisection_on_every_whole_hz_shot_for_shot():
    for d in (0, 1, 1_234_567, 46_415_888):
        a = drive(grids.Bisection(50_000_000, 10_000), sim.Target(d))
        b = drive(pulse.Bisection(50_000_000, 10_000), sim.Target(d))
        assert (a.shots, a.lo_um, a.hi_um, a.status) == (b.shots, b.lo_um, b.hi_um, b.status)


# The grid protocol (grids.py): near(freq_hz) and top_hz, split where the grid searches its
# whole set, freqs_hz where it lists it.


def every_grid():
    # One of each grid class of the library, as the boards build them.
    from rangefinder.device import si5351

    return [grids.Continuous(), grids.Continuous(min_hz=1_000_000, max_hz=150_000_000),
            grids.Table([30_000_000, 41_000_000, 50_000_000, 100_000_000]),
            grids.Divided([84_000_000, 100_000_000], [1, 2, 3]), grids.rp2040_pll(divider=2),
            si5351.Grid(min_hz=1_000_000, max_hz=50_000_000)]  # fmt: skip


def test_every_grid_offers_near_ascending_and_its_top_hz():
    for g in every_grid():
        near = g.near(40_000_000)
        assert near and near == sorted(near), g
        assert all(isinstance(f, int) and f > 0 for f in near), g
        assert g.top_hz is None or isinstance(g.top_hz, int), g
        assert grids.top_hz(g) == g.top_hz


def test_top_hz_is_the_highest_frequency_a_grid_makes_or_none_for_no_limit():
    for g in every_grid():
        if g.top_hz is None:
            assert g.near(10**9)[-1] > 10**9  # every whole Hz: nothing caps it
        else:
            assert g.near(2 * g.top_hz)[-1] == g.top_hz
    assert grids.Continuous(max_hz=150_000_000).top_hz == 150_000_000
    assert grids.top_hz(None) is None  # no grid: every whole Hz


def test_every_grid_with_a_top_searches_its_whole_set_with_split():
    iv = interval(12_000_000, [50_000_000])
    for g in every_grid():
        offered = g.split(iv, 55_555_556)
        assert offered == sorted(offered), g
        if g.top_hz is not None:
            assert all(f <= g.top_hz for f in offered), g


def test_finite_grids_list_their_set_ascending_the_top_last():
    for g in every_grid():
        if isinstance(g, grids.Table):  # Table, and Divided (rp2040_pll) with it
            assert g.freqs_hz == sorted(set(g.freqs_hz))
            assert g.top_hz == g.freqs_hz[-1]


def test_a_grid_of_one_s_own_needs_near_alone():
    # An absent top_hz is the last of freqs_hz where the grid lists them, else None.
    assert grids.top_hz(NearOnly([30, 60])) is None
    assert grids.top_hz(Offers([30, 49, 51, 60])) == 60


class UpTo(NearOnly):
    # A grid as 0.1.0 let one write it: near() and max_hz, no top_hz.
    max_hz = 60


def test_a_grid_of_0_1_0_with_max_hz_tops_there():
    assert grids.top_hz(UpTo([30, 60])) == 60


def test_the_frequency_planner_reads_a_grid_through_the_protocol():
    from rangefinder.uncertainty import gum

    freqs = [1_800_000_000 - 2_500_000 * i for i in range(40)][::-1]
    by_protocol = gum.plan_frequencies(5_000_000, 20_000, grids.Table(freqs), u_phase_deg=2.5)
    by_list = gum.plan_frequencies(5_000_000, 20_000, Offers(freqs), u_phase_deg=2.5)
    assert by_list.freqs_hz == by_protocol.freqs_hz


def test_the_bisection_s_offers_hook_is_what_a_grid_on_it_offers():
    # pulse.Bisection asks offers(iv, freq_hz) where it is set: grids.Bisection sets the grid's.
    assert pulse.Bisection(50_000_000, 10_000).offers is None
    g = grids.Table([30_000_000, 33_000_000, 40_000_000, 47_000_000, 50_000_000, 64_000_000])
    by_hand = pulse.Bisection(50_000_000, 100_000)
    by_hand.offers = g.split
    a = drive(by_hand, sim.Target(12_345_678))
    b = drive(grids.Bisection(50_000_000, 100_000, grid=g), sim.Target(12_345_678))
    assert a.shots == b.shots


class NotCallable:
    near = 5


def test_what_is_not_a_grid_is_an_error_naming_grid_not_an_attribute_error():
    from rangefinder.pulsed import jitter

    for bad in (5, "x", [50_000_000], NotCallable()):
        raises(ValueError, "grid must have near", grids.nearest, bad, 50_000_000)
        raises(ValueError, "grid must have near", grids.top_hz, bad)
        raises(ValueError, "grid must have near", grids.Bisection, 50_000_000, 10_000, grid=bad)
        raises(ValueError, "grid must have near", jitter.edge_near, 80_000_000, 50_000_000, bad,
               100_000)  # fmt: skip
        raises(ValueError, "grid must have near", sim.PulsePort, sim.Target(3_000_000), grid=bad)
    raises(ValueError, "grid must have near", grids.nearest, None, 50_000_000)


def test_a_grid_whose_top_is_not_a_frequency_is_an_error_naming_it():
    g = NearOnly([30, 60])
    g.top_hz = 1.5
    raises(ValueError, "grid.top_hz", grids.top_hz, g)
    raises(ValueError, "freq_hz", grids.nearest, grids.Table([30, 60]), 0)
