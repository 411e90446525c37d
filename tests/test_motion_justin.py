"""The ``ompl`` motion planner with Justin: the working posture reaches the tray scenes, and
with ``arm: auto`` the cups of the row are grasped by the left arm, a cup nearer the right
shoulder by the right arm where it reaches, and by the left arm where the right cannot."""

from __future__ import annotations

from dataclasses import asdict, replace
from typing import Any

import numpy as np
import pytest
from data import motion_plans
from tampkit_plugins.ompl import build
from tampkit_plugins.ompl.params import OmplParams

from tampkit.components import ComponentContext, MotionRequest, StageStatus
from tampkit.model import Pose, Scene


def _plan(scene: Scene, robot: Any, plan: Any) -> Any:
    planner = build(ComponentContext(asdict(OmplParams()), scene, robot, 0))
    return planner.plan(MotionRequest(plan))


def _arms(result: Any) -> list[str]:
    return [step.trajectory.joint_names[0].split("_")[0] for step in result.plan.steps]


@pytest.mark.slow
def test_justin_plans_four_cups_onto_the_tray_and_parks_the_arm() -> None:
    scene, robot = motion_plans.load("tray_a", "justin")
    result = _plan(scene, robot, motion_plans.tray_plan(scene))
    assert result.status is StageStatus.OK, result.failure
    arm = robot.arm(_arms(result)[0])
    for step in result.plan.steps[2::3]:
        assert step.trajectory.waypoints[-1][: len(arm.home)] == pytest.approx(arm.home)


def test_auto_picks_the_left_arm_for_a_cup_of_the_row() -> None:
    scene, robot = motion_plans.load("tray_a", "justin", ["scene.cups=1"])
    left = _plan(scene, robot, motion_plans.pick_and_place(scene, {"cup1": Pose((-0.07, 0.07, 0.74))}))
    assert left.status is StageStatus.OK, left.failure
    assert set(_arms(left)) == {"left"}


def test_auto_takes_the_nearer_arm_where_it_reaches_and_the_other_where_it_does_not() -> None:
    # cup1 stands on the table in front of the tray, right of the middle: nearer Justin's right
    # shoulder, within reach of both arms.
    start = (-0.25, -0.12, 0.72)
    scene, robot = motion_plans.load(
        "tray_a", "justin", ["scene.cups=1", f"scene.objects.cup1.pose.position=[{start[0]},{start[1]},{start[2]}]"]
    )
    shoulders = {
        arm.name: arm.shoulder() for arm in build(ComponentContext(asdict(OmplParams()), scene, robot, 0)).arms
    }
    assert np.linalg.norm(shoulders["right"] - start) < np.linalg.norm(shoulders["left"] - start)
    nearby = _plan(scene, robot, motion_plans.pick_and_place(scene, {"cup1": Pose((-0.25, -0.22, 0.72))}, "table"))
    assert nearby.status is StageStatus.OK, nearby.failure
    assert set(_arms(nearby)) == {"right"}
    # The right arm cannot put it down on the far left of the table: the left arm grasps it instead.
    far_left = motion_plans.pick_and_place(scene, {"cup1": Pose((-0.15, 0.32, 0.72))}, "table")
    right_only = _plan(scene, replace(robot, active_arm="right"), far_left)
    assert right_only.status is StageStatus.FAILED and right_only.failure.reason == "ik_unreachable"
    by_left = _plan(scene, robot, far_left)
    assert by_left.status is StageStatus.OK, by_left.failure
    assert set(_arms(by_left)) == {"left"}
