"""What the dashboard figures say: colours mean what the captions say, labels stay readable."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.dashboard.figures import DeltaMapFigure, _delta_colours
from app.dashboard.state import Job, compute_map_snapshot
from model.scenario import DEFAULT_GRID


def _rgb(colour: str) -> tuple[int, int, int]:
    c = colour.lstrip("#")
    return int(c[0:2], 16), int(c[2:4], 16), int(c[4:6], 16)


def test_delta_colours_red_louder_blue_quieter():
    for lower in (1.0, 3.0, 6.0):  # the design is louder: red end
        r, g, b = _rgb(_delta_colours([lower])[0])
        assert r > b + 40, lower
    for lower in (-100.0, -6.0, -3.0):  # quieter: blue end
        r, g, b = _rgb(_delta_colours([lower])[0])
        assert b > r + 40, lower
    # louder is more saturated further from zero
    reds = [_rgb(c) for c in _delta_colours([1.0, 3.0, 6.0])]
    assert reds[0][1] > reds[1][1] > reds[2][1]


@pytest.fixture(scope="module")
def snap():
    return compute_map_snapshot(Job(grid_spacing=3000.0))




def test_louder_region_is_drawn_red(snap):
    """A design 5 dB louder than the baseline on one half of the grid: the bands drawn there are red."""
    base = np.asarray(snap.z, float)
    design = base.copy()
    east = snap.x[None, :] > np.median(snap.x)
    design = np.where(east, base + 5.0, base - 5.0)
    fig = DeltaMapFigure(replace(DEFAULT_GRID, spacing=3000.0))
    fig.update(replace(snap, z=design), base)
    data = fig.contours.renderer.fill_renderer.data_source.data
    assert len(data["fill_color"]) > 0
    by_level = dict(zip(data["lower_levels"], data["fill_color"]))
    r, _, b = _rgb(by_level[3.0])  # the +3..+6 dB band (the louder half)
    assert r > b + 40
    r, _, b = _rgb(by_level[-6.0])  # the -6..-3 dB band (the quieter half)
    assert b > r + 40
    assert "red louder" in fig.note.text
    # the baseline cleared: the difference map is emptied (it raised on comparing the drawn arrays)
    fig.update(replace(snap, z=design), None)
    assert all(len(np.ravel(np.concatenate([np.ravel(a) for a in x]) if len(x) else [])) == 0
               for x in fig.contours.renderer.fill_renderer.data_source.data["xs"])
    assert fig.note.text == "pin a baseline to compare"


@pytest.fixture(scope="module")
def full():
    from app.dashboard.state import compute_snapshot

    return compute_snapshot(Job(grid_spacing=3000.0))


def test_spectra_colours_group_engine_and_airframe_and_hide_silent_lines(full):
    from app.dashboard.figures import COMPONENT_COLOURS, LINE_WIDTHS, SpectraFigure
    from model.sources.registry import AIRFRAME_COMPONENTS, ENGINE_COMPONENTS

    cool = [_rgb(COMPONENT_COLOURS[k]) for k in ENGINE_COMPONENTS]
    warm = [_rgb(COMPONENT_COLOURS[k]) for k in AIRFRAME_COMPONENTS]
    assert all(b >= r for r, g, b in cool) or all(max(g, b) > r for r, g, b in cool)
    assert all(r > b for r, g, b in warm)
    assert len(set(COMPONENT_COLOURS[k] for k in (*ENGINE_COMPONENTS, *AIRFRAME_COMPONENTS))) == 12
    assert LINE_WIDTHS["total"] > LINE_WIDTHS["engine"] > 1.6
    f = SpectraFigure("arp")
    f.update(full)
    items = f.lines._items
    for k, spec in full.arp_spectra.items():
        if k not in items:
            continue
        a = np.asarray(spec, float)
        audible = bool(np.any(np.isfinite(a) & (a > f.fig.y_range.start)))
        assert items[k].visible == audible, k  # no legend entry for a line below the axis (or −∞ dB)
    assert items["total"].visible


def test_history_axis_spans_the_event(full):
    from app.dashboard.figures import HistoryFigure

    h = HistoryFigure("la")
    h.update(full)
    t0, t1 = h.window
    o = full.observer
    la = np.asarray(o.la["total"], float)
    loud = o.t[la > np.nanmax(la) - 10.0]
    assert t0 <= loud.min() and t1 >= loud.max()  # the loud part is on screen
    assert (t1 - t0) < 0.8 * (o.t[-1] - o.t[0])  # and the axis is not the whole simulated time


def test_profile_legend_leaves_the_start_visible():
    from app.dashboard.figures import ProfileFigures

    p = ProfileFigures()
    assert p.alt.x_range.flipped  # the start (largest distance) on the left
    assert p.alt.legend[0].location == "top_right"  # near the threshold, where the profile is low
    assert p.spd.legend[0] in p.spd.right


def test_map_has_a_colour_bar_with_the_levels(full):
    from app.dashboard.figures import MapFigure

    m = MapFigure(replace(DEFAULT_GRID, spacing=3000.0))
    m.update(full)
    cb = m.contours.colour_bar
    assert cb is not None and cb in m.fig.right
    assert list(cb.ticker.ticks) == list(full.levels)
    # the bar spans the bands, and the colour it shows at each level is the colour of that band on the map
    fill = m.contours.renderer.fill_renderer.data_source.data
    mapper = cb.color_mapper
    assert mapper.low == fill["lower_levels"][0] and mapper.high == fill["upper_levels"][-1]
    n = len(mapper.palette)
    for lo, hi, colour in zip(fill["lower_levels"], fill["upper_levels"], fill["fill_color"]):
        mid = 0.5 * (lo + hi)
        step = min(int((mid - mapper.low) / (mapper.high - mapper.low) * n), n - 1)
        assert mapper.palette[step] == colour


def test_map_shows_the_entry_point_of_the_flight(full):
    from app.dashboard.figures import MapFigure
    from model.procedures.approach import ENTRY

    m = MapFigure(replace(DEFAULT_GRID, spacing=3000.0))
    m.update(full)
    e = m.entry.data
    assert e["distance_nm"] == [ENTRY["start_distance"]] and e["height_ft"] == [ENTRY["initial_altitude"]]
    assert e["cas_kt"] == [ENTRY["initial_speed"]] and "entry 25 NM" in e["label"][0]
    assert len(m.path.data["x"]) == full.result.trajectory.n
