"""The arm explorer (notebook 01): forward kinematics by joint sliders, inverse kinematics to
a target point, and the tip dragged by the mouse (the arm follows by inverse kinematics)."""

from __future__ import annotations

import math

import ipywidgets as W
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle as CirclePatch

from .. import plotting as P
from .. import scenarios
from .._validate import instance
from ..cspace import collides
from ..geometry import Workspace
from ..kinematics import Arm, UnreachableError
from ._base import Explorer, Problem, _deg, _new_figure, _slider, _toggle

__all__ = ["arm_explorer"]

#: A press this close to the tip (a share of the workspace's span) grabs the tip.
GRAB = 0.06


class _ArmExplorer(Explorer):
    def __init__(self, arm: Arm, workspace: Workspace, pose: tuple[float, float], target):
        self.base = arm.base
        self.workspace = workspace
        xmin, xmax, ymin, ymax = workspace.bounds
        self.span = max(xmax - xmin, ymax - ymin)
        top = float(np.ceil(max(self.span, arm.l1, arm.l2)))
        controls = {
            "alpha_deg": _slider("alpha (deg)", _deg(pose[0]), 0, 360, 1),
            "beta_deg": _slider("beta (deg)", _deg(pose[1]), 0, 360, 1),
            "l1": _slider("l1", arm.l1, 0, top, 0.5, fmt=".1f"),
            "l2": _slider("l2", arm.l2, 0, top, 0.5, fmt=".1f"),
            "x": _slider("target x", target[0], xmin, xmax, 0.5, fmt=".1f"),
            "y": _slider("target y", target[1], ymin, ymax, 0.5, fmt=".1f"),
            "tip_elbow": _toggle("drag elbow", ["up", "down"], "up"),
        }
        fig = _new_figure(5.6, 5.2)
        self.ax = ax = fig.add_subplot()
        P.draw_workspace(workspace, ax=ax, arm=arm, legend=False)
        self.reach = [
            CirclePatch(arm.base, r, fill=False, linestyle=":", edgecolor="0.55", zorder=1)
            for r in arm.reach
        ]
        for c in self.reach:
            ax.add_patch(c)
        self.reach[1].set_label("reach")
        (self.pose_line,) = P.draw_arm(arm, [0.0, 0.0], ax=ax, label="pose (alpha, beta)")
        (self.up_line,) = P.draw_arm(arm, [0.0, 0.0], ax=ax, color="C1", label="IK elbow up")
        (self.down_line,) = P.draw_arm(
            arm, [0.0, 0.0], ax=ax, color="C1", linestyle="--", label="IK elbow down"
        )
        (self.target,) = ax.plot([], [], "x", color="C3", markersize=10, mew=2, label="target")
        (self.wish,) = ax.plot([], [], "o", color="C3", mfc="none", markersize=12, mew=2)
        ax.legend(loc="upper right", fontsize="x-small", framealpha=0.85)
        dynamic = [*self.reach, self.pose_line, self.up_line, self.down_line, self.target]
        dynamic.append(self.wish)
        columns = [["alpha_deg", "beta_deg", "l1", "l2"], ["x", "y", "tip_elbow"]]
        # the keyboard's way to drag the tip: put the target where the tip should go (the
        # target sliders), then this button moves the tip there as a drag would
        self.buttons = {
            "tip_to_target": W.Button(
                description="move the tip to the target",
                tooltip="Put the tip on the target by inverse kinematics (elbow: drag elbow)",
                layout=W.Layout(width="16em"),
            )
        }
        self.buttons["tip_to_target"].on_click(lambda _: self.tip_to_target())
        header = [W.HBox(list(self.buttons.values()))]
        super().__init__(controls, fig, columns=columns, dynamic=dynamic, header=header)
        self._grab: str | None = None
        self.update()

    def arm(self) -> Arm:
        """The arm of the current link lengths (a Problem for a zero length)."""
        l1, l2 = self.value("l1"), self.value("l2")
        if l1 <= 0 or l2 <= 0:
            name = "l1" if l1 <= 0 else "l2"
            raise Problem(f"A link of length 0 is no link: make {name} positive.")
        return Arm(l1, l2, base=self.base)

    def _compute(self) -> str:
        self.wish.set_data([], [])
        for c in self.reach:
            c.set_edgecolor("0.55")
        x, y = self.value("x"), self.value("y")
        self.target.set_data([x], [y])
        for line in (self.pose_line, self.up_line, self.down_line):
            line.set_visible(False)
        arm = self.arm()
        for c, r in zip(self.reach, arm.reach, strict=True):
            c.set_radius(r)
        a = np.radians(self.value("alpha_deg"))
        b = np.radians(self.value("beta_deg"))
        xy = P.arm_xy(arm, [a, b])
        self.pose_line.set_data(xy[:, 0], xy[:, 1])
        self.pose_line.set_visible(True)
        hit = bool(collides(arm, self.workspace, a, b))
        tip = (
            f"Pose (alpha, beta) = ({_deg(a):.1f}, {_deg(b):.1f}) deg: the tip is at "
            f"({xy[2, 0]:.1f}, {xy[2, 1]:.1f}) and the arm "
            + ("collides with an obstacle or a wall" if hit else "is clear of the obstacles")
            + "."
        )
        try:
            qu = np.array(arm.inverse(x, y, elbow="up"), dtype=float)
            qd = np.array(arm.inverse(x, y, elbow="down"), dtype=float)
        except UnreachableError:
            d = float(np.hypot(x - self.base[0], y - self.base[1]))
            lo, hi = arm.reach
            raise Problem(
                f"{tip} Target ({x:.1f}, {y:.1f}) is unreachable: it is {d:.1f} from the base "
                f"and this arm reaches only {lo:.1f} to {hi:.1f}."
            ) from None
        for line, q in ((self.up_line, qu), (self.down_line, qd)):
            xy = P.arm_xy(arm, q)
            line.set_data(xy[:, 0], xy[:, 1])
            line.set_visible(True)
        return (
            f"{tip} Target ({x:.1f}, {y:.1f}): elbow up (alpha, beta) = "
            f"({_deg(qu[0]):.1f}, {_deg(qu[1]):.1f}) deg, elbow down "
            f"({_deg(qd[0]):.1f}, {_deg(qd[1]):.1f}) deg."
        )

    # ------------------------------------------------------------ the mouse
    def on_pointer(self, kind: str, ax: Axes | None, x: float, y: float) -> None:
        """Press near the tip and drag: the tip follows by inverse kinematics (elbow from
        the ``tip_elbow`` toggle). Press elsewhere in the room: the target moves there."""
        if kind == "down":
            self._grab = None
            if ax is not self.ax:
                return
            tip = self.pose_line.get_xydata()[-1] if self.pose_line.get_visible() else None
            near = tip is not None and math.hypot(x - tip[0], y - tip[1]) <= GRAB * self.span
            self._grab = "tip" if near else "target"
        if self._grab is None or ax is not self.ax:
            return
        if self._grab == "target":
            self.set_values(x=x, y=y)
        else:
            self.move_tip(x, y)
        if kind == "up":
            self._grab = None

    def tip_to_target(self) -> None:
        """Put the tip on the target (the ``x``, ``y`` sliders), as dragging the tip there
        does: the keyboard's way to move the tip (the "move the tip to the target" button)."""
        self.move_tip(self.value("x"), self.value("y"))

    def move_tip(self, x: float, y: float) -> None:
        """Put the tip at ``(x, y)`` by inverse kinematics (elbow ``tip_elbow``); a point out
        of reach keeps the pose, rings the reach circles and says why."""
        try:
            arm = self.arm()
        except Problem:
            return
        elbow = self.value("tip_elbow")
        try:
            q = arm.inverse(x, y, elbow=elbow)
        except UnreachableError:
            d = math.hypot(x - self.base[0], y - self.base[1])
            lo, hi = arm.reach
            self.update()
            for c in self.reach:
                c.set_edgecolor("C3")
            self.wish.set_data([x], [y])
            self._show(
                f"The tip cannot reach ({x:.1f}, {y:.1f}): it is {d:.1f} from the base and "
                f"this arm reaches only {lo:.1f} to {hi:.1f} (the dotted circles).",
                False,
            )
            self.render()
            return
        self.set_values(alpha_deg=_deg(q[0]), beta_deg=_deg(q[1]))


