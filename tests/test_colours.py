"""The figures' key colour pairs stay apart for readers with a colour-vision deficiency, and
no stored figure is transparent (the site's dark mode would show it black on black).

How "apart" is measured: each colour is passed through colorspacious's simulation of
deuteranopia, protanopia and tritanopia at full severity (Machado, Oliveira and Fernandes
2009: ``sRGB1+CVD`` with ``deuteranomaly``/``protanomaly``/``tritanomaly``, severity 100)
and the two simulated colours are compared in CAM02-UCS (Luo, Cui and Li 2006), the
colour space in which equal distances look equally different; one unit is about one
just-noticeable difference. The threshold, :data:`MIN_DELTA_E`, is 15 units under every
simulation and under normal vision: the course's marks are small (8-point markers, 1.5-point
lines, single 2-degree cells of a map), and small areas need several times the
just-noticeable difference to be told apart at a glance; 15 is what the course's clearly
distinct pairs keep (free and occupied: 72 or more; path and free: 50 or more), while the
pairs a deuteranope confuses fall far below it (tab:green and tab:red: 5).

A pair that fails is marked ``xfail(strict=True)`` in :data:`FAILING_TODAY` with the
colours proposed instead (:data:`PROPOSED`, tested to pass), until a change that re-runs
the notebooks puts them in ``course_lib/plotting/_style.py``; today none fails (start and
goal, the wave's unreached cells and the basin map's reached and collision outcomes took
the proposed colours).
"""

from __future__ import annotations

import base64
import io
import itertools
import json
from pathlib import Path

import matplotlib
import numpy as np
import pytest

colorspacious = pytest.importorskip("colorspacious")

from matplotlib.colors import to_rgb  # noqa: E402

from course_lib.plotting import _style as S  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
MIN_DELTA_E = 15.0
VISIONS = [None, "deuteranomaly", "protanomaly", "tritanomaly"]
VIRIDIS = matplotlib.colormaps["viridis"]


def simulate(colour: object, deficiency: str | None) -> np.ndarray:
    """sRGB (0-1) of ``colour`` as seen with ``deficiency`` at full severity (None: as is)."""
    rgb = np.array(to_rgb(colour))
    if deficiency is None:
        return rgb
    space = {"name": "sRGB1+CVD", "cvd_type": deficiency, "severity": 100}
    return np.clip(colorspacious.cspace_convert(rgb, space, "sRGB1"), 0.0, 1.0)


def distance(a: object, b: object, deficiency: str | None) -> float:
    """CAM02-UCS distance between ``a`` and ``b`` as seen with ``deficiency``."""
    return float(
        colorspacious.deltaE(
            simulate(a, deficiency),
            simulate(b, deficiency),
            input_space="sRGB1",
            uniform_space="CAM02-UCS",
        )
    )


def _pairs(style: dict[str, object]) -> dict[str, tuple[object, object]]:
    pairs = {
        "free/occupied": (style["FREE_COLOR"], style["OCCUPIED_COLOR"]),
        "start/goal": (style["START_COLOR"], style["GOAL_COLOR"]),
        "path/occupied (obstacle)": (style["PATH_COLOR"], style["OCCUPIED_COLOR"]),
        "path/free": (style["PATH_COLOR"], style["FREE_COLOR"]),
        "path/wave obstacle": (style["PATH_COLOR"], style["WAVE_OBSTACLE_COLOR"]),
        "wave obstacle/unreached": (style["WAVE_OBSTACLE_COLOR"], style["WAVE_UNREACHED_COLOR"]),
        "wave obstacle/lowest value": (style["WAVE_OBSTACLE_COLOR"], VIRIDIS(0.0)),
        "wave unreached/highest value": (style["WAVE_UNREACHED_COLOR"], VIRIDIS(1.0)),
    }
    basin = style["BASIN_COLORS"]
    for a, b in itertools.combinations(basin, 2):
        pairs[f"basin {a}/{b}"] = (basin[a], basin[b])
    return pairs


CURRENT = {name: getattr(S, name) for name in dir(S) if name.isupper()}
#: the colours proposed for the pairs that fail: same hue names as the notebooks' prose
#: uses (a green start, a red goal; green reached, red trapped), apart in lightness
PROPOSED = {
    **CURRENT,
    "START_COLOR": "#4daf4a",
    "GOAL_COLOR": "#a50f15",
    "WAVE_UNREACHED_COLOR": "#bdbdbd",
    "BASIN_COLORS": {
        "occupied": "0.25",
        "reached": "#1b9e77",
        "local_minimum": "#e41a1c",
        "collision": "#ffd92f",
        "max_iterations": "#984ea3",
    },
}
#: pairs below the threshold with today's colours, and the change that fixes each
FAILING_TODAY: dict[str, str] = {}


def _worst(a: object, b: object) -> tuple[float, str]:
    return min((distance(a, b, v), v or "normal vision") for v in VISIONS)


def _params():
    for name, (a, b) in _pairs(CURRENT).items():
        marks = []
        if name in FAILING_TODAY:
            marks = [pytest.mark.xfail(strict=True, reason=f"change to {FAILING_TODAY[name]}")]
        yield pytest.param(a, b, id=name, marks=marks)


@pytest.mark.parametrize(("a", "b"), list(_params()))
def test_key_pair_stays_apart_under_colour_vision_deficiencies(a, b):
    worst, vision = _worst(a, b)
    assert worst > MIN_DELTA_E, f"{a} and {b}: {worst:.1f} CAM02-UCS units under {vision}"


@pytest.mark.parametrize("name", sorted(_pairs(PROPOSED)))
def test_proposed_colours_keep_every_pair_apart(name):
    a, b = _pairs(PROPOSED)[name]
    worst, vision = _worst(a, b)
    assert worst > MIN_DELTA_E, f"{name}: {worst:.1f} under {vision}"


def test_the_measure_tells_the_confused_pair_from_the_distinct_one():
    """The yardstick itself: red and green look alike to a deuteranope and not to normal
    vision; black and white stay apart for everyone (oracle: the textbook cases)."""
    assert distance("#d62728", "#2ca02c", None) > 40
    assert distance("#d62728", "#2ca02c", "deuteranomaly") < 10
    assert all(distance("black", "white", v) > 90 for v in VISIONS)
    assert distance("#123456", "#123456", "tritanomaly") == pytest.approx(0.0, abs=1e-9)


def _stored_pngs():
    for path in sorted((REPO / "notebooks").glob("[0-9][0-9]_*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb["cells"]:
            for output in cell.get("outputs", []):
                png = output.get("data", {}).get("image/png")
                if png:
                    yield pytest.param(png, id=f"{path.stem}-{cell.get('id')}")


@pytest.mark.parametrize("png", list(_stored_pngs()))
def test_stored_figures_are_opaque(png):
    from PIL import Image

    data = base64.b64decode("".join(png) if isinstance(png, list) else png)
    rgba = np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
    assert rgba[..., 3].min() == 255, "a transparent figure turns black on the site's dark mode"


def test_the_opacity_check_sees_a_transparent_figure():
    """The check above would catch ``savefig(transparent=True)``."""
    import matplotlib.pyplot as plt
    from PIL import Image

    fig, ax = plt.subplots(figsize=(1, 1))
    ax.plot([0, 1])
    buf = io.BytesIO()
    fig.savefig(buf, format="png", transparent=True)
    plt.close(fig)
    rgba = np.asarray(Image.open(io.BytesIO(buf.getvalue())).convert("RGBA"))
    assert rgba[..., 3].min() < 255
