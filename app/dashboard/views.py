"""The components of one session's dashboard: Panel :class:`~panel.viewable.Viewer` classes around the
session's :class:`~app.dashboard.state.DashboardState`.

Every component declares the state as a ``param`` parameter and reacts to it with
``@param.depends("state.<name>", watch=True)``; widgets of state parameters are made with
``from_param``. The controls edit the state; the views redraw their bokeh figures in place from the
snapshot on screen (:mod:`app.dashboard.figures`: a figure skips an update when what it draws did not
change) and mark themselves when they do not show the newest request (:class:`PendingMark`).

* controls: :class:`ProcedureControls` (procedure, its parameters, aircraft and atmosphere),
  :class:`ModelOptions` (propagation and sources), :class:`MapControls` (metric, component, levels,
  tiles), :class:`ComparisonControls` (pin / clear the baseline), :class:`ExportsView` (downloads);
* views: :class:`StatusView`, :class:`MapView`, :class:`MetricsView`, :class:`SpectraView`,
  :class:`HistoriesView`, :class:`ProfilesView`, :class:`EmissionsView`, :class:`BaselineView`.
"""

from __future__ import annotations

import html
import io
import json
from dataclasses import replace
from typing import ClassVar

import numpy as np
import panel as pn
import param
from bokeh.events import Tap

from model import scenario as msc
from model.contours import areas_above
from model.procedures import PROCEDURES
from model.sources.registry import COMPONENT_LABELS

from . import tables
from .basemap import mercator_to_frame
from .figures import (
    AreasFigure,
    DeltaMapFigure,
    HistoryFigure,
    MapFigure,
    ProfileFigures,
    SpectraFigure,
    _named_point_at,
)
from .state import ATMOSPHERE_PARAMETERS, OPTION_LABELS, DashboardState, compute_snapshot
from .tables import cut_note

__all__ = [
    "BaselineView",
    "ComparisonControls",
    "EmissionsView",
    "ExportsView",
    "HistoriesView",
    "MapControls",
    "MapView",
    "MetricsView",
    "ModelOptions",
    "ParameterSlider",
    "PendingMark",
    "ProcedureControls",
    "ProfilesView",
    "SpectraView",
    "StatusView",
    "parameter_widget",
    "points_state",
]

CSS = """
.hk-table {border-collapse: collapse; font-size: 12px;}
.hk-table th, .hk-table td {border-bottom: 1px solid #ddd; padding: 2px 8px;}
.hk-table th {text-align: left; background: #f3f3f3;}
"""
#: A widget whose input was rejected: outlined in red (toggled with the ``hk-rejected`` CSS class).
REJECTED_CSS = ":host(.hk-rejected) {outline: 2px solid #b00020; outline-offset: 2px; background: #fdecee;}"
PROCEDURE_LABELS = {PROCEDURES[n].title: n for n in PROCEDURES if PROCEDURES[n].kind == "approach"}


def engine_labels() -> dict:
    """Engine select options: label (name and key figures of a design-family member) -> engine name."""
    from model.engine.catalog import engine_names, family_members

    fam = {m["name"]: m for m in family_members()}
    out = {}
    for name in engine_names():
        m = fam.get(name)
        out[name if m is None else (f"{name}: BPR {m['bpr']:.1f}, OPR {m['opr']:.1f}, fan {m['fan_diameter_m']:.2f} m, "
                                   f"installed SFC +{m['installed_sfc_increase_pct']:.1f} %")] = name
    return out
#: The marks of a panel that does not show the newest request.
LAST_VALID = "last valid inputs shown (the newest inputs were rejected, see above)"
PREVIOUS = "updating… (previous inputs shown)"
PREVIEW = "preview on a coarse {spacing:g} m grid; the {grid:g} m grid is computing"
STRETCH = {"sizing_mode": "stretch_width"}


def _labelled(objects) -> dict:
    """``{human label: key}`` for a select (:data:`~app.dashboard.state.OPTION_LABELS`)."""
    return {OPTION_LABELS.get(o, o): o for o in objects}


def _mark_rejected(widget, on: bool) -> None:
    """Add or remove the ``hk-rejected`` class of ``widget`` (no change sent when it already matches)."""
    classes = list(widget.css_classes)
    if on and "hk-rejected" not in classes:
        widget.css_classes = [*classes, "hk-rejected"]
    elif not on and "hk-rejected" in classes:
        widget.css_classes = [c for c in classes if c != "hk-rejected"]


def _observer_label(o) -> str:
    if o.name == "selected":
        return f"x {o.x / 1000:.2f} km, y {o.y / 1000:.2f} km"
    return "approach reference point" if o.name == "approach" else o.name


def _bokeh(fig):
    return pn.pane.Bokeh(fig, **STRETCH)


def is_rejected(state: DashboardState) -> bool:
    """The newest inputs were rejected (and no newer request is computing)."""
    return bool(state.rejected) and not state.busy


