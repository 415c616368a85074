"""Dashboard state and callbacks without a server: widgets from the parameter definitions, newest request
wins, errors keep the last good result, and the real chain changes contours, metrics and spectra.

The real model runs on a coarse 3 km grid (``grid_spacing=3000``) to keep the test fast; the numbers
compared are the model's own outputs before and after an input change (no hard-coded results).
"""

from __future__ import annotations

import asyncio
import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from app.dashboard.state import (
    APPROACHES,
    ATMOSPHERE_PARAMETERS,
    DashboardState,
    Job,
    compute_snapshot,
    default_grid_spacing,
    levels_from,
)
from model import scenario as msc
from model.errors import InputError
from model.procedures import PROCEDURES

SPACING = 3000.0


@pytest.fixture(scope="module")
def real_snapshot():
    return compute_snapshot(Job(grid_spacing=SPACING))


def _flat(xs) -> np.ndarray:
    """Flatten bokeh's ragged contour coordinates."""
    out = []

    def walk(v):
        if isinstance(v, np.ndarray) and v.dtype != object:
            out.append(v.ravel())
        else:
            for w in v:
                walk(w)
    walk(xs)
    return np.concatenate(out) if out else np.zeros(0)


def test_approach_procedures_and_sliders_from_parameter_definitions():
    from app.dashboard.app import parameter_widget

    assert set(APPROACHES) == {n for n, p in PROCEDURES.items() if p.kind == "approach"}
    assert {"conventional", "cda", "ldlp", "segmented", "steep", "multilevel"} <= set(APPROACHES)
    for name in APPROACHES:
        for p in PROCEDURES[name].parameters:
            w = parameter_widget(p)
            assert (w.start, w.end, w.step, w.value) == (p.min, p.max, p.step, p.default)
            assert p.unit in w.name and p.label in w.name


def test_grid_spacing_env(monkeypatch):
    monkeypatch.delenv("HUSHKIT_GRID_SPACING", raising=False)
    assert default_grid_spacing() == msc.DEFAULT_GRID.spacing  # the app's default is the model default grid
    monkeypatch.setenv("HUSHKIT_GRID_SPACING", "2500")
    assert default_grid_spacing() == 2500.0
    monkeypatch.setenv("HUSHKIT_GRID_SPACING", "5")
    with pytest.raises(InputError, match="HUSHKIT_GRID_SPACING"):
        default_grid_spacing()


def test_levels_and_bounds():
    assert levels_from(50, 70, 5) == (50.0, 55.0, 60.0, 65.0, 70.0)
    with pytest.raises(InputError):
        levels_from(70, 50, 5)
    st = DashboardState(compute=lambda job: None, autostart=False, grid_spacing=SPACING)
    p = {q.name: q for q in st.parameters}["glide_slope"]
    with pytest.raises(InputError, match="glide_slope"):
        st.set_value("glide_slope", p.max + 1.0)
    with pytest.raises(InputError, match="unknown parameter"):
        st.set_value("no_such_thing", 1.0)


def test_procedure_change_resets_procedure_values_keeps_atmosphere_and_entry_point():
    calls = []
    st = DashboardState(compute=lambda job: calls.append(job), autostart=False, grid_spacing=SPACING)
    st.set_value("mass", 70.0)
    st.set_value("start_distance", 22.0)
    st.set_value("conf2_distance", 9.5)
    st.procedure = "steep"
    assert set(st.values) == {p.name for p in PROCEDURES["steep"].parameters}
    assert st.values["mass"] == 70.0  # aircraft and atmosphere carry over
    assert "mass" in ATMOSPHERE_PARAMETERS
    # the entry point carries over (designs compared from the same place); the rest is the procedure's
    assert st.values["start_distance"] == 22.0
    assert st.values["conf2_distance"] == PROCEDURES["steep"].defaults()["conf2_distance"]
    assert calls[-1].procedure == "steep"
    # the shared default entry is not forced on a procedure with its own (multilevel: CHOICE's sample)
    st2 = DashboardState(compute=lambda job: None, autostart=False, grid_spacing=SPACING)
    st2.procedure = "multilevel"
    assert st2.values["start_distance"] == PROCEDURES["multilevel"].defaults()["start_distance"]


