"""sphkit.load and sphkit.Simulation: a scene's run driven from Python (docs/python.md)."""
from __future__ import annotations

import difflib
import json
import math
import numbers
import os
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping, MutableMapping, NamedTuple, Optional, Union

import numpy as np

from . import _core
from ._errors import SceneError
from ._views import ParticleArray, wrap

#: The build's real type: the dtype of every float particle array (float32 unless sphkit was
#: built with SPH_USE_DOUBLE).
REAL = np.float32 if _core.real_size == 4 else np.float64
_MAX_STEPS = 2**63 - 1  # step(n): the core counts in 64 bits


def _real_values(value, what: str) -> np.ndarray:
    """``value`` as a numpy array of real numbers for add_particles, or ValueError naming ``what``
    (numpy would drop a complex number's imaginary part with only a warning)."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as e:
        raise ValueError(f"add_particles: {what} must be real numbers: {e}") from None
    if a.dtype == object:  # ragged or mixed input: converted by numpy below, which names the problem
        return a
    if a.dtype.kind not in "biuf":
        raise ValueError(f"add_particles: {what} must be real numbers, got {a.dtype} values")
    return a

PathLike = Union[str, "os.PathLike[str]"]
SceneLike = Union[PathLike, Mapping[str, Any], None]


def _jsonable(v):
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, os.PathLike):
        return os.fspath(v)
    raise TypeError(f"{type(v).__name__} is not a JSON value")


def _non_finite(value, path: str = "") -> Iterator[str]:
    """The problems of the NaN and infinite numbers in a scene value, each with its JSON path:
    JSON has no such numbers, so json.dumps would write a text the scene reader refuses as a whole
    ("not valid JSON"), without saying where."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            yield from _non_finite(v, f"{path}/{k}")
    elif isinstance(value, (list, tuple, np.ndarray)):
        for i, v in enumerate(value):
            yield from _non_finite(v, f"{path}/{i}")
    elif isinstance(value, (numbers.Real, np.generic)) and not isinstance(value, (bool, np.bool_)):
        try:
            x = float(value)
        except (TypeError, ValueError):
            return
        if not math.isfinite(x):
            yield f"{path or '/'}: must be a finite number, got {x}"


def _refuse_non_finite(value, path: str, source: str) -> None:
    problems = list(_non_finite(value, path))
    if problems:
        n = len(problems)
        raise SceneError(f"{source}: invalid scene ({n} problem{'s' if n > 1 else ''}):\n  " + "\n  ".join(problems),
                         problems)