def map_state(state: DashboardState) -> str:
    """What the map shows: "current", "computing…", "last valid inputs" or "waiting"."""
    snap = state.snapshot
    if is_rejected(state):
        return "last valid inputs" if snap is not None else "waiting"
    if state.preview:
        return "preview"
    return "computing…" if state.busy else ("current" if snap is not None else "waiting")


def points_state(state: DashboardState) -> str:
    """What the point panels (spectra, histories, the metrics from them) show: "current", "computing…",
    "not available", "last valid inputs" or "waiting"."""
    snap = state.snapshot
    if is_rejected(state):
        return "last valid inputs" if snap is not None else "waiting"
    if snap is not None and snap.complete and not state.busy:
        return "current"
    if state.busy or state.points_busy:
        return "computing…"
    return "not available" if snap is not None else "waiting"


class PendingMark(pn.viewable.Viewer):
    """A wrapper marking panels that do not show the newest request: a text line above them and, with
    ``grey``, a reduced opacity. Both are plain HTML/CSS changes: the browser repaints no figure (an
    annotation inside a bokeh canvas would redraw the whole plot twice per request)."""

    message = param.String(default=None, allow_None=True, doc="The line above the panels (None: none)")
    grey = param.Boolean(default=True, constant=True, doc="Grey the panels out while marked")

    def __init__(self, *objs, name: str, grey: bool = True):
        super().__init__(grey=grey)
        self.kind = name
        self.label = pn.pane.HTML("", height=18, margin=(0, 8), css_classes=[f"hk-pending-{name}"],
                                  styles={"font-size": "12px", "color": "#7a4100"}, **STRETCH)
        self.body = pn.Column(*objs, margin=0, **STRETCH)
        self._layout = pn.Column(self.label, self.body, margin=0, **STRETCH)

    def set(self, message: str | None) -> None:
        self.message = message

    @param.depends("message", watch=True)
    def _show(self) -> None:
        m = self.message
        self.label.object = (f"<span class='hk-pending' style='background:#ffe8c2;padding:0 6px'>"
                             f"{html.escape(m)}</span>" if m else "")
        if self.grey:
            self.body.styles = {"opacity": "0.35"} if m else {"opacity": "1"}

    @property
    def greyed(self) -> bool:
        return bool(self.grey and self.message)

    def __panel__(self):
        return self._layout


class StateView(pn.viewable.Viewer):
    """A component of one session's dashboard."""

    state = param.ClassSelector(class_=DashboardState, constant=True, doc="The session's state")

    def __init__(self, state: DashboardState, **params):
        super().__init__(state=state, **params)


class _Built:
    """An attribute of a :class:`LazyView` made by its ``_build`` (the view is built on first access)."""

    def __set_name__(self, owner, name):
        self.key = "_" + name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        obj.build()
        return obj.__dict__[self.key]


class LazyView(StateView):
    """A view in a tab: its figures are built the first time the tab is shown (or one of its figures is
    asked for), not with the session's page, and while its tab is hidden it is not redrawn: it is brought
    up to date when shown (or asked for). ``_build`` sets the ``_<name>`` of each :class:`_Built`
    attribute; ``_draw``, ``_marks`` and ``_tiles`` bring the figures, the mark and the tiles up to date
    (a figure skips what did not change)."""

    shown = param.Boolean(default=True, doc="The view's tab is the one shown")

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self._built = False
        self._stale = True  # something changed since the view was last brought up to date

    @property
    def built(self) -> bool:
        """The figures exist."""
        return self._built

    def _build(self) -> None:
        raise NotImplementedError

    def _draw(self) -> None:
        raise NotImplementedError

    def _marks(self) -> None:
        raise NotImplementedError

    def _tiles(self) -> None:
        """Show or hide the map tiles (views with a map)."""

    @param.depends("state.snapshot", "state.baseline", "state.busy", "state.points_busy", "state.rejected",
                   "state.preview", "state.tiles", watch=True)
    def _on_state(self) -> None:
        if self._built and self.shown:
            self._refresh()
        else:
            self._stale = True

    @param.depends("shown", watch=True)
    def _on_shown(self) -> None:
        if self.shown and self._built and self._stale:
            self._refresh()

    def _refresh(self) -> None:
        self._stale = False
        self._draw()
        self._marks()
        self._tiles()

    def build(self) -> None:
        """Build the figures (once) and bring them up to date."""
        if not self._built:
            self._built = True
            self._build()
        if self._stale:
            self._refresh()

    def _layout(self):
        raise NotImplementedError

    def __panel__(self):
        # evaluated when the tab is first rendered (dynamic tabs render the visible tab only)
        return pn.param.ParamMethod(self._rendered, lazy=True, **STRETCH)

    @param.depends()  # on nothing: evaluated once
    def _rendered(self):
        self.build()
        return self._layout()


