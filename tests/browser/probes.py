"""What the browser tests and benchmarks/browser_dashboard.py share: Chromium's flags and the paint probe."""

#: Headless Chromium flags (Debian ``chromium``; no network beyond the local server).
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

#: Installed in the page: time stamps [epoch ms] of every change of the map's filled-contour data source
#: (the patch applied by BokehJS) and of the second animation frame after it (the redrawn canvas).
PAINT_HOOK = """() => {
  let src = null;
  for (const doc of Bokeh.documents) {
    const m = doc.get_model_by_name('hk-map-fill');
    if (m !== null) { src = m; break; }
  }
  if (src === null) return false;
  window.__hk = {patch: [], paint: []};
  const now = () => performance.timeOrigin + performance.now();
  src.change.connect(() => {
    window.__hk.patch.push(now());
    requestAnimationFrame(() => requestAnimationFrame(() => window.__hk.paint.push(now())));
  });
  return true;
}"""

#: Installed in the page (as an init script before the page loads, or evaluated later): every change of
#: the status line's states, ``window.__hkStates`` = [{t [epoch ms], state, map, points}], recorded by a
#: MutationObserver on the shadow root holding ``#hk-state`` (found by a search every 50 ms until it
#: exists), and ``t_paint``, the second animation frame after the change (the page repainted). A test then
#: reads when the page said "current" instead of polling for it from outside (Playwright's locator
#: polling backs off to 0.5-1 s between checks, which measured its own interval).
STATE_HOOK = """() => {
  if (window.__hkStates !== undefined) return true;
  window.__hkStates = [];
  const now = () => performance.timeOrigin + performance.now();
  const find = (root) => {
    const el = root.querySelector('#hk-state');
    if (el !== null) return el;
    for (const n of root.querySelectorAll('*')) {
      if (n.shadowRoot) { const f = find(n.shadowRoot); if (f !== null) return f; }
    }
    return null;
  };
  const watch = (root) => {
    let last = '';
    const record = () => {
      const get = (id) => { const e = root.querySelector(id); return e === null ? '' : e.textContent; };
      const rec = {t: now(), state: get('#hk-state'), map: get('#hk-map-state'), points: get('#hk-points-state')};
      const key = rec.state + '|' + rec.map + '|' + rec.points;
      if (key === last) return;
      last = key;
      window.__hkStates.push(rec);
      requestAnimationFrame(() => requestAnimationFrame(() => { rec.t_paint = now(); }));
    };
    new MutationObserver(record).observe(root, {subtree: true, childList: true, characterData: true});
    record();
  };
  const timer = setInterval(() => {
    const el = find(document);
    if (el !== null) { clearInterval(timer); watch(el.getRootNode()); }
  }, 50);
  return true;
}"""

#: ``(t0, want)`` -> the first recorded status after ``t0`` [epoch ms] whose ``state`` (or, with ``want``
#: "map", whose map state) reads "current" and that has been painted, or null.
STATE_AT = """([t0, want]) => {
  for (const s of (window.__hkStates || [])) {
    if (s.t < t0 || s.t_paint === undefined) continue;
    if ((want === 'map' ? s.map : s.state) === 'current') return s;
  }
  return null;
}"""


def wait_state(page, t0: float, want: str = "all", timeout: float = 120_000) -> dict:
    """The first status record after ``t0`` [epoch ms] saying ``want`` ("all": ``#hk-state``; "map":
    ``#hk-map-state``) is current, painted: ``{t, t_paint, state, map, points}`` (epoch ms), waited for
    inside the page (cheap 50 ms polling)."""
    handle = page.wait_for_function(STATE_AT, arg=[t0, want], polling=50, timeout=timeout)
    return handle.json_value()
