# Type stub of the compiled module `brittle._brittle` (crates/brittle-py/src/lib.rs,
# pyo3). Keep it in step with lib.rs: `python -m mypy.stubtest brittle._brittle`
# compares the two (names, parameters, defaults, kinds), not the return types.
#
# pyo3's `#[new]` is `__new__` (the classes have no `__init__` of their own), and a
# pyclass without `subclass` cannot be subclassed: hence `__new__` and `@final`.

from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import Any, ClassVar, final

import numpy as np
from numpy.typing import NDArray

from brittle import Run

__all__ = ["Config", "Simulation", "run", "sweep", "analyze", "material", "Error", "BlowUp", "Busy", "VERSION"]

# What the arguments accept: `PathBuf` takes a str or an os.PathLike (os.fspath), not
# bytes; `Vec<f64>` / `Vec<u64>` take any sequence (a list, a tuple, a numpy array).
_StrPath = str | PathLike[str]
_Floats = Sequence[float] | NDArray[Any]
_Ints = Sequence[int] | NDArray[Any]

VERSION: str

class Error(RuntimeError):
    """The base of brittle's own errors (BlowUp, Busy)."""

class BlowUp(Error):
    """The simulation blew up (a non-finite state, or more kinetic energy than E_0
    allows): the command line's exit status 3."""

class Busy(Error):
    """Another process is writing the same run folder now (its lock is held)."""

@final
class Config:
    """A configuration of a run, checked exactly as the command line checks
    `--config` and `--set`. `Config.keys()` lists every key with its unit
    (cgs), default and meaning; `Config.help("radius")` says one."""

    # `eq` without `hash`: Python sets __hash__ to None.
    __hash__: ClassVar[None]  # type: ignore[assignment]
    def __new__(cls, **keys: Any) -> Config:
        """The defaults with these keys (the keys of config.toml); a bad key or
        value raises ValueError naming it."""
    @staticmethod
    def from_toml(text: str, written: bool = False) -> Config:
        """A configuration from TOML text (a config.toml); without `integrator` it warns and takes Verlet, unless `written` (a run folder's file: Gear)."""
    @staticmethod
    def keys() -> dict[str, dict[str, str]]:
        """Every key: its `unit` (cgs), `default` and `meaning`, as README.md's table gives them."""
    @staticmethod
    def help(key: str) -> str:
        """One key's unit, default and meaning; an unknown key raises ValueError."""
    def replace(self, **keys: Any) -> Config:
        """A copy with these keys changed (`None`: back to the default)."""
    def to_toml(self) -> str:
        """The resolved configuration as a config.toml."""
    def to_dict(self) -> dict[str, Any]:
        """Every key and its value; optional keys left unset (`duration`, …) are None."""
    def __reduce__(self) -> tuple[Any, tuple[str]]:
        """Pickled as its config.toml (for multiprocessing)."""
    def __getitem__(self, key: str, /) -> Any: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __repr__(self) -> str: ...

