"""The dashboard in headless Chromium against ``panel serve`` on 127.0.0.1 (see conftest.py).

Each test saves a screenshot to tests/artifacts/; the README screenshot docs/img/dashboard.png is written
only by ``make docs`` (``HUSHKIT_DOCS_IMG=1``, :func:`test_page_loads_without_console_errors`). The
slider-to-redrawn-contours time is measured and printed (tests/artifacts/latency.json), not asserted.
"""

from __future__ import annotations

import hashlib
import json
import os
import statistics
import time
from pathlib import Path

import numpy as np

from model.procedures import PROCEDURES
from model.scenario import DEFAULT_GRID

from .conftest import COMPUTE_TIMEOUT_MS, GRID_SPACING, ROOT, Tab
from .probes import PAINT_HOOK, STATE_HOOK, wait_state

APPROACHES = [n for n, p in PROCEDURES.items() if p.kind == "approach"]


def _map_md5(tab: Tab) -> str:
    return hashlib.md5(tab.page.locator(".bk-Figure").first.screenshot()).hexdigest()


def _wait_text_change(tab: Tab, css: str, old: str, timeout_s: float = COMPUTE_TIMEOUT_MS / 1000,
                      poll_ms: int = 100) -> str:
    t0 = time.time()
    while time.time() - t0 < timeout_s:
        try:
            new = tab.text(css)
        except Exception:  # noqa: BLE001 - element re-rendering
            new = old
        if new != old:
            return new
        tab.page.wait_for_timeout(poll_ms)
    raise AssertionError(f"{css} did not change from {old!r}")


def _server_times(tab: Tab) -> dict:
    """The server's time stamps of the newest request [epoch ms] (``#hk-timing``, DashboardState.timing)."""
    el = tab.page.locator("#hk-timing").first
    return json.loads(el.get_attribute("data-t") or "{}")


def test_page_loads_without_console_errors(tab, artifacts):
    page = tab.page
    assert "current" in tab.text("#hk-state")
    # the map and the first tab's two spectra (the other tabs' figures are sent when a tab is shown)
    assert page.locator(".bk-Figure").count() >= 3
    assert tab.text("#hk-epnl") not in ("", "—")
    page.wait_for_timeout(800)
    tab.shot("browser_load.png")
    page.screenshot(path=str(artifacts / "dashboard.png"), full_page=False)
    for w, h in ((1400, 900), (1920, 1080)):  # the figures judged at two common screen sizes
        page.set_viewport_size({"width": w, "height": h})
        page.wait_for_timeout(800)
        page.screenshot(path=str(artifacts / f"dashboard_{w}x{h}.png"), full_page=False)
    page.set_viewport_size({"width": 1500, "height": 1050})
    page.wait_for_timeout(500)
    if os.environ.get("HUSHKIT_DOCS_IMG") == "1":  # `make docs` only: the suite never rewrites docs/
        img = ROOT / "docs" / "img"
        img.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(img / "dashboard.png"), full_page=False)
    tab.assert_clean()


def test_each_procedure_can_be_picked(tab):
    select = tab.page.locator("select").first
    for name in [n for n in APPROACHES if n != "cda"] + ["cda"]:
        select.select_option(label=PROCEDURES[name].title)
        tab.wait_shown(name)
        assert PROCEDURES[name].title in tab.text("#hk-shown")
        tab.shot(f"browser_procedure_{name}.png")
    tab.assert_clean()


