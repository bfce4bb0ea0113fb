"""The Python package against the command line: the same checks of a
configuration, the same files of a run, the same state from stepping.
Needs the `brittle` binary (BRITTLE, or the workspace's target/release)."""

import json
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import brittle

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("BRITTLE", ROOT / "target" / "release" / "brittle"))

# A small, short run: R = 8 cm, 1 ms (≈ 1,000 steps, under a second).
SMALL = dict(radius=8.0, energy=2e7, duration=1e-3)
SMALL_FLAGS = ["--radius", "8", "--energy", "2e7", "--duration", "1e-3"]


def cli(*args, cwd=None):
    if not BIN.exists():
        pytest.fail(f"no brittle binary at {BIN}: cargo build --release first, or set BRITTLE")
    return subprocess.run([str(BIN), *args], capture_output=True, text=True, cwd=cwd)


# --- Config -----------------------------------------------------------------


@pytest.mark.parametrize(
    "keys, flag, words",
    [
        (dict(cell_size=-1.0), "cell_size=-1.0", "invalid `cell_size` = -1: must be a finite number > 0"),
        (dict(beam_model="rubber"), 'beam_model="rubber"', "beam_model"),
        (dict(radus=3.0), "radus=3.0", "unknown field `radus`"),
        (dict(radius="big"), 'radius="big"', "invalid type: string \"big\", expected a number"),
        (dict(impact_speed=100.0), "impact_speed=100.0", "invalid `impact_speed`"),
    ],
)
def test_config_refuses_what_the_cli_refuses_with_the_same_words(tmp_path, keys, flag, words):
    with pytest.raises(ValueError) as e:
        brittle.Config(**keys)
    assert words in str(e.value)
    out = cli("run", "--out", str(tmp_path / "o"), "--set", flag)
    assert out.returncode == 2, out.stderr
    assert words in out.stderr, out.stderr
    assert not (tmp_path / "o").exists()


def test_a_config_without_the_integrator_warns_unless_written_by_a_run():
    with pytest.warns(UserWarning, match="does not name `integrator` or `bonded_overlap`"):
        c = brittle.Config.from_toml("radius = 10.0\n")
    assert c.to_dict()["integrator"] == "verlet"
    assert c.to_dict()["bonded_overlap"] == "bed"
    # A run folder's config.toml from before the keys: Gear and the clip, silently.
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        old = brittle.Config.from_toml("radius = 10.0\n", written=True)
        assert old.to_dict()["integrator"] == "gear"
        assert old.to_dict()["bonded_overlap"] == "clip"
        brittle.Config.from_toml(c.to_toml())


def test_config_lists_its_keys_with_units_and_defaults():
    keys = brittle.Config.keys()
    # Every key a configuration has, and no other.
    assert set(keys) == set(brittle.Config().to_dict())
    assert keys["radius"]["unit"] == "cm" and keys["radius"]["default"] == "20"
    assert keys["beam_modulus"]["unit"] == "dyne/cm²"
    assert "radius (cm), default 20" in brittle.Config.help("radius")
    with pytest.raises(ValueError, match="radus"):
        brittle.Config.help("radus")


def test_config_round_trips_and_reads_like_a_config_toml():
    c = brittle.Config(**SMALL)
    assert c["radius"] == 8.0 and c["energy"] == 2e7 and c["duration"] == 1e-3
    assert brittle.Config.from_toml(c.to_toml()) == c
    # A value of the wrong type in a file: said in words, not Rust's.
    with pytest.raises(ValueError, match="expected a number") as bad:
        brittle.Config.from_toml('radius = "big"\n', written=True)
    assert "f64" not in str(bad.value)
    assert c.replace(duration=None) == brittle.Config(radius=8.0, energy=2e7)
    assert brittle.Config().to_dict()["duration"] is None  # unset keys are listed, as None
    # None is the key's default, the projectile's reading too.
    shells = brittle.Config(projectile_mass="shells")
    assert shells.replace(projectile_mass=None) == brittle.Config()
    with pytest.raises(ValueError, match="radus"):
        brittle.Config(radus=None)
    # numpy's numbers are numbers.
    assert brittle.Config(seed=np.int64(3), radius=np.float32(8.0)) == brittle.Config(seed=3, radius=8.0)
    with pytest.raises(ValueError, match="radius"):
        brittle.Config(radius=object())