# ---------------------------------------------------------------------------------------------- controls
class ParameterSlider(pn.widgets.FloatSlider):
    """The slider of one procedure parameter (a FloatSlider; the class names it in tests and CSS).

    A new value is processed on the server's next tick: Panel otherwise waits 50 ms after a browser
    change (``Syncable._debounce``) to gather more changes of the widget, which a slider sends in one
    message anyway (``value`` and ``value_throttled`` together)."""

    _priority_changes: ClassVar[list[str]] = ["value", "value_throttled"]


def parameter_widget(p, value=None) -> ParameterSlider:
    """A slider for one :class:`model.procedures.Parameter` (bounds, step, unit from the definition)."""
    v = p.default if value is None else float(value)
    return ParameterSlider(label=f"{p.label} [{p.unit}]", start=p.min, end=p.max, step=p.step,
                           value=min(max(v, p.min), p.max), css_classes=[f"hk-param-{p.name}"],
                           stylesheets=[REJECTED_CSS], **STRETCH)


def _reject_widget(state, widget, keep, exc) -> None:
    """A value the state never took: a message, and the widget back to the value in effect (the plots then
    show what the widgets show)."""
    msg = " ".join(str(exc).split())
    if widget is not None and keep is not None and widget.value != keep:
        widget.value = keep
    state.error = f"{msg} (value not taken)"


class ProcedureControls(StateView):
    """The procedure select and one slider per parameter of that procedure (from
    ``model.procedures.PROCEDURES[name].parameters``), the aircraft and atmosphere ones apart. Every slider
    value is checked on the server (``Parameter.check``): a rejected value leaves a message and the slider
    returns to the value in effect; sliders of inputs the model rejected are outlined."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self.procedure = pn.widgets.Select.from_param(state.param.procedure, label="Approach procedure",
                                                      options=PROCEDURE_LABELS, **STRETCH)
        self.engine = pn.widgets.Select.from_param(state.param.engine, label="Engine", options=engine_labels(),
                                                   **STRETCH)
        self.humidity = pn.widgets.FloatSlider.from_param(state.param.humidity_pct, label="Relative humidity [%]",
                                                          **STRETCH)
        self.proc_sliders = pn.Column(**STRETCH)
        self.atm_sliders = pn.Column(**STRETCH)
        self.sliders: dict[str, ParameterSlider] = {}
        self._build_sliders()

    def _build_sliders(self) -> None:
        st = self.state
        proc, atm = [], []
        self.sliders = {}
        for p in st.parameters:
            w = parameter_widget(p, st.values.get(p.name))
            w.param.watch(self._on_slider, "value")
            w.tags = [p.name]
            self.sliders[p.name] = w
            (atm if p.name in ATMOSPHERE_PARAMETERS else proc).append(w)
        self.proc_sliders.objects = proc
        self.atm_sliders.objects = [*atm, self.humidity]

    def _on_slider(self, event) -> None:
        name = event.obj.tags[0]
        try:
            self.state.set_value(name, event.new)
        except Exception as exc:  # noqa: BLE001 - shown to the user
            _reject_widget(self.state, event.obj, self.state.values.get(name), exc)

    @param.depends("state.values", watch=True)
    def _on_values(self) -> None:
        """The state's values changed (a procedure change, a design loaded): sliders follow."""
        values = self.state.values
        if set(values) != set(self.sliders):
            self._build_sliders()
            return
        for k, v in values.items():
            if self.sliders[k].value != v:
                self.sliders[k].value = v

    @param.depends("state.rejected", "state.rejected_names", "state.busy", watch=True)
    def _mark(self) -> None:
        names = set(self.state.rejected_names) if is_rejected(self.state) else set()
        for n, w in self.sliders.items():
            _mark_rejected(w, n in names)

    def __panel__(self):
        card = {"margin": (4, 0), **STRETCH}
        return pn.Column(
            self.procedure,
            self.engine,
            pn.Card(self.proc_sliders, title="Procedure parameters", collapsed=False, **card),
            pn.Card(self.atm_sliders, title="Aircraft and atmosphere", collapsed=True, **card),
            margin=0, **STRETCH)