def test_slider_changes_contours_and_metrics(tab, artifacts):
    """Moving the glide-slope slider redraws the contours and changes the metrics; the latency is
    measured (not asserted): key press -> map data patched in the browser -> canvas redrawn -> status
    "map current" (the map phase), and -> everything current (after the point histories), with the
    server's own time stamps of each step (tests/artifacts/latency.json, docs/DASHBOARD.md)."""
    page = tab.page
    assert page.evaluate(PAINT_HOOK), "the map's contour source was not found in the page"
    page.evaluate(STATE_HOOK)  # the page records the status line's states (found within 50 ms)
    page.wait_for_timeout(1000)  # let the first render of the page settle (measure the slider, not the load)
    # four moves to new model inputs (+0.1 deg each, 3.0 -> 3.4 deg); then back and forth over cached
    # inputs. HUSHKIT_LATENCY_MOVES=N (docs/DASHBOARD.md) makes N new-input moves of the threshold
    # crossing height instead (+1 ft each, 50 -> 50 + N ft)
    n_new = int(os.environ.get("HUSHKIT_LATENCY_MOVES", "0") or 0)
    load_start = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    slider = "threshold_crossing_height" if n_new else "glide_slope"
    handle = page.locator(f".hk-param-{slider} .noUi-handle").first
    moves = []
    keys = ("ArrowRight",) * (n_new or 4) + ("ArrowLeft", "ArrowRight")
    for i, key in enumerate(keys):
        epnl0, area0 = tab.text("#hk-epnl"), tab.text("#hk-area")
        png0 = _map_md5(tab)
        handle.click()
        page.evaluate("() => { window.__hk.patch = []; window.__hk.paint = []; }")
        t0 = time.time() * 1000.0
        page.keyboard.press(key)  # 0.1 deg (the parameter's step)
        # wait inside the page (cheap polling: the test must not load the 2 shared cores while measuring)
        page.wait_for_function("() => window.__hk.paint.length > 0", polling=50, timeout=COMPUTE_TIMEOUT_MS)
        # the point phase (~0.5 s) usually still runs; read the EPNL first: if the point state read after
        # it is still "computing…", the EPNL was read before the point phase arrived
        epnl_then = tab.text("#hk-epnl")
        points_then = tab.text("#hk-points-state")
        _wait_text_change(tab, "#hk-area", area0)
        # when the page said "map current" and "current" (its own records, repainted), not when a poll saw it
        t_map = wait_state(page, t0, "map", COMPUTE_TIMEOUT_MS)["t_paint"]
        t_all = wait_state(page, t0, "all", COMPUTE_TIMEOUT_MS)["t_paint"]
        tab.wait_current()
        page.wait_for_timeout(500)
        hk = page.evaluate("() => window.__hk")
        server = _server_times(tab)
        rel = {k: round(v - t0, 1) for k, v in server.items() if isinstance(v, float) and k != "apply_ms"}
        moves.append({"cached": i >= (n_new or 4), "points_state_when_contours_drawn": points_then,
                      "epnl_when_contours_drawn": epnl_then, "epnl_before": epnl0,
                      "contours_patched_ms": round(hk["patch"][0] - t0, 1) if hk["patch"] else None,
                      "contours_painted_ms": round(hk["paint"][0] - t0, 1) if hk["paint"] else None,
                      # with a preview, the first drawing is the coarse grid's and the last the full grid's
                      "full_contours_painted_ms": round(hk["paint"][-1] - t0, 1) if hk["paint"] else None,
                      "map_current_ms": round(t_map - t0, 1), "all_current_ms": round(t_all - t0, 1),
                      "server_ms_after_keypress": rel, "server_apply_ms": server.get("apply_ms"),
                      "model_map_phase_ms": server.get("model_map_phase")})
        assert tab.text("#hk-epnl") != epnl0 or tab.text("#hk-area") != area0
        assert hk["patch"], "the contour data was not patched in the browser"
        assert _map_md5(tab) != png0, "the contour map did not redraw"
    tab.shot("browser_slider.png")
    # the new contours are drawn either with the point panels still computing (their metrics not shown
    # as numbers) or together with them (map and points in one update): never with the previous EPNL
    # labelled current
    for m in moves:
        if m["cached"]:
            continue
        if m["points_state_when_contours_drawn"] != "current":
            assert "…" in m["epnl_when_contours_drawn"], m
        elif slider == "glide_slope":  # 0.1 deg moves the EPNL at the approach reference point
            assert m["epnl_when_contours_drawn"] != m["epnl_before"], m

    def med(key, cached):
        v = [m[key] for m in moves if m["cached"] == cached and m[key] is not None]
        return round(statistics.median(v) / 1000.0, 3) if v else None

    result = {"grid_spacing_m": float(GRID_SPACING or DEFAULT_GRID.spacing), "slider": slider,
              "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_average_start": load_start,
              "moves": moves,
              "median_s": med("contours_painted_ms", False),
              "median_new_inputs": {k: med(k, False) for k in ("contours_patched_ms", "contours_painted_ms",
                                                              "full_contours_painted_ms", "map_current_ms",
                                                              "all_current_ms")},
              "median_cached_inputs": {k: med(k, True) for k in ("contours_patched_ms", "contours_painted_ms",
                                                                "map_current_ms", "all_current_ms")}}
    try:
        result["load_average"] = list(os.getloadavg())
    except OSError:
        pass
    (artifacts / "latency.json").write_text(json.dumps(result, indent=1))
    nw, ca = result["median_new_inputs"], result["median_cached_inputs"]
    print(f"\nslider -> redrawn contours (new inputs): median {nw['contours_painted_ms']} s, all panels "
          f"{nw['all_current_ms']} s; cached inputs {ca['contours_painted_ms']} s / {ca['all_current_ms']} s "
          f"at grid {result['grid_spacing_m']:g} m")
    tab.assert_clean()


