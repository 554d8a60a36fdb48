"""The memory budget: a setting, not validation (private to course_lib; see ``__init__``).

Two limits, each a setting of its own:

- **per computation**: :func:`check_memory` refuses a grid-sized computation before it
  allocates, with a :class:`MemoryBudgetError` (a ``ValueError``) that says how much it
  would need. The budget is :data:`~course_lib._constants.DEFAULT_MEMORY_BUDGET_MIB`
  (512 MiB, which fits a 2 GB Binder kernel) unless changed with :func:`set_memory_budget`
  or passed as ``budget_mib=`` to one call. A computation is also refused when it needs
  more than the machine can still give (free memory, the process's address-space limit,
  its control group's limit), whatever the budget, where it is made with
  :func:`allocating`, which also turns a ``MemoryError`` met all the same into a
  :class:`MemoryBudgetError` with a sentence.
- **in total, for the caches**: every :class:`ByteCache` (the scenarios' C-spaces and
  fields, the field's kernel spectra) counts its entries' bytes against one shared total,
  :data:`DEFAULT_CACHE_BUDGET_MIB` unless changed with :func:`set_cache_budget`; the least
  recently used entries are dropped beyond it.

``course_lib.set_memory_budget``, ``course_lib.memory_budget`` and
``course_lib.MemoryBudgetError`` are the public names (also importable from
``course_lib._validate``, where they lived before).

Examples
--------
>>> from course_lib._budget import check_memory, memory_budget
>>> memory_budget()
512.0
>>> check_memory("a 10 x 10 grid", 800)  # far below the budget: nothing happens
"""

from __future__ import annotations

import contextlib
import functools
import itertools
import math
import resource
import weakref
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterator
from typing import Any, TypeVar

from ._constants import DEFAULT_MEMORY_BUDGET_MIB, MIB

__all__ = [
    "MemoryBudgetError",
    "memory_budget",
    "set_memory_budget",
    "check_memory",
    "allocating",
    "available_bytes",
    "ByteCache",
    "byte_cached",
    "array_parts",
    "cache_budget",
    "set_cache_budget",
    "cached_bytes",
    "trim_caches",
    "DEFAULT_CACHE_BUDGET_MIB",
]

T = TypeVar("T")

#: The default total of every cache, MiB: with one computation at the 512 MiB budget and a
#: notebook's own few hundred MiB (figures, widgets, its arrays) it fits a 2 GB kernel.
DEFAULT_CACHE_BUDGET_MIB: float = 512.0


class MemoryBudgetError(ValueError):
    """A grid-sized computation would need more memory than the budget allows.

    Raised *before* anything large is allocated, so the kernel survives. Use a coarser
    resolution, or raise the budget with :func:`set_memory_budget` (or ``budget_mib=``).
    """


_budget_mib: float = DEFAULT_MEMORY_BUDGET_MIB
_cache_budget_mib: float = DEFAULT_CACHE_BUDGET_MIB


def memory_budget() -> float:
    """The current memory budget of one grid-sized computation, MiB.

    Examples
    --------
    >>> memory_budget() > 0
    True
    """
    return _budget_mib


def set_memory_budget(mib: float | None) -> float:
    """Set the memory budget of every grid-sized computation; return the previous one.

    Parameters
    ----------
    mib : float or None
        The new budget in MiB, ``> 0`` (``math.inf`` turns the guard off, though a
        computation is still refused when the machine cannot give what it needs); ``None``
        restores the default, 512 MiB.

    Returns
    -------
    float
        The budget that was in force, so it can be restored.

    Examples
    --------
    >>> old = set_memory_budget(1024)
    >>> memory_budget()
    1024.0
    >>> set_memory_budget(old)
    1024.0
    """
    global _budget_mib
    previous = _budget_mib
    if mib is None:
        _budget_mib = DEFAULT_MEMORY_BUDGET_MIB
    else:
        _budget_mib = _budget("mib", mib)
    return previous


def _budget(name: str, value: Any) -> float:
    """A budget in MiB: a number > 0, ``math.inf`` allowed (no guard)."""
    from ._validate import _real, _show  # not at the top: _validate re-exports this module

    v = _real(name, value, "a number of MiB > 0")
    if not v > 0:
        raise ValueError(f"{name} must be a number of MiB > 0, got {_show(value)}")
    return v


