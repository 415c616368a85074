"""Dashboard state: the user's inputs, the off-loop computation and the snapshot on screen.

No bokeh here. :class:`DashboardState` (``param.Parameterized``) holds every input the controls edit;
each change submits a :class:`Job` (the frozen inputs). Jobs run in worker threads when an event loop is
running (the Panel server; results applied with ``pn.state.execute``) and synchronously otherwise (unit
tests, the ``hushkit report`` command). Rules (docs/DASHBOARD.md):

* **newest request wins**: every job carries a generation number; a result whose generation is not the
  newest is cached but never shown; while a job runs, newer requests are coalesced into one pending job;
* **cache**: :func:`compute_map_snapshot`, :func:`compute_view_snapshot` and :func:`compute_snapshot` keep
  the last results by job
  (``pn.cache``; ``model.scenario`` caches the trajectory, engine state and sources by their own inputs);
* **errors**: an ``InputError`` or any model exception becomes ``error`` (a message for the UI); the last
  good ``snapshot`` stays;
* **not stale**: ``busy`` is True and ``stale`` names the pending inputs whenever the map on screen is not
  the newest request; ``points_busy`` is True while the histories at the observers are still computing.
* **two phases**: a request first computes the map phase (:func:`compute_map_snapshot`: grid metric,
  contour areas, trajectory and emissions, no point histories; ``Snapshot.complete`` False), shows it,
  then the point phase (:func:`compute_view_snapshot`: histories and spectra at the approach reference
  point and the selected observer, EPNL; ``complete`` True; with a baseline pinned, :func:`compute_snapshot`
  adds every named point, which the comparison table lists). A newer request skips the point phase of an
  older one.
* **points alongside**: the point histories (:func:`compute_points`) are computed alongside the map
  phase (and the preview), in a second thread of lower priority; when they are ready as the map phase
  ends, the map and the points are shown together (one update of the page).
* **preview**: with ``preview_spacing`` set (``$HUSHKIT_PREVIEW_SPACING``; off by default), the map
  phase on that coarser grid is computed and shown first (``preview`` True, ``busy`` still True: never
  current); its stages are then cached.

A :class:`Snapshot` is everything the views draw: the model ``Result``, the gridded metric, contour areas,
the selected observer's histories and the tables of :mod:`app.dashboard.tables`. ``DashboardState.timing``
holds wall-clock time stamps (epoch seconds) of the newest request's steps, for the latency measurement of
the browser test (docs/DASHBOARD.md).
"""

from __future__ import annotations

import asyncio
import math
import os
import threading
import time
import traceback
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, fields, replace
from functools import partial

import numpy as np
import panel as pn
import param
from panel.io.state import set_curdoc

from model import scenario as msc
from model.contours import areas_above, grid_axes
from model.engine.catalog import engine_names
from model.errors import InputError
from model.geo import Observers
from model.procedures import PROCEDURES
from model.procedures.approach import ENTRY_PARAMETERS
from model.propagation.propagate import PropagationOptions
from model.sources.registry import LANDING_GEAR_MODELS, SourceOptions
from model.sources.registry import components as registry_components

__all__ = [
    "APPROACHES",
    "approaches",
    "map_components",
    "ATMOSPHERE_PARAMETERS",
    "GRID_SPACINGS",
    "DashboardState",
    "Job",
    "ObserverData",
    "Snapshot",
    "clear_cache",
    "compute_map_snapshot",
    "compute_snapshot",
    "compute_view_snapshot",
    "default_grid_spacing",
    "default_preview_spacing",
    "release_memory",
    "warm_snapshot",
    "warm_up",
]

#: Approach procedures offered by the dashboard (the departures are not part of this product).
def approaches() -> tuple[str, ...]:
    """The registered approach procedures (read when a session starts, so later registrations count)."""
    return tuple(n for n, p in PROCEDURES.items() if p.kind == "approach")


APPROACHES = approaches()
#: Procedure parameters shown in the "Aircraft and atmosphere" group (kept across procedure changes).
ATMOSPHERE_PARAMETERS = ("mass", "delta_isa", "wind_speed", "wind_from", "wind_shear_exponent")
#: The entry point (initial approach fix: distance, height, speed). A procedure change keeps the user's
#: entry point, so that designs are compared from the same place; the shared default
#: (``model.procedures.approach.ENTRY``) is not forced on a procedure with other defaults (multilevel).
ENTRY_POINT_PARAMETERS = ENTRY_PARAMETERS
#: Grid spacings [m] offered in the UI; the model default first.
GRID_SPACINGS = tuple(sorted({float(msc.DEFAULT_GRID.spacing), 400.0, 1000.0, 2000.0}))
#: Environment variable overriding the default grid spacing [m] (cheap grids for UI tests).
GRID_ENV = "HUSHKIT_GRID_SPACING"
METRICS = ("sel", "lamax")
#: Map components: the total, the engine and airframe groups, every component.
def map_components() -> tuple[str, ...]:
    """The map's component choices: the sums, then every registered component (read per session)."""
    return ("total", "engine", "airframe", *registry_components())


MAP_COMPONENTS = map_components()
METRIC_LABELS = {"sel": "SEL [dBA]", "lamax": "LAmax [dBA]"}
ABSORPTION_CHOICES = ("iso9613", "arp5534", "arp866a", "none")
GROUND_CHOICES = ("chien_soroka", "air5662", "none")
GEAR_MODELS = LANDING_GEAR_MODELS
#: Human labels of the option keys (selects, status, exports).
OPTION_LABELS = {
    "iso9613": "ISO 9613-1", "arp5534": "SAE ARP 5534", "arp866a": "SAE ARP 866A", "none": "none",
    "chien_soroka": "Chien–Soroka (impedance ground)", "air5662": "SAE AIR 5662 (lateral attenuation)",
    "sen": "Sen et al.", "fink": "Fink (NASA/FAA)", "guo": "Guo (Boeing)",
}


