"""A validation figure: what a case measured, against what, within what, and
on whose authority. The checks are small functions of the measured value,
so that each row of the table says how it was judged."""
from dataclasses import dataclass, field


@dataclass
class Figure:
    name: str         # "sigma_c, sample 3"
    ours: str         # the measured value, formatted
    reference: str    # the value or behaviour it is held against
    tolerance: str    # how close it must be
    source: str       # where the reference and the tolerance come from
    passed: object    # True, False, or None: shown, not checked (a known mismatch, said on the case page)
    value: object = field(default=None, repr=False)  # the raw value, for the plots and the JSON


def _fmt(v, unit, digits):
    """digits after the point, or None for four significant ones (1e-4 and the like)."""
    if v is None:
        return "n/a"
    return (f"{v:.4g}" if digits is None else f"{v:.{digits}f}") + (f" {unit}" if unit else "")


def _limit(v, unit, digits):
    """A limit as given (1e-4, 8) unless it needs rounding to the figure's digits."""
    text = f"{v:g}" if digits is None or float(f"{v:.3g}") == v else f"{v:.{digits}f}"
    return text + (f" {unit}" if unit else "")


def within(name, ours, reference, rel, source, unit="", digits=2, what=""):
    """ours within rel (a fraction) of reference; what says what the reference is."""
    ok = ours is not None and abs(ours - reference) <= rel * abs(reference)
    diff = "" if ours is None else f" ({100 * (ours / reference - 1):+.1f} %)"
    return Figure(name, _fmt(ours, unit, digits) + diff, _fmt(reference, unit, digits) + (f": {what}" if what else ""),
                  f"+-{100 * rel:g} %", source, ok, ours)


def between(name, ours, lo, hi, reference, source, unit="", digits=2):
    """lo <= ours <= hi; reference says what the range stands for."""
    ok = ours is not None and lo <= ours <= hi
    return Figure(name, _fmt(ours, unit, digits), reference,
                  f"{lo:.{digits}f} to {hi:.{digits}f}{(' ' + unit) if unit else ''}", source, ok, ours)


def at_most(name, ours, limit, reference, source, unit="", digits=2):
    ok = ours is not None and ours <= limit
    return Figure(name, _fmt(ours, unit, digits), reference, "<= " + _limit(limit, unit, digits),
                  source, ok, ours)


def at_least(name, ours, limit, reference, source, unit="", digits=2):
    ok = ours is not None and ours >= limit
    return Figure(name, _fmt(ours, unit, digits), reference, ">= " + _limit(limit, unit, digits),
                  source, ok, ours)


def holds(name, ours_text, ok, reference, source):
    """A yes-or-no figure: the bars whole, the cylinder in two halves."""
    return Figure(name, ours_text, reference, "as the reference", source, bool(ok), bool(ok))


def shown(name, ours, reference, source, unit="", digits=2):
    """A figure shown beside its reference but not checked: a known mismatch."""
    text = ours if isinstance(ours, str) else _fmt(ours, unit, digits)
    return Figure(name, text, reference, "not checked", source, None, ours)


def failed(name, why):
    """A case that gave no figure: its run or its measurement failed."""
    return Figure(name, "none", "-", "-", why, False)
