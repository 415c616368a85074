"""The dashboard of one session and the server's hooks.

:class:`Dashboard` is a Panel :class:`~panel.viewable.Viewer` composed of the components of
:mod:`app.dashboard.views` around one :class:`~app.dashboard.state.DashboardState`; :func:`create_app`
builds a fresh one per browser session (bokeh models cannot be shared between documents). The heavy work
runs off the event loop in the state; the views apply snapshots to their figures (holding the document
lock, through ``pn.state.execute``).

Server hooks: :func:`warm_up_server` computes the default scenario when the server starts (so the first
page's request is a cache hit); :func:`on_session_destroyed` gives the memory of the results back when the
last session has closed.
"""

from __future__ import annotations

import logging
import threading

import panel as pn
import param

from .optimise import OptimiseTab
from .state import DashboardState, default_preview_spacing, release_memory, trim_heap, warm_snapshot, warm_up
from .views import (
    BaselineView,
    ComparisonControls,
    EmissionsView,
    ExportsView,
    HistoriesView,
    MapControls,
    MapView,
    MetricsView,
    ModelOptions,
    ParameterSlider,
    PendingMark,
    ProcedureControls,
    ProfilesView,
    SpectraView,
    StatusView,
    parameter_widget,
)

__all__ = ["Dashboard", "ParameterSlider", "PendingMark", "create_app", "on_session_destroyed",
           "parameter_widget", "quiet_rejected_browser_values", "warm_up_server"]

TITLE = "hushkit — A321neo approach noise at Stockholm Arlanda RWY 26"


class _OneLineCallbackErrors(logging.Filter):
    """Panel ("Callback failed") and the Bokeh server ("error handling message") log a value from the
    browser that a widget cannot take (a crafted ``null``) with a traceback; the value is rejected either
    way. This filter keeps one line naming the widget or message and the reason, without the traceback."""

    PREFIXES = ("Callback failed", "error handling message")

    def filter(self, record: logging.LogRecord) -> bool:
        if record.exc_info and str(record.msg).startswith(self.PREFIXES):
            exc = record.exc_info[1]
            text = " ".join(record.getMessage().split())
            record.msg = f"{text}: value rejected ({type(exc).__name__}: {exc})"
            record.args = ()
            record.exc_info = None
            record.exc_text = None
        return True


def quiet_rejected_browser_values() -> None:
    """Install :class:`_OneLineCallbackErrors` on Panel's widget logger and the Bokeh server's message
    handler (once)."""
    for name in ("panel.reactive", "bokeh.server.protocol_handler"):
        log = logging.getLogger(name)
        if not any(isinstance(f, _OneLineCallbackErrors) for f in log.filters):
            log.addFilter(_OneLineCallbackErrors())