#: Environment variable setting the grid spacing of a coarse preview map [m] (unset or 0: no preview).
PREVIEW_ENV = "HUSHKIT_PREVIEW_SPACING"
#: A preview grid spacing [m] that suits the default 200 m grid (9 times fewer observers). Served sessions
#: have no preview unless ``$HUSHKIT_PREVIEW_SPACING`` asks for one: on the 2-core machine the preview
#: drew coarse contours 0.26 s sooner but delayed the full map and every other panel by 0.21 s (browser
#: medians of 20 moves, docs/DASHBOARD.md).
PREVIEW_SPACING = 600.0


def default_preview_spacing() -> float | None:
    """Preview grid spacing [m] of served sessions: ``$HUSHKIT_PREVIEW_SPACING`` if set and not 0 (e.g.
    :data:`PREVIEW_SPACING`), else None (no preview)."""
    raw = os.environ.get(PREVIEW_ENV, "").strip()
    if not raw:
        return None
    try:
        value = float(raw)
    except ValueError:
        raise InputError(PREVIEW_ENV, f"{raw!r} is not a number of metres") from None
    if value == 0.0:
        return None
    if not 50.0 <= value <= 5000.0:
        raise InputError(PREVIEW_ENV, f"{value} m is outside 50..5000 m (0: no preview)")
    return value


def default_grid_spacing() -> float:
    """Grid spacing [m]: ``$HUSHKIT_GRID_SPACING`` if set, else the model default (``DEFAULT_GRID``)."""
    raw = os.environ.get(GRID_ENV, "").strip()
    if not raw:
        return float(msc.DEFAULT_GRID.spacing)
    try:
        value = float(raw)
    except ValueError:
        raise InputError(GRID_ENV, f"{raw!r} is not a number of metres") from None
    if not 50.0 <= value <= 5000.0:
        raise InputError(GRID_ENV, f"{value} m is outside 50..5000 m")
    return value


@dataclass(frozen=True)
class Job:
    """Frozen inputs of one computation (hashable: the cache key)."""

    procedure: str = "cda"
    parameters: tuple = ()
    relative_humidity: float = 0.7
    grid_spacing: float = float(msc.DEFAULT_GRID.spacing)
    absorption: str = "iso9613"
    ground: str = "chien_soroka"
    doppler: bool = True
    landing_gear_model: str = "sen"
    metric: str = "sel"
    component: str = "total"
    levels: tuple = (60.0, 65.0, 70.0, 75.0, 80.0, 85.0, 90.0)
    observer: tuple = (2000.0, 0.0)  # runway frame x, y [m]
    engine: str = "leap1a"

    def scenario(self) -> msc.Scenario:
        """The model scenario (raises :class:`InputError` for bad inputs)."""
        grid = replace(msc.DEFAULT_GRID, spacing=float(self.grid_spacing))
        prop = PropagationOptions(absorption=None if self.absorption == "none" else self.absorption,
                                  ground=None if self.ground == "none" else self.ground,
                                  doppler=bool(self.doppler))
        return msc.Scenario(procedure=self.procedure, parameters=self.parameters,
                            relative_humidity=float(self.relative_humidity), grid=grid, named_points=True,
                            sources=SourceOptions(landing_gear_model=self.landing_gear_model),
                            propagation=prop, engine=self.engine,
                            grid_components=("total", self.component))  # the total and the map shown

    def map_key(self) -> Job:
        """The job without the selected observer: the inputs of the map phase."""
        return replace(self, observer=(0.0, 0.0))

    def point_key(self) -> Job:
        """The job without the map settings and the observer: the inputs of the named points' histories."""
        return replace(self, metric="sel", component="total", levels=(), observer=(0.0, 0.0))

    def describe(self) -> str:
        p = PROCEDURES[self.procedure]
        return f"{p.title}; {self.metric.upper()} {self.component}; grid {self.grid_spacing:g} m"

    def display(self) -> dict:
        """The inputs as the user sees them: ``{label: text}`` (see :func:`display_inputs`)."""
        lv = self.levels
        step = lv[1] - lv[0] if len(lv) > 1 else 0.0
        return display_inputs(self.procedure, dict(self.parameters), 100.0 * self.relative_humidity,
                              self.absorption, self.ground, self.doppler, self.landing_gear_model,
                              self.grid_spacing, self.metric, self.component, _levels_text(lv[0], lv[-1], step))


def _levels_text(lo: float, hi: float, step: float) -> str:
    return f"{lo:g}–{hi:g} dBA every {step:g} dB"


def display_inputs(procedure, values, humidity_pct, absorption, ground, doppler, gear, grid_spacing, metric,
                   component, levels_text) -> dict:
    """``{label: text}`` of every input, in display units, for the status line and the exports: the
    procedure, each of its parameters, atmosphere, propagation and map settings."""
    proc = PROCEDURES[procedure]
    out = {"procedure": proc.title}
    for p in proc.parameters:
        v = values.get(p.name, p.default)
        out[p.label] = f"{v:g} {p.unit}" if isinstance(v, (int, float)) else repr(v)
    out.update({"relative humidity": f"{humidity_pct:g} %", "absorption": OPTION_LABELS.get(absorption, absorption),
                "ground effect": OPTION_LABELS.get(ground, ground), "Doppler": "on" if doppler else "off",
                "landing-gear model": OPTION_LABELS.get(gear, gear), "grid": f"{grid_spacing:g} m",
                "metric": metric.upper(), "component": component, "levels": levels_text})
    return out