class ModelOptions(StateView):
    """Propagation and source options, and the grid spacing (selects with human labels, ``from_param``)."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        p = state.param
        self.absorption = pn.widgets.Select.from_param(p.absorption, label="Atmospheric absorption",
                                                       options=_labelled(p.absorption.objects), **STRETCH)
        self.ground = pn.widgets.Select.from_param(p.ground, label="Ground effect",
                                                   options=_labelled(p.ground.objects), **STRETCH)
        self.doppler = pn.widgets.Checkbox.from_param(p.doppler, label="Doppler shift", css_classes=["hk-doppler"])
        self.gear = pn.widgets.Select.from_param(p.landing_gear_model, label="Landing-gear noise model",
                                                 options=_labelled(p.landing_gear_model.objects), **STRETCH)
        self.grid = pn.widgets.Select.from_param(p.grid_spacing, label="Grid spacing [m]",
                                                 options={f"{v:g} m": v for v in p.grid_spacing.objects}, **STRETCH)

    def __panel__(self):
        return pn.Card(self.absorption, self.ground, self.doppler, self.gear, self.grid,
                       title="Propagation and sources", collapsed=True, margin=(4, 0), **STRETCH)


def _level_slider(p, label: str, css: str) -> pn.widgets.IntSlider:
    """An integer slider for a level parameter of the state: bounds and step from the parameter."""
    lo, hi = p.bounds
    return pn.widgets.IntSlider(label=label, start=int(lo), end=int(hi), step=int(p.step or 1),
                                value=int(p.default), css_classes=[css], stylesheets=[REJECTED_CSS], **STRETCH)


class MapControls(StateView):
    """Metric, component, contour levels (bounds from the state's parameters, each value checked on the
    server) and the OpenStreetMap tiles."""

    LEVELS = {"level_min": ("Lowest level [dBA]", "hk-level-min"),
              "level_max": ("Highest level [dBA]", "hk-level-max"),
              "level_step": ("Level step [dB]", "hk-level-step")}

    def __init__(self, state, **params):
        super().__init__(state, **params)
        p = state.param
        self.metric = pn.widgets.RadioButtonGroup.from_param(p.metric, options={"SEL": "sel", "LAmax": "lamax"})
        self.component = pn.widgets.Select.from_param(
            p.component, label="Component", options={COMPONENT_LABELS.get(c, c): c for c in p.component.objects},
            **STRETCH)
        self.levels = {}
        for name, (label, css) in self.LEVELS.items():
            w = _level_slider(p[name], label, css)
            w.value = int(getattr(state, name))
            w.tags = [name]
            w.param.watch(self._on_level, "value")
            self.levels[name] = w
        self.level_min, self.level_max, self.level_step = self.levels.values()
        self.tiles = pn.widgets.Checkbox.from_param(p.tiles, label="OpenStreetMap tiles (needs internet)",
                                                    css_classes=["hk-tiles"])

    def _on_level(self, event) -> None:
        """A level slider moved (checked here: a number within the state's bounds)."""
        from model.errors import check_range

        name = event.obj.tags[0]
        bounds = self.state.param[name].bounds
        try:
            setattr(self.state, name, check_range(name, event.new, *bounds, "dB"))
        except Exception as exc:  # noqa: BLE001 - shown to the user
            _reject_widget(self.state, event.obj, int(getattr(self.state, name)), exc)

    @param.depends("state.rejected", "state.rejected_names", "state.busy", watch=True)
    def _mark(self) -> None:
        on = is_rejected(self.state) and "levels" in self.state.rejected_names
        for w in self.levels.values():
            _mark_rejected(w, on)

    def __panel__(self):
        return pn.Card(self.metric, self.component, *self.levels.values(), self.tiles, title="Map",
                       collapsed=False, margin=(4, 0), **STRETCH)


class ComparisonControls(StateView):
    """Pin the design on screen as the baseline, or clear it."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self.pin = pn.widgets.Button(label="Pin as baseline", color="primary")
        self.unpin = pn.widgets.Button(label="Clear baseline")
        self.pin.on_click(self._pin)
        self.unpin.on_click(self._unpin)

    def _pin(self, event) -> None:
        self.state.pin_baseline()

    def _unpin(self, event) -> None:
        self.state.clear_baseline()

    def __panel__(self):
        return pn.Row(self.pin, self.unpin, **STRETCH)


class ExportsView(StateView):
    """Downloads of the result on screen (report, GeoJSON, CSV); refused while the newest inputs are
    rejected (the buttons disabled, and the server refuses them too)."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        dl = {"sizing_mode": "stretch_width"}
        self.note = pn.pane.HTML("", css_classes=["hk-export-note"], styles={"font-size": "11px", "color": "#b00020"},
                                 **STRETCH)
        self.buttons = [
            pn.widgets.FileDownload(callback=self.report_file, filename="hushkit_report.html", label="Report (HTML)",
                                    color="success", **dl),
            pn.widgets.FileDownload(callback=self.geojson_file, filename="hushkit_contours.geojson",
                                    label="Contours (GeoJSON)", **dl),
            pn.widgets.FileDownload(callback=self.csv_file("metrics"), filename="hushkit_metrics.csv",
                                    label="Metrics (CSV)", **dl),
            pn.widgets.FileDownload(callback=self.csv_file("profile"), filename="hushkit_profile.csv",
                                    label="Profile (CSV)", **dl),
            pn.widgets.FileDownload(callback=self.csv_file("spectra"), filename="hushkit_spectra.csv",
                                    label="Spectra (CSV)", **dl),
        ]

    @param.depends("state.rejected", "state.busy", watch=True)
    def _refuse(self) -> None:
        rejected = is_rejected(self.state)
        for w in self.buttons:
            w.disabled = rejected
        self.note.object = ("exports refused: the newest inputs were rejected and the plots show the last valid "
                            "inputs" if rejected else "")

    def need(self):
        """The complete snapshot of the inputs on screen with every named point (what the point phase has
        not computed yet, e.g. the airport's named points, is computed here; it is cached)."""
        snap = self.state.snapshot
        if snap is None:
            raise RuntimeError("nothing computed yet")
        if self.state.rejected:
            raise RuntimeError("exports refused: the newest inputs were rejected (the plots show the last "
                               "valid inputs)")
        if snap.complete and snap.named_points:
            return snap
        # a preview is exported on the grid of the inputs
        return compute_snapshot(replace(snap.job, grid_spacing=float(self.state.grid_spacing))
                                if self.state.preview else snap.job)

    def report_file(self):
        from ..report import report_html
        return io.StringIO(report_html(self.need(), self.state.baseline))

    def geojson_file(self):
        return io.StringIO(tables.geojson_text(self.need()))

    def csv_file(self, which: str):
        fn = {"metrics": tables.metrics_table, "profile": tables.profile_table, "spectra": tables.spectra_table}[which]

        def cb():
            return io.StringIO(tables.to_csv(fn(self.need())))
        return cb

    def __panel__(self):
        return pn.Card(pn.Column(*self.buttons, self.note, **STRETCH), title="Export", collapsed=False,
                       margin=(4, 0), **STRETCH)


# ---------------------------------------------------------------------------------------------- views
class StatusView(StateView):
    """The status line above the map: *computing…*, *updating* (map current, point histories computing),
    *current* only when every panel shows the newest request, *rejected* naming the procedure and the
    inputs; sub-states of the map and the point histories, errors, cut contours, model notes; a progress
    bar while anything computes; the server's time stamps of the newest request (``#hk-timing``)."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        # a static (not animated) indeterminate bar: the animation kept Chromium repainting during every
        # computation (about 10-20 % of a core on a 2-core machine, taken from the model)
        self.progress = pn.indicators.Progress(active=False, value=-1, visible=False, width=200, height=14,
                                               bar_color="primary")
        # fixed height: a status change never moves the page below it (no relayout of the figures)
        self.html = pn.pane.HTML("", height=62, styles={"overflow": "hidden", "line-height": "1.35"}, **STRETCH)
        self.timing = pn.pane.HTML("", height=0, margin=0, width=0)
        self.render()
        self.render_timing()

    @param.depends("state.snapshot", "state.busy", "state.points_busy", "state.error", "state.stale",
                   "state.rejected", "state.preview", watch=True)
    def render(self) -> None:
        st = self.state
        self.progress.visible = bool(st.busy or st.points_busy)
        snap = st.snapshot
        shown = (f"<span id='hk-shown' data-procedure='{snap.job.procedure}'>{html.escape(snap.job.describe())}</span>"
                 if snap is not None else "nothing yet")
        rejected, ms, ps = is_rejected(st), map_state(st), points_state(st)
        parts = []
        if rejected:
            title = PROCEDURES[st.procedure].title
            new = st.display()
            what = ", ".join(f"{k} {new[k]}" if k in new else k for k in st.rejected_inputs) or "these inputs"
            old = snap.job.display() if snap is not None else {}
            was = ", ".join(f"{k} {old[k]}" for k in st.rejected_inputs if k in old)
            parts.append(f"<span id='hk-state' style='color:#b00020;font-weight:bold'>rejected</span>: "
                         f"<b>{html.escape(title)}</b> with <span id='hk-rejected-inputs'>{html.escape(what)}</span>"
                         " — the plots show the last valid inputs"
                         + (f" (<span id='hk-shown-inputs'>{html.escape(was)}</span>; <i>{shown}</i>)"
                            if snap is not None else ""))
        elif st.preview and snap is not None:
            parts.append(f"<span id='hk-state' style='color:#b35900'>preview</span>: contours of "
                         f"<b>{html.escape(st.stale)}</b> on a coarse {snap.job.grid_spacing:g} m grid "
                         f"(<i>{shown}</i>); the {st.grid_spacing:g} m grid and the histories are computing")
        elif st.busy:
            parts.append(f"<span id='hk-state' style='color:#b35900'>computing…</span> "
                         f"<b>{html.escape(st.stale)}</b>; the plots still show the previous result "
                         f"(<i>{shown}</i>)")
        elif snap is not None and ps == "current":
            parts.append(f"<span id='hk-state' style='color:#1a7f37'>current</span>: {shown}; "
                         f"computed in {snap.compute_s:.1f} s")
        elif snap is not None:
            parts.append(f"<span id='hk-state' style='color:#b35900'>updating</span>: {shown}; map, profile "
                         "and emissions current; spectra and histories at the observers "
                         + ("computing…" if st.points_busy else "not available"))
        else:
            parts.append("<span id='hk-state'>waiting</span>")
        parts.append(f"<div style='font-size:11px;color:#555'>map <span id='hk-map-state'>{ms}</span> · "
                     f"observer histories <span id='hk-points-state'>{ps}</span></div>")
        if st.error:
            parts.append(f"<div id='hk-error' style='color:#b00020'>⚠ {html.escape(st.error)}"
                         + ("" if rejected else " — the last good result stays on screen.") + "</div>")
        if snap is not None and snap.cut_levels:
            parts.append("<div id='hk-cut' style='color:#b35900;font-size:11px'>"
                         + html.escape(cut_note(snap)) + "</div>")
        warn = snap.result.warnings if snap is not None else ()
        if warn:
            parts.append("<div style='color:#666;font-size:11px'>model notes: "
                         + html.escape("; ".join(warn[:4])) + "</div>")
        self.html.object = " ".join(parts)

    @param.depends("state.timing", watch=True)
    def render_timing(self) -> None:
        """``#hk-timing``: the newest request's time stamps [epoch ms] (and durations [ms]) for the browser
        test's latency measurement (docs/DASHBOARD.md)."""
        t = self.state.timing
        ms = {k: (round(v * 1000.0, 1) if isinstance(v, float) else {kk: round(vv * 1000.0, 1) for kk, vv in v.items()})
              for k, v in t.items() if k != "generation"}
        self.timing.object = (f"<span id='hk-timing' data-generation='{t.get('generation', 0)}' "
                              f"data-t='{html.escape(json.dumps(ms))}'></span>")

    def __panel__(self):
        return pn.Row(self.progress, self.html, self.timing, **STRETCH)


class MapView(StateView):
    """The contour map of the selected metric over the offline basemap; a click selects the observer."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self.figure = MapFigure(replace(msc.DEFAULT_GRID, spacing=float(state.grid_spacing)))
        self.figure.fig.on_event(Tap, self.on_tap)
        self.mark = PendingMark(_bokeh(self.figure.fig), name="map", grey=False)

    def on_tap(self, event) -> None:
        if event.x is None or event.y is None:
            return
        x, y = mercator_to_frame(np.array([event.x]), np.array([event.y]))
        self.state.select_observer(float(x[0]), float(y[0]))
        self.figure.set_observer(float(x[0]), float(y[0]), "selected")

    @param.depends("state.snapshot", watch=True)
    def _draw(self) -> None:
        if self.state.snapshot is not None:
            self.figure.update(self.state.snapshot)  # contours redrawn only for a new grid metric or levels

    @param.depends("state.snapshot", "state.busy", "state.rejected", "state.preview", watch=True)
    def _marks(self) -> None:
        # the status line right above says what the map shows; rejected inputs and a preview are marked
        st = self.state
        if is_rejected(st) and st.snapshot is not None:
            self.mark.set(LAST_VALID)
        elif st.preview and st.snapshot is not None:
            self.mark.set(PREVIEW.format(spacing=st.snapshot.job.grid_spacing, grid=st.grid_spacing))
        else:
            self.mark.set(None)

    @param.depends("state.tiles", watch=True)
    def _tiles(self) -> None:
        self.figure.show_tiles(self.state.tiles)

    def __panel__(self):
        return self.mark


def _marks_map_phase(state, mark: PendingMark, relevant: bool = True, exact_in_preview: bool = False) -> None:
    """The mark of a panel drawn from the map phase (areas, profile, Δ-map). A preview's trajectory is the
    newest request's (``exact_in_preview``: the profile is current); its grid is not (areas and the Δ-map
    keep the previous full grid)."""
    if is_rejected(state) and state.snapshot is not None:
        mark.set(LAST_VALID)
    elif state.preview and exact_in_preview:
        mark.set(None)
    else:
        mark.set(PREVIOUS if relevant and state.busy and state.snapshot is not None else None)


class _PointView(LazyView):
    """A view drawn from the point phase (histories at the observers): greyed and labelled until the newest
    request's point phase is shown."""

    kind = "points"
    mark = _Built()
    figures = _Built()

    def _make_figures(self) -> list:
        raise NotImplementedError

    def _build(self) -> None:
        self._figures = self._make_figures()
        self._mark = PendingMark(pn.Row(*[_bokeh(f.fig) for f in self._figures], **STRETCH), name=self.kind)
        self._drawn = False  # nothing drawn yet: no mark on the empty figures

    def _draw(self) -> None:
        snap = self.state.snapshot
        if self.built and snap is not None and snap.complete:
            for f in self._figures:
                f.update(snap)
            self._drawn = True

    def _marks(self) -> None:
        if not self.built:
            return
        ps = points_state(self.state)
        if is_rejected(self.state) and self.state.snapshot is not None:
            msg = LAST_VALID
        elif ps == "current" or not self._drawn:
            msg = None
        elif ps == "computing…":
            msg = "computing the histories at the observers… (previous inputs shown)"
        else:
            msg = "not available for these inputs (see the message above)"
        self._mark.set(msg)

    def _layout(self):
        return self._mark


