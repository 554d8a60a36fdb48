"""Notebook 7 (``jupyter notebook``): the checks of :func:`browser_harness.check_notebook`
for a server started with ``start_lab(..., notebook7=True)``.

Notebook 7 has no status bar, and it renders off-screen cells with ``content-visibility``,
so their text is not in ``innerText``: the kernel's state and the cells' records come from
the notebook's session and model here.
"""

from __future__ import annotations

import json
import time

from browser_harness import (
    KERNEL_TIMEOUT,
    RUN_TIMEOUT,
    LabServer,
    NotebookReport,
    _ran,
    _record,
    _source,
    has_explorer,
    move_sliders,
    output_problems,
    until,
)

# Notebook 7 has no status bar: the kernel's state comes from the notebook's session
_NB7_KERNEL_JS = """() => {
  const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
  const ctx = w && w.sessionContext;
  const k = ctx && ctx.session && ctx.session.kernel;
  return {status: k ? k.status : null, ready: !!(ctx && ctx.isReady)};
}"""


# Notebook 7 renders off-screen cells with ``content-visibility``, so their text is not in
# ``innerText``: the cell records come from the notebook's model instead (same shape as
# ``_CELLS_JS``; widget error boxes are a DOM matter and are checked for visible cells only)
_NB7_CELLS_JS = """() => {
  const w = window.jupyterapp.shell.currentWidget;
  const cells = w.content.model.cells;
  const dom = [...w.node.querySelectorAll('.jp-Notebook .jp-Cell')];
  const text = (t) => Array.isArray(t) ? t.join('') : String(t || '');
  const out = [];
  for (let i = 0; i < cells.length; i++) {
    const c = cells.get(i).toJSON();
    const outputs = c.outputs || [];
    const stderr = [], plain = [];
    for (const o of outputs) {
      if (o.output_type === 'error') stderr.push((o.ename + ': ' + o.evalue).slice(0, 1500));
      if (o.output_type === 'stream' && o.name === 'stderr')
        stderr.push(text(o.text).slice(0, 1500));
      const data = o.data || {};
      if (data['text/plain'] && !data['application/vnd.jupyter.widget-view+json'])
        plain.push(text(data['text/plain']).slice(0, 300));
    }
    const el = dom[i];
    out.push({
      prompt: c.cell_type !== 'code' ? ''
        : (c.execution_count ? `[${c.execution_count}]:` : '[ ]:'),
      stderr, plain,
      widgetErrors: el ? [...el.querySelectorAll('.jupyter-widgets-error-widget')]
        .map(e => e.textContent.slice(0, 300)) : [],
      handles: el ? el.querySelectorAll('.noUi-handle').length : 0,
    });
  }
  return out;
}"""


def _nb7_idle(page) -> bool:
    state = page.evaluate(_NB7_KERNEL_JS)
    return state["ready"] and state["status"] == "idle"


def check_notebook7(page, server: LabServer, rel_path: str) -> NotebookReport:
    """As :func:`check_notebook`, for a server started with ``notebook7=True``: open
    ``notebooks/<rel_path>`` in Notebook 7, run all cells, require no error or stderr, and
    move each explorer's first slider (readout and figure must change)."""
    nb = json.loads((server.root / rel_path).read_text(encoding="utf-8"))
    report = NotebookReport(f"{rel_path} (Notebook 7)", has_explorer(nb))
    try:
        t0 = time.monotonic()
        page.goto(server.url(f"notebooks/{rel_path}"))
        page.wait_for_function(
            "([n]) => { const p = document.querySelector('.jp-NotebookPanel');"
            " return p && p.querySelectorAll('.jp-Notebook .jp-Cell').length === n; }",
            arg=[len(nb["cells"])],
            timeout=KERNEL_TIMEOUT * 1000,
        )
        if not until(page, lambda: _nb7_idle(page), KERNEL_TIMEOUT):
            raise AssertionError(f"kernel not idle: {page.evaluate(_NB7_KERNEL_JS)}")
        report.timings["open"] = time.monotonic() - t0
        t1 = time.monotonic()
        page.evaluate("() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); }")
        expect = [
            i for i, c in enumerate(nb["cells"]) if c["cell_type"] == "code" and _source(c).strip()
        ]

        def finished():
            cells = page.evaluate(_NB7_CELLS_JS)
            done = all(_ran(cells[i]["prompt"]) for i in expect)
            errored = any(c["stderr"] for c in cells)
            running = any(c["prompt"] == "[*]:" for c in cells)
            return cells if (done or errored) and not running and _nb7_idle(page) else None

        cells = until(page, finished, RUN_TIMEOUT)
        if not cells:
            raise AssertionError(f"Run All did not finish in {RUN_TIMEOUT:.0f} s")
        report.timings["run_all"] = time.monotonic() - t1
        if report.explorer:
            until(page, lambda: page.locator(".jp-Cell-outputArea .noUi-handle").count(), 10)
            cells = page.evaluate(_NB7_CELLS_JS)
        report.problems += output_problems(nb, cells)
        if report.explorer and not report.problems:
            if not any(c["handles"] for c in cells):
                report.problems.append("no slider (.noUi-handle) rendered under Notebook 7")
            # the keyboard does not reach the sliders' handles in Notebook 7.6: drag them
            move_sliders(page, nb, report, mouse=True)
            report.problems += [
                p
                for p in output_problems(nb, page.evaluate(_NB7_CELLS_JS))
                if p not in report.problems
            ]
        return report
    finally:
        _record(report)