def _override_strings(overrides) -> list[str]:
    """`--set` strings ("wcsph.stiffness=200000.0") from a dict or a list of such strings."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        raise TypeError("overrides: a dict {'key.path': value} or a list of 'key.path=value' strings, not one string")
    if isinstance(overrides, Mapping):
        out = []
        for key, value in overrides.items():
            if not isinstance(key, str) or not key:
                raise TypeError(f"overrides: keys are key paths like 'wcsph.stiffness', got {key!r}")
            _refuse_non_finite(value, "/" + key.replace(".", "/"), "overrides")
            try:
                text = json.dumps(value, default=_jsonable)
            except (TypeError, ValueError) as e:
                raise TypeError(f"overrides: {key}: {e}") from None
            out.append(f"{key}={text}")
        return out
    out = list(overrides)
    for o in out:
        if not isinstance(o, str):
            raise TypeError(f"overrides: 'key.path=value' strings, got {o!r}")
    return out


def load(scene: SceneLike = None, overrides: Union[Mapping[str, Any], Iterable[str], None] = None, *,
         resume: Optional[PathLike] = None) -> "Simulation":
    """Loads a scene and builds its simulation, as ``sphkit run`` does before its first step.

    ``scene``: the path of a scene file (docs/scene-format.md), a dict in the same format, or
    ``None`` for the built-in 2D dam break (``scenes/dam_break_2d.json``).

    ``overrides``: ``{"wcsph.stiffness": 2e5, "fluids.0.spacing": 0.01}``: each key path is a
    ``--set`` key (object keys and array indices joined by dots), each value any JSON value (it
    replaces what the scene says). A list of ``"key.path=value"`` strings works as on the command
    line. ``resume``: a checkpoint (``sim.save_checkpoint`` or ``sphkit run --checkpoint-every``)
    of the same scene with the same overrides; the run continues from it bit for bit.

    Raises :class:`sphkit.SceneError` listing every problem with its JSON path (unknown keys,
    wrong types, values out of range, impossible geometry, too many particles for the memory),
    :class:`sphkit.CheckpointError` for a checkpoint that does not fit.
    """
    ov = _override_strings(overrides)
    res = "" if resume is None else os.fspath(resume)
    if scene is None:
        core = _core.load_default(ov, res)
    elif isinstance(scene, Mapping):
        _refuse_non_finite(scene, "", "scene (dict)")
        core = _core.load_text(json.dumps(scene, default=_jsonable), "scene (dict)", ov, res)
    elif isinstance(scene, (str, os.PathLike)):
        core = _core.load_file(os.fspath(scene), ov, res)
    else:
        raise TypeError(f"scene: a path, a dict or None, got {type(scene).__name__}")
    return Simulation(core)


class Simulation:
    """A scene's simulation: the runner of ``sphkit run`` (solver, emitters, sinks, probes, clock,
    frame schedule, divergence guard). Made by :func:`sphkit.load`.

    Units are SI throughout: m, s, kg, Pa (2D: masses per metre of depth).

    Steps follow the frame schedule of ``sphkit run``: each step is capped at the next frame time
    (k / fps) and at the end time, so the trajectory does not depend on what is written, and
    ``sim.run(T)`` gives bit for bit the state of ``sphkit run --end-time T`` with the same frame
    rate. Stepping releases the GIL and uses the threads of ``sphkit run``
    (:func:`sphkit.set_threads`).
    """

    def __init__(self, core: "_core.Simulation"):
        self._core = core
        self._particles = Particles(self)
        self._params = Params(self)
        self._in_callback = False

    # --- what it is ---
    @property
    def dimension(self) -> int:
        """2 or 3, the scene's."""
        return self._core.dimension

    @property
    def name(self) -> str:
        """The scene's name."""
        return self._core.name

    @property
    def solver(self) -> str:
        """The solver's registry name ("wcsph")."""
        return self._core.solver

    @property
    def scene(self) -> dict:
        """The resolved scene: every key with its default filled in (what ``sphkit info`` prints)."""
        return json.loads(self._core.resolved_scene)

    @property
    def domain(self) -> tuple[np.ndarray, np.ndarray]:
        """The domain box, (lower corner, upper corner), m, in the build's real type (as the solver holds it)."""
        lo, hi = self._core.domain
        return np.array(lo, dtype=REAL), np.array(hi, dtype=REAL)

    @property
    def particle_mass(self) -> float:
        """Mass of a particle of the scene's lattice, kg (2D: kg/m): what :meth:`add_particles` gives."""
        return self._core.lattice_particle_mass

    # --- the clock ---
    @property
    def time(self) -> float:
        """Simulated time, s."""
        return self._core.time

    @property
    def step_count(self) -> int:
        """Steps taken since the start of the run (a resumed run counts from its start)."""
        return self._core.step_count

    @property
    def end_time(self) -> float:
        """The end time, s (the scene's ``time.end``; :meth:`run` sets it to its ``until``)."""
        return self._core.end_time

    @end_time.setter
    def end_time(self, t: float) -> None:
        self._core.reschedule(float(t), self._core.fps)

    @property
    def fps(self) -> float:
        """Frames per second of simulated time (the scene's ``output.fps``; :meth:`run`'s ``every``
        sets it to 1/every). Frame times cap the steps."""
        return self._core.fps

    @fps.setter
    def fps(self, f: float) -> None:
        self._core.reschedule(self._core.end_time, float(f))

    @property
    def finished(self) -> bool:
        """True once the clock has reached the end time."""
        return self._core.finished

    # --- stepping ---
    def _not_in_callback(self, what: str) -> None:
        if self._in_callback:
            raise RuntimeError(f"{what}() inside a run() callback: a callback may read and change the particles and "
                               "parameters, but stepping is run()'s")

    def step(self, n: int = 1) -> dict:
        """Takes ``n`` steps along the frame schedule (each capped at the next frame time and at the
        end time; past the end time, uncapped). Returns the last step's figures: ``dt`` (s),
        ``max_speed`` (m/s) and the density error max, mean and 99th percentile of
        max(rho/rho0 - 1, 0). Raises :class:`sphkit.DivergenceError` if the run blows up."""
        self._not_in_callback("step")
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 0 <= n <= _MAX_STEPS:
            raise ValueError(f"step(n): n must be an integer in [0, 2**63 - 1], got {n!r}")
        return self._core.step(int(n))

    def run(self, until: Optional[float] = None, every: Optional[float] = None,
            callback: Optional[Callable[["Simulation"], Any]] = None) -> None:
        """Runs to simulated time ``until`` (s; default: the end time), which becomes the end time.

        ``every`` (s) sets the frame interval (the frame rate becomes 1/every, rounded to a whole
        number when within 1e-9 of one: ``every=0.01`` gives the frames of ``sphkit run --fps 100``);
        by default the frame rate stays (the scene's ``output.fps`` at first, 30 by default).

        ``callback(sim)`` is called at every frame, as ``sphkit run`` writes frames: at the current
        time when it is a frame time not yet reached (t = 0 at the start), at each multiple of
        ``every``, and at ``until`` when that is not one. It may read and change the particles
        (views, :meth:`add_particles`, :meth:`remove_particles`) and the parameters, and write
        files; an exception in it stops the run and propagates. The trajectory is that of
        ``sphkit run --end-time until --fps 1/every``, with or without a callback.

        Ctrl-C stops the run after the current step (KeyboardInterrupt)."""
        self._not_in_callback("run")
        until = self.end_time if until is None else float(until)
        if not (math.isfinite(until) and until > 0):
            raise ValueError(f"run(until): until must be a time > 0 s, got {until!r}")
        if until < self.time - 1e-9 * max(1.0, until):
            raise ValueError(f"run(until): until = {until} s is before the current time {self.time} s")
        fps = self.fps
        if every is not None:
            every = float(every)
            if not (math.isfinite(every) and every > 0):
                raise ValueError(f"run(every): every must be an interval > 0 s, got {every!r}")
            fps = 1.0 / every
            whole = round(fps)
            if whole > 0 and abs(fps - whole) <= 1e-9 * whole:
                fps = float(whole)
        if callback is not None and not callable(callback):
            raise TypeError(f"run(callback): a function of the simulation, got {type(callback).__name__}")
        self._core.reschedule(until, fps)
        if callback is None:
            self._core.run(False)
            return
        while True:
            frames, finished = self._core.run(True)
            for _ in range(frames):
                self._in_callback = True
                try:
                    callback(self)
                finally:
                    self._in_callback = False
            if finished:
                return

    # --- the particles ---
    @property
    def particles(self) -> "Particles":
        """The particle arrays as numpy views of the simulation's memory (see :class:`Particles`)."""
        return self._particles

    def add_particles(self, position, velocity=None) -> np.ndarray:
        """Adds particles at ``position`` (m, an (n, D) array, or one point of D values) with
        ``velocity`` (m/s, same shape, or one velocity for all; default 0). They get the mass of the
        scene's lattice (:attr:`particle_mass`) and the rest density, take part from the next step
        on, and are not counted as ``particles_emitted`` in the summary (that counts the scene's
        emitters). Returns their ids (uint64). Views taken before are stale afterwards.

        Raises ValueError, adding nothing, for shapes that do not fit, values that are not finite
        or positions outside the domain."""
        d = self.dimension
        x = np.array(_real_values(position, "position"), dtype=REAL, ndmin=2, copy=True)
        if x.ndim != 2 or x.shape[1] != d:
            raise ValueError(f"add_particles: position must be an (n, {d}) array (m), got shape "
                             f"{np.shape(position)}")
        if velocity is None:
            v = np.zeros_like(x)
        else:
            v = np.asarray(_real_values(velocity, "velocity"), dtype=REAL)
            try:
                v = np.array(np.broadcast_to(v, x.shape), dtype=REAL)
            except ValueError:
                raise ValueError(f"add_particles: velocity must have the shape of position {x.shape} (or be one "
                                 f"velocity of {d} values), got {np.shape(velocity)}") from None
        for name, a in (("position", x), ("velocity", v)):
            bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
            if bad.size:
                raise ValueError(f"add_particles: particle {bad[0]} has a non-finite {name} {a[bad[0]].tolist()}")
        lo, hi = self._core.domain
        lo, hi = np.array(lo, dtype=REAL), np.array(hi, dtype=REAL)
        out = np.flatnonzero(((x < lo) | (x > hi)).any(axis=1))
        if out.size:
            raise ValueError(f"add_particles: particle {out[0]} at {x[out[0]].tolist()} is outside the domain "
                             f"{lo.tolist()} .. {hi.tolist()}")
        return np.asarray(self._core.add_particles(x, v), dtype=np.uint64)

    def remove_particles(self, ids) -> int:
        """Removes the particles with these ids (``sim.particles.id`` values; any order, duplicates
        allowed). Returns how many were removed. Views taken before are stale afterwards.

        Raises ValueError, removing nothing, for an id that no particle has."""
        a = np.asarray(ids)
        if a.size == 0:
            return 0
        if a.dtype == bool or not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"remove_particles: ids must be integers (sim.particles.id values), got dtype {a.dtype}")
        if (a < 0).any():
            raise ValueError(f"remove_particles: ids are >= 0, got {int(a.min())}")
        return self._core.remove_particles(a.astype(np.uint64).ravel().tolist())

    # --- files ---
    def write_frame(self, path: PathLike, format: Optional[str] = None) -> Path:
        """Writes the particles as one frame in a format of ``sphkit run``: ``"vtk"`` (.vtu),
        ``"ply"`` or ``"csv"`` (default: from the file's extension), with the scene's
        ``output.fields``, atomically (a crash never leaves a torn file). Creates missing parent
        folders. Returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        self._core.write_frame(os.fspath(p), format or "")
        return p

    def save_checkpoint(self, path: PathLike) -> Path:
        """Writes a checkpoint (the ``.sphc`` of ``sphkit run --checkpoint-every``), atomically;
        ``sphkit.load(scene, overrides, resume=path)`` or ``sphkit run SCENE --resume path``
        continues from it bit for bit. Creates missing parent folders. Returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        self._core.save_checkpoint(os.fspath(p))
        return p

    # --- reports ---
    def summary(self) -> dict:
        """The summary ``sphkit run --json`` prints, for the steps taken through this object:
        particles, steps, total_steps, sim_time (s), wall_time_s, particle_steps_per_s, the density
        errors in % (mean_density_error_pct, p99_density_error_pct, max_density_error_pct),
        output_dir (the folder of the last :meth:`write_frame`, or None), frames (written by
        :meth:`write_frame`), formats, threads, particles_emitted, particles_removed (by the
        scene's emitters and sinks), scene, dimension, solver, solver_diagnostics."""
        return json.loads(self._core.summary_json())

    def diagnostics(self) -> dict[str, float]:
        """The solver's named figures of the current state (WCSPH: ``sound_speed`` in m/s,
        ``stiffness`` in m²/s², ...), as in the summary's ``solver_diagnostics``."""
        return {key: value for key, value, _unit, _doc in self._core.diagnostics()}

    def probes(self) -> dict[str, np.ndarray]:
        """The scene's probes sampled so far: ``"t"`` (s) and one array per probe (Pa for pressure
        probes, m for water heights), one value per sample (as ``probes.csv``)."""
        names, rows = self._core.probes()
        table = np.array(rows, dtype=np.float64).reshape(len(rows), len(names) + 1)
        return {"t": table[:, 0], **{n: table[:, i + 1] for i, n in enumerate(names)}}

    def solid_forces(self) -> dict[str, np.ndarray]:
        """The loads of the fluid on the scene's solids so far, as ``solid_forces.csv``: at every
        frame after t = 0 one row per solid, ``"t"`` (s), ``"solid"`` (its index in ``solids``),
        the force ``"fx"``, ``"fy"`` (, ``"fz"``) in N (N/m in 2D) and the torque about the
        solid's reference point (the centre of its bounding box) in N m, ``"tz"`` in 2D, ``"tx"``,
        ``"ty"``, ``"tz"`` in 3D; each the mean over the steps since the previous frame, weighted
        by their time steps. Empty arrays without solids."""
        names, rows = self._core.solid_forces()
        table = np.array(rows, dtype=np.float64).reshape(len(rows), len(names))
        return {n: table[:, i] for i, n in enumerate(names)}

    @property
    def params(self) -> "Params":
        """The solver's parameters, by their ``--set`` names (see :class:`Params`)."""
        return self._params

    def __repr__(self) -> str:
        return (f"<sphkit.Simulation {self.name!r} ({self.dimension}D, {self.solver}): {self._core.particle_count} "
                f"particles, t = {self.time:.6g} s of {self.end_time:.6g} s, {self.step_count} steps>")

    def __reduce__(self):
        raise TypeError("a sphkit.Simulation cannot be pickled: save_checkpoint() it and load(scene, resume=...)")