# --- run --------------------------------------------------------------------


def test_a_run_writes_the_files_the_cli_writes(tmp_path):
    out = cli("run", *SMALL_FLAGS, "--threads", "1", "--out", str(tmp_path / "cli"))
    assert out.returncode == 0, out.stderr
    run = brittle.run(brittle.Config(**SMALL), tmp_path / "py")
    for name in ["fragments.csv", "polygons.csv", "beams.csv", "config.toml"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    cli_frags = brittle.read_table(tmp_path / "cli" / "fragments.csv")
    assert run.fragments.equals(cli_frags)
    assert run.summary["n_fragments"] == len(cli_frags)
    assert run.path == tmp_path / "py"
    # A temporary folder by default: read back, then gone.
    again = brittle.run(brittle.Config(**SMALL))
    assert again.path is None and again.fragments.equals(cli_frags)
    # An existing folder is refused without force, as the CLI does.
    # ... in Python's words: the keyword, not the CLI's flag.
    with pytest.raises(ValueError, match=r"invalid `out` = .*force=True"):
        brittle.run(brittle.Config(**SMALL), tmp_path / "py")
    brittle.run(brittle.Config(**SMALL), tmp_path / "py", force=True)


def test_tables_without_pandas_are_numpy_arrays(tmp_path, monkeypatch):
    brittle.run(brittle.Config(**SMALL), tmp_path / "o", lean=True)
    monkeypatch.setitem(sys.modules, "pandas", None)
    run = brittle.Run(tmp_path / "o")
    f = run.fragments
    assert isinstance(f, np.ndarray) and f.dtype.names[:3] == ("id", "n_polygons", "mass")
    assert f["id"].dtype == np.int64 and f["mass"].dtype == np.float64
    assert run.polygons is None and run.beams is None  # a lean run
    assert abs(f["mass"].sum() - run.summary["total_mass"]) < 1e-9 * run.summary["total_mass"]


# --- Simulation -------------------------------------------------------------


def test_stepping_to_the_end_is_the_run():
    cfg = brittle.Config(**SMALL)
    run = brittle.run(cfg)
    sim = brittle.Simulation(cfg)
    taken = 0
    while not sim.finished:
        taken += sim.step(300)
    assert taken == sim.steps == run.summary["steps"]
    f = sim.fragments()
    for col in ["n_polygons", "mass", "x", "y", "vx", "vy", "kinetic_energy", "internal_kinetic_energy"]:
        assert np.array_equal(f[col], run.fragments[col].to_numpy()), col
    poly = run.polygons
    assert np.array_equal(sim.fragment_of(), poly["fragment"].to_numpy())
    # The same kind of table as Run.fragments, column for column.
    assert type(f) is type(run.fragments) and list(f.columns) == list(run.fragments.columns)
    assert sim.broken().sum() == run.summary["n_broken"]
    # The break log without a folder: beams.csv's *_break columns.
    b = sim.breaks()
    assert len(b["beam"]) == run.summary["n_broken"] and set(b["mode"]) <= {"stretching", "bending"}
    beams = run.beams
    for k, col in [("time", "t_break"), ("strain", "strain_break"), ("energy", "energy_break")]:
        logged = dict(zip(b["beam"].tolist(), b[k].tolist()))
        for beam, v in zip(beams["id"].to_numpy(), beams[col].to_numpy()):
            if int(beam) in logged:
                assert logged[int(beam)] == pytest.approx(v, rel=1e-12, abs=1e-300), (k, beam)
    e = sim.energy_balance()
    assert abs(e["error"]) < 1e-2 * e["initial"]
    assert e["initial"] == pytest.approx(2e7, rel=1e-12)
    # The temporary folder is gone; its crack tables and pictures stay.
    assert run.path is None
    assert len(run.crack_sides["beam"]) == run.summary["n_broken"]
    assert len(run.cracks["class"]) >= 1
    assert run.pictures["crack.png"][:8] == b"\x89PNG\r\n\x1a\n"


def test_a_stepped_simulation_writes_the_run_folder(tmp_path):
    """Stepped from Python to the end and written: the CLI's folder, file
    for file (the summary but for its clock fields)."""
    out = cli("run", *SMALL_FLAGS, "--threads", "1", "--out", str(tmp_path / "cli"))
    assert out.returncode == 0, out.stderr
    sim = brittle.Simulation(brittle.Config(**SMALL))
    sim.step(to_end=True)
    run = brittle.write(sim, tmp_path / "py")
    assert isinstance(run, brittle.Run) and run.path == tmp_path / "py"
    cli_files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == cli_files
    for name in cli_files:
        if name != "summary.json":
            assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    clock = {"wall_seconds", "polygon_steps_per_second", "stage_seconds"}
    mine = {k: v for k, v in run.summary.items() if k not in clock}
    theirs = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert mine == {k: v for k, v in theirs.items() if k not in clock}
    # The same summary without writing a folder.
    now = {k: v for k, v in sim.summary().items() if k not in clock}
    assert now == mine
    with pytest.raises(ValueError, match="force=True"):
        brittle.write(sim, tmp_path / "py")


def test_force_replaces_only_a_run_folder(tmp_path):
    """force=True replaces a run folder, never a folder of the user's own
    files: refused with a ValueError naming what is there, left as it was."""
    sim = brittle.Simulation(brittle.Config(**SMALL))
    sim.step(50)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="notes.txt"):
        brittle.write(sim, mine, force=True)
    with pytest.raises(ValueError, match="notes.txt"):
        brittle.run(brittle.Config(**SMALL), mine, force=True)
    assert (mine / "notes.txt").read_text() == "mine"
    # A run folder is replaced.
    first = brittle.write(sim, tmp_path / "run")
    sim.step(50)
    again = brittle.write(sim, tmp_path / "run", force=True)
    assert again.summary["steps"] == first.summary["steps"] + 50


