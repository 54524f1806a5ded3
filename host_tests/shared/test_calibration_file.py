# The calibration file: a versioned record, checked whole before it is believed, that power cuts
# never roll back beyond the save under way. A file system that loses power after its k-th byte
# or rename is cut at every k of a save, and at every pair of cuts in two saves in a row.

from expect import raises

from rangefinder import device, pulse, sim
from rangefinder.device import calstore
from rangefinder.device.calibration import Calibration, from_record

HERE = __file__.rsplit("/", 1)[0] if "/" in __file__ else "."
BUILD = HERE + "/../../build/"


class PowerCut(Exception):
    pass


class FakeFiles:
    # Files as calstore writes them: every byte written is one step, a rename or a remove one
    # step; after `budget` steps the power goes (what is written so far stays, as on flash).
    def __init__(self, files=None):
        self.files = dict(files or {})
        self.budget = None
        self.steps = 0

    def _spend(self, n):
        # How many of n steps run before the power goes (all of them with no budget).
        self.steps += n
        if self.budget is None or self.budget >= n:
            self.budget = None if self.budget is None else self.budget - n
            return n
        done, self.budget = self.budget, 0
        return done

    def open(self, path, mode="r"):
        if mode == "r":
            if path not in self.files:
                raise OSError(2, "no such file")
            return _Reader(self.files[path])
        if mode != "w":
            raise ValueError("mode %r" % mode)
        self.files[path] = ""  # opened for writing: truncated
        return _Writer(self, path)

    def rename(self, old, new):
        if self._spend(1) == 0:
            raise PowerCut()
        if old not in self.files or new in self.files:  # FAT refuses to rename onto a file
            raise OSError(2, "no such file")
        self.files[new] = self.files.pop(old)

    def remove(self, path):
        if self._spend(1) == 0:
            raise PowerCut()
        if path not in self.files:
            raise OSError(2, "no such file")
        del self.files[path]


class _Reader:
    def __init__(self, text):
        self.text = text

    def read(self, n=-1):
        return self.text if n < 0 else self.text[:n]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class _Writer(_Reader):
    def __init__(self, fs, path):
        self.fs, self.path = fs, path

    def write(self, text):
        done = self.fs._spend(len(text))
        self.fs.files[self.path] += text[:done]
        if done < len(text):
            raise PowerCut()


def generation(k):
    # Calibration number k: each field differs from the others'.
    return Calibration((900 * k, 1100 * k, 1000 * k, 60), 10 * k, "uniform",
                       {1_800_000_000: k}, k)  # fmt: skip


def cut_save(files, calibration, budget):
    # A save that loses power after `budget` steps; True if it got through.
    files.budget = budget
    try:
        calstore.save("cal.json", calibration, files)
        through = True
    except PowerCut:
        through = False
    files.budget = None
    return through


def loaded(files):
    state, calibration, why = calstore.load("cal.json", files)
    assert state == calstore.GOOD, (state, why, files.files)
    return calibration


def board(files):
    return device.Rangefinder(sim.PulsePort(sim.Target(5_000_000)), calibration_file="cal.json",
                              files=files)  # fmt: skip


def test_a_cut_at_every_byte_and_rename_leaves_the_old_or_the_new_calibration():
    old, new = generation(1), generation(2)
    k = 0
    while True:
        files = FakeFiles()
        calstore.save("cal.json", old, files)
        through = cut_save(files, new, k)
        assert loaded(files) in (old, new), k
        rf = board(files)
        assert not rf.uncalibrated and rf.calibration in (old, new), k
        if through:
            break
        k += 1
    assert k > len(str(new.record()))  # every byte of the record was a cut point


def test_two_cuts_in_a_row_never_lose_more_than_the_save_under_way():
    # Every pair of cut points: one in a save, one in the next save after the reboot. What the
    # second boot loads is what the first loaded, or the second save's: never an older one.
    g1, g2, g3 = generation(1), generation(2), generation(3)
    pairs = rollbacks = 0
    i = 0
    while True:
        files = FakeFiles()
        calstore.save("cal.json", g1, files)
        first_through = cut_save(files, g2, i)
        first = loaded(files)
        assert first in (g1, g2), i
        j = 0
        while True:
            again = FakeFiles(files.files)
            second_through = cut_save(again, g3, j)
            pairs += 1
            rollbacks += loaded(again) not in (first, g3)
            if second_through:
                break
            j += 1
        if first_through:
            break
        i += 1
    assert rollbacks == 0, "%d of %d pairs rolled back" % (rollbacks, pairs)
    print("two cuts: %d pairs, %d rolled back" % (pairs, rollbacks))
    assert pairs > 100 * 100


def test_the_last_save_wins_once_it_is_through():
    files = FakeFiles()
    calstore.save("cal.json", generation(1), files)
    calstore.save("cal.json", generation(2), files)
    assert calstore.load("cal.json", files) == (calstore.GOOD, generation(2), None)
    assert loaded(FakeFiles({"cal.json": files.files["cal.json.bak"]})) == generation(1)


def test_the_file_is_a_versioned_record():
    files = FakeFiles()
    calstore.save("cal.json", generation(1), files)
    text = files.files["cal.json"]
    assert '"version": 1' in text and '"format": "rangefinder-calibration"' in text
    assert from_record(generation(1).record()) == generation(1)


def test_a_record_of_a_newer_version_is_not_believed():
    record = generation(1).record()
    record["version"] = 2
    raises(ValueError, "version 2", from_record, record)


def test_the_unversioned_file_of_0_1_0_still_loads():
    text = '{"pulse": [900, 1100, 1000, 60], "jitter": [120, "gauss"], "phase:1800000000": 7}'
    assert loaded(FakeFiles({"cal.json": text})) == Calibration(
        (900, 1100, 1000, 60), 120, "gauss", {1_800_000_000: 7}
    )


