#!/usr/bin/env python
"""Dashboard costs without a browser, split the way a slider move is: the model's map phase and point
phase (``model.scenario.evaluate`` without / with the named points), the dashboard's phases (the map
phase; the point phase the panels show, at the approach reference point and the selected observer; the
airport's named points the exports and the baseline comparison add), the dashboard's own work around
them (grid metric and areas, applying each phase to the figures of a document), the change message the
server sends (events, JSON and binary bytes, serialisation time), a cached request round trip and the
static report.

Prints one JSON object (one line) of medians [ms] (and message sizes [KiB]). The browser side (key press to the
patched and repainted canvas) is measured by ``tests/browser/test_dashboard.py`` (tests/artifacts/
latency.json). Grid: ``HUSHKIT_GRID_SPACING`` [m] (default here the model's default grid, 200 m).
Run with ``nice -n 10`` on the shared machine; about a minute at 200 m.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _timing import median_ms


def _timed(fn) -> tuple[float, object]:
    t0 = time.perf_counter()
    out = fn()
    return 1000.0 * (time.perf_counter() - t0), out


def main() -> None:
    import panel as pn
    from bokeh.document import Document
    from bokeh.protocol import Protocol

    from app.dashboard.app import Dashboard
    from app.dashboard.state import (
        DashboardState,
        Job,
        clear_cache,
        compute_map_snapshot,
        compute_snapshot,
        compute_view_snapshot,
        default_grid_spacing,
    )
    from app.report import report_html
    from model import scenario as msc

    spacing = default_grid_spacing()
    res: dict = {"grid_spacing_m": spacing}
    try:
        res["load_average"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:
        pass

    # ---- the model, new inputs (every glide slope is evaluated once: no cache hit)
    base = Job(grid_spacing=spacing)
    compute_snapshot(base)  # warm-up: engine deck, absorption tables, first trajectory
    slopes = (3.1, 3.2, 3.3)  # the model alone
    model_map, model_points, map_snap, full_snap, named_snap = [], [], [], [], []
    for g in slopes:
        job = replace(base, parameters=(("glide_slope", g),))
        sc = job.scenario()
        t, _ = _timed(lambda sc=sc: msc.evaluate(replace(sc, named_points=False)))
        model_map.append(t)
        t, _ = _timed(lambda sc=sc: msc.evaluate(sc))  # the grid is cached: the named points only
        model_points.append(t)
    for g in (2.9, 2.8, 2.7):  # the dashboard's phases (model + its own work), new inputs
        job = replace(base, parameters=(("glide_slope", g),))
        t, _ = _timed(lambda job=job: compute_map_snapshot(job))
        map_snap.append(t)
        t, _ = _timed(lambda job=job: compute_view_snapshot(job))  # what the panels show
        full_snap.append(t)
        t, _ = _timed(lambda job=job: compute_snapshot(job))  # + every named point (exports, baseline)
        named_snap.append(t)
    res["model_map_phase_ms"] = statistics.median(model_map)
    res["model_point_phase_ms"] = statistics.median(model_points)
    res["map_phase_ms"] = statistics.median(map_snap)
    res["point_phase_ms"] = statistics.median(full_snap)
    res["named_points_ms"] = statistics.median(named_snap)
    # the dashboard's own part of the map phase (grid metric, contour areas): the model cached
    job = replace(base, parameters=(("glide_slope", 2.9),))
    res["map_phase_dashboard_only_ms"] = median_ms(lambda: (clear_cache(), compute_map_snapshot(job)), repeat=7)

    # ---- applying the phases to the figures of a document, and the message sent to the browser
    st = DashboardState(autostart=False, grid_spacing=spacing)
    dash = Dashboard(st)
    doc = Document()
    root = pn.Column(dash.main(), dash.sidebar()).get_root(doc)
    doc.add_root(root)
    events: list = []
    doc.on_change(events.append)
    jobs = [replace(base, parameters=(("glide_slope", g),)) for g in (2.9, 2.8)]
    phases = [(compute_map_snapshot(j), compute_view_snapshot(j)) for j in jobs]
    apply1, apply2, msg1, msg2 = [], [], [], []

    def message(evts):
        t0 = time.perf_counter()
        msg = Protocol().create("PATCH-DOC", list(evts))
        content = len(msg.content_json)
        binary = sum(len(b.data) if hasattr(b, "data") else len(b[1]) for b in msg.buffers)
        return {"events": len(evts), "json_kib": content / 1024.0, "binary_kib": binary / 1024.0,
                "buffers": len(msg.buffers), "serialise_ms": 1000.0 * (time.perf_counter() - t0)}

    for k in range(6):
        m, f = phases[k % 2]
        events.clear()
        t, _ = _timed(lambda m=m: st.param.update(snapshot=m, busy=False, points_busy=True))
        apply1.append(t)
        msg1.append(message(events))
        events.clear()
        t, _ = _timed(lambda f=f: st.param.update(snapshot=f, busy=False, points_busy=False))
        apply2.append(t)
        msg2.append(message(events))
    for name, vals in (("apply_map_phase_ms", apply1), ("apply_point_phase_ms", apply2)):
        res[name] = statistics.median(vals[1:])
    for name, msgs in (("map_phase_message", msg1), ("point_phase_message", msg2)):
        res[name] = {k: statistics.median(m[k] for m in msgs[1:]) for k in msgs[0]}
    # an observer change: the map phase is cached, the contours are not redrawn
    events.clear()
    obs = replace(jobs[1], observer=(9000.0, 1500.0))
    t, _ = _timed(lambda: st.param.update(snapshot=compute_map_snapshot(obs), busy=False, points_busy=True))
    res["observer_change_map_phase"] = {"apply_ms": t, **message(events)}

    # ---- a cached request round trip (both phases from the caches, synchronous: no server)
    st2 = DashboardState(autostart=False, grid_spacing=spacing)
    Dashboard(st2)
    st2.values = {**st2.values, "glide_slope": 2.9}
    st2.values = {**st2.values, "glide_slope": 2.8}

    def cached_request():
        st2.values = {**st2.values, "glide_slope": 2.9 if st2.values["glide_slope"] == 2.8 else 2.8}

    res["cached_request_round_trip_ms"] = median_ms(cached_request, repeat=7, warmup=1)
    a, b = compute_snapshot(jobs[0]), compute_snapshot(jobs[1])  # the report lists every named point
    res["report_html_ms"] = median_ms(lambda: report_html(a, b), repeat=3, warmup=0)
    print(json.dumps({k: (round(v, 2) if isinstance(v, float) else
                          {kk: round(vv, 2) if isinstance(vv, float) else vv for kk, vv in v.items()}
                          if isinstance(v, dict) else v) for k, v in res.items()}))


if __name__ == "__main__":
    main()