class SpectraView(_PointView):
    """Spectra per component at the selected observer and at the approach reference point (the first tab:
    built with the page)."""

    kind = "spectra"
    observer = _Built()
    arp = _Built()

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self.build()

    def _make_figures(self) -> list:
        self._observer, self._arp = SpectraFigure("observer"), SpectraFigure("arp")
        return [self._observer, self._arp]

    def __panel__(self):
        return self.mark


class HistoriesView(_PointView):
    """LA(t) and PNLT(t) per component at the selected observer."""

    kind = "histories"
    la = _Built()
    pnlt = _Built()

    def _make_figures(self) -> list:
        self._la, self._pnlt = HistoryFigure("la"), HistoryFigure("pnlt")
        return [self._la, self._pnlt]


class ProfilesView(LazyView):
    """Vertical profile, speed and thrust of the trajectory on screen."""

    figure = _Built()
    mark = _Built()

    def _build(self) -> None:
        self._figure = ProfileFigures()
        self._mark = PendingMark(*[_bokeh(f) for f in self._figure.figs], name="profile", grey=False)

    def _draw(self) -> None:
        if self.built and self.state.snapshot is not None:
            self._figure.update(self.state.snapshot)  # nothing to do for the trajectory on screen

    def _marks(self) -> None:
        if self.built:
            _marks_map_phase(self.state, self._mark, exact_in_preview=True)

    def _layout(self):
        return self._mark


