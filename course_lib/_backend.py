"""Notebooks show their figures whatever ``MPLBACKEND`` says.

A Jupyter kernel normally draws with matplotlib's inline backend: ipykernel sets
``MPLBACKEND=module://matplotlib_inline.backend_inline`` when it starts, *unless* the variable
is already set. Many CI configurations and some hubs export ``MPLBACKEND=Agg``; a kernel
started there draws into memory and shows nothing, so every figure of the course disappears
(and ``plt.show()`` warns instead). :func:`use_inline_in_kernel`, called when ``course_lib`` is
imported, switches such a kernel to the inline backend.

It changes nothing outside an IPython kernel (scripts, tests and terminals keep the backend
they were given, and matplotlib is not even imported), nothing when the backend in use is an
interactive one (``%matplotlib widget``, a GUI backend) and nothing when the backend in use is
not the one the environment asked for (the notebook chose it itself).
"""

from __future__ import annotations

import os
import sys

__all__: list[str] = []

#: matplotlib's non-interactive backends, by their lower-case names: they draw to memory or to
#: files and show nothing in a notebook.
NON_INTERACTIVE = frozenset({"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"})


def wants_inline(env_backend: str | None, current_backend: str) -> bool:
    """Whether a kernel should switch to the inline backend.

    Parameters
    ----------
    env_backend : str or None
        The value of ``MPLBACKEND`` in the environment (None when unset).
    current_backend : str
        ``matplotlib.get_backend()`` now.

    Returns
    -------
    bool
        True exactly when the environment chose a non-interactive backend and that backend is
        still the one in use.

    Examples
    --------
    >>> wants_inline("Agg", "agg")
    True
    >>> wants_inline(None, "module://matplotlib_inline.backend_inline")
    False
    >>> wants_inline("Agg", "module://ipympl.backend_nbagg")  # the notebook chose widget
    False
    """
    if not env_backend:
        return False
    env = env_backend.strip().lower()
    return env in NON_INTERACTIVE and current_backend.strip().lower() == env


def _kernel_shell() -> object | None:
    """The running IPython shell if this process is a Jupyter kernel, else None."""
    if "ipykernel" not in sys.modules or "IPython" not in sys.modules:
        return None
    from IPython import get_ipython

    shell = get_ipython()
    if shell is None or getattr(shell, "kernel", None) is None:
        return None
    return shell


def use_inline_in_kernel() -> bool:
    """Switch a Jupyter kernel from an environment-chosen non-interactive backend to inline.

    Returns
    -------
    bool
        True when it switched, False when it left everything as it was (not a kernel,
        ``MPLBACKEND`` unset or interactive, or the notebook chose its backend itself).

    Examples
    --------
    Outside a kernel it does nothing:

    >>> use_inline_in_kernel()
    False
    """
    env_backend = os.environ.get("MPLBACKEND")
    if not env_backend:
        return False
    shell = _kernel_shell()
    if shell is None:
        return False
    import matplotlib

    if not wants_inline(env_backend, matplotlib.get_backend()):
        return False
    # The magic, not matplotlib.use(): it also installs the hook that shows each cell's
    # figures when the cell ends, exactly as a kernel started without MPLBACKEND has it.
    shell.run_line_magic("matplotlib", "inline")  # type: ignore[attr-defined]
    return True
