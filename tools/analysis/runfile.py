# SPDX-License-Identifier: GPL-3.0-or-later
"""A gouge fault run read from its HDF5 file (README "Output"): sensor rows, interface mu,
gouge thickness, and the run's P, V and E from the scene text and overrides stored in /meta.
Everything is kept in SI (s, m, m/s, Pa); InputError names what is missing.
"""
import os
import shlex
import tomllib
from dataclasses import dataclass, field

import h5py
import numpy as np

from tools.analysis.units import quantity

# Defaults of the [fault] generator (scenarios/README.md), used when a scene leaves them out.
FAULT_DEFAULTS = {"normal_load": "28 kPa", "shear_velocity": "5e-4 mm/ms", "shear_start": "40 ms", "seed": 1,
                  "plate_material": "plate"}

# What the report needs, with the units the engine writes.
REPORT_DATASETS = {
    "time": "s",
    "sensors/upper/vx": "m/s", "sensors/lower/vx": "m/s",
    "sensors/upper/ux": "m", "sensors/lower/ux": "m",
    "fault/thickness": "m",
}


class InputError(Exception):
    """A run that cannot be analysed: missing or unreadable file, missing dataset, wrong units,
    bad parameter. The command-line tools report it and exit with 2."""


@dataclass
class Run:
    path: str
    name: str
    t: np.ndarray                       # s, one per output step
    mu: np.ndarray                      # the interface's macroscopic friction coefficient
    vx: dict                            # "upper"/"lower" -> (steps x sensors) m/s
    ux: dict = field(default_factory=dict)  # same, m (empty when not loaded)
    thickness: np.ndarray = None        # m, mean distance between the tooth-centre rows
    interface: str = "upper"
    meta: dict = field(default_factory=dict)    # /meta attributes
    scene: dict = field(default_factory=dict)   # scene TOML with the run's --set overrides
    params: dict = field(default_factory=dict)  # "P", "V", "E" -> SI value or None
    param_sources: dict = field(default_factory=dict)
    seed: int = None                    # fault.seed (packing), 1 when the scene leaves it out
    notes: list = field(default_factory=list)


def _decode(x):
    if isinstance(x, bytes):
        return x.decode("utf-8", "replace")
    if isinstance(x, np.ndarray) and x.shape == ():
        return _decode(x[()])
    return x if isinstance(x, str) else str(x)


def _meta_value(v):
    if isinstance(v, (bytes, str)):
        return _decode(v)
    if isinstance(v, np.generic):
        return v.item()
    return v


def set_overrides(command_line):
    """The `--set KEY=VALUE` overrides of a stored gouge command line (/meta command_line, the
    arguments joined by spaces, so quoting may be lost: a value's following words are joined
    back while the result still reads as a quantity, e.g. `--set fault.normal_load=12 kPa`)."""
    try:
        toks = shlex.split(command_line)
    except ValueError:
        toks = command_line.split()
    out = []
    i = 0
    while i < len(toks):
        tok = toks[i]
        if tok.startswith("--set="):
            arg, i = tok[len("--set="):], i + 1
        elif tok == "--set" and i + 1 < len(toks):
            arg, i = toks[i + 1], i + 2
        else:
            i += 1
            continue
        key, sep, value = arg.partition("=")
        if not sep:
            continue
        joined = value
        j = i
        while j < len(toks) and not toks[j].startswith("-"):
            trial = joined + " " + toks[j]
            try:
                quantity(trial)
            except ValueError:
                break
            joined, j = trial, j + 1
        out.append((key.strip(), joined))
        i = j
    return out