def test_a_file_that_is_not_whole_falls_back_to_the_backup():
    good = FakeFiles()
    calstore.save("cal.json", generation(1), good)
    backup = good.files["cal.json"]
    for text in ('{"pulse": [1, 2]}', '{"pulse": "near"}', '{"pulse": {"lo": 1}}',
                 '{"pulse": [NaN, 1, 1, 1]}', '{"pulse": [1, 3, 2, Infinity]}',
                 '{"pulse": [true, 3, 2, 1]}', '{"pulse": [3, 1, 2, 1]}', '[1, 2]', '"x"',
                 '{"colour": "red"}', '{"version": 1}', '{"pulse": [1, 3, 2, 1]',
                 '{"jitter": [-5, "uniform"]}', '{"jitter": [5, "cauchy"]}',
                 '{"phase:0x10": 5}', '{"phase:100": 360000}', " " * 5000):  # fmt: skip
        files = FakeFiles({"cal.json": text, "cal.json.bak": backup})
        state, calibration, why = calstore.load("cal.json", files)
        assert (state, calibration) == (calstore.GOOD, generation(1)), text
        assert why.startswith("cal.json: "), why


def test_bytes_that_are_not_utf8_fall_back_to_the_backup():
    path = BUILD + "test_calibration_utf8.json"
    calstore.save(path, generation(1))
    calstore.save(path, generation(2))
    with open(path, "wb") as f:
        f.write(b'{"pulse": [\xff\xfe, 1, 1, 1]}')
    state, calibration, why = calstore.load(path)
    assert (state, calibration) == (calstore.GOOD, generation(1)) and path in why


def test_with_no_file_whole_the_board_is_uncalibrated_and_says_why():
    files = FakeFiles({"cal.json": '{"pulse": [29', "cal.json.bak": '{"pulse": [1, 2]}'})
    rf = board(files)
    assert rf.uncalibrated and rf.calibration is None
    assert "cal.json: not whole" in rf.calibration_why
    assert "cal.json.bak: not whole" in rf.calibration_why
    assert rf.measure(50_000_000, 10_000).status == device.STATUS_UNCALIBRATED
    raises(ValueError, "cal.json.bak: not whole", rf.measure, 50_000_000, 10_000,
           raise_uncalibrated=True)  # fmt: skip


def test_a_lost_calibration_is_a_status_until_calibrate_runs_again():
    files = FakeFiles({"cal.json": '{"pulse": [29'})  # cut short, and no backup
    rf = board(files)
    rf.calibrate(5_000_000, 50_000_000, average=1)
    assert not rf.uncalibrated and rf.calibration_why is None
    assert rf.measure(50_000_000, 10_000).status == pulse.OK
    assert loaded(files) == rf.calibration


def test_a_fresh_board_without_a_file_measures_uncalibrated_as_ever():
    rf = board(FakeFiles())
    assert not rf.uncalibrated and rf.calibration == Calibration()
    assert rf.measure(50_000_000, 10_000).status == pulse.OK


def test_nan_and_inf_can_never_be_stored():
    nan, inf = float("nan"), float("inf")
    raises(ValueError, "lo_um", Calibration, (nan, 1, 1, 1))
    raises(ValueError, "u_um", Calibration, (0, 1, 1, inf))
    raises(ValueError, "jitter_ps", Calibration, None, inf)
    raises(ValueError, "offset_mdeg", Calibration, None, 0, "uniform", {100: nan})
    raises(ValueError, "calibration", calstore.save, "cal.json", {"pulse": [nan, 1, 1, 1]},
           FakeFiles())  # fmt: skip


def test_a_calibration_is_a_value_replace_builds_a_new_one():
    a = generation(1)
    b = a.replace(jitter_ps=0)
    assert a == generation(1) and b.jitter_ps == 0 and b.delay_um == a.delay_um
    raises(ValueError, "field", a.replace, colour="red")


def test_a_calibration_checks_its_fields():
    raises(ValueError, "delay_um", Calibration, (1, 2, 3))
    raises(ValueError, "mid_um", Calibration, (1, 2, 3, 0))
    raises(ValueError, "hi_um", Calibration, (5, 2, 3, 0))
    raises(ValueError, "u_um", Calibration, (1, 3, 2, -1))
    raises(ValueError, "jitter_ps", Calibration, None, True)
    raises(ValueError, "jitter", Calibration, None, 0, "cauchy")
    raises(ValueError, "freq_hz", Calibration, None, 0, "uniform", {0: 5})
    raises(ValueError, "at most 64", Calibration, None, 0, "uniform", [(f, 0) for f in
                                                                        range(1, 66)])  # fmt: skip
    raises(ValueError, "latency_counts", Calibration, None, 0, "uniform", (), 256)


def test_a_missing_phase_frequency_is_an_error_once_others_are_calibrated():
    cal = Calibration(phase_mdeg={100: 5})
    assert cal.phase_offset_mdeg(100) == 5 and Calibration().phase_offset_mdeg(100) is None
    raises(ValueError, "no phase calibration at 200 Hz", cal.phase_offset_mdeg, 200)


def test_the_file_and_its_file_system_are_checked():
    port = sim.PulsePort(sim.Target(5_000_000))
    raises(ValueError, "calibration_file", device.Rangefinder, port, calibration_file=5)
    raises(ValueError, "calibration_file", device.Rangefinder, port, calibration_file="")
    raises(ValueError, "files", device.Rangefinder, port, calibration_file="c.json", files=5)
    raises(ValueError, "files", calstore.save, "cal.json", Calibration(), object())