def changed_inputs(new: dict, old: dict) -> list[str]:
    """Labels whose text differs between two :func:`display_inputs` dicts (in ``new``'s order)."""
    return [k for k in new if old.get(k) != new[k]] + [k for k in old if k not in new]


@dataclass(frozen=True)
class ObserverData:
    """Histories at the selected observer: ``t`` [s]; per component (and ``total``) ``la``, ``pnlt``
    (n_rec,), ``spectrum_at_max`` (24,) [dB]; ``sel``, ``lamax`` per component [dBA]; ``note`` says how
    the observer was evaluated."""

    name: str
    x: float
    y: float
    t: np.ndarray = field(repr=False)
    la: dict = field(repr=False)
    pnlt: dict = field(repr=False)
    spectrum_at_max: dict = field(repr=False)
    sel: dict = field(repr=False)
    lamax: dict = field(repr=False)
    note: str = ""


@dataclass(frozen=True)
class Snapshot:
    """Everything on screen for one job."""

    job: Job
    result: object = field(repr=False)  # model.results.Result
    x: np.ndarray = field(repr=False)  # grid axes [m], runway frame (nx,), (ny,)
    y: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)  # (ny, nx) metric [dBA]
    levels: tuple = ()
    areas_km2: tuple = ()  # area where z >= level [km^2], per level
    observer: ObserverData | None = field(default=None, repr=False)
    arp_spectra: dict = field(default_factory=dict, repr=False)  # component -> (24,) at the ARP maximum
    compute_s: float = 0.0
    #: False for the map phase: no point histories (``result.points`` None, ``observer`` None)
    complete: bool = True
    #: levels whose contours reach the grid edge: their areas are lower bounds
    cut_levels: tuple = ()
    #: True: ``result.points`` holds every named point (the approach reference point and the airport's
    #: named points, as ``hushkit evaluate`` computes them; the exports and the baseline comparison);
    #: False: the approach reference point only (what the panels show, :func:`compute_view_snapshot`)
    named_points: bool = True

    def area_text(self, level: float, digits: int = 2) -> str:
        """The area above ``level`` [km²] as text, "≥ …" when the contour is cut by the grid edge."""
        a = dict(zip(self.levels, self.areas_km2)).get(level, float("nan"))
        txt = f"{a:.{digits}f}" if math.isfinite(a) else "—"
        return f"≥ {txt}" if level in self.cut_levels else txt

    def same_map(self, other) -> bool:
        """True when ``other`` draws the same map (grid metric, levels, metric and component)."""
        return (other is not None and other.z is self.z and other.levels == self.levels
                and other.job.map_key() == self.job.map_key())


def _points_observer(points, i: int, note: str) -> ObserverData:
    keys = list(points.la)
    return ObserverData(name=str(points.names[i]), x=float(points.observers.x[i]), y=float(points.observers.y[i]),
                        t=np.asarray(points.t), la={k: points.la[k][i] for k in keys},
                        pnlt={k: points.pnlt[k][i] for k in keys},
                        spectrum_at_max={k: points.spectrum_at_max[k][i] for k in keys},
                        sel={k: float(points.sel[k][i]) for k in keys},
                        lamax={k: float(points.lamax[k][i]) for k in keys}, note=note)


def observer_data(result, x: float, y: float) -> ObserverData:
    """Histories at runway-frame (x, y) on the ground (:func:`observer_at` of the result's points and
    scenario)."""
    return observer_at(result.points, result.scenario, x, y)


def observer_at(points, scenario, x: float, y: float) -> ObserverData:
    """Histories at runway-frame (x, y) on the ground.

    A point of ``points`` (a ``PointResult`` or None) within 1 m is reused; otherwise
    ``model.scenario.point_histories`` computes the point for ``scenario``.
    """
    if points is not None:  # e.g. the default observer, the approach reference point: already computed
        d = np.hypot(points.observers.x - x, points.observers.y - y)
        if d.min() < 1.0:
            return _points_observer(points, int(np.argmin(d)), "")
    obs = Observers.points(np.array([float(x)]), np.array([float(y)]), names=("selected",))
    return _points_observer(msc.point_histories(scenario, obs), 0, "")


#: Snapshots kept by the dashboard's caches (each phase; least recently used dropped first).
CACHE_SIZE = 32


def _key(job: Job) -> tuple:
    """The job as a tuple of plain values (``Job(*key)`` rebuilds it): what :func:`panel.cache` hashes."""
    return tuple(getattr(job, f.name) for f in fields(Job))


def _light(result):
    """The model ``Result`` without what the dashboard never shows: the source matrices (~300 MB on the
    default trajectory) and the band-spectrum histories at the named points (~15 MB). Snapshots are cached
    (:data:`CACHE_SIZE` of each phase): keeping the full results would pin gigabytes and defeat the
    model's own memory-bounded caches. The result keeps its grid maps (the total and the component
    shown); another map of the same scenario is computed explicitly by ``model.scenario.grid_map``."""
    points = result.points
    return replace(result, sources={}, points=None if points is None else replace(points, spl={}))


@pn.cache(max_items=CACHE_SIZE, policy="LRU")
def _map_phase(key: tuple) -> Snapshot:
    job = Job(*key)
    t0 = time.perf_counter()
    levels = _check_job(job)
    result = msc.evaluate(replace(job.scenario(), named_points=False))
    x, y = grid_axes(result.grid)
    z = np.asarray(result.grid_map(job.metric, job.component), float)
    zf = np.where(np.isfinite(z), z, -100.0)
    zf.setflags(write=False)
    areas = tuple(float(a) / 1e6 for a in areas_above(x, y, zf, levels))
    return Snapshot(job, _light(result), x, y, zf, levels, areas, None, {}, time.perf_counter() - t0,
                    complete=False, cut_levels=tuple(edge_levels(zf, levels)), named_points=False)


