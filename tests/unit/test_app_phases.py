"""The dashboard's two-phase update without a server: the map phase (contours, profile, emissions, areas)
is shown first, the point phase (histories and spectra at the observers, EPNL) after; the newest request
wins in both phases, a failure of either keeps the last good result with a message, and nothing that is
not the newest request is labelled current.

Fake compute functions return the real chain's snapshot (3 km grid) relabelled with the job, so the
tests exercise the scheduling; the real chain's two phases are checked against each other (the map
phase's grid is the complete snapshot's grid, the same array).
"""

from __future__ import annotations

import asyncio
import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from app.dashboard.state import DashboardState, Job, compute_map_snapshot, compute_snapshot
from model.scenario import DEFAULT_GRID

SPACING = 3000.0
PREVIEW = 4000.0  # a coarser preview grid [m]


@pytest.fixture(scope="module")
def real():
    return compute_snapshot(Job(grid_spacing=SPACING))


def _partial(snap, job):
    """The map phase of ``snap`` for ``job`` (no point results), as compute_map_snapshot returns it."""
    return replace(snap, job=job, complete=False, observer=None, arp_spectra={},
                   result=replace(snap.result, points=None, epnl={}))


def _glide(job) -> float:
    return dict(job.parameters)["glide_slope"]


def test_real_chain_map_phase_then_complete_share_the_grid():
    job = Job(grid_spacing=SPACING, parameters=(("glide_slope", 3.2),))
    m = compute_map_snapshot(job)
    assert not m.complete and m.result.points is None and m.observer is None
    assert m.result.trajectory is not None and m.result.emissions is not None and len(m.areas_km2) == len(m.levels)
    full = compute_snapshot(job)
    assert full.complete and full.observer is not None and "total" in full.result.epnl
    assert full.z is m.z  # the point phase reuses the map phase: the contours need no redraw
    assert full.same_map(m) and m.same_map(full)
    # another observer: the same map phase (cached without the observer)
    other = replace(job, observer=(9000.0, 1500.0))
    m2 = compute_map_snapshot(other)
    assert m2.z is m.z and m2.job == other
    # a new design is a new map
    m3 = compute_map_snapshot(replace(job, parameters=(("glide_slope", 3.4),)))
    assert not m3.same_map(m) and not np.array_equal(m3.z, m.z)


def test_sync_two_phases_show_the_map_first(real):
    seen = []
    st = DashboardState(compute=lambda job: replace(real, job=job), compute_map=lambda job: _partial(real, job),
                        autostart=False, grid_spacing=SPACING)
    st.param.watch(lambda e: seen.append((e.new.complete, st.busy, st.points_busy)), "snapshot")
    st.request()
    # phase 1 shown with the map current and the points pending, then phase 2 with everything current
    assert seen == [(False, False, True), (True, False, False)]
    assert st.snapshot.complete and not st.busy and not st.points_busy and st.error == ""
    assert {"request", "map_done", "map_shown", "points_done", "points_shown"} <= set(st.timing)
    assert st.timing["request"] <= st.timing["map_done"] <= st.timing["map_shown"] <= st.timing["points_done"]


def _run_async(fn):
    return asyncio.run(fn())


def test_newer_request_skips_the_point_phase_of_an_older_one(real):
    calls, release = [], threading.Event()

    def slow_map(job):
        calls.append(("map", _glide(job)))
        if _glide(job) == 3.0:
            release.wait(5.0)
        return _partial(real, job)

    def full(job):
        calls.append(("points", _glide(job)))
        return replace(real, job=job)

    async def run():
        st = DashboardState(compute=full, compute_map=slow_map, autostart=False, grid_spacing=SPACING)
        shown = []
        st.param.watch(lambda e: shown.append((_glide(e.new.job), e.new.complete)), "snapshot")
        st.request()  # 3.0: the map phase blocks in the worker thread
        await asyncio.sleep(0.05)
        assert st.busy and st.points_busy
        st.set_value("glide_slope", 3.2)  # pending
        st.set_value("glide_slope", 3.3)  # replaces it
        release.set()
        t0 = time.perf_counter()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 10:
            await asyncio.sleep(0.02)
        return st, shown

    st, shown = _run_async(run)
    # 3.0's map ran (it was running), its point phase was skipped; 3.2 never ran; 3.3 ran both phases
    assert calls == [("map", 3.0), ("map", 3.3), ("points", 3.3)]
    assert shown == [(3.3, False), (3.3, True)]  # the older map result is never shown
    assert st.snapshot.complete and _glide(st.snapshot.job) == 3.3 and st.stale == ""