def baseline_map(state) -> np.ndarray | None:
    """The pinned baseline's grid metric for the metric and component on screen (None without one)."""
    b, snap = state.baseline, state.snapshot
    if b is None or snap is None:
        return None
    try:
        z = np.asarray(tables.map_of(b.result, snap.job.metric, snap.job.component), float)
    except Exception:  # noqa: BLE001 - a baseline the model cannot redraw: no comparison
        return None
    return np.where(np.isfinite(z), z, -100.0)


def _same(drawn, snap, base) -> bool:
    """True when ``drawn`` (snapshot, baseline) draws the same map as ``snap`` against the same ``base``."""
    return drawn is not None and drawn[1] is base and snap.same_map(drawn[0])


class EmissionsView(LazyView):
    """The emissions table and the area above each level (design and baseline)."""

    table = _Built()
    areas = _Built()
    mark = _Built()

    def _build(self) -> None:
        self._table = pn.pane.HTML("", stylesheets=[CSS], **STRETCH)
        self._areas = AreasFigure()
        self._mark = PendingMark(_bokeh(self._areas.fig), name="areas", grey=False)
        self._drawn = None  # (snapshot, baseline) on screen

    def _draw(self) -> None:
        snap, base = self.state.snapshot, self.state.baseline
        if not self.built or snap is None:
            return
        self._table.object = self.emissions_html(snap)  # the preview's trajectory is the newest request's
        if self.state.preview or _same(self._drawn, snap, base):
            return  # a preview's coarse grid does not replace the areas of the last full grid
        self._drawn = (snap, base)
        bz = baseline_map(self.state)
        ba = (areas_above(snap.x, snap.y, bz, snap.levels) / 1e6
              if bz is not None and np.shape(bz) == np.shape(snap.z) else None)
        self._areas.update(snap, ba)

    def _marks(self) -> None:
        if self.built:
            _marks_map_phase(self.state, self._mark)

    @staticmethod
    def emissions_html(snap) -> str:
        e = snap.result.emissions
        rows = []
        for key, label, unit in (("fuel_kg", "Fuel", "kg"), ("co2_kg", "CO2", "kg"), ("h2o_kg", "H2O", "kg"),
                                 ("nox_g", "NOx", "g"), ("co_g", "CO", "g"), ("hc_g", "HC", "g"), ("sox_g", "SOx", "g")):
            rows.append(f"<tr><td>{label}</td><td style='text-align:right'>{tables.fmt(e.totals[key])}</td>"
                        f"<td style='text-align:right'>{tables.fmt(e.totals_below_ceiling[key])}</td><td>{unit}</td></tr>")
        return ("<table class='hk-table'><thead><tr><th>species</th><th>whole procedure</th>"
                "<th>below 3000 ft AGL</th><th>unit</th></tr></thead><tbody>" + "".join(rows) + "</tbody></table>")

    def _layout(self):
        return pn.Row(self._table, self._mark, **STRETCH)


