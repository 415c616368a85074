"""The dashboard's components without a server: a hidden tab's view is not redrawn (and not built before it
is first shown or asked for), the tab shown is brought up to date; the Optimise tab's display waits while
hidden. The model runs on a coarse 3 km grid; the values compared are its own outputs before and after an
input change."""

from __future__ import annotations

import pytest

from app.dashboard.app import Dashboard
from app.dashboard.state import DashboardState

SPACING = 3000.0


@pytest.fixture
def dash():
    d = Dashboard(DashboardState(autostart=False, grid_spacing=SPACING))
    d.main()  # the layout: the tabs, the first one shown
    d.start()
    return d


def test_hidden_tab_views_are_built_and_redrawn_when_shown(dash):
    d, st = dash, dash.state
    assert d.spectra.shown and not d.profiles.shown and not d.profiles.built  # not built with the page
    d._on_tab(type("E", (), {"new": 2})())  # the Profile tab is shown (rendering it builds it; here:
    drawn = d.profiles.figure.src.data  # asking for its figure)
    assert d.profiles.built and not d.spectra.shown
    assert len(drawn["d"]) == st.snapshot.result.trajectory.n
    spectra = d.spectra.observer.lines.source.data
    d.controls.sliders["glide_slope"].value = 3.4
    assert d.profiles.figure.src.data is not drawn  # the tab shown follows the new trajectory
    assert d.spectra._figures[0].lines.source.data is spectra  # the hidden one waits ...
    d._on_tab(type("E", (), {"new": 0})())
    assert d.spectra._figures[0].lines.source.data is not spectra  # ... until it is shown


def test_hidden_optimise_tab_display_waits(dash):
    tab = dash.optimise
    tab.shown = False
    calls = []
    tab._display(lambda: calls.append("progress 1"), ())
    tab._display(lambda: calls.append("progress 2"), ())  # the same step: only the newest is kept
    assert calls == []
    tab.shown = True
    assert calls == ["progress 2"]


def test_the_warmed_snapshot_is_shown_with_the_first_page():
    """A session whose inputs are the warmed default shows the warmed snapshot at once, current, without a
    computation (the first page carries it)."""
    import panel as pn

    from app.dashboard.state import WARM_KEY, Job, compute_snapshot

    calls = []
    st = DashboardState(compute=lambda job: calls.append(job), autostart=False, grid_spacing=SPACING)
    warm = compute_snapshot(Job(**{**vars(st.job())}))
    pn.state.cache[WARM_KEY] = warm
    try:
        d = Dashboard(st)
        d.start()
    finally:
        pn.state.cache.pop(WARM_KEY, None)
    assert calls == [] and st.snapshot is warm and not st.busy
    assert "color:#1a7f37'>current" in d.status.html.object


def test_a_parameter_slider_change_is_processed_on_the_next_tick(monkeypatch):
    """A procedure slider's new value from the browser is handled on the server's next tick, not after
    Panel's 50 ms gathering delay (``Syncable._debounce``) that other widgets keep (measured: the request
    started 60 ms after the key press, 15-30 ms without the delay)."""
    import panel as pn
    from bokeh.document import Document

    from app.dashboard.views import ParameterSlider

    def scheduled(widget) -> list:
        doc = Document()
        model = widget.get_root(doc)
        doc.add_root(model)
        calls = []
        monkeypatch.setattr(Document, "session_context", property(lambda self: object()), raising=False)
        monkeypatch.setattr(doc, "add_timeout_callback", lambda cb, ms: calls.append(("after", ms)))
        monkeypatch.setattr(pn.state, "execute", lambda cb, schedule=False: calls.append(("next tick", schedule)))
        widget._server_change(doc, model.ref["id"], None, "value_throttled", 0.5, 0.6)
        monkeypatch.undo()
        return calls

    assert scheduled(ParameterSlider(start=0.0, end=1.0, value=0.5)) == [("next tick", True)]
    assert scheduled(pn.widgets.FloatSlider(start=0.0, end=1.0, value=0.5)) == [("after", 50)]  # Panel's default