def test_request_during_the_point_phase_discards_it(real):
    release = threading.Event()
    calls = []

    def full(job):
        calls.append(_glide(job))
        if _glide(job) == 3.0:
            release.wait(5.0)
        return replace(real, job=job)

    async def run():
        st = DashboardState(compute=full, compute_map=lambda job: _partial(real, job), autostart=False,
                            grid_spacing=SPACING)
        shown = []
        st.param.watch(lambda e: shown.append((_glide(e.new.job), e.new.complete)), "snapshot")
        st.request()
        t0 = time.perf_counter()
        while not calls and time.perf_counter() - t0 < 5:  # 3.0's point phase is running
            await asyncio.sleep(0.01)
        assert st.snapshot is not None and not st.snapshot.complete and st.points_busy and not st.busy
        st.set_value("glide_slope", 3.1)
        assert st.busy  # the map on screen is no longer the newest request
        release.set()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 10:
            await asyncio.sleep(0.02)
        return st, shown

    st, shown = _run_async(run)
    assert st.snapshot.complete and _glide(st.snapshot.job) == 3.1
    assert shown == [(3.0, False), (3.1, False), (3.1, True)]  # 3.0's complete result is never shown
    assert calls == [3.0, 3.1]


def test_point_phase_error_keeps_the_map_and_says_so(real):
    from app.dashboard.app import Dashboard

    def full(job):
        raise RuntimeError("histories exploded")

    st = DashboardState(compute=full, compute_map=lambda job: _partial(real, job), autostart=False,
                        grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    assert st.snapshot is not None and not st.snapshot.complete  # the map is on screen
    assert st.error.startswith("histories at the observers: model error") and "histories exploded" in st.error
    assert not st.busy and not st.points_busy
    assert "hk-state' style='color:#b35900'>updating" in dash.status.html.object  # not "current"
    assert "not available" in dash.status.html.object
    assert "…" in dash.metrics.html.object  # EPNL etc. not shown as numbers


def test_map_phase_error_keeps_the_last_good_result_and_runs_no_point_phase(real):
    calls = []

    def cmap(job):
        if _glide(job) > 3.4:
            raise RuntimeError("map exploded")
        return _partial(real, job)

    def full(job):
        calls.append(_glide(job))
        return replace(real, job=job)

    st = DashboardState(compute=full, compute_map=cmap, autostart=False, grid_spacing=SPACING)
    st.request()
    good = st.snapshot
    assert good.complete
    st.set_value("glide_slope", 3.5)
    assert "map exploded" in st.error and st.error.startswith("model error")
    assert st.snapshot is good and not st.busy and not st.points_busy
    assert calls == [3.0]


def test_views_mark_pending_panels_and_keep_the_map_for_an_observer_change(real):
    """After the map phase the point panels carry an "updating" mark and the metrics from the histories
    read "…"; after the point phase the marks are gone. A new observer does not redraw the contours."""
    from app.dashboard.app import Dashboard

    gate = {"points": True}
    st = DashboardState(compute=lambda job: replace(real, job=job) if gate["points"] else _partial(real, job),
                        compute_map=lambda job: _partial(real, job), autostart=False, grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    assert st.snapshot.complete
    point_marks = [dash.marks["spectra"], dash.marks["histories"]]
    assert all(m.message is None and not m.greyed and m.label.object == "" for m in point_marks)
    assert "<span id='hk-state' style='color:#1a7f37'>current</span>" in dash.status.html.object
    fill = dash.map.figure.contours.renderer.fill_renderer.data_source
    data0 = fill.data
    epnl = dash.metrics.html.object
    # the point phase "does not finish" (returns a map-phase snapshot): panels stay marked
    gate["points"] = False
    st.observer = (9000.0, 1500.0)
    assert not st.snapshot.complete
    assert fill.data is data0  # same grid metric and levels: the contours were not recomputed
    assert dash.map.figure.observer.data["label"] == ["x 9.0 km, y 1.5 km"]
    assert all(m.message and m.greyed and m.body.styles["opacity"] != "1" and "hk-pending" in m.label.object
               for m in point_marks)
    assert "hk-epnl'><span style='color:#999'" in dash.metrics.html.object and dash.metrics.html.object != epnl
    assert "current</span>:" not in dash.status.html.object
    assert "map <span id='hk-map-state'>current</span>" in dash.status.html.object
    # the point phase completes: marks removed, everything current
    gate["points"] = True
    st.observer = (9000.0, 1600.0)
    assert st.snapshot.complete
    assert all(m.message is None and m.body.styles["opacity"] == "1" and m.label.object == "" for m in point_marks)
    assert "<span id='hk-state' style='color:#1a7f37'>current</span>" in dash.status.html.object
    # a design change redraws the contours (a new grid metric from the map phase)
    other = compute_map_snapshot(Job(grid_spacing=SPACING, parameters=(("glide_slope", 3.4),)))
    st.param.update(snapshot=replace(other, job=st.job()))
    assert fill.data is not data0


def test_busy_marks_the_panels_as_showing_previous_inputs(real):
    from app.dashboard.app import Dashboard

    st = DashboardState(compute=lambda job: replace(real, job=job), compute_map=lambda job: _partial(real, job),
                        autostart=False, grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    st.param.update(busy=True, points_busy=True, stale="something new")  # what request() sets first
    # the status line right above the map says what the plots show; every other panel is labelled
    assert "computing…" in dash.status.html.object and "still show the previous result" in dash.status.html.object
    assert "current</span>:" not in dash.status.html.object
    assert "previous inputs" in dash.marks["profile"].message and "previous inputs" in dash.marks["areas"].message
    assert dash.marks["spectra"].greyed and dash.marks["histories"].greyed
    assert dash.marks["delta"].message is None  # no baseline pinned: nothing to mark
    st.param.update(busy=False, points_busy=False)
    assert all(m.message is None for m in dash.marks.values())


def test_map_phase_names_a_named_observer(real):
    """Before its histories exist, a selected observer on a named point (the default: the ICAO approach
    reference point, 2000 m before the threshold on the centreline) is still named on the map and in the
    metrics."""
    from app.dashboard.figures import MapFigure, _named_point_at
    from app.dashboard.views import MetricsView
    from model.geo import Observers

    arp = Observers.approach_reference_point()
    assert _named_point_at(float(arp.x[0]), float(arp.y[0])) == "approach"
    assert _named_point_at(float(arp.x[0]) + 50.0, float(arp.y[0])) == ""
    part = _partial(real, Job(grid_spacing=SPACING, observer=(float(arp.x[0]), float(arp.y[0]))))
    assert "<span id='hk-observer'>approach reference point</span>" in MetricsView.summary_html(part)
    m = MapFigure(replace(DEFAULT_GRID, spacing=SPACING))
    m.update(part)
    assert m.observer.data["label"] == ["approach"]


def test_cached_snapshots_do_not_pin_the_source_matrices(real):
    """The dashboard caches 32 snapshots: they must not keep the model's source matrices (~300 MB per
    trajectory) or band-spectrum histories alive; what the views draw is still there."""
    m = compute_map_snapshot(Job(grid_spacing=SPACING))
    for snap in (m, real):
        assert snap.result.sources == {}
        assert snap.result.trajectory is not None and snap.result.emissions is not None
        assert np.array_equal(np.where(np.isfinite(g := snap.result.grid_map("sel", "total")), g, -100.0), snap.z)
    assert real.result.points.spl == {} and "total" in real.result.points.la
    assert real.observer.spectrum_at_max["total"].shape == (24,)
    # an observer change keeps the inputs of the named points: the ARP spectra are not redrawn
    from app.dashboard.figures import SpectraFigure

    again = compute_snapshot(replace(real.job, observer=(9000.0, 1500.0)))
    assert again.job.point_key() == real.job.point_key()
    arp = SpectraFigure("arp")
    arp.update(real)
    data = arp.lines.source.data
    arp.update(again)
    assert arp.lines.source.data is data


def test_start_is_idempotent(real):
    # The first computation is started by the page-load event and by a fallback timer
    # (app.dashboard.app.create_app): whichever comes second must not submit another request.
    from app.dashboard.app import Dashboard

    calls = []
    st = DashboardState(compute=lambda job: calls.append(job) or real, autostart=False,
                        grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    dash.start()
    assert st.generation == 1 and len(calls) == 1


def test_preview_is_shown_first_and_never_current(real):
    """Served with a preview grid, a request shows the coarse preview of its contours first (labelled
    "preview", never current; the area from the coarse grid not shown), then the full map, then the
    points; a newer request during the preview skips the older request's full map."""
    from app.dashboard.app import Dashboard

    grids, release = [], threading.Event()

    def cmap(job):
        grids.append((_glide(job), job.grid_spacing))
        if _glide(job) == 3.1 and job.grid_spacing == SPACING:
            release.wait(5.0)
        return _partial(real, job)

    async def run():
        st = DashboardState(compute=lambda job: replace(real, job=job), compute_map=cmap, autostart=False,
                            grid_spacing=SPACING, preview_spacing=PREVIEW)
        dash = Dashboard(st)
        seen = []
        st.param.watch(lambda e: seen.append((e.new.job.grid_spacing, e.new.complete, st.preview, st.busy,
                                              dash.status.html.object, dash.map.mark.message,
                                              dash.metrics.html.object)), "snapshot")
        st.request()
        t0 = time.perf_counter()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 10:
            await asyncio.sleep(0.02)
        st.set_value("glide_slope", 3.1)  # its full map blocks ...
        while not release.is_set() and len(grids) < 4 and time.perf_counter() - t0 < 10:
            await asyncio.sleep(0.01)
        st.set_value("glide_slope", 3.2)  # ... and a newer request arrives meanwhile
        release.set()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 20:
            await asyncio.sleep(0.02)
        return st, seen

    st, seen = _run_async(run)
    spacing, complete, preview, busy, status, mark, metrics = seen[0]
    assert spacing == PREVIEW and not complete and preview and busy
    assert "hk-state' style='color:#b35900'>preview" in status and "current</span>" not in status
    assert "map <span id='hk-map-state'>preview" in status and "coarse" in mark
    assert "hk-area'><span style='color:#999'" in metrics  # the coarse grid's area is not shown
    assert [(s[0], s[1], s[2]) for s in seen[1:3]] == [(SPACING, False, False), (SPACING, True, False)]
    assert "color:#1a7f37'>current" in seen[2][4] and seen[2][5] is None
    # 3.1: preview, its blocked full map; then 3.2 (pending): preview, full map; 3.1's points never ran
    assert grids[2:] == [(3.1, PREVIEW), (3.1, SPACING), (3.2, PREVIEW), (3.2, SPACING)]
    assert st.snapshot.complete and _glide(st.snapshot.job) == 3.2 and not st.preview


def test_point_histories_start_with_the_preview_at_a_lower_priority(monkeypatch):
    """With a preview (served), the default phases start the point histories together with the preview:
    they share its trajectory, engine state and sources (computed once, the model's stage caches) and run
    at a lower scheduling priority (Linux: the thread's own niceness), so the contours come first. The
    shown snapshot is the one the phases give in order."""
    import os

    import app.dashboard.state as state_mod

    events, lock = [], threading.Lock()

    def log(what, job):
        with lock:
            events.append((what, job.grid_spacing, time.perf_counter()))

    real_map, real_points = state_mod.compute_map_snapshot, state_mod.compute_points
    nice = {}

    def cmap(job):
        log("map start", job)
        try:
            return real_map(job)
        finally:
            log("map end", job)

    def cpoints(job, **kw):
        log("points start", job)
        if hasattr(os, "getpriority"):
            nice["points"] = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
        return real_points(job, **kw)

    monkeypatch.setattr(state_mod, "compute_map_snapshot", cmap)
    monkeypatch.setattr(state_mod, "compute_points", cpoints)

    async def run():
        st = DashboardState(autostart=False, grid_spacing=SPACING, preview_spacing=PREVIEW)
        st.set_value("glide_slope", 3.35)
        t0 = time.perf_counter()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 60:
            await asyncio.sleep(0.02)
        return st

    st = _run_async(run)
    t = {(w, g): v for w, g, v in events}
    assert ("points start", SPACING) in t
    # started before the preview had finished (alongside it), not after the map phase
    assert t[("points start", SPACING)] < t[("map end", PREVIEW)]
    if hasattr(os, "getpriority") and "points" in nice:
        assert nice["points"] >= os.getpriority(os.PRIO_PROCESS, 0) + state_mod.BACKGROUND_NICENESS or \
            nice["points"] == 19  # the niceness saturates at 19
    assert st.snapshot.complete and st.snapshot.job == st.job() and _glide(st.snapshot.job) == 3.35
    ref = state_mod.compute_view_snapshot(st.job())  # no baseline pinned: the panels' point phase
    assert st.snapshot is ref and not ref.named_points and ref.result.points.names == ("approach",)


def _run_default(monkeypatch, cview=None, value=3.45):
    """One served-style request through the default phases (no preview) in which the map phase ends only
    after the point histories running alongside it have finished (the case where both are shown
    together), with the panels' point phase optionally replaced; returns (state, [(complete, busy,
    points_busy) of every snapshot shown])."""
    import app.dashboard.state as state_mod

    done = threading.Event()
    real_points, real_map = state_mod.compute_points, state_mod.compute_map_snapshot

    def cpoints(job, **kw):
        try:
            return real_points(job, **kw)
        finally:
            done.set()

    def cmap(job):
        out = real_map(job)
        assert done.wait(30.0)  # the points finish first
        time.sleep(0.05)  # ... and their thread has returned
        return out

    monkeypatch.setattr(state_mod, "compute_points", cpoints)
    monkeypatch.setattr(state_mod, "compute_map_snapshot", cmap)
    if cview is not None:
        monkeypatch.setattr(state_mod, "compute_view_snapshot", cview)

    async def run():
        st = DashboardState(autostart=False, grid_spacing=SPACING)
        seen = []
        st.param.watch(lambda e: seen.append((e.new.complete, st.busy, st.points_busy)), "snapshot")
        st.set_value("glide_slope", value)
        t0 = time.perf_counter()
        while (st.busy or st.points_busy) and time.perf_counter() - t0 < 60:
            await asyncio.sleep(0.02)
        return st, seen

    return _run_async(run)


def test_map_and_points_ready_together_are_shown_in_one_update(monkeypatch):
    """The point histories run alongside the map phase; when they are ready as the map phase ends, the
    page gets one update with both (the map is never shown alone then)."""
    st, seen = _run_default(monkeypatch)
    assert seen == [(True, False, False)]  # one update: map and points, current
    assert st.snapshot.complete and _glide(st.snapshot.job) == 3.45 and st.error == ""
    assert st.timing["map_shown"] == st.timing["points_shown"]


def test_points_failing_after_a_held_map_still_show_the_new_map(monkeypatch):
    """If the point phase fails after the map was held back for it, the new map is shown and the point
    panels say the histories are not available (the map phase's own result is never lost)."""
    def failing(job):
        raise RuntimeError("point phase failed")

    st, seen = _run_default(monkeypatch, cview=failing, value=3.15)
    assert seen and seen[-1][0] is False  # the map phase, shown
    assert _glide(st.snapshot.job) == 3.15 and not st.snapshot.complete
    assert "point phase failed" in st.error and not st.busy and not st.points_busy