class Dashboard(pn.viewable.Viewer):
    """Controls, views and layout of one session around a :class:`DashboardState`."""

    state = param.ClassSelector(class_=DashboardState, constant=True, doc="The session's inputs and results")
    started = param.Boolean(default=False, doc="The first computation was submitted")

    def __init__(self, state: DashboardState | None = None, **params):
        if state is None:  # a served session (a coarse preview first if $HUSHKIT_PREVIEW_SPACING asks)
            state = DashboardState(autostart=False, preview_spacing=default_preview_spacing())
        super().__init__(state=state, **params)
        st = self.state
        # controls (sidebar)
        self.controls = ProcedureControls(st)
        self.options = ModelOptions(st)
        self.map_controls = MapControls(st)
        self.comparison = ComparisonControls(st)
        self.exports = ExportsView(st)
        # views (main area)
        self.status = StatusView(st)
        self.map = MapView(st)
        self.metrics = MetricsView(st)
        self.spectra = SpectraView(st)
        self.histories = HistoriesView(st)
        self.profiles = ProfilesView(st)
        self.emissions = EmissionsView(st)
        self.baseline = BaselineView(st)
        self.optimise = OptimiseTab(st)

    @property
    def tabs(self) -> list[tuple[str, pn.viewable.Viewer]]:
        """(title, view) of the tabs, in order."""
        return [("Spectra", self.spectra), ("LA(t) / PNLT(t)", self.histories), ("Profile", self.profiles),
                ("Emissions and areas", self.emissions), ("Baseline", self.baseline), ("Optimise", self.optimise)]

    def _on_tab(self, event=None) -> None:
        """The views of hidden tabs are not redrawn; the one shown is brought up to date. (Panel components
        updated while their dynamic tab is hidden also get their stylesheets from Panel's CDN when shown
        again: a request that leaves the machine.)"""
        active = 0 if event is None else event.new
        for i, (_, view) in enumerate(self.tabs):
            view.shown = i == active

    @property
    def marks(self) -> dict[str, PendingMark]:
        """The pending marks of the panels, by panel."""
        return {"map": self.map.mark, "spectra": self.spectra.mark, "histories": self.histories.mark,
                "profile": self.profiles.mark, "areas": self.emissions.mark, "delta": self.baseline.mark}

    # ------------------------------------------------------------------------------ layout
    def sidebar(self) -> pn.Column:
        return pn.Column(self.controls, self.options, self.map_controls, self.comparison, self.exports,
                         margin=0, sizing_mode="stretch_width")

    def main(self) -> pn.Column:
        s = {"sizing_mode": "stretch_width"}
        # dynamic: a tab is rendered when it is shown, and the views of the other tabs build their figures
        # then (the first page carries the map and the spectra only); once built, a view follows every
        # snapshot, shown or not
        tabs = pn.Tabs(*self.tabs, dynamic=True, **s)
        tabs.param.watch(self._on_tab, "active")
        self._on_tab()
        return pn.Column(self.status, pn.Row(pn.Column(self.map, **s), self.metrics, **s), tabs, margin=0, **s)

    def __panel__(self):
        return pn.Row(pn.Column(self.sidebar(), width=330), self.main(), sizing_mode="stretch_width")

    def start(self) -> None:
        """Submit the first computation (after the layout exists); later calls do nothing. The warmed
        default scenario is shown at once (:func:`~app.dashboard.state.warm_snapshot`)."""
        if self.started:
            return
        self.started = True
        try:
            warm = warm_snapshot(self.state.job())
        except Exception:  # noqa: BLE001 - invalid inputs: the request reports them
            warm = None
        if warm is not None:
            self.state.show(warm)
        else:
            self.state.request()


# ---------------------------------------------------------------------------------------------- server
_WARMING = threading.Lock()  # one warm-up at a time


def warm_up_server() -> None:
    """Compute and cache the default scenario (kernels, tables, the first page's result); run when the
    server starts (``panel serve --warm`` runs app/main.py once) and after the memory was released. A
    warm-up already running makes this call return at once."""
    if not _WARMING.acquire(blocking=False):
        return
    try:
        warm_up()
    finally:
        _WARMING.release()


def on_session_destroyed(session_context) -> None:
    """A session was discarded: when no other session of the server is open, drop the cached results of
    every session and the model's caches and hand the memory back to the operating system
    (:func:`~app.dashboard.state.release_memory`), then warm the default scenario again in a background
    thread (the next first page stays fast)."""
    sessions = getattr(session_context.server_context, "sessions", [])
    if any(s.id != session_context.id and not s.destroyed for s in sessions):
        return
    # a moment later: the session's own document and views are gone by then (collectable)
    threading.Timer(2.0, _release_and_warm_up).start()


def _release_and_warm_up() -> None:
    release_memory()
    warm_up_server()
    trim_heap()  # what the warm-up's intermediate arrays left


def create_app() -> pn.template.BootstrapTemplate:
    """A new template for the current session."""
    dash = Dashboard()
    # one root per template area: each root added to the document recomputes its model graph
    tmpl = pn.template.BootstrapTemplate(title=TITLE, sidebar=[dash.sidebar()], main=[dash.main()],
                                         sidebar_width=330, header_background="#1f3b57")
    doc = pn.state.curdoc
    if doc is not None and doc.session_context:
        pn.state.on_session_destroyed(on_session_destroyed)
        if warm_snapshot(dash.state.job()) is not None:
            dash.start()  # the warmed default: drawn into the first page (no update after it loads)
        pn.state.onload(dash.start)
        # a fallback in case the page's load event never reaches the server (one browser-test session
        # in a CI run stayed without its first computation for 3 minutes): start anyway after 3 s
        pn.state.add_periodic_callback(dash.start, period=3000, count=1)
    else:
        dash.start()
    tmpl.dashboard = dash  # for tests and scripts
    return tmpl