@pn.cache(max_items=CACHE_SIZE, policy="LRU")
def _point_phase(key: tuple) -> tuple:
    """The histories of ``Job(*key)`` the panels show, without the grid: at the approach reference point
    (every component, its EPNL) and at the selected observer. (light points, EPNL by component, selected
    observer, approach-reference-point spectra, seconds)."""
    job = Job(*key)
    t0 = time.perf_counter()
    _check_job(job)
    sc = replace(job.scenario(), grid=None, named_points=False)
    pts = msc.point_histories(sc, Observers.approach_reference_point())
    epnl = {k: float(v[0]) for k, v in pts.epnl.items()}
    obs = observer_at(pts, sc, *job.observer)
    arp_spectra = {k: np.asarray(v[0]) for k, v in pts.spectrum_at_max.items()}
    return replace(pts, spl={}), epnl, obs, arp_spectra, time.perf_counter() - t0


@pn.cache(max_items=CACHE_SIZE, policy="LRU")
def _named_phase(key: tuple) -> tuple:
    """The histories of ``Job(*key)`` (a :meth:`Job.point_key`) at every named point, as
    ``model.scenario.evaluate`` computes them (the model's named-point stage): (light points, EPNL at
    the approach reference point by component, seconds)."""
    job = Job(*key)
    t0 = time.perf_counter()
    result = msc.evaluate(replace(job.scenario(), grid=None))  # the scenario checks its inputs
    return replace(result.points, spl={}), dict(result.epnl), time.perf_counter() - t0


@pn.cache(max_items=CACHE_SIZE, policy="LRU")
def _complete(key: tuple) -> Snapshot:
    job = Job(*key)
    _check_job(job)
    m = compute_map_snapshot(job)  # cached when the map phase ran first: the same grid metric array
    pts, epnl, obs, arp_spectra, seconds = _point_phase(key)  # cached when it ran alongside the map phase
    timing = {**m.result.timing_s, "points": seconds}
    result = replace(m.result, scenario=job.scenario(), points=pts, epnl=epnl, timing_s=timing)
    return replace(m, job=job, result=result, observer=obs, arp_spectra=arp_spectra,
                   compute_s=m.compute_s + seconds, complete=True, named_points=False)


@pn.cache(max_items=CACHE_SIZE, policy="LRU")
def _complete_named(key: tuple) -> Snapshot:
    job = Job(*key)
    snap = _complete(key)
    pts, epnl, seconds = _named_phase(_key(job.point_key()))
    timing = {**snap.result.timing_s, "named_points": seconds}
    return replace(snap, result=replace(snap.result, points=pts, epnl=epnl, timing_s=timing),
                   compute_s=snap.compute_s + seconds, named_points=True)


def compute_map_snapshot(job: Job) -> Snapshot:
    """The map phase of ``job`` (cached by the job without its observer, :func:`panel.cache`): the grid
    metric, contour areas, trajectory and emissions, without point histories (``complete`` False).
    Raises InputError / model exceptions."""
    snap = _map_phase(_key(job.map_key()))
    return snap if snap.job == job else replace(snap, job=job)


def compute_points(job: Job, named_points: bool = False) -> None:
    """The point phase of ``job`` into its cache (:func:`panel.cache`), without the map: run alongside the
    map phase, so that :func:`compute_view_snapshot` (with ``named_points``, :func:`compute_snapshot`) then
    only joins the phases. Raises InputError / model exceptions."""
    _point_phase(_key(job))
    if named_points:
        _named_phase(_key(job.point_key()))


def compute_view_snapshot(job: Job) -> Snapshot:
    """What the panels show of ``job`` (cached by the job, :func:`panel.cache`): the map phase (reused
    from :func:`compute_map_snapshot`'s cache when present), the histories at the approach reference point
    (EPNL, spectra) and at the selected observer; ``named_points`` False (the airport's named points are
    computed by :func:`compute_snapshot`, for the exports and the baseline comparison). Raises InputError
    / model exceptions."""
    return _complete(_key(job))


def compute_snapshot(job: Job) -> Snapshot:
    """Evaluate ``job`` completely (cached by the job, :func:`panel.cache`): :func:`compute_view_snapshot`
    with the histories at every named point (the approach reference point and the airport's named points,
    ``model.scenario.evaluate``'s named-point stage). Raises InputError / model exceptions."""
    return _complete_named(_key(job))


def clear_cache() -> None:
    """Forget the cached snapshots of every phase."""
    _map_phase.clear()
    _point_phase.clear()
    _named_phase.clear()
    _complete.clear()
    _complete_named.clear()


#: Key of the warmed snapshot in ``pn.state.cache`` (Panel's cache shared by the sessions of a server).
WARM_KEY = "hushkit-warm-snapshot"


def warm_up(job: Job | None = None) -> Snapshot:
    """Compute (and cache) the complete snapshot of ``job`` (by default the default scenario on the
    default grid): the kernels, tables and the first page's result are then ready. The snapshot is kept
    in ``pn.state.cache[WARM_KEY]``, so that a new session shows it with its first page."""
    snap = compute_snapshot(DashboardState(autostart=False).job() if job is None else job)
    pn.state.cache[WARM_KEY] = snap
    return snap


def warm_snapshot(job: Job) -> Snapshot | None:
    """The warmed snapshot if it is the one of ``job`` (None otherwise: nothing is computed)."""
    snap = pn.state.cache.get(WARM_KEY)
    return snap if snap is not None and snap.job == job else None


def release_memory() -> None:
    """Drop every cached snapshot and the model's caches, hand freed heap back to the operating system
    (glibc ``malloc_trim``, where available). Called when the last session closes; the server then warms
    the default scenario again (:func:`warm_up`)."""
    clear_cache()
    pn.state.cache.pop(WARM_KEY, None)
    msc.clear_caches()
    trim_heap()


