"""Checks of notebook 02 (course_lib/checks/nb02_configuration_space.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import (
    MODELS,
    arm_collides_library,
    arm_collides_link1,
    arm_collides_link2,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    coarse_cspace_link2,
    grid_of,
    links,
)

from course_lib.checks import nb02_configuration_space as nb02
from course_lib.cspace import build_cspace, collides
from course_lib.geometry import Circle, Rectangle, Workspace, segment_point_distance


def segment_hits_line(p, q, center, radius):  # the infinite line, not the segment
    d = q - p
    t = np.dot(center - p, d) / np.dot(d, d)
    return bool(np.linalg.norm(p + t * d - center) <= radius)


def segment_hits_ends(p, q, center, radius):
    return bool(min(np.linalg.norm(p - center), np.linalg.norm(q - center)) <= radius)


def segment_hits_strict(p, q, center, radius):
    d = q - p
    t = np.clip(np.dot(center - p, d) / np.dot(d, d), 0.0, 1.0)
    return bool(np.linalg.norm(p + t * d - center) < radius)


def segment_hits_library(p, q, center, radius):
    from course_lib.geometry import Circle

    return bool(Circle(tuple(center), radius).segment_hits(p, q))


def segment_hits_distance(p, q, center, radius):
    return bool(segment_point_distance(p, q, center) <= radius)


def arm_collides_no_walls(arm, workspace, alpha, beta):
    base, elbow, tip = links(arm, alpha, beta)
    return any(
        bool(ob.segment_hits(base, elbow) or ob.segment_hits(elbow, tip))
        for ob in workspace.obstacles
    )


def arm_collides_walls_only(arm, workspace, alpha, beta):
    return bool(Workspace(workspace.bounds).segment_collides(*links(arm, alpha, beta)[1:])) or (
        bool(Workspace(workspace.bounds).segment_collides(*links(arm, alpha, beta)[:2]))
    )


def coarse_cspace_transposed(arm, workspace, resolution_deg):
    return grid_of(arm, workspace, resolution_deg, MODELS["arm_collides"]).T


def coarse_cspace_endpoint(arm, workspace, resolution_deg):  # 0..360 deg inclusive
    return grid_of(arm, workspace, resolution_deg, MODELS["arm_collides"], n_extra=1)


def coarse_cspace_degrees(arm, workspace, resolution_deg):  # i * d in degrees, not radians
    n = round(360 / resolution_deg)
    return np.array(
        [
            [
                MODELS["arm_collides"](arm, workspace, i * resolution_deg, j * resolution_deg)
                for j in range(n)
            ]
            for i in range(n)
        ]
    )


def coarse_cspace_library(arm, workspace, resolution_deg):
    return build_cspace(arm, workspace, resolution_deg).occupied


def coarse_cspace_vectorised_library(arm, workspace, resolution_deg):
    a = np.radians(np.arange(round(360 / resolution_deg)) * resolution_deg)
    return collides(arm, workspace, a[:, None], a[None, :])


def coarse_cspace_no_return(arm, workspace, resolution_deg):
    grid_of(arm, workspace, resolution_deg, MODELS["arm_collides"])


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "segment_hits_circle": [
        (segment_hits_line, "clamp"),
        (segment_hits_ends, "middle of the segment"),
        (segment_hits_strict, "Touching counts"),
        (segment_hits_library, "calls `Circle.segment_hits`"),
        (segment_hits_distance, "calls `segment_point_distance`"),
    ],
    "arm_collides": [
        (arm_collides_link2, "link 1 (base to elbow)"),
        (arm_collides_link1, "link 2"),
        (arm_collides_no_walls, "leaves the workspace box"),
        (arm_collides_walls_only, "touches the"),
        (arm_collides_library, "calls `collides`"),
    ],
    "coarse_cspace": [
        (coarse_cspace_transposed, "transposed"),
        (coarse_cspace_endpoint, "360 deg is the same"),
        (coarse_cspace_link2, "link 1"),
        (coarse_cspace_degrees, "from degrees to radians"),
        (coarse_cspace_library, "calls `build_cspace`"),
        (coarse_cspace_vectorised_library, "calls `collides`"),
        (coarse_cspace_no_return, "forget `return`"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("02_configuration_space", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_cspace_check_has_no_near_ties():
    """No configuration of the 30/15 deg grids is within 1e-6 of touching anything, so any
    correct implementation (own geometry, other float order) agrees cell for cell."""
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    eps = 1e-6

    def grown(e):
        obstacles = []
        for ob in ws.obstacles:
            if isinstance(ob, Circle):
                obstacles.append(Circle(ob.center, ob.radius + e))
            else:
                obstacles.append(Rectangle(ob.xmin - e, ob.xmax + e, ob.ymin - e, ob.ymax + e))
        x0, x1, y0, y1 = ws.bounds
        return Workspace((x0 + e, x1 - e, y0 + e, y1 - e), obstacles)

    for res in (30, 15):
        plain = build_cspace(arm, ws, res).occupied
        assert np.array_equal(plain, build_cspace(arm, grown(eps), res).occupied)
        assert np.array_equal(plain, build_cspace(arm, grown(-eps), res).occupied)


def test_collision_configs_cover_every_kind_of_collision():
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    reasons = {nb02._collision_reason(arm, ws, a, b) for a, b in nb02._collide_configs()}
    for words in ("link 1 (base to elbow) touches the circle", "link 2 touches", "link 2 leaves"):
        assert any(words in r for r in reasons), reasons
    assert "both links stay inside the box and clear of the obstacles" in reasons
