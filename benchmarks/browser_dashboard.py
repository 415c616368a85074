#!/usr/bin/env python
"""The dashboard as a user meets it, in headless Chromium against ``panel serve app/main.py --warm``:

* **server start**: from the start of the process to ``/liveness`` answering (the warm-up computes the
  default scenario meanwhile) and the server's resident memory then;
* **first page**: from ``page.goto`` to the status line reading *current* (every panel of the default
  design drawn; the page's own record of it and the second animation frame after it), on the freshly
  started server;
* **slider moves**: ``--moves`` key presses on the threshold-crossing-height slider (+1 ft each, new model
  inputs every time): the time from the key press to the first and to the last change of the map's
  filled-contour data in the browser, to the second animation frame after the last one (the redrawn
  canvas), to the status "map current" and to every panel current (the page's own records of the
  status line and the second animation frame after them, ``tests/browser/probes.py``); medians;
* **memory**: resident memory of the server with ``--sessions`` more sessions open that computed other
  procedures, and after every session closed (the server drops its cached results when the last session
  closes, ``app.dashboard.app.on_session_destroyed``, then warms the default scenario again).

Prints one JSON object (and writes it to ``tests/artifacts/browser_dashboard.json``) with the load average
at the start and the end. Needs Chromium (``chromium`` on the PATH) and the playwright package; run with
``nice -n 10`` on a shared machine. ``HUSHKIT_GRID_SPACING`` [m] serves another grid.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.browser.probes import CHROMIUM_ARGS, PAINT_HOOK, STATE_HOOK, wait_state  # noqa: E402  (shared with the browser tests)

ARTIFACTS = ROOT / "tests" / "artifacts"
TIMEOUT_MS = 180_000


def _rss_mb(pid: int) -> float:
    """Resident memory of process ``pid`` [MB] (``VmRSS`` of /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return float(line.split()[1]) / 1024.0
    return float("nan")


def _cpu_s(pid: int) -> float:
    """CPU time [s] (user + system, every thread) process ``pid`` has used (/proc/PID/stat)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _chromium_cpu_s() -> float:
    """CPU time [s] used by every running Chromium process (the browser, renderers, GPU and utility
    processes) of this machine."""
    total = 0.0
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if b"chromium" in (d / "cmdline").read_bytes().split(b"\0")[0]:
                    total += _cpu_s(int(d.name))
            except OSError:
                pass
    return total


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _load() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def _guard(page, blocked: list) -> None:
    """Abort (and record) every request that does not go to 127.0.0.1, as the browser tests do: offline, a
    request to another host would wait for a DNS timeout."""
    def route(r):
        if r.request.url.startswith(("http://127.0.0.1:", "ws://127.0.0.1:", "data:", "blob:")):
            r.continue_()
        else:
            blocked.append(r.request.url)
            r.abort()
    page.route("**/*", route)


def _wait_current(page, timeout=TIMEOUT_MS) -> None:
    page.locator("#hk-state").filter(has_text="current").wait_for(timeout=timeout)


def _median(values) -> float | None:
    v = [x for x in values if x is not None]
    return round(statistics.median(v) / 1000.0, 3) if v else None


def slider_moves(page, n: int) -> dict:
    """``n`` moves of the threshold-crossing-height slider (new model inputs each): medians [s]."""
    assert page.evaluate(PAINT_HOOK), "the map's contour source was not found in the page"
    page.wait_for_timeout(1000)
    handle = page.locator(".hk-param-threshold_crossing_height .noUi-handle").first
    moves = []
    for _ in range(n):
        handle.click()
        page.evaluate("() => { window.__hk.patch = []; window.__hk.paint = []; }")
        t0 = time.time() * 1000.0
        page.keyboard.press("ArrowRight")
        page.wait_for_function("() => window.__hk.paint.length > 0", polling=50, timeout=TIMEOUT_MS)
        # the page's own records of the status line (STATE_HOOK): when it said so, and was repainted
        s_map = wait_state(page, t0, "map", TIMEOUT_MS)
        s_all = wait_state(page, t0, "all", TIMEOUT_MS)
        page.wait_for_timeout(500)
        hk = page.evaluate("() => window.__hk")
        moves.append({"first_patch": hk["patch"][0] - t0 if hk["patch"] else None,
                      "first_paint": hk["paint"][0] - t0 if hk["paint"] else None,
                      "last_patch": hk["patch"][-1] - t0 if hk["patch"] else None,
                      "last_paint": hk["paint"][-1] - t0 if hk["paint"] else None,
                      "patches": len(hk["patch"]), "map_current": s_map["t_paint"] - t0,
                      "all_current": s_all["t_paint"] - t0})
    return {"moves": n, "median_s": {k: _median(m[k] for m in moves) for k in
                                     ("first_patch", "first_paint", "last_patch", "last_paint", "map_current",
                                      "all_current")},
            "patches_per_move": statistics.median(m["patches"] for m in moves), "raw_ms": moves}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--moves", type=int, default=20, help="slider moves (default 20)")
    ap.add_argument("--sessions", type=int, default=2, help="further sessions for the memory check (default 2)")
    ap.add_argument("--out", default=str(ARTIFACTS / "browser_dashboard.json"))
    args = ap.parse_args()
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        sys.exit("Chromium not found (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    res: dict = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_average_start": _load(),
                 "grid_spacing_m": os.environ.get("HUSHKIT_GRID_SPACING") or "model default"}
    port = _free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.setdefault("NUMPY_MADVISE_HUGEPAGE", "0")  # as `hushkit serve` sets it
    ARTIFACTS.mkdir(exist_ok=True)
    log = open(ARTIFACTS / "browser_dashboard_serve.log", "w")
    t_start = time.time()
    # Bokeh's defaults: closed sessions are looked for every 17 s and discarded after 15 s (shorter settings
    # made Panel give the pages CDN stylesheets)
    proc = subprocess.Popen([sys.executable, "-m", "panel", "serve", str(ROOT / "app" / "main.py"), "--address",
                             "127.0.0.1", "--port", str(port), "--allow-websocket-origin", f"127.0.0.1:{port}",
                             "--liveness", "--warm"], cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        while True:
            try:
                with urllib.request.urlopen(base + "/liveness", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if proc.poll() is not None or time.time() - t_start > 300:
                sys.exit("panel serve did not start; see tests/artifacts/browser_dashboard_serve.log")
            time.sleep(0.2)
        res["server_start_s"] = round(time.time() - t_start, 2)
        res["rss_after_start_mb"] = round(_rss_mb(proc.pid), 1)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, headless=True, args=CHROMIUM_ARGS)
            blocked: list = []
            ctx = browser.new_context(viewport={"width": 1400, "height": 900})
            ctx.add_init_script(f"({STATE_HOOK})()")  # the status line's states, recorded by the page
            page = ctx.new_page()
            _guard(page, blocked)
            t0 = time.time()
            page.goto(base + "/main", timeout=TIMEOUT_MS, wait_until="commit")
            res["first_page_response_s"] = round(time.time() - t0, 2)  # the server built the session's page
            page.locator(".bk-Figure").first.wait_for(timeout=TIMEOUT_MS)
            res["first_page_map_figure_seen_s"] = round(time.time() - t0, 2)  # Playwright's polling included
            first = wait_state(page, 1000.0 * t0, "all", TIMEOUT_MS)
            res["first_page_current_s"] = round(first["t_paint"] / 1000.0 - t0, 2)  # said and repainted
            page.wait_for_timeout(500)
            ctx2 = browser.new_context(viewport={"width": 1400, "height": 900})
            page2 = ctx2.new_page()
            _guard(page2, blocked)
            t0 = time.time()
            page2.goto(base + "/main", timeout=TIMEOUT_MS)
            _wait_current(page2)
            res["second_page_current_s"] = round(time.time() - t0, 2)
            ctx2.close()
            if args.moves:
                cpu0 = _cpu_s(proc.pid), _chromium_cpu_s(), time.time()
                res["slider"] = slider_moves(page, args.moves)
                cpu1 = _cpu_s(proc.pid), _chromium_cpu_s(), time.time()
                # per move, including the 0.5 s pause after each move's last update (an idle page)
                res["slider"]["cpu_per_move_s"] = {"server": round((cpu1[0] - cpu0[0]) / args.moves, 3),
                                                   "chromium": round((cpu1[1] - cpu0[1]) / args.moves, 3),
                                                   "wall": round((cpu1[2] - cpu0[2]) / args.moves, 3)}
                res["load_average_after_moves"] = _load()
            others = []
            for i, name in zip(range(args.sessions), ("Steep approach", "Conventional approach", "LDLP approach")):
                c = browser.new_context(viewport={"width": 1400, "height": 900})
                pg = c.new_page()
                _guard(pg, blocked)
                pg.goto(base + "/main", timeout=TIMEOUT_MS)
                _wait_current(pg)
                sel = pg.locator("select").first
                labels = sel.locator("option").all_inner_texts()
                pick = next((lb for lb in labels if lb.lower().startswith(name.split()[0].lower())), labels[-1])
                sel.select_option(label=pick)
                pg.wait_for_timeout(500)
                _wait_current(pg)
                others.append(c)
            res["rss_with_sessions_mb"] = round(_rss_mb(proc.pid), 1)
            res["requests_blocked"] = blocked
            for c in others:
                c.close()
            ctx.close()
            browser.close()
        t0 = time.time()
        samples = []
        while time.time() - t0 < 90:
            time.sleep(2)
            samples.append(round(_rss_mb(proc.pid), 1))
        res["rss_after_close_mb"] = samples[-1]
        res["rss_after_close_samples_mb"] = samples
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()
    res["load_average_end"] = _load()
    Path(args.out).write_text(json.dumps(res, indent=1))
    print(json.dumps({k: v for k, v in res.items() if k != "slider"} | (
        {"slider_median_s": res["slider"]["median_s"], "cpu_per_move_s": res["slider"]["cpu_per_move_s"]}
        if "slider" in res else {})))


if __name__ == "__main__":
    main()