def _toml_value(text):
    """A --set VALUE as the engine reads it: TOML if it parses, else the plain string."""
    try:
        return tomllib.loads("v = " + text)["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(scene, overrides):
    """Edits the parsed scene like `gouge run --set`: `section.key`, or `section.ENTRY.key` for
    arrays of tables, ENTRY a `name` or a 0-based index."""
    for key, value in overrides:
        parts = key.split(".")
        if len(parts) == 2:
            table = scene.setdefault(parts[0], {})
            if isinstance(table, dict):
                table[parts[1]] = _toml_value(value)
        elif len(parts) == 3 and isinstance(scene.get(parts[0]), list):
            entries = scene[parts[0]]
            hit = [e for e in entries if isinstance(e, dict) and e.get("name") == parts[1]]
            if not hit and parts[1].isdigit() and int(parts[1]) < len(entries):
                hit = [entries[int(parts[1])]]
            for e in hit:
                e[parts[2]] = _toml_value(value)
    return scene


def scene_params(scene, overridden=()):
    """P (Pa), V (m/s) and E (Pa, the plate material's young) of a fault scene, each with where
    it came from (`overridden`: the keys a --set changed); None where the scene does not say."""
    fault = scene.get("fault")
    params, sources = {}, {}
    if not isinstance(fault, dict):
        return {"P": None, "V": None, "E": None}, {k: "no [fault] in the scene" for k in "PVE"}
    for k, key in (("P", "normal_load"), ("V", "shear_velocity")):
        if key in fault:
            how = "--set" if f"fault.{key}" in overridden else "scene"
            params[k], sources[k] = quantity(fault[key]), f"{how} fault.{key}"
        else:
            params[k], sources[k] = quantity(FAULT_DEFAULTS[key]), f"fault.{key} default"
    plate = fault.get("plate_material", FAULT_DEFAULTS["plate_material"])
    mats = [(i, m) for i, m in enumerate(scene.get("material", []))
            if isinstance(m, dict) and m.get("name") == plate]
    if mats and "young" in mats[0][1]:
        i, m = mats[0]
        how = "--set" if {f"material.{plate}.young", f"material.{i}.young"} & set(overridden) else "scene"
        params["E"], sources["E"] = quantity(m["young"]), f"{how} material.{plate}.young"
    else:
        params["E"], sources["E"] = None, f"no material '{plate}' with young in the scene"
    return params, sources


def _check_units(f, name, want):
    got = f[name].attrs.get("units")
    if got is not None and _decode(got) != want:
        raise InputError(f"{name} has units '{_decode(got)}', expected '{want}'")


def load_run(path, interface="upper", required=REPORT_DATASETS, name=None):
    """Reads a run for analysis. `required` maps dataset -> units (checked when the dataset has
    a `units` attribute); /interface/INTERFACE/mu is always required. Series of unequal length
    (a run killed while writing a sample) are cut to the shortest."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: not a readable HDF5 file ({e})") from None
    with f:
        need = dict(required)
        need.setdefault("time", "s")
        need[f"interface/{interface}/mu"] = "1"
        missing = [n for n in need if n not in f]
        if missing:
            raise InputError(f"{path}: missing dataset{'s' if len(missing) > 1 else ''} "
                             + ", ".join("/" + n for n in missing)
                             + " (is this a [fault] scene's output?)")
        for n, u in need.items():
            _check_units(f, n, u)
        data = {n: f[n][()] for n in need}
        meta = {k: _meta_value(v) for k, v in f["meta"].attrs.items()} if "meta" in f else {}
        scene_text = _decode(f["meta/scene"][()]) if "meta/scene" in f else ""
    for n, v in data.items():
        if n != "time" and (v.ndim == 0 or (v.ndim == 2 and n.startswith("sensors") and v.shape[1] == 0)):
            raise InputError(f"{path}: /{n} has shape {v.shape}")
    rows = [n for n in data if n.startswith("sensors/")]
    if len({data[n].shape[1] for n in rows if data[n].ndim == 2}) > 1:
        raise InputError(f"{path}: the sensor rows differ in sensor count: "
                         + ", ".join(f"/{n} {data[n].shape}" for n in rows))
    lengths = [len(v) for v in data.values()]
    steps = min(lengths)
    data = {n: v[:steps] for n, v in data.items()}
    run = Run(path=path, name=name or os.path.splitext(os.path.basename(path))[0],
              t=data["time"].astype(float), mu=data[f"interface/{interface}/mu"].astype(float),
              vx={r: data[f"sensors/{r}/vx"] for r in ("upper", "lower") if f"sensors/{r}/vx" in data},
              ux={r: data[f"sensors/{r}/ux"] for r in ("upper", "lower") if f"sensors/{r}/ux" in data},
              thickness=data.get("fault/thickness"), interface=interface, meta=meta)
    if steps < max(lengths):
        run.notes.append(f"series cut to {steps} samples")
    if scene_text:
        try:
            run.scene = tomllib.loads(scene_text)
        except tomllib.TOMLDecodeError as e:
            run.notes.append(f"/meta/scene does not parse as TOML ({e})")
    overrides = set_overrides(str(meta.get("command_line", "")))
    apply_overrides(run.scene, overrides)
    fault = run.scene.get("fault")
    if isinstance(fault, dict):
        seed = fault.get("seed", FAULT_DEFAULTS["seed"])
        run.seed = seed if isinstance(seed, int) else None
    try:
        run.params, run.param_sources = scene_params(run.scene, [k for k, _ in overrides])
    except ValueError as e:
        raise InputError(f"{path}: {e}") from None
    return run


def finished_run(path, command_line=None):
    """Whether `path` is the results file of a run that ended, not one stopped by a signal or
    --stop-after: /meta `wall_seconds` is written only then (README "Output"). With
    `command_line`, also that the run was made by it (gouge stores its argv joined by spaces).
    False for a missing or unreadable file."""
    try:
        with h5py.File(path, "r") as f:
            m = f["meta"].attrs
            return "wall_seconds" in m and (command_line is None
                                            or _decode(m["command_line"]) == command_line)
    except (OSError, KeyError):
        return False


def stage_begins(run):
    """Stage name -> start time (s) from /meta (`stage_begin_NAME`; written when a run ends)."""
    return {k[len("stage_begin_"):]: float(v) for k, v in run.meta.items()
            if k.startswith("stage_begin_")}


def window_start(run, t_from=None, margin=5e-3):
    """Start of the analysis window (s) and where it came from: `t_from` if given; else the
    start of the shearing stage plus `margin`; with no stage times in /meta (a run stopped
    before its end), the fault's shear_start plus `margin` (the latest the shearing can begin);
    else the first sample."""
    if t_from is not None:
        return float(t_from), "given"
    begins = stage_begins(run)
    if "shearing" in begins:
        return begins["shearing"] + margin, f"stage_begin_shearing + {margin * 1e3:g} ms"
    if begins:
        last = max(begins, key=begins.get)
        return begins[last] + margin, f"stage_begin_{last} (last stage) + {margin * 1e3:g} ms"
    fault = run.scene.get("fault")
    if isinstance(fault, dict):
        t = quantity(fault.get("shear_start", FAULT_DEFAULTS["shear_start"]))
        return t + margin, f"fault.shear_start + {margin * 1e3:g} ms (no stage times in /meta)"
    return float(run.t[0]) if run.t.size else 0.0, "first sample (no stages, no [fault])"
