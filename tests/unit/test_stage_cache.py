"""The chain's stage cache: bounded LRU memo, computed once per key even when threads ask together."""

from __future__ import annotations

import threading

import pytest

from model.cache import StageCache


def _slow_stage(calls: list, started: threading.Event, release: threading.Event):
    def stage(x):
        calls.append(x)
        started.set()
        assert release.wait(10.0)
        return [x]  # a new object per computation: identity tells computations apart
    return stage


def test_a_key_being_computed_is_computed_once_for_two_threads():
    calls, started, release = [], threading.Event(), threading.Event()
    cache = StageCache("stage", _slow_stage(calls, started, release), maxsize=4)
    out = {}
    first = threading.Thread(target=lambda: out.setdefault("first", cache(1)))
    first.start()
    assert started.wait(10.0)
    second = threading.Thread(target=lambda: out.setdefault("second", cache(1)))
    second.start()
    second.join(0.2)
    assert second.is_alive(), "the second thread did not wait for the computation in progress"
    release.set()
    first.join(10.0)
    second.join(10.0)
    assert calls == [1]
    assert out["first"] is out["second"]
    assert cache.info().misses == 1 and cache.info().hits == 1 and cache.info().currsize == 1


def test_an_error_reaches_every_waiting_thread_and_is_not_stored():
    started, release = threading.Event(), threading.Event()
    n = []

    def failing(x):
        n.append(x)
        started.set()
        assert release.wait(10.0)
        raise ValueError("stage failed")

    cache = StageCache("stage", failing, maxsize=4)
    errors = []

    def ask():
        try:
            cache(7)
        except ValueError as exc:
            errors.append(str(exc))

    threads = [threading.Thread(target=ask) for _ in range(3)]
    threads[0].start()
    assert started.wait(10.0)
    for t in threads[1:]:
        t.start()
    release.set()
    for t in threads:
        t.join(10.0)
    assert errors == ["stage failed"] * 3
    assert n == [7]
    assert cache.info().currsize == 0
    with pytest.raises(ValueError):
        cache(7)  # not stored: computed again
    assert n == [7, 7]


def test_least_recently_used_entry_dropped_beyond_the_bound():
    cache = StageCache("stage", lambda x: [x], maxsize=2)
    a = cache(1)
    cache(2)
    assert cache(1) is a  # 1 is now the most recent
    cache(3)  # drops 2
    assert cache.info().currsize == 2
    assert cache(1) is a
    misses = cache.info().misses
    cache(2)
    assert cache.info().misses == misses + 1