def test_state_arrays_and_threads():
    cfg = brittle.Config(**SMALL)
    one, two = brittle.Simulation(cfg), brittle.Simulation(cfg, threads=2)
    n = one.n_polygons
    assert one.positions().shape == (n, 3) and one.velocities().shape == (n, 3)
    assert one.masses().shape == (n,) and one.beam_ends().shape == (one.n_beams, 2)
    # The projectile moves at t = 0, the rest of the disc is at rest.
    assert (np.abs(one.velocities()[:, 0]) > 0).sum() >= 1
    one.step(400)
    two.step(400)
    assert np.array_equal(one.positions(), two.positions())
    assert np.array_equal(one.velocities(), two.velocities())
    assert one.time == pytest.approx(400 * one.dt, rel=1e-12)
    # A copy: stepping does not change an array already returned.
    x = one.positions()
    one.step(10)
    assert not np.array_equal(x, one.positions())
    for bad in [0, 10**6]:
        with pytest.raises(ValueError, match="threads"):
            brittle.Simulation(cfg, threads=bad)


def test_the_gil_is_released_while_stepping():
    """Another Python thread runs *during* a step: it stamps the clock, and
    some stamps fall well inside the step's own interval. (Counting alone
    would not do: when the step returns, the waiting thread takes the GIL
    and counts before the main thread reads.)"""
    sim = brittle.Simulation(brittle.Config(radius=12.0, energy=4e7))
    stamps = []
    stop = threading.Event()
    started = threading.Event()

    def spin():
        started.set()
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=spin)
    t.start()
    started.wait()
    t0 = time.perf_counter()
    sim.step(400)  # one piece: no GIL taken back inside it
    t1 = time.perf_counter()
    stop.set()
    t.join()
    margin = 0.2 * (t1 - t0)
    inside = [s for s in stamps if t0 + margin < s < t1 - margin]
    # With the GIL held the other thread could not stamp inside.
    assert len(inside) > 100, (len(inside), t1 - t0)


