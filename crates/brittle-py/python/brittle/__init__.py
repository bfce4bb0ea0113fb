"""brittle from Python: the fragmentation of a brittle disc (Behera, Kun,
McNamara, Herrmann), a 2D discrete element model of Voronoi polygons glued
by breakable beams, struck by a projectile or another loading.

The physics is the Rust library that the ``brittle`` command line runs;
every call here goes through the same functions, so a configuration is
checked with the same words, a run writes the same files and a sweep
resumes the same folders. Units are cgs (cm, g, s, dyne, erg).

    import brittle
    cfg = brittle.Config(radius=10.0, energy=4e7)
    run = brittle.run(cfg)                 # a temporary folder, read back
    run.summary["n_fragments"], run.fragments   # a DataFrame with pandas

    sim = brittle.Simulation(cfg)          # your own loop
    while not sim.finished:
        sim.step(500)                      # the GIL is released meanwhile
        x = sim.positions()                # (n, 3): x, y (cm), phi (rad)
    sim.summary()["m_max"]                 # summary.json's dict, no folder written

``brittle.sweep(...)`` and ``brittle.analyze(dir)`` mirror ``brittle sweep``
and ``brittle analyze``.

A Simulation belongs to one thread at a time: while it steps (the GIL
released), a call on it from another thread raises RuntimeError ("Already
mutably borrowed"). Ctrl-C stops ``Simulation.step`` within 500 steps;
``run`` and ``sweep`` finish their run first.
"""

from __future__ import annotations

import csv
import importlib
import json
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, Callable, Optional, Union

import numpy as np
from numpy.typing import NDArray

from . import _brittle
from ._brittle import BlowUp, Busy, Config, Error, Simulation

__all__ = [
    "BlowUp",
    "Busy",
    "Config",
    "Error",
    "Run",
    "Simulation",
    "analyze",
    "material",
    "read_table",
    "run",
    "sweep",
    "write",
]

__version__ = _brittle.VERSION

PathLike = Union[str, "os.PathLike[str]"]

# What the extension's list arguments take: a list, a tuple, a numpy array.
_Floats = Union[Sequence[float], NDArray[Any]]
_Ints = Union[Sequence[int], NDArray[Any]]


def read_table(path: PathLike) -> Any:
    """A CSV file of a run folder: a pandas DataFrame when pandas is
    installed, else a numpy structured array with the file's column names
    (integer columns as int64, true/false ones as bool, the other numbers as
    float64 with empty cells NaN, text as str). An empty file (a table with
    no rows: cracks.csv of a run without breaks) gives an empty table."""
    # pandas by name: a DataFrame or a numpy array comes back (hence Any), and
    # type checkers need no pandas stubs.
    pd: Optional[ModuleType]
    try:
        pd = importlib.import_module("pandas")
    except ImportError:
        pd = None
    if os.path.getsize(path) == 0:
        return pd.DataFrame() if pd is not None else np.empty(0)
    if pd is not None:
        return pd.read_csv(path)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    columns = [[row[k] for row in body] for k in range(len(names))]
    kinds = [_column_type(col) for col in columns]
    out = np.empty(len(body), dtype=[(n, k) for n, k in zip(names, kinds)])
    for name, kind, col in zip(names, kinds, columns):
        if kind is np.int64:
            out[name] = [int(v) for v in col]
        elif kind is np.bool_:
            out[name] = [v == "true" for v in col]
        elif kind is np.float64:
            out[name] = [float(v) if v != "" else np.nan for v in col]
        else:
            out[name] = col
    return out


def _table(columns: dict[str, Any]) -> Any:
    """Equal-length columns (arrays or lists) as the kind of table
    ``read_table`` gives: a pandas DataFrame when pandas is installed, else a
    numpy structured array (lists of text as str columns). What
    ``Simulation.fragments()`` and ``Simulation.breaks()`` return."""
    pd: Optional[ModuleType]
    try:
        pd = importlib.import_module("pandas")
    except ImportError:
        pd = None
    if pd is not None:
        return pd.DataFrame(columns)
    arrays = {k: np.asarray(v) for k, v in columns.items()}
    n = len(next(iter(arrays.values()))) if arrays else 0
    out = np.empty(n, dtype=[(k, a.dtype if a.dtype.kind != "U" else object) for k, a in arrays.items()])
    for k, a in arrays.items():
        out[k] = a
    return out


def _column_type(col: list[str]) -> type[Any]:
    def all_parse(conv: Callable[[str], object]) -> bool:
        try:
            for v in col:
                conv(v)
            return True
        except ValueError:
            return False

    if col and all(v in ("true", "false") for v in col):
        return np.bool_
    if all_parse(int):
        return np.int64
    if all_parse(lambda v: v == "" or float(v)):
        return np.float64
    return object