def test_click_on_map_updates_spectra(tab):
    page = tab.page
    obs0 = tab.text("#hk-observer")
    spectra = page.locator(".bk-Figure").nth(1)
    spec0 = hashlib.md5(spectra.screenshot()).hexdigest()
    fig = page.locator(".bk-Figure").first
    box = fig.bounding_box()
    # a point north of the extended centreline, about 8 km from the threshold
    page.mouse.click(box["x"] + box["width"] * 0.52, box["y"] + box["height"] * 0.40)
    obs1 = _wait_text_change(tab, "#hk-observer", obs0)
    tab.wait_current()
    assert obs1.startswith("x ")
    page.wait_for_timeout(400)
    assert hashlib.md5(spectra.screenshot()).hexdigest() != spec0, "the spectra did not change"
    tab.shot("browser_click.png")
    tab.assert_clean()


def test_report_exports_and_opens_offline(tab, hk_browser, artifacts):
    page = tab.page
    with page.expect_download(timeout=COMPUTE_TIMEOUT_MS) as dl:
        page.get_by_text("Report (HTML)").first.click()
    out = artifacts / "browser_report.html"
    dl.value.save_as(str(out))
    html = out.read_text(encoding="utf-8")
    assert "hushkit report" in html
    # open the file with every non-file request aborted
    ctx = hk_browser.new_context(viewport={"width": 1250, "height": 1000}, offline=True)
    p2 = ctx.new_page()
    off = Tab(p2)
    p2.goto(Path(out).as_uri())
    p2.locator(".bk-Figure, .bk-Canvas, canvas").first.wait_for(timeout=30000)
    p2.wait_for_timeout(1500)
    assert p2.locator("canvas").count() >= 5
    off.shot("browser_report_offline.png")
    off.assert_clean()
    ctx.close()
    tab.assert_clean()


def test_two_sessions_do_not_interfere(hk_browser, server, tab):
    ctx = hk_browser.new_context(viewport={"width": 1500, "height": 1050})
    other = Tab(ctx.new_page())
    other.page.goto(server, timeout=COMPUTE_TIMEOUT_MS)
    other.wait_current()
    other.page.locator("select").first.select_option(label=PROCEDURES["steep"].title)
    other.wait_shown("steep")
    # the first session still shows its own procedure, current
    tab.page.wait_for_timeout(500)
    assert tab.page.locator("#hk-shown").first.get_attribute("data-procedure") == "cda"
    assert "current" in tab.text("#hk-state")
    assert other.page.locator("#hk-shown").first.get_attribute("data-procedure") == "steep"
    other.shot("browser_session_b.png")
    tab.shot("browser_session_a.png")
    other.assert_clean()
    tab.assert_clean()
    ctx.close()