@final
class Simulation:
    """A simulation stepped from Python."""

    def __repr__(self) -> str: ...
    def __new__(cls, config: Config, threads: int = 1) -> Simulation:
        """Build the disc, its beams and its loading (`threads`: workers of the step)."""
    def step(self, n: int = 1, to_end: bool = False) -> int:
        """Take `n` steps (fewer if the run ends; `to_end`: until then), the GIL
        released; raises BlowUp. Returns the steps taken."""
    def write(self, out: _StrPath, force: bool = False, lean: bool = False) -> Run:
        """Write the run folder as it is now to `out`; the folder read back, a `brittle.Run`."""
    def summary(self) -> dict[str, Any]:
        """The summary now, as summary.json holds it, without writing a folder."""
    def warnings(self) -> list[str]:
        """What `brittle run` warns of before it starts, one line each."""
    @property
    def finished(self) -> bool:
        """Whether the run is over (its stop rule or `duration`)."""
    @property
    def time(self) -> float:
        """Simulated time (s)."""
    @property
    def steps(self) -> int:
        """Steps taken."""
    @property
    def dt(self) -> float:
        """The time step (s)."""
    @property
    def initial_energy(self) -> float:
        """E_0, the energy the loading gave (erg)."""
    @property
    def input_energy(self) -> float:
        """The energy put in so far (erg): E_0, plus a platen test's work."""
    @property
    def n_polygons(self) -> int:
        """Number of polygons."""
    @property
    def n_beams(self) -> int:
        """Number of beams (intact or broken)."""
    def masses(self) -> NDArray[np.float64]:
        """Polygon masses (g), shape (n,)."""
    def positions(self) -> NDArray[np.float64]:
        """x, y (cm) and phi (rad) of every polygon, shape (n, 3): a copy."""
    def velocities(self) -> NDArray[np.float64]:
        """v_x, v_y (cm/s) and omega (rad/s) of every polygon, shape (n, 3): a copy."""
    def set_velocities(self, v: NDArray[Any] | Sequence[Sequence[float]]) -> None:
        """Give every polygon a new velocity (shape (n, 3)); E_0 follows."""
    def beam_ends(self) -> NDArray[np.uint64]:
        """The polygons i, j of every beam, shape (m, 2)."""
    def broken(self) -> NDArray[np.bool_]:
        """Whether each beam is broken, shape (m,)."""
    def breaks(self) -> Any:
        """The break log in order of breaking, as a table (a DataFrame with pandas,
        else a numpy structured array): `beam` (uint64), `time` (s), `strain`,
        `theta` (rad), `mode` ("stretching" / "bending"), `energy` (erg)."""
    def fragments(self) -> Any:
        """The fragments now as a table (a DataFrame with pandas, else a numpy
        structured array, as `Run.fragments`): `id`, `n_polygons`, `mass`, `x`, `y`,
        `vx`, `vy`, `kinetic_energy`, `internal_kinetic_energy`, and `disc` for a
        collision."""
    def fragment_of(self) -> NDArray[np.uint64]:
        """The fragment id of every polygon now (polygons.csv's `fragment`)."""
    def energy_balance(self) -> dict[str, float]:
        """The energy balance now (erg): kinetic, kinetic_rotational, beam_elastic,
        contact_elastic, cracking, damping, friction, error, initial."""
    def stage_seconds(self) -> dict[str, float]:
        """Seconds of wall time per stage of the steps taken (and `steps`)."""

def run(
    config: Config,
    out: _StrPath,
    force: bool = False,
    threads: int = 1,
    lean: bool = False,
    vtk: bool = False,
    checkpoint_every: float | None = None,
) -> str:
    """Run `config` to its end and write its folder to `out`; the summary as JSON text."""

# `status=True` gives one dict per radius instead of a (name, outcome, error) per run.
def sweep(
    out: _StrPath,
    *,
    preset: str | None = None,
    plan: _StrPath | None = None,
    config: Config | None = None,
    set: dict[str, Any] | None = None,
    radii: _Floats = ...,
    energies: _Floats = ...,
    energy_range: str | None = None,
    speeds: _Floats = ...,
    strain_rates: _Floats = ...,
    seeds: int | None = None,
    seed_list: _Ints = ...,
    scale_energy_with_mass: bool = False,
    reference_radius: float | None = None,
    jobs: int | None = None,
    threads: int = 1,
    lean: bool = False,
    checkpoint_every: float | None = None,
    allow_mixed_builds: bool = False,
    status: bool = False,
    progress: bool = False,
    locate: bool = False,
    locate_width: float | None = None,
    locate_max_runs: int | None = None,
    locate_estimator: str | None = None,
) -> list[Any]: ...
def analyze(
    dir: _StrPath,
    ec: str = "parabola",
    observed_at: float | None = None,
    radii: list[float] | None = None,
    bootstrap: str = "seeds",
) -> Path:
    """`brittle analyze DIR [--observed-at K] [--radii R,...] [--bootstrap seeds|runs]`: writes DIR/analysis/ (or DIR/analysis-at-K/, each with `-R10-R20` for a choice of radii and `-by-runs` for `bootstrap = "runs"`) and returns the path of its summary.json."""
def material(config: Config, seeds: int = 10, strengths: bool = False) -> dict[str, Any]:
    """`brittle material`: the lattice of `config` as an elastic material over seeds 1..=seeds (material.json as a dict); with `strengths`, the platen tests' strengths too."""