def _read_int(path: str, field: str | None = None) -> int | None:
    """An integer from a ``/proc`` or ``/sys`` file (``field``: a ``name: value kB`` line)."""
    try:
        with open(path, encoding="ascii") as f:
            for line in f:
                if field is None:
                    word = line.split()[0]
                    return None if word == "max" else int(word)
                if line.startswith(field + ":"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def available_bytes() -> float:
    """What this process can still allocate, bytes (``inf`` where nothing says).

    The least of: the machine's available memory (``MemAvailable``), the room left under the
    address-space limit (``RLIMIT_AS``, against the process's virtual size), and the room
    left in its control group (``memory.max`` minus ``memory.current``).

    Examples
    --------
    >>> available_bytes() > 0
    True
    """
    room = [math.inf]
    free = _read_int("/proc/meminfo", "MemAvailable")
    if free is not None:
        room.append(free)
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    size = _read_int("/proc/self/status", "VmSize")
    if soft != resource.RLIM_INFINITY and size is not None:
        room.append(soft - size)
    limit = _read_int("/sys/fs/cgroup/memory.max")
    used = _read_int("/sys/fs/cgroup/memory.current")
    if limit is not None and used is not None:
        room.append(limit - used)
    return float(max(0, min(room)))


_HINT = "use a coarser resolution, or raise the budget with course_lib.set_memory_budget(mib)"


def _mib(value: float) -> str:
    """MiB for a message: ``1,024``, or ``3.5e+303`` past what digits can say shortly."""
    return f"{value:,.0f}" if value < 1e9 else f"{value:.3g}"


def check_memory(
    what: str, nbytes: float, *, budget_mib: float | None = None, hint: str = _HINT
) -> None:
    """Refuse, before allocating, a computation that needs more than the memory budget.

    Parameters
    ----------
    what : str
        What would be allocated, with its cells or arrays, e.g. ``"the potential grid (4
        float arrays of 1440 x 1440 cells)"``; it starts the message.
    nbytes : float
        The bytes it needs at its peak (an int, or a float for sizes past any int64).
    budget_mib : float, optional
        This call's budget in MiB; default the one :func:`set_memory_budget` set (512).
    hint : str, optional
        What to do instead, which ends the message; by default a coarser resolution or a
        higher budget.

    Raises
    ------
    MemoryBudgetError
        When ``nbytes`` exceeds the budget; the message gives both in MiB.

    Examples
    --------
    >>> check_memory("a 10 x 10 grid", 800)
    >>> check_memory("the potential grid (4 arrays of 8192 x 8192 cells)", 4 * 8 * 8192**2)
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    course_lib._budget.MemoryBudgetError: the potential grid (4 arrays of ... needs 2,048 MiB, ...
    """
    from ._validate import _real

    budget = _budget_mib if budget_mib is None else _budget("budget_mib", budget_mib)
    need = _real("nbytes", nbytes, "a number of bytes") / MIB
    if need > budget:
        raise MemoryBudgetError(
            f"{what} needs {_mib(need)} MiB, more than the memory budget of {_mib(budget)} MiB; "
            + hint
        )


def _no_room(what: str, need: float, room: float) -> str:
    return (
        f"{what} needs {_mib(need)} MiB, more than this machine can still give this process "
        f"({_mib(room)} MiB: its free memory and its limits); use a coarser resolution"
    )


@contextlib.contextmanager
def allocating(what: str, nbytes: float, *, budget_mib: float | None = None) -> Iterator[None]:
    """:func:`check_memory`, then whether the machine can give ``nbytes``
    (:func:`available_bytes`, whatever the budget: ``set_memory_budget(math.inf)`` lifts the
    budget, not the machine's limits), then the allocation in the ``with`` block, its
    ``MemoryError`` turned into a :class:`MemoryBudgetError` with a sentence (an estimate
    can fall short, and other processes change what is left at any moment).

    Examples
    --------
    >>> import numpy as np
    >>> with allocating("a small array", 80):
    ...     a = np.zeros(10)
    >>> with allocating("an array", 80):  # doctest: +ELLIPSIS
    ...     raise MemoryError()
    Traceback (most recent call last):
    ...
    course_lib._budget.MemoryBudgetError: an array ran out of memory: ...
    """
    check_memory(what, nbytes, budget_mib=budget_mib)
    if nbytes > MIB:  # reading /proc costs some microseconds: only for sizeable requests
        room = available_bytes() / MIB
        if nbytes / MIB > room:
            raise MemoryBudgetError(_no_room(what, nbytes / MIB, room))
    try:
        yield
    except MemoryError:
        room = available_bytes() / MIB
        raise MemoryBudgetError(
            f"{what} ran out of memory: it needs about {_mib(nbytes / MIB)} MiB and this "
            f"machine can now give this process {_mib(room)} MiB; use a coarser resolution"
        ) from None


# -- the caches, bounded in bytes together ----------------------------------------------------


def cache_budget() -> float:
    """The total every cache of course_lib may hold together, MiB.

    Examples
    --------
    >>> cache_budget() > 0
    True
    """
    return _cache_budget_mib


def set_cache_budget(mib: float | None) -> float:
    """Set the total every cache may hold together, MiB; return the previous one.

    The least recently used entries are dropped at once until the caches fit.

    Parameters
    ----------
    mib : float or None
        The new total in MiB, ``> 0`` (``math.inf``: no bound); ``None`` restores the
        default, :data:`DEFAULT_CACHE_BUDGET_MIB`.

    Examples
    --------
    >>> old = set_cache_budget(256)
    >>> cache_budget()
    256.0
    >>> set_cache_budget(math.inf)  # no bound, as set_memory_budget(math.inf) is no guard
    256.0
    >>> set_cache_budget(old)
    inf
    """
    global _cache_budget_mib
    previous = _cache_budget_mib
    _cache_budget_mib = DEFAULT_CACHE_BUDGET_MIB if mib is None else _budget("mib", mib)
    trim_caches()
    return previous


_CACHES: weakref.WeakSet[ByteCache] = weakref.WeakSet()
_CLOCK = itertools.count()


class ByteCache:
    """A least-recently-used cache whose entries count against the shared cache budget.

    Parameters
    ----------
    parts : callable
        ``parts(value)`` gives the memory an entry keeps alive as ``{id(obj): nbytes}``; an
        object kept by several entries (a C-space under several fields) counts once.
    maxsize : int, optional
        At most this many entries as well (the least recently used goes first).

    Examples
    --------
    >>> import numpy as np
    >>> cache = ByteCache(lambda a: {id(a): a.nbytes})
    >>> a = cache.get("zeros", lambda: np.zeros(10))
    >>> cache.get("zeros", lambda: None) is a, len(cache)
    (True, 1)
    """

    def __init__(self, parts: Callable[[Any], dict[int, int]], maxsize: int | None = None) -> None:
        self._parts = parts
        self._maxsize = maxsize
        self._entries: OrderedDict[Hashable, list[Any]] = OrderedDict()
        _CACHES.add(self)

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, key: Hashable, make: Callable[[], T]) -> T:
        """The value for ``key``, made by ``make()`` on a miss (then the caches are trimmed)."""
        entry = self._entries.get(key)
        if entry is not None:
            entry[1] = next(_CLOCK)
            self._entries.move_to_end(key)
            return entry[0]
        value = make()
        self._entries[key] = [value, next(_CLOCK)]
        if self._maxsize is not None and len(self._entries) > self._maxsize:
            self._entries.popitem(last=False)
        trim_caches()
        return value

    def clear(self) -> None:
        """Drop every entry."""
        self._entries.clear()

    def values(self) -> list[Any]:
        """The cached values, least recently used first."""
        return [entry[0] for entry in self._entries.values()]