def arm_explorer(arm: Arm | None = None, workspace: Workspace | None = None) -> Explorer:
    """Joint sliders (forward kinematics), a target point (both inverse solutions), and the
    tip dragged by the mouse.

    Controls: ``alpha_deg``, ``beta_deg`` (degrees), ``l1``, ``l2``, target ``x``, ``y``
    (workspace units) and ``tip_elbow``. The arm at ``(alpha, beta)`` is drawn in blue; the
    two solutions of ``arm.inverse`` for the target in orange, elbow up solid and elbow down
    dashed. A target outside the reachable annulus (dotted circles) or a zero link length
    is reported on the status line. In the figure: press near the tip and drag, and the arm
    follows by inverse kinematics with the ``tip_elbow`` branch (a point out of reach rings
    the reach circles in red and says so); press elsewhere to move the target there. With
    the keyboard alone: set the target by its sliders, then the button "move the tip to the
    target" (``w.tip_to_target()``) moves the tip there as a drag would. The status line
    gives the pose in degrees, the tip's position, whether the arm collides, and the
    target's two inverse solutions.

    Parameters
    ----------
    arm, workspace : optional
        Default: those of :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer

    Raises
    ------
    TypeError
        For an ``arm`` that is not an Arm, a ``workspace`` that is not a Workspace.

    Examples
    --------
    >>> w = arm_explorer()
    >>> w.controls["x"].value = 99.0
    >>> w.controls["y"].value = 99.0
    >>> w.ok, "unreachable" in w.message
    (False, True)
    >>> w.move_tip(50.0, 70.0)  # straight up from the base (50, 10), 60 away
    >>> w.message.startswith("Pose (alpha, beta) = ("), "the tip is at (50.0, 70.0)" in w.message
    (True, True)
    >>> w.set_values(x=20.0, y=40.0)
    >>> w.tip_to_target()  # the keyboard's drag of the tip
    >>> "the tip is at (20.0, 40.0)" in w.message
    True
    """
    sc = scenarios.DEFAULT
    arm = sc.arm if arm is None else instance("arm", arm, Arm, "an Arm or None")
    workspace = (
        sc.workspace
        if workspace is None
        else instance("workspace", workspace, Workspace, "a Workspace or None")
    )
    if arm == sc.arm:
        pose = tuple(float(v) for v in sc.start_q())
        target = sc.goal
    else:
        pose = (np.pi / 2, np.pi / 2)
        xmin, xmax, ymin, ymax = workspace.bounds
        target = ((xmin + xmax) / 2, (ymin + ymax) / 2)
    return _ArmExplorer(arm, workspace, pose, target)