def trim_heap() -> None:
    """Collect garbage and hand the free heap pages back to the operating system (glibc ``malloc_trim``;
    nothing where it is not available)."""
    import ctypes
    import gc

    gc.collect()
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass


def _check_job(job: Job) -> tuple:
    if job.metric not in METRICS:
        raise InputError("metric", f"expected one of {', '.join(METRICS)}")
    allowed = map_components()
    if job.component not in allowed:
        raise InputError("component", f"expected one of {', '.join(allowed)}")
    levels = tuple(sorted({float(v) for v in job.levels}))
    if not levels or not all(math.isfinite(v) for v in levels):
        raise InputError("levels", "need at least one finite contour level")
    return levels



#: Niceness added to the threads computing the point histories alongside the preview and the map (Linux
#: schedules threads one by one): on the 2 shared cores the contours, which the user waits for first,
#: take precedence over the histories when both want the same core.
BACKGROUND_NICENESS = 10


def _background_priority() -> None:
    """Lower the scheduling priority of the calling thread by :data:`BACKGROUND_NICENESS` (Linux: a
    thread's own niceness; elsewhere, or where it fails, nothing changes)."""
    try:
        tid = threading.get_native_id()
        os.setpriority(os.PRIO_PROCESS, tid, os.getpriority(os.PRIO_PROCESS, tid) + BACKGROUND_NICENESS)
    except (AttributeError, OSError):
        pass


#: The threads of the point histories computed alongside the map (two: an older request's histories,
#: which go to the cache, do not hold up a newer request's).
_POINTS_EXECUTOR = ThreadPoolExecutor(max_workers=2, thread_name_prefix="hushkit-points",
                                      initializer=_background_priority)


#: Time stamps of each phase: (computed, shown).
STAMPS = {0: ("preview_done", "preview_shown"), 1: ("map_done", "map_shown"), 2: ("points_done", "points_shown")}


def _on_grid(compute, spacing: float, job: Job):
    """``compute`` of ``job`` on a grid of ``spacing`` [m] (the preview)."""
    return compute(replace(job, grid_spacing=spacing))


def edge_levels(z, levels) -> list[float]:
    """The levels reached on the boundary of the grid metric ``z`` (ny, nx): their contours are cut by
    the grid edge, so their areas are lower bounds."""
    z = np.asarray(z, float)
    edge = np.concatenate([z[0], z[-1], z[:, 0], z[:, -1]])
    top = float(np.max(np.where(np.isfinite(edge), edge, -np.inf)))
    return [float(v) for v in levels if top >= v]


def levels_from(lo: float, hi: float, step: float) -> tuple:
    """Contour levels lo, lo+step, ... <= hi [dB]."""
    if step <= 0 or hi < lo:
        raise InputError("levels", f"need step > 0 and max >= min (got {lo}..{hi} step {step})")
    n = math.floor((hi - lo) / step + 1e-9) + 1
    return tuple(round(lo + i * step, 6) for i in range(min(n, 40)))