class Particles:
    """The particle arrays of a simulation, each a :class:`sphkit.ParticleArray`: a numpy view of
    the simulation's own memory (no copy), shape (N, D) for vectors and (N,) for scalars, dtype
    :data:`sphkit.REAL` (``id``: uint64).

    The view rule: every attribute access returns a fresh view of the current arrays. A view stays
    valid until the arrays change: adding or removing particles, or a step (each step reorders
    the particles by grid cell, so index i may be another particle afterwards; ``id`` tells them
    apart). Using a stale view raises :class:`sphkit.StaleViewError`; it never reads freed memory.
    So read ``sim.particles.position`` after each step rather than keeping it.

    ``position`` and ``velocity`` are writable: a change takes effect in the next step. The others
    are read-only (the solver recomputes them).

    Besides the attributes below, every array a solver registers is an attribute and an item:
    ``sim.particles["name"]``; :meth:`fields` lists them all.
    """

    __slots__ = ("_sim",)

    def __init__(self, sim: Simulation):
        self._sim = sim

    def __len__(self) -> int:
        return self._sim._core.particle_count

    def fields(self) -> list[str]:
        """The names of every particle array: the built-in ones, then the solver's."""
        return [f[0] for f in self._sim._core.fields()]

    def info(self) -> dict[str, dict]:
        """Per array: ``components`` (1 or D), ``dtype``, ``state`` (carried between steps, else
        recomputed within a step) and ``writable``."""
        return {name: {"components": comps, "dtype": np.dtype(np.uint64 if is_id else REAL), "state": state,
                       "writable": writable}
                for name, comps, is_id, state, writable in self._sim._core.fields()}

    def __getitem__(self, name: str) -> ParticleArray:
        array, token = self._sim._core.view(name)
        return wrap(array, token)

    def __getattr__(self, name: str) -> ParticleArray:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(e.args[0] if e.args else name) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.fields()))

    def __contains__(self, name: str) -> bool:
        return name in self.fields()

    def copy(self, names: Optional[Iterable[str]] = None) -> dict[str, np.ndarray]:
        """Copies of the arrays (all, or those named), independent of the simulation."""
        return {n: self[n].copy() for n in (self.fields() if names is None else names)}

    @property
    def position(self) -> ParticleArray:
        """Positions, m, (N, D), writable."""
        return self["position"]

    @property
    def velocity(self) -> ParticleArray:
        """Velocities, m/s, (N, D), writable."""
        return self["velocity"]

    @property
    def acceleration(self) -> ParticleArray:
        """Accelerations of the last step, m/s², (N, D), read-only."""
        return self["acceleration"]

    @property
    def density(self) -> ParticleArray:
        """Densities, kg/m³, (N,), read-only."""
        return self["density"]

    @property
    def pressure(self) -> ParticleArray:
        """Pressures, Pa, (N,), read-only."""
        return self["pressure"]

    @property
    def mass(self) -> ParticleArray:
        """Masses, kg (2D: kg per metre of depth), (N,), read-only."""
        return self["mass"]

    @property
    def id(self) -> ParticleArray:
        """Stable ids (uint64), (N,), read-only: never reused, unchanged by reordering."""
        return self["id"]

    def __repr__(self) -> str:
        return f"<sphkit.Particles: {len(self)} particles; arrays {', '.join(self.fields())}>"