def test_a_blow_up_raises_blowup():
    # Gear at 1e-5 s, far past its bound (Verlet's is 6.4 × larger).
    sim = brittle.Simulation(brittle.Config(radius=6.0, time_step=1e-5, integrator="gear"))
    assert any("time_step" in w for w in sim.warnings())
    with pytest.raises(brittle.BlowUp, match="numerical blow-up"):
        sim.step(to_end=True)
    with pytest.raises(brittle.BlowUp):
        brittle.run(brittle.Config(radius=6.0, time_step=1e-5, integrator="gear"))


# --- sweep and analyze --------------------------------------------------------


def test_a_locate_sweep_mirrors_the_cli(tmp_path):
    opts = dict(radii=[4.0], energies=[2e6, 1e7, 5e7], seeds=2, set=dict(duration=1e-3), jobs=2,
                lean=True, locate_width=0.25, locate_max_runs=10)
    ran = brittle.sweep(tmp_path / "l", **opts)
    assert len(ran) == 10 and all(o == "ran" for _, o, _ in ran)
    (st,) = brittle.sweep(tmp_path / "l", status=True, **opts)
    assert st["spent"] == 10 and st["budget"] == 10 and "budget" in st["done"]
    assert st["pending"] == [] and len(st["rounds"]) >= 2
    assert {p["observable"] for p in st["peaks"]} == {"m_second", "m2_over_m1"}
    # The CLI finds the same locate done: nothing runs.
    out = cli("sweep", "--out", str(tmp_path / "l"), "--radii", "4", "--energies", "2e6,1e7,5e7",
              "--seeds", "2", "--set", "duration=1e-3", "--lean", "--locate-width", "0.25",
              "--locate-max-runs", "10")
    assert out.returncode == 0 and "done: run budget spent" in out.stdout, out.stdout + out.stderr
    with pytest.raises(ValueError, match="locate.width"):
        brittle.sweep(tmp_path / "m", radii=[4.0], energies=[1e6, 2e6, 3e6], locate_width=2.0)