def _usage() -> tuple[dict[int, int], list[tuple[int, ByteCache, Hashable, dict[int, int]]]]:
    every: dict[int, int] = {}
    entries = []
    for cache in list(_CACHES):
        for key, (value, used) in cache._entries.items():
            parts = cache._parts(value)
            every.update(parts)
            entries.append((used, cache, key, parts))
    return every, entries


def array_parts(value: Any) -> dict[int, int]:
    """``parts`` of a :class:`ByteCache` of arrays, or of tuples of them.

    Examples
    --------
    >>> import numpy as np
    >>> list(array_parts((np.zeros(2), 1.0)).values())
    [16]
    """
    items = value if isinstance(value, tuple) else (value,)
    return {id(a): int(a.nbytes) for a in items if hasattr(a, "nbytes")}


def cached_bytes() -> int:
    """The bytes every cache holds together (objects kept by several entries once).

    Examples
    --------
    >>> cached_bytes() >= 0
    True
    """
    return sum(_usage()[0].values())


def trim_caches() -> None:
    """Drop the least recently used entries of every cache until they fit the budget.

    The most recently used entry stays (it was just made or asked for), and so does an entry
    whose memory a newer one keeps alive anyway (the C-space under the newest field). Called
    by every cache on a miss, and by whoever makes a cached value grow (a field's grid).
    """
    every, entries = _usage()
    total = sum(every.values())
    limit = _cache_budget_mib * MIB
    if total <= limit:
        return
    entries.sort(key=lambda e: e[0])
    dropped = []
    for _, cache, key, parts in entries[:-1]:
        dropped.append((cache, key, cache._entries.pop(key), parts))
        every = _usage()[0]
        if sum(every.values()) <= limit:
            break
    # an entry whose memory the ones left keep alive anyway costs nothing: it comes back
    for cache, key, entry, parts in dropped:
        if parts.keys() <= every.keys():
            cache._entries[key] = entry


def byte_cached(
    parts: Callable[[Any], dict[int, int]], maxsize: int | None = None
) -> Callable[[Callable[..., T]], Any]:
    """Decorator: cache a function of hashable arguments in a :class:`ByteCache`.

    ``parts`` and ``maxsize`` as for :class:`ByteCache`.

    The wrapper has ``cache_clear()`` and ``cache`` (the :class:`ByteCache`), like
    :func:`functools.lru_cache`.

    Examples
    --------
    >>> import numpy as np
    >>> @byte_cached(lambda a: {id(a): a.nbytes})
    ... def zeros(n):
    ...     return np.zeros(n)
    >>> zeros(3) is zeros(3)
    True
    """

    def decorate(fn: Callable[..., T]) -> Any:
        cache = ByteCache(parts, maxsize)

        @functools.wraps(fn)
        def wrapper(*args: Any) -> T:
            return cache.get(args, lambda: fn(*args))

        wrapper.cache = cache  # type: ignore[attr-defined]
        wrapper.cache_clear = cache.clear  # type: ignore[attr-defined]
        return wrapper

    return decorate
