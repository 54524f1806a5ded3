"""A fake `rp2` (MicroPython 1.29) for CPython: `asm_pio` assembles the DSL the board files use
into real PIO opcodes (RP2040 datasheet 3.4), and `StateMachine` runs them in the PIO emulator
(pip rp2040-pio-emulator), clocked by the fake machine.freq(), with the stop pin driven by the
fake world's target. Signatures follow micropython-rp2-stubs 1.29.
"""

import array
import types
from collections import deque
from fractions import Fraction

import machine
import pioemu
from world import world

_COND = {"not_x": 1, "x_dec": 2, "not_y": 3, "y_dec": 4, "x_not_y": 5, "pin": 6, "not_osre": 7}


class _Src(int):
    pass


class _Program:
    # The DSL's names, bound while the decorated function runs (as MicroPython's rp2.py does).
    def __init__(self):
        self.words = []
        self.labels = {}
        self.fixups = []
        self.wrap_target = -1
        self.wrap = -1

    def emit(self, word):
        self.words.append(word)
        return _Delay(self, len(self.words) - 1)

    def names(self):
        src = {"pins": 0, "x": 1, "y": 2, "null": 3, "pindirs": 4, "pc": 5, "status": 5,
               "isr": 6, "osr": 7, "exec": 8}  # fmt: skip
        names = {k: _Src(v) for k, v in src.items()}
        names.update(_COND)
        names["pin"] = "pin"
        names.update(block=0x20, noblock=0x00, iffull=0x40, ifempty=0x40, gpio=0)
        names["invert"] = lambda s: _Src(s | 0x08)
        names["reverse"] = lambda s: _Src(s | 0x10)
        p = self

        def label(name):
            p.labels[name] = len(p.words)

        def wrap_target():
            p.wrap_target = len(p.words)

        def wrap():
            p.wrap = len(p.words) - 1

        def nop():
            return p.emit(0xA042)  # mov y, y

        def jmp(cond, target=None):
            if target is None:
                cond, target = 0, cond
            c = 6 if cond == "pin" else cond
            p.fixups.append((len(p.words), target))
            return p.emit(0x0000 | c << 5)

        def wait(polarity, src, index):
            s = 1 if src == "pin" else src
            return p.emit(0x2000 | polarity << 7 | s << 5 | index)

        def in_(src, bits):
            return p.emit(0x4000 | src << 5 | (bits & 31))

        def out(dest, bits):
            return p.emit(0x6000 | dest << 5 | (bits & 31))

        def push(a=0, b=0):
            return p.emit(0x8000 | ((a | b) & 0x60))

        def pull(a=0, b=0):
            return p.emit(0x8080 | ((a | b) & 0x60))

        def mov(dest, src):
            d = 4 if dest == 8 else dest
            return p.emit(0xA000 | d << 5 | src)

        def set(dest, data):  # noqa: A001 - the DSL's name
            return p.emit(0xE000 | dest << 5 | (data & 31))

        for fn in (label, wrap_target, wrap, nop, jmp, wait, in_, out, push, pull, mov, set):
            names[fn.__name__] = fn
        return names


class _Delay:
    def __init__(self, program, index):
        self.program, self.index = program, index

    def __getitem__(self, delay):
        if not 0 <= delay <= 31:
            raise ValueError("delay out of range")
        self.program.words[self.index] |= delay << 8
        return self


class PIO:
    IN_LOW = 0
    IN_HIGH = 1
    OUT_LOW = 2
    OUT_HIGH = 3
    SHIFT_LEFT = 0
    SHIFT_RIGHT = 1
    JOIN_NONE = 0
    JOIN_TX = 1
    JOIN_RX = 2


def asm_pio(*, out_init=None, set_init=None, sideset_init=None, side_pindir=False,
            in_shiftdir=0, out_shiftdir=0, autopush=False, autopull=False, push_thresh=32,
            pull_thresh=32, fifo_join=0):  # fmt: skip
    def assemble(fn):
        p = _Program()
        types.FunctionType(fn.__code__, {**fn.__globals__, **p.names()})()
        for index, target in p.fixups:
            p.words[index] |= p.labels[target]
        opcodes = array.array("H", p.words)
        return [opcodes, p.wrap_target, p.wrap, {"set_init": set_init, "out_init": out_init}]

    return assemble


def _divider_256(freq):
    # rp2_state_machine_init_helper: the clock divider in 1/256ths, computed from the system
    # clock when the state machine is set up: -1 is divider 1, 0 is 65536.
    if freq == -1:
        return 256
    if freq == 0:
        return 65536 * 256
    d = machine.freq() * 256 // freq
    if not 256 <= d <= 65536 * 256:
        raise ValueError("freq out of range")
    return d