class Param(NamedTuple):
    """One parameter: ``name`` (the ``--set`` key), ``value``, ``kind`` (number, integer, boolean,
    choice, vector, flags), ``unit``, ``doc``, ``range`` (text, e.g. ">= 0 (0: automatic)"),
    ``low`` / ``high`` (the range's ends; NaN for non-numbers), ``live`` (may change between
    steps), ``choices`` (for a choice) and ``components`` (for vectors and flags: D)."""

    name: str
    value: Any
    kind: str
    unit: str
    doc: str
    range: str
    low: float
    high: float
    live: bool
    choices: tuple
    components: int


class Params(MutableMapping):
    """The solver's parameters (the common ones, then its own), named as in ``--set`` and the
    overrides: ``sim.params["wcsph.stiffness"]``, ``sim.params["gravity"]``,
    ``sim.params["time.cfl_factor"]``.

    Reading gives the current value (numbers as float, integers as int, booleans as bool, choices
    as their name, vectors and flags as tuples of D values). Assigning changes a live parameter
    between steps (it takes effect in the next one) with the scene's rules: its range, then the
    solver's rules between parameters; otherwise nothing changes and ValueError says why in the
    scene's words (``/wcsph/alpha: must be >= 0, got -1``); a value of the wrong type is a
    TypeError. Parameters that are not live are fixed when the solver is built: give them in the
    overrides of :func:`sphkit.load`. :meth:`info` and :meth:`describe` give units, ranges and docs.
    """

    def __init__(self, sim: Simulation):
        self._sim = sim

    def describe(self) -> list[Param]:
        """Every parameter with its value, unit, range, doc and whether it is live."""
        return [Param(d["name"], d["value"], d["kind"], d["unit"], d["doc"], d["range"], d["low"], d["high"],
                      d["live"], tuple(d["choices"]), d["components"]) for d in self._sim._core.params()]

    def info(self, name: str) -> Param:
        """One parameter's description."""
        for p in self.describe():
            if p.name == name:
                return p
        raise self._unknown(name)

    def _unknown(self, name) -> KeyError:
        names = [p.name for p in self.describe()]
        near = difflib.get_close_matches(str(name), names, n=3)
        hint = f" (did you mean {', '.join(near)}?)" if near else f" (parameters: {', '.join(names)})"
        return KeyError(f"no parameter {name!r}{hint}")

    def __getitem__(self, name: str):
        try:
            return self._sim._core.get_param(name)
        except KeyError:
            raise self._unknown(name) from None

    def __setitem__(self, name: str, value) -> None:
        p = self.info(name)
        path = "/" + name.replace(".", "/")

        def number(v, what="a number"):
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real):
                raise TypeError(f"{path}: must be {what}, got {type(v).__name__} {v!r}")
            if what == "an integer" and not isinstance(v, numbers.Integral):
                raise TypeError(f"{path}: must be an integer, got {type(v).__name__} {v!r}")
            return float(v)

        def flag(v):
            if not isinstance(v, (bool, np.bool_)):
                raise TypeError(f"{path}: must be true or false, got {type(v).__name__} {v!r}")
            return 1.0 if v else 0.0

        def many(v, one):
            if isinstance(v, (str, bytes)) or not hasattr(v, "__len__") or len(v) != p.components:
                raise TypeError(f"{path}: must be {p.components} values (one per axis), got {v!r}")
            return [one(x) for x in v]

        if p.kind == "choice":
            if not isinstance(value, str):
                raise TypeError(f"{path}: must be one of {', '.join(map(repr, p.choices))}, got "
                                f"{type(value).__name__} {value!r}")
            self._sim._core.set_param(name, [], value)
            return
        numbers_ = {"number": lambda: [number(value)], "integer": lambda: [number(value, "an integer")],
                    "boolean": lambda: [flag(value)], "vector": lambda: many(value, number),
                    "flags": lambda: many(value, flag)}[p.kind]()
        self._sim._core.set_param(name, numbers_, "")

    def __delitem__(self, name: str) -> None:
        raise TypeError("parameters cannot be deleted")

    def __iter__(self) -> Iterator[str]:
        return iter([p.name for p in self.describe()])

    def __len__(self) -> int:
        return len(self.describe())

    def __contains__(self, name) -> bool:
        return any(p.name == name for p in self.describe())

    def __repr__(self) -> str:
        rows = [f"  {p.name:<32} {p.value!s:<24} {p.unit:<7} {'live' if p.live else ''}" for p in self.describe()]
        return "<sphkit.Params:\n" + "\n".join(rows) + "\n>"


def set_threads(n: int) -> None:
    """Threads of the steps, as ``sphkit run --threads n``; 0 restores the default (OMP_NUM_THREADS,
    else every core). Results are bitwise the same for any thread count."""
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 0 <= n <= _core.max_threads:
        raise ValueError(f"set_threads(n): n must be an integer in [0, {_core.max_threads}], got {n!r}")
    _core.set_threads(int(n))


def threads() -> int:
    """Threads the steps use."""
    return _core.threads()
