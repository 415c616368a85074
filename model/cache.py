"""Explicit, bounded, inspectable caches of the chain's stages (owned by a ``model.chain.Model``).

A :class:`StageCache` memoises one stage of the chain by the stage's inputs (least recently used entries
dropped beyond its bound); :class:`CacheInfo` reports its counters. No module-level state: every cache
belongs to the :class:`~model.chain.Model` that created it.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from concurrent.futures import Future
from typing import NamedTuple

__all__ = ["CacheInfo", "StageCache"]


class CacheInfo(NamedTuple):
    """Counters of a :class:`StageCache`."""

    hits: int
    misses: int
    maxsize: int
    currsize: int


class StageCache:
    """A bounded least-recently-used memo of one stage of the chain, keyed by the stage's inputs.

    ``cache(*key)`` returns the stored result for ``key`` or computes ``func(*key)``, stores it and
    drops the least recently used entry beyond ``maxsize``; ``info()`` (hits, misses, bound, size) and
    ``clear()`` make it inspectable. Thread-safe, and a key is computed once: a thread asking for a key
    another thread is computing waits for that result (counted as a hit) instead of computing it again
    (the dashboard's map and point phases start together and share their first stages); an exception
    of the computation reaches every waiting thread."""

    def __init__(self, name: str, func, maxsize: int, doc: str = ""):
        self.name, self.func, self.maxsize, self.doc = name, func, int(maxsize), doc
        self._data: OrderedDict = OrderedDict()
        self._lock = threading.Lock()
        self._running: dict = {}  # key -> Future of the computation in progress
        self._hits = self._misses = 0

    def __call__(self, *key):
        with self._lock:
            if key in self._data:
                self._hits += 1
                self._data.move_to_end(key)
                return self._data[key]
            running = self._running.get(key)
            if running is None:
                self._misses += 1
                running = self._running[key] = Future()
                owner = True
            else:
                self._hits += 1
                owner = False
        if not owner:
            return running.result()
        try:
            value = self.func(*key)
        except BaseException as exc:
            with self._lock:
                del self._running[key]
            running.set_exception(exc)
            raise
        with self._lock:
            del self._running[key]
            self._data[key] = value
            self._data.move_to_end(key)
            while len(self._data) > self.maxsize:
                self._data.popitem(last=False)
        running.set_result(value)
        return value

    def info(self) -> CacheInfo:
        with self._lock:
            return CacheInfo(self._hits, self._misses, self.maxsize, len(self._data))

    def clear(self) -> None:
        with self._lock:
            self._data.clear()
            self._hits = self._misses = 0