class BaselineView(LazyView):
    """Δ-contours design − baseline (blue quieter, red louder) and the design-vs-baseline table."""

    figure = _Built()
    compare = _Built()
    mark = _Built()

    def _build(self) -> None:
        self._figure = DeltaMapFigure(replace(msc.DEFAULT_GRID, spacing=float(self.state.grid_spacing)))
        self._figure.show_tiles(self.state.tiles)
        self._compare = pn.pane.HTML("<i>Pin a baseline to compare designs.</i>", stylesheets=[CSS], **STRETCH)
        # no opacity on a figure that may hold a tile renderer (Panel does not send the change then)
        self._mark = PendingMark(_bokeh(self._figure.fig), name="delta", grey=False)
        self._drawn = None  # (snapshot, baseline) on screen

    def _draw(self) -> None:
        snap, base = self.state.snapshot, self.state.baseline
        if not self.built or snap is None or self.state.preview:
            return  # a preview's coarse grid does not replace the Δ-map of the last full grid
        if not _same(self._drawn, snap, base):
            self._drawn = (snap, base)
            self._figure.update(snap, baseline_map(self.state))
        if snap.complete or base is None:
            self._compare.object = self.compare_html(snap, base)
        else:
            self._compare.object = ("<p id='hk-compare-pending' style='color:#b35900'>updating the comparison "
                                    "(waiting for the histories at the observers)…</p>")

    def _marks(self) -> None:
        if self.built:
            _marks_map_phase(self.state, self._mark, relevant=self.state.baseline is not None)

    def _tiles(self) -> None:
        if self.built:
            self._figure.show_tiles(self.state.tiles)

    @staticmethod
    def compare_html(snap, base) -> str:
        if base is None:
            return "<i>Pin a baseline to compare designs.</i>"
        return (f"<p>baseline: <i>{html.escape(base.job.describe())}</i></p>"
                + tables.html_table(tables.comparison_table(snap, base)))

    def _layout(self):
        return pn.Column(self._mark, self._compare, **STRETCH)


