"""Bokeh figures of the dashboard, shared by the live app and the static report.

Each class builds its figure once (``.fig``) and redraws in place from a
:class:`~app.dashboard.state.Snapshot` with ``update(snapshot)``: data sources are replaced, never the
figure (bokeh's native contour renderer updated with new polygon data is the cheapest redraw, see
docs/DASHBOARD.md). No Panel import: the report renders these with plain ``bokeh.io``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from bokeh.models import (
    ColorBar,
    ColumnDataSource,
    FixedTicker,
    HoverTool,
    Label,
    LabelSet,
    LinearAxis,
    LinearColorMapper,
    Range1d,
)
from bokeh.palettes import Turbo256
from bokeh.plotting import figure
from bokeh.plotting.contour import contour_data

from model import bands
from model.constants import FT, KT, NM
from model.geo import FRAME
from model.procedures import PROCEDURES
from model.sources.registry import AIRFRAME_COMPONENTS, COMPONENT_LABELS, COMPONENTS, ENGINE_COMPONENTS

from .basemap import basemap_layers, frame_to_mercator, km_ticks

__all__ = [
    "COMPONENT_COLOURS",
    "AreasFigure",
    "DeltaMapFigure",
    "HistoryFigure",
    "MapFigure",
    "ProfileFigures",
    "SpectraFigure",
    "level_colours",
]

SERIES = (*COMPONENTS, "engine", "airframe", "total")
#: Engine components in cool colours (blues and greens), airframe components in warm ones (reds, oranges,
#: browns); the group sums darker and dashed, the total black and bold.
_ENGINE_PAL = ("#08519c", "#4292c6", "#9ecae1", "#006d2c", "#41ab5d", "#17becf")
_AIRFRAME_PAL = ("#a50f15", "#ef3b2c", "#fc9272", "#d94801", "#fdae6b", "#8c510a")
COMPONENT_COLOURS = {**{k: _ENGINE_PAL[i % 6] for i, k in enumerate(ENGINE_COMPONENTS)},
                     **{k: _AIRFRAME_PAL[i % 6] for i, k in enumerate(AIRFRAME_COMPONENTS)}}
for _k in COMPONENTS:  # a component of neither group (a registered extra)
    COMPONENT_COLOURS.setdefault(_k, "#777777")
COMPONENT_COLOURS.update(engine="#08306b", airframe="#67000d", total="black")
LINE_WIDTHS = {"total": 3.2, "engine": 2.4, "airframe": 2.4}
#: Fixed colour scale for levels [dB]: the same dB value is always the same colour.
LEVEL_SCALE = (40.0, 100.0)
TOOLS = "pan,wheel_zoom,box_zoom,reset,save"


def level_colours(lower_levels) -> list[str]:
    """Colour of each filled band from its lower level on the fixed :data:`LEVEL_SCALE`."""
    lo, hi = LEVEL_SCALE
    out = []
    for v in np.asarray(lower_levels, float):
        f = min(max((v - lo) / (hi - lo), 0.0), 1.0)
        out.append(Turbo256[round(40 + f * 170)])
    return out


def _finite(a, floor: float = -20.0) -> np.ndarray:
    a = np.asarray(a, float)
    return np.where(np.isfinite(a), a, floor)


@lru_cache(maxsize=8)
def _mercator_grid_cached(xkey: bytes, ykey: bytes):
    x = np.frombuffer(xkey, float)
    y = np.frombuffer(ykey, float)
    gx, gy = np.meshgrid(x, y)
    X, Y = frame_to_mercator(gx, gy)
    X, Y = np.array(X, float), np.array(Y, float)
    X.setflags(write=False)
    Y.setflags(write=False)
    return X, Y


def _mercator_grid(x, y):
    """Web Mercator coordinates (ny, nx) of the runway-frame grid axes (cached: the grid changes only
    with the grid spacing)."""
    return _mercator_grid_cached(np.ascontiguousarray(x, float).tobytes(),
                                 np.ascontiguousarray(y, float).tobytes())


def _f32(v):
    """Contour coordinates as float32 (nested lists of arrays): half the bytes sent to the browser; in
    Web Mercator near 2e6 m a float32 step is 0.25 m (0.13 m on the ground), far below a grid cell."""
    if isinstance(v, np.ndarray) and v.dtype != object:
        return v.astype(np.float32)
    return [_f32(w) for w in v]


def _centreline_axes():
    """Origin and unit vectors (along, left) of the runway frame in Web Mercator (near the threshold)."""
    X, Y = frame_to_mercator(np.array([0.0, 10000.0, 0.0]), np.array([0.0, 0.0, 10000.0]))
    o = np.array([X[0], Y[0]])
    u = np.array([X[1], Y[1]]) - o
    v = np.array([X[2], Y[2]]) - o
    return o, u / np.hypot(*u), v / np.hypot(*v)


def _line_label_positions(line_xs, line_ys, levels):
    """One label per level: the vertex of that level's line farthest to the left of the extended
    centreline (+y of the runway frame). Nested contours are widest at different places, so the labels of
    neighbouring levels do not fall on one another (the far end of the footprint, where the contours
    converge, and the threshold are avoided)."""
    o, _, v = _centreline_axes()
    out = {"x": [], "y": [], "text": []}
    for xs, ys, lv in zip(line_xs, line_ys, levels):
        xs = np.asarray(xs, float)
        ys = np.asarray(ys, float)
        ok = np.isfinite(xs) & np.isfinite(ys)
        if not ok.any():
            continue
        left = np.where(ok, (xs - o[0]) * v[0] + (ys - o[1]) * v[1], -np.inf)
        i = int(np.argmax(left))
        out["x"].append(float(xs[i]))
        out["y"].append(float(ys[i]))
        out["text"].append(f"{lv:g}")
    return out


#: Colour steps of the map's colour bar.
_BAR_STEPS = 256


def _stepped_palette(colours, bounds) -> list[str]:
    """``_BAR_STEPS`` colours spanning ``bounds[0]..bounds[-1]``: each step the colour of the band it lies
    in (``colours(lower levels)``), so that the bar shows the map's bands."""
    b = np.asarray(bounds, float)
    edges = np.linspace(b[0], b[-1], _BAR_STEPS + 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    band = np.clip(np.searchsorted(b, centres, side="right") - 1, 0, b.size - 2)
    return list(colours(b[band]))


class _ContourLayer:
    """A filled + line contour pair on ``fig`` whose levels and data can change (colours per band)."""

    def __init__(self, fig, colours, label_fmt: str, alpha: float = 0.55, line_color="#333333",
                 colour_bar: str | None = None):
        X0 = np.array([[0.0, 1.0], [0.0, 1.0]])
        Y0 = np.array([[0.0, 0.0], [1.0, 1.0]])
        self.colours = colours
        self.label_fmt = label_fmt
        self.renderer = fig.contour(X0, Y0, np.array([[0.0, 1.0], [1.0, 2.0]]), [0.5, 1.5],
                                    fill_color=colours([0.5]), fill_alpha=alpha, line_color=line_color,
                                    line_width=1.0, line_alpha=0.8)
        self.colour_bar = None
        if colour_bar is not None:  # the bands and their levels beside the map
            # a stepped palette on a linear mapper: each band of the bar has the colour of its band on the
            # map, and a change in the number of bands never has to agree with the fill data at any moment
            # in the browser (bokeh's ContourColorBar asserts len(levels) == bands + 1 on every repaint,
            # which fails between the two messages of an update)
            self.mapper = LinearColorMapper(palette=["#ffffff"] * _BAR_STEPS, low=0.0, high=1.0)
            self.colour_bar = ColorBar(color_mapper=self.mapper, ticker=FixedTicker(ticks=[]), title=colour_bar,
                                       width=12, scale_alpha=alpha, major_label_text_font_size="10px",
                                       title_text_font_size="10px")
            fig.add_layout(self.colour_bar, "right")
        self.labels = ColumnDataSource({"x": [], "y": [], "text": []})
        fig.add_layout(LabelSet(x="x", y="y", text="text", source=self.labels, text_font_size="10px",
                                text_color="#111111", background_fill_color="white",
                                background_fill_alpha=0.7, x_offset=3, y_offset=-6))
        self.set(np.zeros((2, 2)), np.zeros((2, 2)), np.full((2, 2), np.nan), [0.0, 1.0], top=2.0)

    def set(self, X, Y, Z, levels, top: float, bottom: float | None = None, label=None):
        """Contour ``Z`` on the (ny, nx) coordinates ``X``, ``Y`` at ``levels`` (bands up to ``top``, and
        from ``bottom`` when given); ``label(lo, hi)`` is the hover text of a band."""
        lv = [float(v) for v in levels]
        bounds = ([bottom] if bottom is not None else []) + lv + [top]
        z = np.ma.masked_invalid(np.asarray(Z, float))
        if z.count() == 0:
            z = np.ma.masked_all(np.shape(Z))
        cd = contour_data(X, Y, np.ma.filled(z, np.nan), bounds, want_fill=True, want_line=True)
        fd = cd.fill_data.asdict()
        fd["xs"], fd["ys"] = _f32(fd["xs"]), _f32(fd["ys"])
        lower, upper = list(fd["lower_levels"]), list(fd["upper_levels"])
        fd["fill_color"] = self.colours(lower)
        fd["label"] = ([label(lo, hi) for lo, hi in zip(lower, upper)] if label is not None else
                       [self.label_fmt.format(lo=lo, hi=hi) for lo, hi in zip(lower, upper)])
        self.renderer.fill_renderer.data_source.data = fd
        ld = cd.line_data.asdict()
        keep = [i for i, v in enumerate(ld["levels"]) if v in lv]
        ld = {"xs": [_f32(ld["xs"][i]) for i in keep], "ys": [_f32(ld["ys"][i]) for i in keep],
              "levels": [ld["levels"][i] for i in keep]}
        old = self.renderer.line_renderer.data_source.data
        for k in old:
            if k not in ld and len(old[k]) and not isinstance(old[k], str):
                ld[k] = [old[k][0]] * len(ld["levels"])
        self.renderer.line_renderer.data_source.data = ld
        self.renderer.levels = bounds
        if self.colour_bar is not None:
            self.mapper.palette = _stepped_palette(self.colours, bounds)
            self.mapper.low, self.mapper.high = float(bounds[0]), float(bounds[-1])
            self.colour_bar.ticker.ticks = lv
        self.labels.data = _line_label_positions(ld["xs"], ld["ys"], ld["levels"])


class _BaseMap:
    """Figure in Web Mercator with the offline vector basemap, km ticks from THR 26, optional OSM tiles."""

    def __init__(self, title: str, grid, height=520, width=1000, tools=TOOLS):
        _X0, _Y0 = frame_to_mercator(np.array([grid.x_min, grid.x_max]), np.array([grid.y_min, grid.y_max]))
        xs = frame_to_mercator(np.array([grid.x_min, grid.x_max, grid.x_min, grid.x_max]),
                               np.array([grid.y_min, grid.y_min, grid.y_max, grid.y_max]))
        L = basemap_layers()
        px = list(xs[0]) + L["community"]["x"] + L["poi"]["x"]
        py = list(xs[1]) + L["community"]["y"] + L["poi"]["y"]
        xlo, xhi = float(np.min(px)), float(np.max(px))  # the grid and every named place
        ylo, yhi = float(np.min(py)), float(np.max(py))
        pad = 0.03 * (xhi - xlo)
        fig = figure(title=title, height=height, width=width, tools=tools, active_scroll="wheel_zoom",
                     x_range=Range1d(xlo - pad, xhi + pad), y_range=Range1d(ylo - pad, yhi + pad),
                     sizing_mode="stretch_width", background_fill_color="#eef3ea")
        for axis, (lo, hi), ax in (("x", (xlo - pad, xhi + pad), fig.xaxis[0]),
                                   ("y", (ylo - pad, yhi + pad), fig.yaxis[0])):
            ticks, labels = km_ticks(lo, hi, axis, 10.0 if axis == "x" else 4.0)
            ax.ticker = FixedTicker(ticks=ticks)
            ax.major_label_overrides = {float(t): s for t, s in labels.items()}
        fig.xaxis.axis_label = "distance east of THR 26 (true km, Web Mercator)"
        fig.yaxis.axis_label = "north of THR 26"
        fig.grid.grid_line_alpha = 0.25
        self.fig = fig
        self.grid = grid
        self.tile_renderer = None
        self._draw_basemap()

    def _draw_basemap(self):
        fig = self.fig
        L = basemap_layers()
        fig.line(L["centreline"]["x"], L["centreline"]["y"], line_dash="dashed", line_color="#444444",
                 line_width=1.2, legend_label="RWY 26 extended centreline")
        fig.patches("xs", "ys", source=ColumnDataSource(L["runway"]), fill_color="#555555",
                    line_color="#222222", line_width=1.5)
        marks = dict(L["gs_mark"])  # labelled every 5 NM (every NM crowds the threshold)
        marks["label"] = [lb if int(str(n).split()[0]) % 5 == 0 and int(str(n).split()[0]) < 25 else ""
                          for n, lb in zip(marks["name"], marks["label"])]
        gs = ColumnDataSource(marks)
        fig.scatter("x", "y", source=gs, marker="dash", size=10, angle=math.pi / 2 - FRAME.bearing,
                    line_color="#222222", line_width=2)
        fig.add_layout(LabelSet(x="x", y="y", text="label", source=gs, text_font_size="8px", y_offset=6,
                                angle=0, text_color="#333333"))
        com = ColumnDataSource(L["community"])
        fig.scatter("x", "y", source=com, marker="square", size=8, fill_color="#7b3294", line_color="white",
                    legend_label="communities")
        fig.add_layout(LabelSet(x="x", y="y", text="label", source=com, text_font_size="11px",
                                text_font_style="bold", x_offset=6, y_offset=2, text_color="#4a1660"))
        poi = ColumnDataSource(L["poi"])
        fig.scatter("x", "y", source=poi, marker="triangle", size=7, fill_color="#2c7bb6", line_color="white",
                    legend_label="points of interest")
        fig.add_layout(LabelSet(x="x", y="y", text="label", source=poi, text_font_size="9px", x_offset=5,
                                y_offset=-12, text_color="#1c4f75"))
        ref = ColumnDataSource({k: L["reference"][k] + L["arp"][k] for k in L["reference"]})
        fig.scatter("x", "y", source=ref, marker="circle_cross", size=10, fill_color="white",
                    line_color="#d7191c", legend_label="approach reference point / ARP")
        fig.add_layout(LabelSet(x="x", y="y", text="label", source=ref, text_font_size="9px", x_offset=6,
                                y_offset=-14, text_color="#9e1316"))
        # the ground path flown and its entry point (initial approach fix), shared by the approaches
        self.path = ColumnDataSource({"x": [], "y": []})
        fig.line("x", "y", source=self.path, line_color="#1f3b57", line_width=1.5, line_alpha=0.8,
                 legend_label="ground path flown")
        self.entry = ColumnDataSource({"x": [], "y": [], "label": [], "distance_nm": [], "height_ft": [],
                                       "cas_kt": []})
        fig.scatter("x", "y", source=self.entry, marker="inverted_triangle", size=12, fill_color="#1f3b57",
                    line_color="white", legend_label="entry point (initial approach fix)")
        fig.add_layout(LabelSet(x="x", y="y", text="label", source=self.entry, text_font_size="10px",
                                x_offset=-10, y_offset=10, text_align="right", text_color="#1f3b57",
                                background_fill_color="white", background_fill_alpha=0.7))
        self._path_drawn = None
        fig.legend.location = "bottom_right"
        fig.legend.label_text_font_size = "9px"
        fig.legend.background_fill_alpha = 0.7
        fig.legend.click_policy = "hide"

    def set_flight_path(self, tr) -> None:
        """Draw the ground path of trajectory ``tr`` and its first point, the entry point, labelled with
        its distance to go, height and CAS (nothing to do for the trajectory on screen)."""
        if tr is self._path_drawn:
            return
        self._path_drawn = tr
        X, Y = frame_to_mercator(np.asarray(tr.x, float), np.asarray(tr.y, float))
        self.path.data = {"x": np.asarray(X, np.float32), "y": np.asarray(Y, np.float32)}
        d = float(tr.distance[-1] - tr.distance[0]) / NM
        h, v = float(tr.z[0]) / FT, float(tr.cas[0]) / KT
        self.entry.data = {"x": [float(X[0])], "y": [float(Y[0])], "distance_nm": [round(d, 2)],
                           "height_ft": [round(h)], "cas_kt": [round(v)],
                           "label": [f"entry {d:.4g} NM · {h:.0f} ft · {v:.0f} kt"]}

    def show_tiles(self, on: bool) -> None:
        """Toggle OpenStreetMap tiles (the renderer is added on first use, so no tile request is made
        before the user asks for it; offline the tiles simply fail and the vector layers remain)."""
        if on and self.tile_renderer is None:
            import xyzservices.providers as xyz
            from bokeh.models import WMTSTileSource

            prov = xyz.OpenStreetMap.Mapnik
            url = prov.build_url().replace("{x}", "{X}").replace("{y}", "{Y}").replace("{z}", "{Z}")
            src = WMTSTileSource(url=url, attribution=prov.html_attribution, max_zoom=prov.get("max_zoom", 19))
            self.tile_renderer = self.fig.add_tile(src, alpha=0.6)
            # keep tiles below everything else
            self.fig.renderers.remove(self.tile_renderer)
            self.fig.renderers.insert(0, self.tile_renderer)
        if self.tile_renderer is not None:
            self.tile_renderer.visible = bool(on)


class MapFigure(_BaseMap):
    """Filled + line contours of the selected metric, labelled levels, hover level, selected observer."""

    def __init__(self, grid, height=520, width=1000):
        super().__init__("SEL contours", grid, height, width)
        self.contours = _ContourLayer(self.fig, level_colours, "{lo:g}–{hi:g} dBA", alpha=0.55,
                                      colour_bar="dBA")
        self.contours.label_fmt = "{lo:g}–{hi:g} dBA"
        self.fig.add_tools(HoverTool(renderers=[self.contours.renderer.fill_renderer],
                                     tooltips=[("level", "@label")], point_policy="follow_mouse"))
        self.observer = ColumnDataSource({"x": [], "y": [], "label": []})
        self.fig.scatter("x", "y", source=self.observer, marker="star", size=16, fill_color="yellow",
                         line_color="black", legend_label="selected observer")
        self.fig.add_layout(LabelSet(x="x", y="y", text="label", source=self.observer, x_offset=8, y_offset=6,
                                     text_font_size="10px", background_fill_color="yellow",
                                     background_fill_alpha=0.8))
        self.fig.legend.items = self.fig.legend.items  # keep order
        self.contours.renderer.fill_renderer.data_source.name = "hk-map-fill"  # the browser test's hooks
        self.entry.name = "hk-entry"
        self._drawn = None  # (z, levels) on screen

    def update(self, snap) -> None:
        """Redraw the contours (only if the grid metric or the levels changed) and the observer."""
        job = snap.job
        if self._drawn is None or self._drawn[0] is not snap.z or self._drawn[1] != snap.levels:
            X, Y = _mercator_grid(snap.x, snap.y)
            top = max(float(np.nanmax(snap.z)) + 1.0, snap.levels[-1] + 1.0)
            self.contours.set(X, Y, snap.z, snap.levels, top=top,  # the top band reads "≥ last level"
                              label=lambda lo, hi: f"≥ {lo:g} dBA" if hi == top else f"{lo:g}–{hi:g} dBA")
            self._drawn = (snap.z, snap.levels)
        self.set_flight_path(snap.result.trajectory)
        comp = COMPONENT_LABELS.get(job.component, job.component)
        self.fig.title.text = (f"{job.metric.upper()} [dBA], {comp} — {PROCEDURES[job.procedure].title} "
                               f"(grid {job.grid_spacing:g} m)")
        self.set_observer(job.observer[0], job.observer[1], snap.observer.name if snap.observer else
                          _named_point_at(*job.observer))

    def set_observer(self, x, y, name=""):
        X, Y = frame_to_mercator(np.array([x]), np.array([y]))
        label = f"{name}" if name and name != "selected" else f"x {x / 1000:.1f} km, y {y / 1000:.1f} km"
        self.observer.data = {"x": [float(X[0])], "y": [float(Y[0])], "label": [label]}


@lru_cache(maxsize=1)
def _named_points():
    from model.geo import Observers

    arp, named = Observers.approach_reference_point(), Observers.named_points()
    return (np.concatenate([arp.x, named.x]), np.concatenate([arp.y, named.y]), tuple(arp.names + named.names))


def _named_point_at(x: float, y: float) -> str:
    """Name of the named observer (approach reference point, ARP, communities; the model's named points)
    within 1 m of runway-frame (x, y), else ''."""
    px, py, names = _named_points()
    d = np.hypot(px - x, py - y)
    i = int(np.argmin(d))
    return str(names[i]) if d[i] < 1.0 else ""


DELTA_BOUNDS = (-6.0, -3.0, -1.0, 1.0, 3.0, 6.0)


#: Colours of the Δ bands by their lower bound [dB]: blue where the design is quieter (Δ < 0), red where
#: it is louder (Δ > 0), white within ±1 dB. Given as colours, not palette indices: bokeh's RdBu runs from
#: dark blue (index 0) to dark red.
DELTA_COLOURS = {-100.0: "#2166ac", -6.0: "#4393c3", -3.0: "#92c5de", -1.0: "#f7f7f7", 1.0: "#f4a582",
                 3.0: "#d6604d", 6.0: "#b2182b"}


def _delta_colours(lower):
    """Colour of each Δ band from its lower bound (:data:`DELTA_COLOURS`; grey for anything else)."""
    return [DELTA_COLOURS.get(float(v), "#cccccc") for v in lower]


class DeltaMapFigure(_BaseMap):
    """Design minus baseline of the selected metric (same grid), diverging bands."""

    def __init__(self, grid, height=520, width=1000):
        super().__init__("Δ design − baseline", grid, height, width)
        self.contours = _ContourLayer(self.fig, _delta_colours, "{lo:g}…{hi:g} dB", alpha=0.65,
                                      line_color="#555555")
        self.fig.add_tools(HoverTool(renderers=[self.contours.renderer.fill_renderer],
                                     tooltips=[("Δ", "@label")], point_policy="follow_mouse"))
        self.note = Label(x=10, y=10, x_units="screen", y_units="screen", text="pin a baseline to compare",
                          text_font_size="12px", background_fill_color="white", background_fill_alpha=0.8)
        self.fig.add_layout(self.note)
        self._drawn = ("empty",)  # what the contours show: ("empty",) or (z, baseline_z, levels)
        self.fig.name = "hk-delta"  # the browser test's hook

    def update(self, snap, baseline_z) -> None:
        """Redraw the difference map (nothing to do when neither map nor baseline changed)."""
        if baseline_z is None or np.shape(baseline_z) != np.shape(snap.z):
            if len(self._drawn) != 1:  # contours on screen (comparing the tuples would compare arrays)
                X, Y = _mercator_grid(snap.x, snap.y)
                self.contours.set(X, Y, np.full(np.shape(snap.z), np.nan), list(DELTA_BOUNDS), top=100.0,
                                  bottom=-100.0)
                self._drawn = ("empty",)
            self.note.text = ("pin a baseline to compare" if baseline_z is None
                              else "baseline is on another grid: pin it again")
            return
        key = (snap.z, baseline_z, snap.levels)
        if (self._drawn[0] is snap.z and self._drawn[1] is baseline_z and self._drawn[2] == snap.levels
                if len(self._drawn) == 3 else False):
            return
        self.set_flight_path(snap.result.trajectory)
        X, Y = _mercator_grid(snap.x, snap.y)
        d = np.asarray(snap.z, float) - np.asarray(baseline_z, float)
        both_quiet = (snap.z < snap.levels[0] - 10) & (np.asarray(baseline_z) < snap.levels[0] - 10)
        d = np.where(both_quiet, np.nan, d)
        self.contours.set(X, Y, d, list(DELTA_BOUNDS), top=100.0, bottom=-100.0,
                          label=lambda lo, hi: (f"< {hi:+g} dB" if lo == -100 else f"> {lo:+g} dB" if hi == 100
                                                else f"{lo:+g}…{hi:+g} dB"))
        self._drawn = key
        self.note.text = (f"{snap.job.metric.upper()} design − baseline: blue quieter, red louder "
                          f"(max {np.nanmax(d):+.1f}, min {np.nanmin(d):+.1f} dB)" if np.isfinite(d).any()
                          else "no difference above the lowest level − 10 dB")
        self.fig.title.text = f"Δ {snap.job.metric.upper()} design − baseline [dB]"


def _series_figure(title, x_label, y_label, height=300, x_axis_type="linear", **kw):
    fig = figure(title=title, height=height, tools=TOOLS, x_axis_type=x_axis_type,
                 sizing_mode="stretch_width", **kw)
    fig.xaxis.axis_label = x_label
    fig.yaxis.axis_label = y_label
    return fig


class _MultiLine:
    """One line per component (+ engine, airframe, total), all in ONE ColumnDataSource (column ``x`` and
    one column per series: a redraw is a single data change), legend clickable per line."""

    def __init__(self, fig, keys=SERIES, x="x"):
        self.fig = fig
        self.keys = tuple(keys)
        self.source = ColumnDataSource({"x": np.zeros(0, np.float32), **{k: np.zeros(0, np.float32) for k in keys}})
        self.renderers = {}
        for k in keys:
            self.renderers[k] = fig.line("x", k, source=self.source, line_color=COMPONENT_COLOURS[k],
                                         line_width=LINE_WIDTHS.get(k, 1.6), name=k,
                                         line_dash="dashed" if k in ("engine", "airframe") else "solid",
                                         legend_label=COMPONENT_LABELS.get(k, k))
        fig.legend.click_policy = "hide"
        fig.legend.label_text_font_size = "8px"
        fig.legend.spacing = 0
        fig.legend.padding = 4
        fig.add_layout(fig.legend[0], "right")
        self._items = {it.renderers[0].name: it for it in fig.legend[0].items}

    def set(self, x, ys: dict, floor=-20.0):
        """One line per series in ``ys`` (float32: plenty for dB and seconds). A series absent from ``ys``
        or never above ``floor`` (the bottom of the axis: a silent component, −∞ dB) has no legend entry."""
        x32 = np.asarray(x, np.float32)
        nan = np.full(x32.shape, np.nan, np.float32)
        data = {"x": x32}
        for k in self.keys:
            a = np.asarray(ys[k], float) if k in ys else None
            shown = a is not None and bool(np.any(np.isfinite(a) & (a > floor)))
            data[k] = np.where(np.isfinite(a), a, np.nan).astype(np.float32) if shown else nan
            item = self._items.get(k)
            if item is not None and item.visible != shown:
                item.visible = shown
        self.source.data = data

    def series(self, key: str) -> np.ndarray:
        """The y values of one series on screen."""
        return np.asarray(self.source.data[key])


class SpectraFigure:
    """One-third-octave spectra per component: at the selected observer (time of the total LA maximum)
    and at the approach reference point."""

    def __init__(self, which: str = "observer"):
        self.which = which
        title = ("Spectra at the selected observer (time of LA,max)" if which == "observer"
                 else "Spectra at the approach reference point (time of LA,max)")
        self.fig = _series_figure(title, "one-third-octave band centre frequency [Hz]", "SPL [dB]", height=320,
                                  x_axis_type="log", y_range=Range1d(0, 100))
        self.fig.xaxis.ticker = FixedTicker(ticks=[63, 125, 250, 500, 1000, 2000, 4000, 8000])
        self.lines = _MultiLine(self.fig)
        self.fig.add_tools(HoverTool(tooltips=[("", "$name"), ("f", "@x{0} Hz"), ("SPL", "@$name{0.0} dB")],
                                     mode="mouse"))
        self._drawn = None

    def update(self, snap) -> None:
        """Redraw (nothing to do when the inputs of the point results and the observer are the ones on
        screen)."""
        key = (snap.job.point_key(), snap.job.observer if self.which == "observer" else None)
        if key == self._drawn:
            return
        self._drawn = key
        spec = snap.observer.spectrum_at_max if self.which == "observer" else snap.arp_spectra
        self.lines.set(bands.NOMINAL, spec, floor=0.0)  # the bottom of the axis
        top = max(float(np.nanmax(_finite(spec.get("total", [0.0])))) + 5.0, 40.0)
        self.fig.y_range.start, self.fig.y_range.end = 0.0, 10.0 * math.ceil(top / 10.0)
        if self.which == "observer":
            o = snap.observer
            where = (f"x {o.x / 1000:.1f} km, y {o.y / 1000:.1f} km" if o.name == "selected"
                     else "the approach reference point" if o.name == "approach" else o.name)
            self.fig.title.text = (f"Spectra at {where}"
                                   f" (time of LA,max; LAmax {o.lamax.get('total', float('nan')):.1f} dBA)"
                                   + (f" — {o.note}" if o.note else ""))


def event_window(t, level, floor: float, pad: float = 0.08) -> tuple[float, float]:
    """The time span [s] where ``level`` (dB) is above ``floor`` (the bottom of the axis), padded by
    ``pad`` of its length: the axis spans the event, not the whole simulated time."""
    t = np.asarray(t, float)
    above = np.flatnonzero(np.asarray(level, float) > floor)
    if t.size < 2:
        return 0.0, 1.0
    if above.size == 0:
        return float(t[0]), float(t[-1])
    t0, t1 = float(t[above[0]]), float(t[above[-1]])
    d = max(t1 - t0, 1.0) * pad
    return max(float(t[0]), t0 - d), min(float(t[-1]), t1 + d)


class HistoryFigure:
    """LA(t) or PNLT(t) per component at the selected observer."""

    def __init__(self, quantity: str = "la"):
        self.quantity = quantity
        label = "LA [dBA]" if quantity == "la" else "PNLT [TPNdB]"
        self.fig = _series_figure(f"{'LA' if quantity == 'la' else 'PNLT'}(t) at the selected observer",
                                  "reception time [s]", label, height=300, y_range=Range1d(0, 100),
                                  x_range=Range1d(0, 1))
        self.lines = _MultiLine(self.fig)
        self._drawn = None

    def update(self, snap) -> None:
        """Redraw (nothing to do when the inputs of the point results and the observer are the ones on
        screen)."""
        key = (snap.job.point_key(), snap.job.observer)
        if key == self._drawn:
            return
        self._drawn = key
        o = snap.observer
        data = o.la if self.quantity == "la" else o.pnlt
        tot = _finite(data.get("total", [0.0]))
        top = float(np.max(tot)) if tot.size else 60.0
        bottom = max(0.0, 10 * math.floor((top - 50) / 10))
        self.lines.set(o.t, data, floor=bottom)
        self.fig.y_range.start, self.fig.y_range.end = bottom, 10 * math.ceil((top + 5) / 10)
        self.fig.x_range.start, self.fig.x_range.end = event_window(o.t, tot, bottom)

    @property
    def window(self) -> tuple[float, float]:
        """The time axis on screen [s]."""
        return float(self.fig.x_range.start), float(self.fig.x_range.end)


class ProfileFigures:
    """Vertical profile (height against distance to the threshold, with the 3° glide slope and the
    configuration/gear changes), speed, and thrust against distance."""

    def __init__(self):
        self.alt = _series_figure("Vertical profile", "distance to THR 26 [NM]", "height above THR [ft]",
                                  height=280)
        self.alt.x_range.flipped = True
        self.src = ColumnDataSource({"d": [], "h": [], "cas": [], "tas": [], "thrust": [], "config": [], "gear": []})
        self.gs = ColumnDataSource({"d": [], "h": []})
        self.alt.line("d", "h", source=self.gs, line_dash="dashed", line_color="gray", legend_label="3° glide slope")
        self.alt.line("d", "h", source=self.src, line_width=2.5, legend_label="procedure")
        self.marks = ColumnDataSource({"d": [], "h": [], "text": []})
        self.alt.scatter("d", "h", source=self.marks, size=7, marker="diamond", fill_color="orange")
        self.alt.add_layout(LabelSet(x="d", y="h", text="text", source=self.marks, text_font_size="9px",
                                     y_offset=6, angle=0.6))
        self.alt.legend.location = "top_right"  # near the threshold the profile is low: the corner is empty
        self.alt.add_tools(HoverTool(tooltips=[("d", "@d{0.0} NM"), ("h", "@h{0} ft"), ("config", "@config"),
                                               ("gear", "@gear")]))
        self.spd = _series_figure("Speed and thrust", "distance to THR 26 [NM]", "speed [kt]", height=260,
                                  x_range=self.alt.x_range)
        self.spd.line("d", "cas", source=self.src, line_width=2, legend_label="CAS")
        self.spd.line("d", "tas", source=self.src, line_width=1.5, line_dash="dotted", legend_label="TAS")
        self.spd.extra_y_ranges = {"thrust": Range1d(0, 100)}
        self.spd.add_layout(LinearAxis(y_range_name="thrust", axis_label="total thrust [kN]"), "right")
        self.spd.line("d", "thrust", source=self.src, y_range_name="thrust", line_color="firebrick",
                      line_width=2, legend_label="thrust")
        self.spd.add_layout(self.spd.legend[0], "right")  # outside the plot: it hides no part of the profile
        self.spd.add_tools(HoverTool(tooltips=[("d", "@d{0.0} NM"), ("CAS", "@cas{0} kt"),
                                               ("thrust", "@thrust{0.0} kN")]))
        self._drawn = None  # trajectory on screen

    @property
    def figs(self):
        return [self.alt, self.spd]

    def update(self, snap) -> None:
        """Redraw from the snapshot's trajectory (nothing to do when it is the one on screen)."""
        tr = snap.result.trajectory
        if tr is self._drawn:
            return
        self._drawn = tr
        d = np.asarray(tr.x, float) / NM
        h = np.asarray(tr.z, float) / FT
        cfg = np.asarray(tr.config).astype(str)
        gear = np.where(np.asarray(tr.gear_down, bool), "down", "up")
        thrust = np.asarray(tr.thrust, float) / 1000.0
        self.src.data = {"d": d, "h": h, "cas": np.asarray(tr.cas) / KT, "tas": np.asarray(tr.tas) / KT, "thrust": thrust,
                             "config": list(cfg), "gear": list(gear)}
        xg = np.linspace(0.0, max(float(d.max()), 1.0), 50) * NM
        self.gs.data = {"d": xg / NM, "h": FRAME.glide_path_height(xg) / FT}
        md, mh, mt = [], [], []
        for i in range(1, d.size):
            if cfg[i] != cfg[i - 1]:
                md.append(d[i]), mh.append(h[i]), mt.append(f"CONF {cfg[i]}")
            if gear[i] != gear[i - 1]:
                md.append(d[i]), mh.append(h[i]), mt.append(f"gear {gear[i]}")
        self.marks.data = {"d": md, "h": mh, "text": mt}
        self.spd.extra_y_ranges["thrust"].end = 10 * math.ceil(max(float(thrust.max()), 1.0) * 1.1 / 10)
        self.alt.title.text = f"Vertical profile — {tr.procedure if hasattr(tr, 'procedure') else ''}"


class AreasFigure:
    """Contour area per level [km²] (current design and, when pinned, the baseline)."""

    def __init__(self):
        self.src = ColumnDataSource({"level": [], "design": [], "baseline": [], "x": [], "xb": []})
        self.fig = _series_figure("Area above each level", "level [dBA]", "area [km²]", height=260)
        self.fig.vbar(x="x", top="design", width=1.6, source=self.src, legend_label="design", fill_color="#3182bd")
        self.fig.vbar(x="xb", top="baseline", width=1.6, source=self.src, legend_label="baseline",
                      fill_color="#bdbdbd")
        self.fig.add_tools(HoverTool(tooltips=[("level", "≥ @level dBA"), ("design", "@design{0.00} km²"),
                                               ("baseline", "@baseline{0.00} km²")]))
        self.fig.legend.location = "top_right"

    def update(self, snap, baseline_areas=None) -> None:
        lv = np.asarray(snap.levels, float)
        base = (np.asarray(baseline_areas, float) if baseline_areas is not None and len(baseline_areas) == lv.size
                else np.full(lv.size, np.nan))
        self.src.data = {"level": lv, "design": np.asarray(snap.areas_km2, float), "baseline": base, "x": lv - 0.9,
                             "xb": lv + 0.9}
        self.fig.title.text = f"Area above each {snap.job.metric.upper()} level [km²]"