class Run:
    """A finished run: ``summary`` (the dict of summary.json), and its
    tables read from the folder's CSV files, as DataFrames with pandas or
    numpy structured arrays without: ``fragments`` (fragments.csv: one row
    per fragment, mass g, centre cm, velocity cm/s, energies erg),
    ``polygons`` (polygons.csv), ``beams`` (beams.csv), ``cracks``
    (cracks.csv: one row per crack path, its class, length cm, times s) and
    ``crack_sides`` (crack_sides.csv: one row per broken beam, its time s,
    side cm, class, mode, energy erg); these four are ``None`` for a lean
    run. ``pictures``
    maps each picture's file name (``crack.png``, ``cracks_time.png``) to its
    PNG bytes, so that a run without a folder keeps them:
    ``IPython.display.Image(run.pictures["crack.png"])`` shows the cracks,
    ``Path("crack.png").write_bytes(...)`` saves them. ``path`` is the run
    folder, ``None`` once a temporary one is gone."""

    def __init__(self, folder: PathLike, keep: bool = True) -> None:
        folder = Path(folder)
        with open(folder / "summary.json") as f:
            self.summary: dict[str, Any] = json.load(f)
        self.config: Config = Config.from_toml((folder / "config.toml").read_text(), written=True)
        self.fragments: Any = read_table(folder / "fragments.csv")

        def table(name: str) -> Any:
            return read_table(folder / name) if (folder / name).exists() else None

        self.polygons: Any = table("polygons.csv")
        self.beams: Any = table("beams.csv")
        self.cracks: Any = table("cracks.csv")
        self.crack_sides: Any = table("crack_sides.csv")
        self.pictures: dict[str, bytes] = {
            p.name: p.read_bytes() for p in sorted(folder.glob("*.png"))
        }
        self.path: Optional[Path] = folder if keep else None

    def __repr__(self) -> str:
        s = self.summary
        where = f", path={str(self.path)!r}" if self.path else ""
        return f"Run(n_fragments={s.get('n_fragments')}, energy={s.get('energy')}{where})"


def write(sim: Simulation, out: PathLike, *, force: bool = False, lean: bool = False) -> Run:
    """The run folder of ``sim`` as it is now (after your own loop), as
    ``brittle run --out OUT`` writes it at a run's end, read back as a
    ``Run``; ``brittle.analyze`` takes such folders in a sweep's ``runs/``."""
    run: Run = sim.write(os.fspath(out), force, lean)
    return run


def run(
    config: Optional[Config] = None,
    out: Optional[PathLike] = None,
    *,
    force: bool = False,
    threads: int = 1,
    lean: bool = False,
    vtk: bool = False,
    checkpoint_every: Optional[float] = None,
) -> Run:
    """Run ``config`` (the default run without one) to its end, as ``brittle
    run --out OUT``. With ``out``, its folder stays there (an existing one is
    refused unless ``force``); without, the run goes to a temporary folder
    that is read back and removed: its tables and pictures stay in the
    ``Run`` (``pictures["crack.png"]``), its VTK files and checkpoints do not
    (give ``out`` for those). ``threads`` changes no bit of the result.
    Raises ``ValueError`` for a bad option, ``BlowUp`` for a numerical
    blow-up, ``Busy`` if another process writes ``out``."""
    config = Config() if config is None else config
    if out is not None:
        _brittle.run(config, os.fspath(out), force, threads, lean, vtk, checkpoint_every)
        return Run(out)
    with tempfile.TemporaryDirectory(prefix="brittle-") as tmp:
        folder = Path(tmp) / "run"
        _brittle.run(config, os.fspath(folder), False, threads, lean, vtk, checkpoint_every)
        return Run(folder, keep=False)