def test_newest_request_wins_and_pending_requests_coalesce(real_snapshot):
    started, release = [], threading.Event()

    def slow(job):
        started.append(job)
        release.wait(5.0)
        return replace(real_snapshot, job=job)

    async def run():
        st = DashboardState(compute=slow, autostart=False, grid_spacing=SPACING)
        st.request()  # runs in a worker thread
        await asyncio.sleep(0.05)
        assert st.busy and st.stale
        st.set_value("glide_slope", 3.2)  # pending
        st.set_value("glide_slope", 3.3)  # replaces the pending one
        release.set()
        t0 = time.perf_counter()
        while st.busy and time.perf_counter() - t0 < 10:
            await asyncio.sleep(0.02)
        return st

    st = asyncio.run(run())
    assert not st.busy and st.stale == ""
    assert dict(st.snapshot.job.parameters)["glide_slope"] == 3.3
    # the first job and the newest one ran; the intermediate 3.2 request never did
    assert [dict(j.parameters)["glide_slope"] for j in started] == [3.0, 3.3]


def test_stale_result_is_never_shown(real_snapshot):
    st = DashboardState(compute=lambda job: replace(real_snapshot, job=job), autostart=False,
                        grid_spacing=SPACING)
    st.request()
    shown = st.snapshot
    job = st.job()
    st._finish(st.generation - 1, job, replace(real_snapshot, job=replace(job, procedure="steep")))
    assert st.snapshot is shown  # an older generation is discarded


def test_model_error_keeps_last_good_result(real_snapshot):
    def compute(job):
        if dict(job.parameters)["glide_slope"] > 3.4:
            raise RuntimeError("boom in the model")
        return replace(real_snapshot, job=job)

    st = DashboardState(compute=compute, autostart=False, grid_spacing=SPACING)
    st.request()
    good = st.snapshot
    st.set_value("glide_slope", 3.5)
    assert "boom in the model" in st.error and st.error.startswith("model error")
    assert st.snapshot is good and not st.busy
    st.set_value("glide_slope", 3.1)
    assert st.error == "" and st.snapshot is not good


def test_infeasible_input_is_a_message_not_a_crash(real_snapshot):
    st = DashboardState(compute=lambda job: replace(real_snapshot, job=job), autostart=False,
                        grid_spacing=SPACING)
    st.level_min = 80.0
    good = st.snapshot
    st.level_max = 60.0  # max below min: no levels
    assert "levels" in st.error and st.snapshot is good


