"""build_cspace: growth with resolution, against naive per-configuration loops, and memory.

Baselines, measured in the same run:
- "naive loop": one Python call of the exact (scalar) collision test per configuration,
  the way a first implementation does it;
- "PythonRobotics-style": a loop per configuration that samples points along each link and
  checks each against the obstacle (AtsushiSakai/PythonRobotics ArmNavigation does this).
"""

from __future__ import annotations

import math
import time

import numpy as np
from _timing import Row, median_time, peak_memory

from course_lib import Arm, Circle, Workspace, build_cspace

ARM = Arm(35, 35, base=(50, 10))
WS = Workspace(obstacles=[Circle((40, 55), 8)])


def _naive_collides(arm: Arm, ws: Workspace, a: float, b: float) -> bool:
    bx, by = arm.base
    ex, ey = bx + arm.l1 * math.cos(a), by + arm.l1 * math.sin(a)
    tx, ty = ex + arm.l2 * math.cos(a - b), ey + arm.l2 * math.sin(a - b)
    xmin, xmax, ymin, ymax = ws.bounds
    for x, y in ((ex, ey), (tx, ty)):
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            return True
    for c in ws.obstacles:
        for (px, py), (qx, qy) in (((bx, by), (ex, ey)), ((ex, ey), (tx, ty))):
            dx, dy = qx - px, qy - py
            t = ((c.center[0] - px) * dx + (c.center[1] - py) * dy) / (dx * dx + dy * dy)
            t = min(1.0, max(0.0, t))
            if math.hypot(px + t * dx - c.center[0], py + t * dy - c.center[1]) <= c.radius:
                return True
    return False


def naive_cspace(n: int) -> np.ndarray:
    occ = np.zeros((n, n), dtype=bool)
    for i in range(n):
        for j in range(n):
            occ[i, j] = _naive_collides(ARM, WS, 2 * math.pi * i / n, 2 * math.pi * j / n)
    return occ


def robotics_style_cspace(n: int, samples: int = 20) -> np.ndarray:
    occ = np.zeros((n, n), dtype=bool)
    c = WS.obstacles[0]
    for i in range(n):
        for j in range(n):
            a, b = 2 * math.pi * i / n, 2 * math.pi * j / n
            elbow, tip = ARM.forward(a, b)
            pts = [np.asarray(ARM.base) + (elbow - ARM.base) * k / samples for k in range(samples)]
            pts += [elbow + (tip - elbow) * k / samples for k in range(samples + 1)]
            hit = False
            for p in pts:
                if not (0 <= p[0] <= 100 and 0 <= p[1] <= 100):
                    hit = True
                    break
                if math.hypot(p[0] - c.center[0], p[1] - c.center[1]) <= c.radius:
                    hit = True
                    break
            occ[i, j] = hit
    return occ


def _once(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def run() -> tuple[str, list[Row]]:
    rows: list[Row] = []
    # the naive loop at 1 deg is checked once for equality and timed once (it takes a while)
    for res in (4.0, 2.0, 1.0, 0.5, 0.25):
        n = round(360 / res)
        t = median_time(lambda res=res: build_cspace(ARM, WS, resolution_deg=res), repeat=7)
        if res == 1.0:
            occ_naive = naive_cspace(n)
            t_naive_1 = median_time(lambda n=n: naive_cspace(n), repeat=3)
            agree = np.array_equal(occ_naive, build_cspace(ARM, WS, resolution_deg=1).occupied)
            rows.append(
                Row(
                    f"build_cspace {res:g} deg ({n}x{n})",
                    t,
                    "naive loop (median of 3)",
                    t_naive_1,
                    f"same grid: {agree}",
                )
            )
        else:
            rows.append(Row(f"build_cspace {res:g} deg ({n}x{n})", t, note=f"{n * n:,} cells"))
    t_vec_100 = median_time(lambda: build_cspace(ARM, WS, resolution_deg=3.6))
    t_rs_100 = _once(lambda: robotics_style_cspace(100))
    rows.append(
        Row("build_cspace 3.6 deg (100x100)", t_vec_100, "PythonRobotics-style (1 run)", t_rs_100)
    )
    t_naive_100 = _once(lambda: naive_cspace(100))
    rows.append(
        Row("build_cspace 3.6 deg (100x100)", t_vec_100, "naive loop (median of 3)", t_naive_100)
    )

    cs, peak = peak_memory(lambda: build_cspace(ARM, WS, resolution_deg=0.25))
    result = cs.occupied.nbytes
    rows.append(
        Row(
            "build_cspace 0.25 deg, peak memory",
            median_time(lambda: None, repeat=1),
            note=f"peak {peak / 2**20:.1f} MiB traced, of which result {result / 2**20:.1f} MiB; "
            f"{(peak - result) / 2**20:.1f} MiB beyond the result",
        )
    )
    return "Configuration space (Arm(35, 35, base=(50, 10)), one circle)", rows


if __name__ == "__main__":
    from _timing import print_table

    print_table(*run())
