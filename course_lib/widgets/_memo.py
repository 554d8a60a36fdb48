"""The explorers' one rule for remembering what they computed: a dict per explorer, keyed
by the control values (or the figure state) it was computed for, emptied when it is full."""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import TypeVar

__all__ = ["memo"]

T = TypeVar("T")


def memo(cache: dict, key: Hashable, make: Callable[[], T], most: int) -> T:
    """``cache[key]``, made by ``make()`` the first time (None is remembered too); the
    cache is emptied first when it already holds more than ``most`` entries.

    Examples
    --------
    >>> cache = {}
    >>> memo(cache, "a", lambda: 1, 1), memo(cache, "a", lambda: 2, 1)
    (1, 1)
    >>> memo(cache, "b", lambda: None, 1), memo(cache, "c", lambda: 4, 1), sorted(cache)
    (None, 4, ['c'])
    """
    if key not in cache:
        value = make()
        if len(cache) > most:
            cache.clear()
        cache[key] = value
    return cache[key]