def test_tiles_toggle_is_graceful_offline(tab):
    # no tile request before the user asks for tiles (checked by assert_clean in the other tests); with
    # the network blocked the tiles fail, the vector basemap and contours stay, the app keeps working
    page = tab.page
    page.locator(".hk-tiles input[type=checkbox]").first.check()
    for _ in range(150):  # the tile layer is added by the server, then the browser asks for tiles
        if tab.blocked:
            break
        page.wait_for_timeout(100)
    page.wait_for_timeout(1000)
    tab.shot("browser_tiles_offline.png")
    assert page.locator(".hk-tiles input[type=checkbox]").first.is_checked()
    assert tab.blocked, "the tile layer made no request"
    assert all("openstreetmap" in u for u in tab.blocked), tab.blocked[:3]
    assert all("Failed to load resource" in e for e in tab.errors), tab.errors[:3]
    assert "current" in tab.text("#hk-state")
    assert page.locator(".bk-Figure").first.is_visible()
    page.locator(".hk-tiles input[type=checkbox]").first.uncheck()


def _model_js(body: str) -> str:
    """A page function finding ``m``, the first model of the documents with a name or CSS class."""
    return ("(key) => { let m = null; for (const doc of Bokeh.documents) { "
            "m = doc.get_model_by_name(key); if (m !== null) break; "
            "for (const x of doc.all_models) { if ((x.css_classes || []).includes(key)) { m = x; break; } } "
            "if (m !== null) break; } " + body + " }")


def _entry(tab: Tab) -> dict:
    return tab.page.evaluate(_model_js("return m === null ? null : Object.fromEntries("
                                       "['x', 'y', 'label'].map(k => [k, Array.from(m.data[k])]));"), "hk-entry")


def test_procedures_share_the_entry_point_shown_on_the_map(tab):
    """Every default approach starts at the same entry point, drawn and labelled on the map."""
    from model.procedures.approach import ENTRY

    first = _entry(tab)
    assert first is not None and len(first["x"]) == 1
    assert (f"entry {ENTRY['start_distance']:g} NM · {ENTRY['initial_altitude']:.0f} ft · "
            f"{ENTRY['initial_speed']:.0f} kt") in first["label"][0]
    select = tab.page.locator("select").first
    for name in ("steep", "conventional"):
        select.select_option(label=PROCEDURES[name].title)
        tab.wait_shown(name)
        e = _entry(tab)
        assert e["label"] == first["label"], name
        assert abs(e["x"][0] - first["x"][0]) < 1.0 and abs(e["y"][0] - first["y"][0]) < 1.0, name
    tab.shot("browser_entry_point.png")
    tab.assert_clean()


def _wait_generation(tab: Tab, generation: int) -> None:
    """Wait until the status describes request ``generation`` (or a newer one)."""
    t0 = time.time()
    while time.time() - t0 < COMPUTE_TIMEOUT_MS / 1000:
        g = tab.page.locator("#hk-timing").first.get_attribute("data-generation")
        if g is not None and int(g) >= generation:
            return
        tab.page.wait_for_timeout(200)
    raise AssertionError(f"request {generation} never reached the status")


#: Page coordinates of Web Mercator (X, Y) on the figure named ``key``.
PIXEL_JS = """(args) => {
  const [key, X, Y] = args;
  let m = null;
  for (const doc of Bokeh.documents) { m = doc.get_model_by_name(key); if (m !== null) break; }
  const v = Bokeh.index.find_one(m);
  const r = v.canvas_view.el.getBoundingClientRect();
  return [window.scrollX + r.left + v.frame.x_scale.compute(X),
          window.scrollY + r.top + v.frame.y_scale.compute(Y)];
}"""


def _delta_pixel(tab: Tab, x: float, y: float) -> tuple[int, int, int]:
    """The colour drawn on the Δ map at runway-frame (x, y) [m]."""
    import io

    from PIL import Image

    from app.dashboard.basemap import frame_to_mercator
    X, Y = frame_to_mercator(np.array([x]), np.array([y]))
    pos = tab.page.evaluate(PIXEL_JS, ["hk-delta", float(X[0]), float(Y[0])])
    png = tab.page.screenshot(full_page=True, clip={"x": pos[0] - 1, "y": pos[1] - 1, "width": 3, "height": 3})
    return Image.open(io.BytesIO(png)).convert("RGB").getpixel((1, 1))


