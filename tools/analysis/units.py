# SPDX-License-Identifier: GPL-3.0-or-later
"""Quantity strings of gouge scenes ("28 kPa", "5e-4 mm/ms") to SI values, and the paper's
presentation units (mm, ms, mm/ms, kPa, MPa) as factors from SI.
"""
import re

# SI value of one unit, as the engine's scene parser reads them (engine/scene/units.cpp).
_UNITS = {
    "m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "km": 1e3,
    "s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9, "min": 60.0, "h": 3600.0,
    "kg": 1.0, "g": 1e-3,
    "N": 1.0, "kN": 1e3, "MN": 1e6,
    "Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9,
    "J": 1.0, "kJ": 1e3, "W": 1.0, "Hz": 1.0, "kHz": 1e3,
    "rad": 1.0, "%": 0.01, "1": 1.0,
}

# Presentation: multiply an SI value by these to get the paper's units.
MM = 1e3          # m -> mm
MS = 1e3          # s -> ms
MM_PER_MS = 1.0   # m/s -> mm/ms (the same number)
PER_MS = 1e-3     # 1/s -> 1/ms
KPA = 1e-3        # Pa -> kPa
MPA = 1e-6        # Pa -> MPa
KPA_PER_MS = 1e-6  # Pa/s -> kPa/ms

_NUMBER = re.compile(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def quantity(value):
    """SI value of a scene quantity: a plain number (already SI) or a string such as
    "2.5 MPa", "5e-4 mm/ms", "1150 kg/m^3". Raises ValueError naming the text."""
    if isinstance(value, bool):
        raise ValueError(f"expected a quantity, got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise ValueError(f"expected a quantity, got {value!r}")
    m = _NUMBER.match(value)
    if not m:
        raise ValueError(f"expected a number at the start of {value!r}")
    number = float(m.group(0))
    rest = value[m.end():]
    factor, denominator = 1.0, False
    # A product of units with optional integer exponents; everything after '/' divides.
    for tok in re.findall(r"[*/]|[A-Za-z%1]+(?:\^-?\d+)?|\S", rest):
        if tok == "/":
            denominator = True
            continue
        if tok == "*":
            continue
        name, _, exp = tok.partition("^")
        if name not in _UNITS:
            raise ValueError(f"unknown unit '{name}' in {value!r} (known: {' '.join(_UNITS)})")
        f = _UNITS[name] ** (int(exp) if exp else 1)
        factor = factor / f if denominator else factor * f
    return number * factor