class DashboardState(param.Parameterized):
    """Inputs of one dashboard session and the snapshot on screen (one instance per session)."""

    procedure = param.Selector(default="cda", objects=list(APPROACHES), doc="Approach procedure")
    engine = param.Selector(default="leap1a", objects=engine_names(), doc="Engine (LEAP-1A or a design-family member)")
    values = param.Dict(default={}, doc="Procedure parameter values in display units")
    humidity_pct = param.Number(default=70.0, bounds=(0.0, 100.0), step=1.0, doc="Relative humidity [%]")
    absorption = param.Selector(default="iso9613", objects=list(ABSORPTION_CHOICES))
    ground = param.Selector(default="chien_soroka", objects=list(GROUND_CHOICES))
    doppler = param.Boolean(default=True)
    landing_gear_model = param.Selector(default="sen", objects=list(GEAR_MODELS))
    grid_spacing = param.Selector(default=float(msc.DEFAULT_GRID.spacing), objects=list(GRID_SPACINGS))
    metric = param.Selector(default="sel", objects=list(METRICS))
    component = param.Selector(default="total", objects=list(MAP_COMPONENTS))
    level_min = param.Number(default=60.0, bounds=(30.0, 100.0), step=1.0,
                             doc="Lowest contour level [dBA] (the default grid contains the 60 dBA SEL contour "
                             "of the default approaches)")
    level_max = param.Number(default=90.0, bounds=(40.0, 120.0), step=1.0)
    level_step = param.Number(default=5.0, bounds=(1.0, 10.0), step=1.0)
    observer = param.Tuple(default=(2000.0, 0.0), length=2, doc="Selected observer (x, y) [m], runway frame")

    snapshot = param.Parameter(default=None, doc="The Snapshot on screen (last good result)")
    baseline = param.Parameter(default=None, doc="Pinned baseline Snapshot")
    error = param.String(default="", doc="Message of the last failed request ('' if none)")
    busy = param.Boolean(default=False, doc="The map on screen is not the newest request")
    points_busy = param.Boolean(default=False, doc="The point histories of the newest request are computing")
    stale = param.String(default="", doc="Description of the request being computed ('' when current)")
    rejected = param.String(default="", doc="Why the newest inputs were rejected ('' if they were not): "
                            "the plots show the last valid inputs")
    rejected_inputs = param.List(default=[], doc="Labels of the rejected inputs that differ from those shown, "
                                 "and the input the model named")
    rejected_names = param.List(default=[], doc="Parameter names to mark (procedure parameters or 'levels')")
    generation = param.Integer(default=0)
    preview_spacing = param.Number(default=None, allow_None=True, bounds=(50.0, 5000.0),
                                   doc="Grid spacing [m] of a coarse preview of the map computed first when the "
                                   "server serves a finer grid (None: no preview); a preview is labelled as such, "
                                   "never current")
    preview = param.Boolean(default=False, doc="The map on screen is the coarse preview of the newest request "
                            "(the full grid is computing)")
    timing = param.Dict(default={}, doc="Wall-clock time stamps [epoch s] of the newest request's steps: "
                        "request, map_done, map_shown, points_done, points_shown (and error); reassigned when "
                        "a request starts and when a result is shown")
    tiles = param.Boolean(default=False, doc="Show OpenStreetMap tiles under the maps (display only: no request)")

    def __init__(self, compute=None, autostart=True, compute_map=None, **params):
        """``compute(job)`` returns the complete :class:`Snapshot`; ``compute_map(job)`` the map phase.
        With neither given the two phases are :func:`compute_map_snapshot` then :func:`compute_view_snapshot`
        (:func:`compute_snapshot` while a baseline is pinned);
        a ``compute`` without ``compute_map`` runs in one phase."""
        spacing = params.pop("grid_spacing", None)
        # the registries as they are now (a procedure or source registered after import is offered)
        type(self).param["procedure"].objects = list(approaches())
        type(self).param["component"].objects = list(map_components())
        super().__init__(**params)
        sp = default_grid_spacing() if spacing is None else float(spacing)
        if sp not in self.param.grid_spacing.objects:
            self.param.grid_spacing.objects = sorted({*self.param.grid_spacing.objects, sp})
        with param.parameterized.discard_events(self):  # the spacing is an initial value, not a request
            self.grid_spacing = sp
            if not self.values:
                self.values = PROCEDURES[self.procedure].defaults()
        #: the point phase computed alongside the preview and the map phase (the default phases only)
        self._prefetch_points = self._default_points if compute is None and compute_map is None else None
        if compute is None:
            compute = self._default_compute
            compute_map = compute_map_snapshot if compute_map is None else compute_map
        self._compute = compute
        self._compute_map = compute_map
        self._times: dict = {}
        self._doc = None  # the session's document, once a request came from it
        self._before_preview = None  # the snapshot on screen before the preview of the newest request
        self._worker: asyncio.Task | None = None  # the session's worker coroutine while it runs
        self._pending: tuple | None = None  # (generation, job) waiting for the worker
        self.last_request_time = 0.0
        self.param.watch(self._on_procedure, ["procedure"])
        if autostart:
            self.request()

    def _default_compute(self, job: Job) -> Snapshot:
        """The default point phase: what the panels show (:func:`compute_view_snapshot`), with the histories
        at every named point while a baseline is pinned (:func:`compute_snapshot`: the comparison table
        lists them)."""
        return compute_snapshot(job) if self.baseline is not None else compute_view_snapshot(job)

    def _default_points(self, job: Job) -> None:
        compute_points(job, named_points=self.baseline is not None)

    # -- inputs ------------------------------------------------------------------------------------
    @property
    def parameters(self):
        """The current procedure's :class:`model.procedures.Parameter` definitions."""
        return PROCEDURES[self.procedure].parameters

    def set_value(self, name: str, value: float) -> None:
        """Set one procedure parameter (display units); InputError if unknown or out of range."""
        defs = {p.name: p for p in self.parameters}
        if name not in defs:
            raise InputError(name, f"unknown parameter; allowed: {', '.join(sorted(defs))}")
        v = defs[name].check(value)
        if self.values.get(name) != v:
            self.values = {**self.values, name: v}

    def _on_procedure(self, event) -> None:
        new = PROCEDURES[event.new].defaults()
        old_defaults = PROCEDURES[event.old].defaults()
        for k in ATMOSPHERE_PARAMETERS:  # aircraft and atmosphere carry over
            if k in new and k in self.values:
                new[k] = self.values[k]
        for k in ENTRY_POINT_PARAMETERS:  # the entry point carries over (unless still the old default)
            if k in new and k in self.values and (self.values[k] != old_defaults.get(k)
                                                  or old_defaults.get(k) == new[k]):
                new[k] = self.values[k]
        self.values = new

    @param.depends("values", "humidity_pct", "absorption", "ground", "doppler", "landing_gear_model",
                   "grid_spacing", "metric", "component", "level_min", "level_max", "level_step", "observer",
                   "engine", watch=True)
    def _on_input(self) -> None:
        """Any model or map input changed: a new request."""
        self.request()

    def job(self) -> Job:
        """The frozen inputs (raises InputError for bad inputs)."""
        return Job(procedure=self.procedure, parameters=tuple(sorted(self.values.items())),
                   relative_humidity=float(self.humidity_pct) / 100.0, grid_spacing=float(self.grid_spacing),
                   absorption=self.absorption, ground=self.ground, doppler=bool(self.doppler),
                   landing_gear_model=self.landing_gear_model, metric=self.metric, component=self.component,
                   levels=levels_from(self.level_min, self.level_max, self.level_step),
                   observer=(float(self.observer[0]), float(self.observer[1])), engine=self.engine)

    def display(self) -> dict:
        """The requested inputs as the user sees them (:func:`display_inputs`; also when they are invalid)."""
        try:
            lv = levels_from(self.level_min, self.level_max, self.level_step)
            step = lv[1] - lv[0] if len(lv) > 1 else 0.0
            levels = _levels_text(lv[0], lv[-1], step)
        except InputError:
            levels = f"{self.level_min:g}–{self.level_max:g} dBA every {self.level_step:g} dB (invalid)"
        return display_inputs(self.procedure, self.values, self.humidity_pct, self.absorption, self.ground,
                              self.doppler, self.landing_gear_model, self.grid_spacing, self.metric,
                              self.component, levels)

    def changes(self) -> list[str]:
        """``label value`` of each requested input that differs from the snapshot on screen."""
        snap = self.snapshot
        if snap is None:
            return []
        new = self.display()
        return [f"{k} {new[k]}" for k in changed_inputs(new, snap.job.display()) if k in new]

    def select_observer(self, x: float, y: float) -> None:
        """Select the ground observer at runway-frame (x, y) [m] (clamped to the grid)."""
        g = replace(msc.DEFAULT_GRID, spacing=float(self.grid_spacing))
        self.observer = (float(np.clip(x, g.x_min, g.x_max)), float(np.clip(y, g.y_min, g.y_max)))

    def pin_baseline(self) -> None:
        """Pin the snapshot on screen as the baseline (no-op without one); a map-phase snapshot is
        completed first (its point phase is usually cached already)."""
        snap = self.snapshot
        if snap is None:
            return
        named = self._prefetch_points is not None  # the default phases: a baseline has every named point
        if not getattr(snap, "complete", True) or (named and not snap.named_points):
            job = replace(snap.job, grid_spacing=float(self.grid_spacing)) if self.preview else snap.job
            try:  # a preview is pinned on the grid of the inputs
                snap = compute_snapshot(job) if named else self._compute(job)
            except Exception as exc:  # noqa: BLE001 - shown to the user
                self.error = f"cannot pin the baseline: {exc}"
                return
        self.baseline = snap
        shown = self.snapshot
        if named and shown.complete and not shown.named_points and shown.job == snap.job:
            self.snapshot = snap  # the design on screen, with its named points for the comparison table

    def clear_baseline(self) -> None:
        self.baseline = None

    # -- computation -------------------------------------------------------------------------------
    def request(self) -> None:
        """Submit the current inputs; the newest request wins.

        Served (an event loop is running), the first phase starts at once in a worker thread of the loop's
        default executor and the session's worker coroutine (:meth:`_work`) awaits it; results are applied
        with :func:`panel.state.execute` (on the session's event loop, holding the document lock). Without
        an event loop (unit tests, scripts) both phases run synchronously."""
        self.generation += 1
        gen = self.generation
        self.last_request_time = time.perf_counter()
        self._times = {"generation": gen, "request": time.time()}  # the steps of this request, in place
        self.timing = dict(self._times)
        try:
            job = self.job()
            job.scenario()  # validate inputs at once (cheap)
        except Exception as exc:  # noqa: BLE001 - shown to the user
            self._fail(gen, exc)
            return
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            loop = None
        if loop is None:  # no server: the phases synchronously (no preview)
            self.param.update(stale=job.describe(), busy=True, points_busy=True)
            for phase, fn in self._phases(job, preview=False):
                out = self._safe(fn, job)
                self._stamp(gen, STAMPS[phase][0])
                self._finish(gen, job, out, phase)
                if isinstance(out, BaseException):
                    return
            return
        stale = job.describe()
        changes = self.changes()
        if changes:
            stale += "; changed: " + ", ".join(changes[:4]) + (" …" if len(changes) > 4 else "")
        if pn.state.curdoc is not None:
            self._doc = pn.state.curdoc  # the session this state serves
        if self._worker is not None:
            self._pending = (gen, job)  # replaces an older pending request (coalesced, never run)
        else:
            # the first phase starts before the status change below is processed and sent
            self._worker = loop.create_task(self._work(gen, job, self._start(loop, job)))
        self.param.update(stale=stale, busy=True, points_busy=True)

    def show(self, snap: Snapshot) -> None:
        """Show ``snap`` (the complete snapshot of the current inputs, e.g. the warmed one) as a request
        that is already done: a new generation, its time stamps, current at once."""
        self.generation += 1
        now = time.time()
        self._times = {"generation": self.generation, "request": now, "map_done": now, "points_done": now}
        self._finish(self.generation, snap.job, snap, 2)

    def _phases(self, job: Job, preview: bool = True) -> list:
        """``[(phase, compute)]`` of ``job``: the coarse preview (0, when enabled and coarser than the
        job's grid), the map phase (1) and the point phase (2); a ``compute`` without ``compute_map`` is the
        only phase (2)."""
        out = []
        sp = self.preview_spacing
        if preview and self._compute_map is not None and sp is not None and sp > job.grid_spacing:
            out.append((0, partial(_on_grid, self._compute_map, float(sp))))
        if self._compute_map is not None:
            out.append((1, self._compute_map))
        return [*out, (2, self._compute)]

    def _start(self, loop, job: Job) -> asyncio.Future:
        """The first phase of ``job`` running in a worker thread (of the loop's default executor)."""
        return loop.run_in_executor(None, self._safe, self._phases(job)[0][1], job)

    @staticmethod
    def _safe(fn, job: Job):
        try:
            return fn(job)
        except Exception as exc:  # noqa: BLE001 - any model error is reported, the server keeps serving
            return exc

    async def _work(self, gen: int, job: Job, first: asyncio.Future) -> None:
        """The session's worker: the phases of a request (the first already running as ``first``), each
        shown in order, the rest of a request skipped once a newer one is pending; then the pending
        request, if any (off the event loop). The point histories are computed alongside the preview and
        the map's grid, in a second thread of lower priority that shares the request's trajectory, engine
        state and sources with them through the model's stage caches (a newer request does not stop that
        thread: its result goes to the cache). When they are ready as the map phase ends, the map and the
        points are shown together."""
        try:
            while True:
                phases = self._phases(job)
                early = None  # the point phase, running alongside the preview and the map phase
                if self._prefetch_points is not None and len(phases) > 1:
                    # the point histories need the trajectory, engine state and sources the first phase
                    # computes first (the model's stage caches compute each once and make the other
                    # thread wait), not the grid's source sums and preparation: from then on they run on
                    # the second core, at a lower priority than the contours
                    early = asyncio.get_running_loop().run_in_executor(_POINTS_EXECUTOR, self._safe,
                                                                   self._prefetch_points, job)
                held = None  # the map phase, held back to be shown with the point phase
                for i, (phase, fn) in enumerate(phases):
                    if i == 0:
                        out = await first
                    else:
                        if phase == 2 and early is not None:
                            await early  # then the point phase joins the cached phases
                        out = await asyncio.to_thread(self._safe, fn, job)
                    self._stamp(gen, STAMPS[phase][0])
                    if (phase == 1 and early is not None and early.done() and self._pending is None
                            and not isinstance(out, BaseException)):
                        # the point histories are ready too: the map and the points reach the page in
                        # one update (one layout and paint pass in the browser instead of two)
                        held = out
                        continue
                    if held is not None and isinstance(out, BaseException):
                        await self._show(gen, job, held, 1)  # the new map, then the point phase's error
                    await self._show(gen, job, out, phase)
                    if isinstance(out, BaseException) or self._pending is not None:
                        break  # an error, or a newer request wins
                if self._pending is None:
                    break
                (gen, job), self._pending = self._pending, None
                first = self._start(asyncio.get_running_loop(), job)
        finally:
            self._worker = None

    async def _show(self, gen: int, job: Job, out, phase: int, timeout: float = 30.0) -> None:
        """Apply a phase's result with :func:`panel.state.execute` (next tick on the session's event loop,
        document lock held; at once without a session) and wait until it ran (at most ``timeout`` s: a
        closed session never runs it)."""
        done = asyncio.get_running_loop().create_future()

        def apply():
            try:
                self._finish(gen, job, out, phase)
            finally:
                if not done.done():
                    done.set_result(None)
        with set_curdoc(self._doc):  # the session of the request (the worker runs outside its callbacks)
            pn.state.execute(apply, schedule=True)
        await asyncio.wait([done], timeout=timeout)

    def _stamp(self, gen: int, key: str) -> None:
        if gen == self.generation:
            self._times[key] = time.time()

    def _finish(self, gen: int, job: Job, out, phase: int = 2) -> None:
        """Show the result of ``phase`` (1 map, 2 complete) of request ``gen`` if it is the newest."""
        if gen != self.generation:
            return  # an older request: cached, never shown
        if isinstance(out, BaseException):
            self._fail(gen, out, phase)
            return
        t0 = time.perf_counter()
        clear = {"error": "", "rejected": "", "rejected_inputs": [], "rejected_names": []}
        if phase == 0:  # the preview: the newest request is still computing (busy), never current
            if not self.preview:
                self._before_preview = self.snapshot
            self.param.update(snapshot=out, preview=True, busy=True, points_busy=True, **clear)
        elif phase == 1:
            model = getattr(getattr(out, "result", None), "timing_s", None) or {}
            self._times["model_map_phase"] = {k: float(v) for k, v in model.items()}  # [s], as computed
            self.param.update(snapshot=out, stale="", busy=False, preview=False,
                              points_busy=not getattr(out, "complete", True), **clear)
        else:
            if "model_map_phase" not in self._times:  # the map phase was shown with the points
                model = getattr(getattr(out, "result", None), "timing_s", None) or {}
                self._times["model_map_phase"] = {k: float(v) for k, v in model.items() if k != "points"}
            self.param.update(snapshot=out, stale="", busy=False, preview=False, points_busy=False, **clear)
        self._times[STAMPS[phase][1]] = time.time()
        if phase == 2:
            self._times.setdefault("map_shown", self._times[STAMPS[phase][1]])  # shown together
        self._times["apply_ms"] = time.perf_counter() - t0  # [s] applying the result to every view
        self.timing = dict(self._times)

    def _fail(self, gen: int, exc: BaseException, phase: int = 1) -> None:
        if gen != self.generation:
            return
        if isinstance(exc, (InputError, ValueError)):
            msg = " ".join(str(exc).split())
        else:
            tb = traceback.format_exception_only(type(exc), exc)
            msg = "model error: " + " ".join("".join(tb).split())
        self._times["error"] = time.time()
        self.timing = dict(self._times)
        if self.preview:  # the full grid failed where its preview did not: back to the last valid result
            self.param.update(snapshot=self._before_preview, preview=False)
        if phase == 2 and self._compute_map is not None:  # the map of this request is on screen
            self.param.update(error="histories at the observers: " + msg, stale="", busy=False,
                              points_busy=False)
            return
        # the newest inputs were rejected: the plots show the last valid inputs (never "current")
        names = self.changed_names()
        named = getattr(exc, "parameter", "")  # the input the model names (marked too)
        labels = self.changes_labels()
        if named and named not in names:
            names.append(named)
        self.param.update(error=msg, rejected=msg, rejected_inputs=labels, rejected_names=names, stale="",
                          busy=False, points_busy=False)

    def changes_labels(self) -> list[str]:
        """Labels of the requested inputs that differ from the snapshot on screen (all with none)."""
        snap = self.snapshot
        new = self.display()
        return list(new)[1:] if snap is None else [k for k in changed_inputs(new, snap.job.display()) if k in new]

    def changed_names(self) -> list[str]:
        """Procedure parameter names (and 'levels') whose values differ from the snapshot on screen."""
        snap = self.snapshot
        if snap is None:
            return []
        shown = dict(snap.job.parameters)
        out = [k for k, v in self.values.items() if shown.get(k) != v]
        if snap.job.procedure != self.procedure:
            out.insert(0, "procedure")
        if "levels" in self.changes_labels():
            out.append("levels")
        return out

    def _label_of(self, name: str) -> str:
        for p in self.parameters:
            if p.name == name:
                return p.label
        return {"levels": "levels", "relative_humidity": "relative humidity"}.get(name, name)
