# One checking rule for the package's inputs: what a function cannot use is a ValueError naming
# the parameter and its valid range (a TypeError for a wrong kind would do; this says more). The
# core modules pulse.py and vernier.py keep their own one-line check, for the micro:bit.


def _span(lo, hi):
    if lo is None:
        return "<= %r" % (hi,)
    if hi is None:
        return ">= %r" % (lo,)
    return "in [%r, %r]" % (lo, hi)


def whole(name, value, lo=None, hi=None):
    # An int (never a bool or a float) within [lo, hi]; returns it.
    if (isinstance(value, bool) or not isinstance(value, int)
            or (lo is not None and value < lo) or (hi is not None and value > hi)):  # fmt: skip
        raise ValueError("%s must be an int %s, got %r" % (name, _span(lo, hi), value))
    return value


def real(name, value, lo=None, hi=None, above=False):
    # A finite number (int or float, numpy's too; never a str or a bool) within [lo, hi], or
    # above lo (above=True); returns it.
    try:
        finite = not isinstance(value, (str, bytes, bool)) and value - value == 0
    except TypeError:
        finite = False
    if (not finite or (lo is not None and (value <= lo if above else value < lo))
            or (hi is not None and value > hi)):  # fmt: skip
        span = "> %r" % (lo,) if above and hi is None else _span(lo, hi)
        raise ValueError("%s must be a finite number %s, got %r" % (name, span, value))
    return value


def one_of(name, value, options):
    if value not in options:
        raise ValueError("%s must be one of %s, got %r" % (name, ", ".join(map(repr, options)),
                                                           value))  # fmt: skip
    return value


def items(name, value, least=1):
    # A list or tuple of at least `least` items; returns it.
    if not isinstance(value, (list, tuple)) or len(value) < least:
        raise ValueError(
            "%s must be a list or tuple of at least %d, got %r" % (name, least, value)
        )
    return value