class StateMachine:
    # Runs one program per put(): the program pulls the word, and what it pushes before it
    # stalls again (or a cycle bound, which the board's timeout must stay under) is read back.
    MAX_CYCLES = 5_000_000

    def __init__(self, id, program=None, *, freq=-1, in_base=None, out_base=None,
                 set_base=None, jmp_pin=None, sideset_base=None, in_shiftdir=None,
                 out_shiftdir=None, push_thresh=None, pull_thresh=None):  # fmt: skip
        if not isinstance(id, int) or not 0 <= id <= 11:
            raise ValueError("invalid StateMachine id")
        self._d256 = _divider_256(freq)  # fixed until the next init, as CLKDIV is
        self.id = id
        self.program = program
        self.set_base = set_base
        self.in_base = in_base
        self.jmp_pin = jmp_pin
        self.freq = freq
        self._active = 0
        self._rx = []

    def init(self, program, *, freq=-1, in_base=None, out_base=None, set_base=None,
             jmp_pin=None, sideset_base=None, in_shiftdir=None, out_shiftdir=None,
             push_thresh=None, pull_thresh=None):  # fmt: skip
        # As the real one: the program loaded afresh, the FIFOs cleared, the machine stopped.
        self._d256 = _divider_256(freq)
        self.program = program
        self.freq = freq
        self.in_base, self.set_base, self.jmp_pin = in_base, set_base, jmp_pin
        self._rx = []
        self._active = 0

    def active(self, value=None, /):
        if value is None:
            return self._active
        self._active = 1 if value else 0
        return None

    def put(self, value, shift=0, /):
        if not self._active:
            raise RuntimeError("fake: put() to a stopped StateMachine would block forever")
        self._rx.extend(self._run(value >> shift))

    def rx_fifo(self):
        return len(self._rx)

    def get(self, buf=None, shift=0, /):
        if not self._rx:
            raise RuntimeError("fake: get() on an empty RX FIFO would block forever")
        return self._rx.pop(0) >> shift

    def _run(self, word):
        if self.set_base is None:
            return self._run_phase(word)
        opcodes, wrap_target, wrap, _ = self.program
        trig = 1 << self.set_base.id
        stop = 1 << self.jmp_pin.id
        f_sm = Fraction(256 * machine.freq(), self._d256)  # exact: D may not divide
        # Whole SM cycles before the stop edge is seen: floor(T f_sm), plus the synchroniser's
        # system clocks in SM cycles.
        threshold = world.count_at(f_sm, Fraction(world.sync_clocks * self._d256, 256))
        fired = []

        def pins(state: pioemu.State) -> int:
            if not fired and state.pin_values & trig:
                fired.append(state.clock)
            if world.stop_stuck_high:
                return stop
            if world.echo and fired and state.clock - fired[0] > threshold:
                return stop
            return 0

        initial = pioemu.State(pin_directions=trig, transmit_fifo=deque([word]))
        pushed = []
        for before, after in pioemu.emulate(
            list(opcodes),
            stop_when=lambda op, s: bool(pushed) or s.clock > self.MAX_CYCLES,
            initial_state=initial,
            input_source=pins,
            set_base=self.set_base.id,
            set_count=1,
            jmp_pin=self.jmp_pin.id,
            wrap_target=max(wrap_target, 0),
            wrap_top=wrap if wrap >= 0 else len(opcodes) - 1,
        ):
            # TRIGGER rises at the clock its set instruction runs.
            if not fired and after.pin_values & trig and not before.pin_values & trig:
                fired.append(before.clock)
            if after.receive_fifo:
                pushed.extend(after.receive_fifo)
        return pushed

    def _run_phase(self, word):
        # The phase meter: REF (in_base) and RX (jmp_pin) are square waves at the IF, RX late by
        # the target's phase at the modulation frequency (the LO below f keeps the phase's sign;
        # with it above, RX would lead). pioemu reads a WAIT PIN index as an absolute GPIO, so
        # the in_base pin is mirrored at bit 0.
        opcodes, wrap_target, wrap, _ = self.program
        f_sm = Fraction(256 * machine.freq(), self._d256)  # exact: D may not divide
        f_if = world.wiring["if_hz"]()
        if f_if <= 0:
            raise AssertionError("fake: the LO must be below f (an IF of %s Hz)" % f_if)
        phase = world.target.phase(world.wiring["clock"]())  # mdeg at the modulation frequency
        period = Fraction(f_sm) / f_if  # SM clocks per IF period
        start = period / 3  # REF's first rising edge, a third of a period in

        def level(t):
            return 1 if (t - start) % period < period / 2 else 0

        ref, rx = self.in_base.id, self.jmp_pin.id

        def pins(state: pioemu.State) -> int:
            t = state.clock
            r = level(t)
            x = level(t - period * phase / 360_000) if world.echo else 0
            return r | r << ref | x << rx

        pushed = []
        for _, after in pioemu.emulate(
            list(opcodes),
            stop_when=lambda op, s: bool(pushed) or s.clock > self.MAX_CYCLES,
            initial_state=pioemu.State(transmit_fifo=deque([word])),
            input_source=pins,
            jmp_pin=rx,
            wrap_target=max(wrap_target, 0),
            wrap_top=wrap if wrap >= 0 else len(opcodes) - 1,
        ):
            pushed.extend(after.receive_fifo)
        return pushed