def test_dashboard_real_chain_slider_changes_contours_metrics_and_click_changes_spectra():
    from app.dashboard.app import Dashboard

    st = DashboardState(autostart=False, grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    assert st.error == "" and st.snapshot is not None
    fill = dash.map.figure.contours.renderer.fill_renderer.data_source
    xs0 = _flat(fill.data["xs"])
    summary0 = dash.metrics.html.object
    epnl0 = st.snapshot.result.epnl["total"]
    assert xs0.size > 0 and "hk-epnl" in summary0
    # a steeper final glide path (3.0 -> 3.5 deg) is higher over the ARP: quieter there, smaller contours
    dash.controls.sliders["glide_slope"].value = 3.5
    assert st.error == ""
    assert dict(st.snapshot.job.parameters)["glide_slope"] == 3.5
    xs1 = _flat(fill.data["xs"])
    assert xs1.shape != xs0.shape or not np.allclose(xs1, xs0)
    assert dash.metrics.html.object != summary0
    assert st.snapshot.result.epnl["total"] < epnl0
    # clicking the map selects an observer: the spectra at that observer change
    y0 = dash.spectra.observer.lines.series("total").copy()
    from bokeh.events import Tap

    from app.dashboard.basemap import frame_to_mercator
    X, Y = frame_to_mercator(np.array([9000.0]), np.array([1500.0]))
    dash.map.on_tap(Tap(model=dash.map.figure.fig, x=float(X[0]), y=float(Y[0])))
    ox, oy = st.snapshot.job.observer
    assert abs(ox - 9000.0) < 1.0 and abs(oy - 1500.0) < 1.0
    assert not np.allclose(dash.spectra.observer.lines.series("total"), y0)
    # pin a baseline, change the design: the comparison table and the delta map appear
    st.pin_baseline()
    dash.controls.sliders["glide_slope"].value = 3.0
    assert "delta" in dash.baseline.compare.object and "baseline" in dash.baseline.compare.object
    assert _flat(dash.baseline.figure.contours.renderer.fill_renderer.data_source.data["xs"]).size > 0
    assert "design − baseline" in dash.baseline.figure.note.text
    # downloads produce content
    assert dash.exports.geojson_file().getvalue().startswith('{"type": "FeatureCollection"')
    assert "EPNL" in dash.exports.csv_file("metrics")().getvalue()


def test_dashboard_renders_into_a_document(monkeypatch):
    from bokeh.document import Document

    monkeypatch.setenv("HUSHKIT_GRID_SPACING", str(SPACING))

    from app.dashboard.app import create_app

    tmpl = create_app()
    doc = Document()
    tmpl.server_doc(doc)
    assert len(doc.roots) > 0


def test_metric_and_component_switch_the_map(real_snapshot):
    from app.dashboard.app import Dashboard

    st = DashboardState(autostart=False, grid_spacing=SPACING)
    dash = Dashboard(st)
    dash.start()
    sel = st.snapshot.z.copy()
    st.metric = "lamax"
    assert st.error == "" and "LAMAX" in dash.map.figure.fig.title.text
    lam = st.snapshot.z
    # SEL is the energy over a 1 s reference (ISO 1996-1 §3.1.5): it exceeds LAmax where the event lasts
    # longer than ~1 s, i.e. beyond the approach reference point (aircraft >= 100 m up, t_10 of seconds);
    # over the threshold (15 m up) the event is shorter and SEL < LAmax is allowed
    far = (snap_x := st.snapshot.x)[None, :] >= 2000.0
    loud = (lam > 50.0) & np.broadcast_to(far, lam.shape)
    assert loud.any() and np.all(sel[loud] > lam[loud])
    assert snap_x.size == sel.shape[1]
    # a component map is requested with the component name (computed lazily by the model)
    calls = []
    st2 = DashboardState(compute=lambda job: calls.append(job) or replace(real_snapshot, job=job),
                         autostart=False, grid_spacing=SPACING)
    d2 = Dashboard(st2)
    d2.start()
    st2.component = "jet"
    assert calls[-1].component == "jet" and "Jet" in d2.map.figure.fig.title.text


def test_release_memory_drops_the_cached_snapshots():
    from app.dashboard import state as S

    S.clear_cache()
    job = S.Job(grid_spacing=SPACING, procedure="steep")
    first = S.compute_map_snapshot(job)
    assert S.compute_map_snapshot(job).z is first.z  # cached
    S.release_memory()
    again = S.compute_map_snapshot(job)
    assert again.z is not first.z and np.array_equal(again.z, first.z)  # recomputed: the same map


def test_panels_get_the_approach_point_and_exports_and_baselines_every_named_point():
    """The point phase computes what the panels show: the histories at the approach reference point and
    the selected observer. The airport's named points (listed by the metrics CSV, the report and the
    comparison table) come with every export and, while a baseline is pinned, with every request; their
    values are ``model.scenario.evaluate``'s."""
    from app.dashboard.app import Dashboard
    from app.dashboard.state import compute_view_snapshot
    from model import scenario as msc
    from model.geo import Observers

    st = DashboardState(autostart=False, grid_spacing=SPACING)
    dash = Dashboard(st)
    st.set_value("glide_slope", 3.3)
    snap = st.snapshot
    assert snap.complete and not snap.named_points and snap.result.points.names == ("approach",)
    full = compute_snapshot(snap.job)
    assert full.named_points and full.z is snap.z and full.observer is snap.observer
    names = Observers.named_points().names
    assert set(names) < set(full.result.points.names)
    ref = msc.evaluate(replace(snap.job.scenario(), grid=None))  # the CLI's named points
    assert full.result.points.names == ref.points.names
    assert np.array_equal(full.result.points.sel["total"], ref.points.sel["total"])
    # the approach reference point alone gives the same EPNL; its SEL differs only by the emission
    # samples the other observers add near them (refined path; < 1e-4 dB)
    for k, v in ref.epnl.items():
        assert snap.result.epnl[k] == v or (np.isnan(v) and np.isnan(snap.result.epnl[k]))
    i = ref.points.index("approach")
    assert abs(snap.result.points.sel["total"][0] - ref.points.sel["total"][i]) < 1e-4
    # an export lists every named point although the panels' snapshot does not hold them
    csv = dash.exports.csv_file("metrics")().getvalue()
    assert all(f"SEL at {n}" in csv for n in names if n != "approach")
    assert st.snapshot is snap  # the export did not change what is on screen
    # pinned: the baseline and the design on screen carry every named point, and so does every request
    st.pin_baseline()
    assert st.baseline.named_points and st.snapshot.named_points
    st.set_value("glide_slope", 3.1)
    assert st.snapshot.named_points and "Märsta" in dash.baseline.compare.object
    st.clear_baseline()
    st.set_value("glide_slope", 3.2)
    assert not st.snapshot.named_points
    assert compute_view_snapshot(st.snapshot.job) is st.snapshot