class MetricsView(StateView):
    """The design metrics: EPNL, SEL/LAmax at the approach reference point and the selected observer, the
    area above 65 dBA ("≥" when cut by the grid edge), fuel and NOx. The metrics from the point histories
    read "…" until they are computed."""

    def __init__(self, state, **params):
        super().__init__(state, **params)
        self.html = pn.pane.HTML("", stylesheets=[CSS], **STRETCH)

    @param.depends("state.snapshot", watch=True)
    def _draw(self) -> None:
        if self.state.snapshot is not None:
            self.html.object = self.summary_html(self.state.snapshot, preview=self.state.preview)

    @staticmethod
    def summary_html(snap, preview: bool = False) -> str:
        """The metrics table of ``snap`` (a ``preview``: the area, from the coarse grid, reads "…")."""
        r = snap.result
        e = r.emissions
        lv65 = min(snap.levels, key=lambda v: abs(v - 65.0))
        wait = "<span style='color:#999' title='computing'>…</span>"
        if snap.complete:
            arp = r.points.index("approach")
            o = snap.observer
            epnl = tables.fmt(r.epnl.get('total'), 1)
            arp_levels = f"{tables.fmt(r.points.sel['total'][arp])} / {tables.fmt(r.points.lamax['total'][arp])}"
            obs_label = _observer_label(o)
            obs_sel, obs_lamax = tables.fmt(o.sel.get('total')), tables.fmt(o.lamax.get('total'))
        else:
            x, y = snap.job.observer
            name = _named_point_at(x, y)
            obs_label = ("approach reference point" if name == "approach" else name) if name else \
                f"x {x / 1000:.2f} km, y {y / 1000:.2f} km"
            epnl, arp_levels, obs_sel, obs_lamax = wait, f"{wait} / {wait}", wait, wait
        rows = [
            ("EPNL, approach reference point", f"<span id='hk-epnl'>{epnl}</span> EPNdB"),
            ("SEL / LAmax there", f"{arp_levels} dBA"),
            (f"area {snap.job.metric.upper()} ≥ {lv65:g} dBA"
             + (" <span style='color:#b35900' title='the contour reaches the grid edge'>(lower bound)</span>"
                if lv65 in snap.cut_levels else ""),
             f"<span id='hk-area'>{wait if preview else snap.area_text(lv65)}</span> km²"),
            ("selected observer", f"<span id='hk-observer'>{html.escape(obs_label)}</span>"),
            ("SEL / LAmax there", f"<span id='hk-obs-sel'>{obs_sel}</span> / {obs_lamax} dBA"),
            ("fuel (below 3000 ft)",
             f"{tables.fmt(e.totals['fuel_kg'])} ({tables.fmt(e.totals_below_ceiling['fuel_kg'])}) kg"),
            ("NOx (below 3000 ft)",
             f"{tables.fmt(e.totals['nox_g'] / 1e3, 2)} ({tables.fmt(e.totals_below_ceiling['nox_g'] / 1e3, 2)}) kg"),
        ]
        body = "".join(f"<tr><td>{a}</td><td style='text-align:right'>{b}</td></tr>" for a, b in rows)
        return f"<table class='hk-table'>{body}</table>"

    def __panel__(self):
        return pn.Column("### Design metrics", self.html, width=330)