def test_sweep_status_and_analyze_mirror_the_cli(tmp_path):
    opts = dict(radii=[6.0], energies=[1e7, 2e7], seeds=2, set=dict(duration=1e-3), jobs=2, lean=True)
    first = brittle.sweep(tmp_path / "s", **opts)
    assert [o for _, o, _ in first] == ["ran"] * 4
    assert {n for n, _, _ in first} == {f"R6_E{e}_seed{s}" for e in ["1e7", "2e7"] for s in [1, 2]}
    again = brittle.sweep(tmp_path / "s", **opts)
    assert [o for _, o, _ in again] == ["already finished"] * 4
    (st,) = brittle.sweep(tmp_path / "s", status=True, **opts)
    assert st["planned"] == st["finished"] == 4 and st["seconds_left"] == 0
    # The CLI resumes the same folder: nothing left to run.
    out = cli("sweep", "--out", str(tmp_path / "s"), "--radii", "6", "--energies", "1e7,2e7",
              "--seeds", "2", "--set", "duration=1e-3", "--lean", "--jobs", "2")
    assert out.returncode == 0 and "0 run now, 4 already finished" in out.stdout, out.stdout + out.stderr
    a = brittle.analyze(tmp_path / "s")
    assert (tmp_path / "s" / "analysis" / "report.md").exists()
    assert a["n_runs"] == 4
    # Two energies: no E_c, β or τ, and the dict says why (not only report.md).
    (r,) = a["radii"]
    assert r["ec"] is None and r["beta"] is None and r["tau_mle"] is None
    assert "a peak needs 3" in r["ec_note"]
    assert r["beta_note"] == "E_c not found" and "E_c not found" in r["tau_note"]
    with pytest.raises(ValueError, match="speeds"):
        brittle.sweep(tmp_path / "t", radii=[6.0], energies=[1e7], speeds=[100.0])
    with pytest.raises(ValueError, match="preset"):
        brittle.sweep(tmp_path / "t", preset="nope")
    with pytest.raises(ValueError, match="ec"):
        brittle.analyze(tmp_path / "s", ec="middle")
    # These runs observed nothing: a time they did not observe is refused.
    with pytest.raises(ValueError, match="observed_at.*observe_per_radius"):
        brittle.analyze(tmp_path / "s", observed_at=5e-4)
    # Only some radii: the folder is named with them; a radius without runs is refused.
    only = brittle.analyze(tmp_path / "s", radii=[6])
    assert only["only_radii"] == [6.0] and only["radii"] == a["radii"]
    assert (tmp_path / "s" / "analysis-R6" / "summary.json").exists()
    with pytest.raises(ValueError, match="radii.*7.*finished runs: 6"):
        brittle.analyze(tmp_path / "s", radii=[7.0])
    # Seeds resampled by default; each energy's runs apart on request, in a folder of its own.
    assert a["resampling"] == "seeds"
    by_runs = brittle.analyze(tmp_path / "s", bootstrap="runs")
    assert by_runs["resampling"] == "runs" and (tmp_path / "s" / "analysis-by-runs" / "summary.json").exists()
    with pytest.raises(ValueError, match="bootstrap.*seeds.*runs"):
        brittle.analyze(tmp_path / "s", bootstrap="energies")


def test_analyze_observed_at_reads_the_runs_earlier(tmp_path):
    """Runs of 1 ms/cm × R observed at 0.2 and 1 ms/cm: read at their end,
    the analysis is the end's; earlier, fewer beams had broken."""
    opts = dict(radii=[3.0], energies=[5e6, 1e7, 2e7], seeds=2, jobs=2, lean=True,
                set=dict(duration_per_radius=1e-3, observe_per_radius=[2e-4, 1e-3]))
    brittle.sweep(tmp_path / "s", **opts)
    end = brittle.analyze(tmp_path / "s")
    at_end = brittle.analyze(tmp_path / "s", observed_at=1e-3)
    early = brittle.analyze(tmp_path / "s", observed_at=2e-4)
    assert (tmp_path / "s" / "analysis-at-2e-4" / "report.md").exists()
    assert early["observed_at"] == 2e-4 and "observed_at" not in end
    frac = lambda a: [p["m_max_frac"]["mean"] for p in a["radii"][0]["points"]]
    assert frac(at_end) == frac(end)
    ed = lambda a: [p["cracking_efficiency"]["mean"] for p in a["radii"][0]["points"]]
    assert all(x <= y for x, y in zip(ed(early), ed(end))) and ed(early) != ed(end)


def test_a_loading_of_ones_own_a_rigid_translation_breaks_nothing():
    """Set every polygon moving at 100 cm/s along x, the projectile's polygon
    too (its velocity is replaced, and E_0 with it): a rigid translation
    stretches no beam, so nothing breaks, the disc moves by v t, and the
    ledger stays balanced because E_0 took the kinetic energy given."""
    cfg = brittle.Config(radius=6.0, projectile_mass="shells", projectile_shells=0, duration=2e-4)
    sim = brittle.Simulation(cfg)
    n, m = sim.n_polygons, sim.masses()
    v = np.zeros((n, 3))
    v[:, 0] = 100.0
    x0 = sim.positions()
    sim.set_velocities(v)
    assert sim.initial_energy == pytest.approx(0.5 * m.sum() * 100.0**2, rel=1e-12)
    taken = sim.step(to_end=True)
    assert taken >= 0.9 * 2e-4 / sim.dt and not sim.broken().any()
    dx = sim.positions() - x0
    assert np.allclose(dx[:, 0], 100.0 * sim.time, rtol=1e-9)
    assert np.abs(dx[:, 1:]).max() < 1e-9
    e = sim.energy_balance()
    assert abs(e["error"]) < 1e-9 * e["initial"]
    with pytest.raises(ValueError, match="velocities"):
        sim.set_velocities(np.zeros((n, 2)))
    with pytest.raises(ValueError, match="velocities"):
        sim.set_velocities(np.full((n, 3), np.nan))