# The keywords of the extension's sweep (its #[pyo3(signature)] in lib.rs), passed
# through unchanged; the empty lists are () here (the same to the extension).
def sweep(
    out: PathLike,
    *,
    preset: Optional[str] = None,
    plan: Optional[PathLike] = None,
    config: Optional[Config] = None,
    set: Optional[dict[str, Any]] = None,
    radii: _Floats = (),
    energies: _Floats = (),
    energy_range: Optional[str] = None,
    speeds: _Floats = (),
    strain_rates: _Floats = (),
    seeds: Optional[int] = None,
    seed_list: _Ints = (),
    scale_energy_with_mass: bool = False,
    reference_radius: Optional[float] = None,
    jobs: Optional[int] = None,
    threads: int = 1,
    lean: bool = False,
    checkpoint_every: Optional[float] = None,
    allow_mixed_builds: bool = False,
    status: bool = False,
    progress: bool = False,
    locate: bool = False,
    locate_width: Optional[float] = None,
    locate_max_runs: Optional[int] = None,
    locate_estimator: Optional[str] = None,
) -> list[Any]:
    """``brittle sweep --out OUT``: run every (radius, value, seed) of a plan
    that is not finished in ``out`` yet, ``jobs`` at a time (all cores by
    default), and write ``out/runs.csv``. Options, as the command line's
    flags: ``preset`` ("paper", "quick", "scaling") or ``plan`` (a
    plan.toml), ``config`` (a Config for every run) and ``set`` (a dict of
    keys over it), ``radii`` (cm), one of ``energies`` (erg),
    ``energy_range`` ("MIN:MAX:N[:log]"), ``speeds`` (cm/s) or
    ``strain_rates`` (1/s), ``seeds`` (1..N) or ``seed_list``,
    ``scale_energy_with_mass``, ``reference_radius`` (cm), ``jobs``,
    ``threads``, ``lean``, ``checkpoint_every`` (s), ``allow_mixed_builds``,
    ``progress`` (a line per run on stderr), ``locate`` (find E_c by
    itself: the energies are a coarse grid, refined round by round around
    the peaks; the plan's ``[locate]`` table, or its defaults),
    ``locate_width`` (the goal, each peak's 95% interval within ± this
    fraction), ``locate_max_runs`` (the budget per radius) and
    ``locate_estimator`` ("fit", the default, "parabola" or "top-centre");
    any of the last three implies ``locate``.

    Returns a list of (name, outcome, error) per run; outcome is "ran",
    "resumed", "redone", "already finished", "running in another process",
    "failed" or "blew up". With ``status=True`` nothing runs: a list of one
    dict per radius (radius, planned, finished, wall_seconds, seconds_left,
    damaged), as ``brittle sweep --status``; for a locate, one dict per
    radius (radius, rounds, spent, budget, peaks, done, pending) as
    ``out/locate.toml`` records it."""
    return _brittle.sweep(
        os.fspath(out),
        preset=preset,
        plan=plan,
        config=config,
        set=set,
        radii=radii,
        energies=energies,
        energy_range=energy_range,
        speeds=speeds,
        strain_rates=strain_rates,
        seeds=seeds,
        seed_list=seed_list,
        scale_energy_with_mass=scale_energy_with_mass,
        reference_radius=reference_radius,
        jobs=jobs,
        threads=threads,
        lean=lean,
        checkpoint_every=checkpoint_every,
        allow_mixed_builds=allow_mixed_builds,
        status=status,
        progress=progress,
        locate=locate,
        locate_width=locate_width,
        locate_max_runs=locate_max_runs,
        locate_estimator=locate_estimator,
    )


def analyze(
    dir: PathLike,
    ec: str = "parabola",
    observed_at: Optional[float] = None,
    radii: Optional[Sequence[float]] = None,
    bootstrap: str = "seeds",
) -> dict[str, Any]:
    """``brittle analyze DIR``: the figures, report.md and summary.json of a
    sweep folder, written to ``DIR/analysis``; returns that summary.json as a
    dict. ``ec`` is the estimator of E_c: "parabola", "top-centre" or "fit".
    With ``observed_at`` (s/cm), the runs as they were at that time × R, one
    of their ``observe_per_radius`` (``--observed-at``), written to
    ``DIR/analysis-at-K`` without figures. With ``radii`` (cm), only the runs
    at those radii (``--radii``; each must have finished runs), written to a
    folder named with them (``DIR/analysis-R10-R20``). ``bootstrap`` is how
    every interval's replicates are drawn (``--bootstrap``): "seeds" (each
    drawn seed brings its runs at every energy) or "runs" (each energy's
    runs apart; the folder's name then ends in ``-by-runs``)."""
    path = _brittle.analyze(
        os.fspath(dir), ec, observed_at, None if radii is None else [float(r) for r in radii], bootstrap
    )
    with open(path) as f:
        summary: dict[str, Any] = json.load(f)
    return summary


def material(config: Optional[Config] = None, seeds: int = 10, strengths: bool = False) -> dict[str, Any]:
    """``brittle material``: the lattice of ``config`` (default: the
    defaults) as an elastic material in plane stress over seeds 1..seeds, as
    a dict: per seed (``"seeds"``) and as means with 95% bootstrap intervals
    (``"open"``: beams only, tension; ``"pressed"``: beams and contact beds,
    compression) of E and μ, K (Ba), ν, the Zener ratio and the wave speeds
    c_p, c_s (cm/s). With ``strengths=True`` (``brittle material
    --strengths``), also ``"strengths"``: the direct tension, Brazilian and
    uniaxial compression strengths (Ba) over the seeds from platen tests run
    to failure, each with ``test``, ``size`` (cm), ``speed`` (cm/s),
    ``per_seed`` and ``strength`` (``value``: the mean, ``lo``, ``hi``); tens of seconds a seed for
    an R = 20 cm disc. docs/MATERIAL.md says how."""
    result: dict[str, Any] = _brittle.material(config if config is not None else Config(), seeds, strengths)
    return result