def test_baseline_map_draws_a_louder_design_red(tab):
    """Pin the default CDA, lower its entry altitude (the aircraft is lower, hence louder, far out): the
    Baseline tab draws the region that is louder in red, never in blue."""
    page = tab.page
    page.get_by_text("Pin as baseline").first.click()
    g0 = int(page.locator("#hk-timing").first.get_attribute("data-generation") or 0)
    handle = page.locator(".hk-param-initial_altitude .noUi-handle").first
    handle.click()
    for _ in range(15):  # 7000 -> 5500 ft
        page.keyboard.press("ArrowLeft")
    page.locator(".hk-param-initial_altitude").filter(has_text="5500").wait_for(timeout=COMPUTE_TIMEOUT_MS)
    _wait_generation(tab, g0 + 1)
    page.wait_for_timeout(1000)
    tab.wait_current()
    page.get_by_text("Baseline", exact=True).first.click()
    page.wait_for_timeout(1500)
    tab.shot("browser_baseline.png")
    page.locator(".bk-Figure").filter(has=page.locator("canvas")).last.scroll_into_view_if_needed()
    # 21.6 NM out, beside the centreline: near the entry the aircraft is up to 1500 ft lower than the
    # baseline (both descend onto the same glide path later, where the difference vanishes)
    r, g, b = _delta_pixel(tab, 40000.0, 500.0)
    tab.shot("browser_baseline.png")
    assert r > b + 40, (r, g, b)
    tab.assert_clean()


def test_rejected_input_is_shown_as_rejected(tab, server):
    """An input the model rejects: the status says *rejected* (never current), names the procedure and the
    input, the slider is outlined, the plots say they show the last valid inputs, the exports are off;
    a crafted null value is rejected without a traceback in the server log."""
    page = tab.page
    handle = page.locator(".hk-param-glide_slope .noUi-handle").first
    handle.click()
    for _ in range(5):  # 3.0 -> 2.5 deg: the CDA's descent from the entry point is then too steep
        page.keyboard.press("ArrowLeft")
    page.locator("#hk-rejected-inputs").filter(has_text="Final glide-path angle 2.5 deg").wait_for(
        timeout=COMPUTE_TIMEOUT_MS)
    status = tab.text("#hk-state") + " " + page.locator("#hk-rejected-inputs").first.inner_text()
    assert "rejected" in status and "Final glide-path angle 2.5 deg" in status
    assert "current" not in tab.text("#hk-map-state")
    assert page.locator(".hk-param-glide_slope.hk-rejected").count() == 1
    assert page.get_by_text("last valid inputs shown").count() >= 2  # the map and the spectra tab
    assert page.locator("button:has-text('Report (HTML)')").first.is_disabled()
    tab.shot("browser_rejected.png")
    # a tab first shown now is marked too (its figures are built when it is first shown)
    page.locator(".bk-tab", has_text="Profile").first.click()
    page.locator(".hk-pending-profile").filter(has_text="last valid inputs shown").wait_for(timeout=30_000)
    page.locator(".bk-tab", has_text="Spectra").first.click()
    # back to a valid value: current again
    handle.click()
    for _ in range(5):
        page.keyboard.press("ArrowRight")
    tab.wait_current()
    assert page.locator(".hk-param-glide_slope.hk-rejected").count() == 0
    # a crafted null value (what a modified page could send): the server log gets one line, no traceback
    from .conftest import ARTIFACTS
    log = ARTIFACTS / "panel_serve.log"
    start = len(log.read_text(errors="replace"))
    page.evaluate(_model_js("m.value = null;"), "hk-doppler")
    page.evaluate(_model_js("m.value = null;"), "hk-param-mass")
    page.wait_for_timeout(1500)
    assert "current" in tab.text("#hk-state")
    text = log.read_text(errors="replace")[start:]
    assert "value rejected" in text
    # the shared server may also log tornado's closed-stream errors of a page an earlier test closed (a
    # client gone, not this input): every other traceback fails the test
    blocks = text.split("Traceback (most recent call last):")[1:]
    assert all("WebSocketClosedError" in b or "StreamClosedError" in b for b in blocks), text
    tab.errors.clear()  # the page logs the server's refusal of the crafted value
    tab.assert_clean()