def test_velocities_set_mid_run_keep_the_ledger():
    """Halfway through an impact, the velocities set to what they are: E_0
    does not change, and the run goes on with its ledger balanced (the
    forces are kept; only the Gear's third to fifth derivatives restart)."""
    cfg = brittle.Config(**SMALL)
    sim = brittle.Simulation(cfg)
    sim.step(500)
    e0 = sim.initial_energy
    sim.set_velocities(sim.velocities())
    assert sim.initial_energy == pytest.approx(e0, rel=1e-12)
    sim.step(to_end=True)
    e = sim.energy_balance()
    assert abs(e["error"]) < 1e-2 * e["initial"]


def test_tables_read_without_pandas_keep_their_types(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    (tmp_path / "empty.csv").write_text("")
    assert len(brittle.read_table(tmp_path / "empty.csv")) == 0
    (tmp_path / "t.csv").write_text("id,broken,t_break,mode\n0,false,,\n1,true,1.5e-4,bending\n")
    t = brittle.read_table(tmp_path / "t.csv")
    assert t["id"].dtype == np.int64 and t["broken"].dtype == np.bool_
    assert list(t["broken"]) == [False, True]
    assert np.isnan(t["t_break"][0]) and t["t_break"][1] == 1.5e-4
    assert list(t["mode"]) == ["", "bending"]


def test_a_collision_steps_to_the_cli_files(tmp_path):
    """Another loading through Python: two discs colliding; stepping to the
    end gives fragments.csv's columns, `disc` among them."""
    keys = dict(radius=5.0, loading="collision", collision_speed=400.0, duration=5e-4)
    out = cli("run", "--threads", "1", "--out", str(tmp_path / "c"),
              *[a for k, v in keys.items() for a in ("--set", f"{k}={v!r}".replace("'", '"'))])
    assert out.returncode == 0, out.stderr
    files = brittle.read_table(tmp_path / "c" / "fragments.csv")
    sim = brittle.Simulation(brittle.Config(**keys))
    sim.step(to_end=True)
    f = sim.fragments()
    for col in ["mass", "vx", "disc"]:
        assert np.array_equal(f[col], files[col].to_numpy()), col
    assert set(f["disc"]) == {0, 1}


def test_errors_share_a_base_and_config_pickles():
    import pickle

    assert issubclass(brittle.BlowUp, brittle.Error) and issubclass(brittle.Busy, brittle.Error)
    c = brittle.Config(**SMALL)
    assert pickle.loads(pickle.dumps(c)) == c
    sim = brittle.Simulation(c)
    assert repr(sim).startswith("Simulation(R = 8 cm") and "0 steps" in repr(sim)


def test_messages_are_in_python_words():
    with pytest.raises(ValueError, match="expected a number"):
        brittle.Config(radius="big")
    with pytest.raises(ValueError, match="whole number"):
        brittle.Config(seed=-1)
    with pytest.raises(ValueError, match="invalid `threads` = -1"):
        brittle.Simulation(brittle.Config(**SMALL), threads=-1)
    with pytest.raises(ValueError, match="invalid `n` = -5"):
        brittle.Simulation(brittle.Config(**SMALL)).step(-5)


def test_list_arguments_are_refused_in_python_words(tmp_path):
    """A str or a lone number where `sweep` takes a list: the argument
    named, no Rust type words."""
    for kw, value, words in [
        ("radii", "20", "argument 'radii': a list of numbers, not the str '20'"),
        ("energies", 1e8, "argument 'energies': a list of numbers, not the float 100000000.0"),
        ("speeds", ["fast"], "argument 'speeds': a list of numbers (int or float)"),
        ("seed_list", 3, "argument 'seed_list': a list of whole numbers, not the int 3"),
    ]:
        with pytest.raises(TypeError) as e:
            brittle.sweep(tmp_path / "s", **{kw: value})
        assert words in str(e.value) and "Vec" not in str(e.value), str(e.value)
    # Tuples are lists here.
    brittle.sweep(tmp_path / "t", preset="quick", radii=(10,), seed_list=(1,), status=True)


def test_to_dict_lists_every_key():
    d = brittle.Config().to_dict()
    assert d["duration"] is None and d["impact_speed"] is None
    assert brittle.Config(duration=1e-3).to_dict()["duration"] == 1e-3
    # Every key the command line prints is there.
    out = cli("run", "--print-config")
    keys = {line.split("=")[0].strip() for line in out.stdout.splitlines() if "=" in line and not line.startswith("[")}
    assert keys <= set(d), keys - set(d)


def test_material_of_the_lattice() -> None:
    """`brittle.material` gives what `brittle material` does: per seed and
    means with intervals; the pressed lattice stiffer than the open one;
    E proportional to the beam and contact moduli together."""
    cfg = brittle.Config(radius=5.0)
    m = brittle.material(cfg, seeds=2)
    assert len(m["seeds"]) == 2
    e_open = m["open"]["young"]["value"]
    assert m["pressed"]["young"]["value"] > e_open > 0
    assert m["open"]["young"]["lo"] <= e_open <= m["open"]["young"]["hi"]
    stiff = brittle.material(cfg.replace(beam_modulus=2e9, grain_modulus=2e10), seeds=2)
    assert abs(stiff["open"]["young"]["value"] / e_open - 2.0) < 1e-9
    ring = cfg.replace(specimen="ring", inner_radius=2.0)
    with pytest.raises(ValueError, match="specimen"):
        brittle.material(ring, seeds=1)


def test_material_strengths_from_python() -> None:
    """`brittle.material(strengths=True)` gives the three platen tests'
    strengths as `brittle material --strengths` does: one per seed, the
    compressive above the direct tensile above the Brazilian."""
    m = brittle.material(brittle.Config(radius=6.0), seeds=2, strengths=True)
    by = {s["test"]: s for s in m["strengths"]}
    assert set(by) == {"tension", "brazilian", "compression"}
    assert all(len(s["per_seed"]) == 2 for s in by.values())
    value = {t: s["strength"]["value"] for t, s in by.items()}
    assert value["compression"] > value["tension"] > value["brazilian"] > 0
    assert "strengths" not in brittle.material(brittle.Config(radius=5.0), seeds=1)


def test_a_brazilian_test_from_python() -> None:
    """A platen test stepped from Python: it fails by the stop rule, its
    summary has the Brazilian strength 2F/(pi D h) of its peak, and the
    ledger closes on the platens' work (`input_energy`, the specimen starts
    at rest); tension on a disc is refused naming `platen_mode`."""
    cfg = brittle.Config(radius=5.0, loading="platens")
    sim = brittle.Simulation(cfg, threads=1)
    assert sim.initial_energy == 0.0
    sim.step(to_end=True)
    p = sim.summary()["platens"]
    assert p["failed"] and p["strength_formula"] == "brazilian"
    assert p["strength"] == pytest.approx(2 * p["peak_force"] / (math.pi * 10.0 * 1.0), rel=1e-12)
    e = sim.energy_balance()
    assert sim.input_energy > 0 and abs(e["error"]) < 1e-3 * sim.input_energy
    with pytest.raises(ValueError, match="platen_mode"):
        brittle.Config(loading="platens", platen_mode="tension")
