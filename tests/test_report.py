"""The built-in reporter writes pictures and a self-contained animation of each run's plan."""

from __future__ import annotations

import bisect
import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageColor
from tampkit_plugins.report.animation import frame_times
from tampkit_plugins.report.heatmaps import placement_heatmap
from tampkit_plugins.report.job import robot_lines
from tampkit_plugins.report.pictures import DPI, ROBOT_COLOUR, Canvas

from tampkit import testing
from tampkit.components import PredicateModel, RobotTrack, SimulationResult, StageStatus
from tampkit.mapping import literals_for, log_probability_at
from tampkit.model import Failure, PrimitiveKind, Scene, Stage
from tampkit.results import RunResult, RunStatus
from tampkit.runner import build_driver


def figure(page: str) -> tuple[list[dict], list[dict]]:
    """The first traces and the frames of a ``plan.html``, as its script hands them to plotly."""

    def argument_after(call: str) -> list[dict]:
        start = page.index(",", page.rindex(call)) + 1
        while page[start].isspace():
            start += 1
        value, _ = json.JSONDecoder().raw_decode(page, start)
        return value

    return argument_after("Plotly.newPlot("), argument_after("Plotly.addFrames(")


def offline(path: Path) -> str:
    page = path.read_text()
    assert not re.search(r"<script[^>]*\ssrc=", page) and len(page) > 1_000_000  # the library is inlined
    return page


PLANNED = ["+robot=kuka", "+scene=tray_a", "scene.cups=2", "simulator=none"]
"""Two cups on tray A with the real components, the plan not simulated (no robot track)."""


@pytest.fixture(scope="module")
def planned() -> tuple[Scene, RunResult, PredicateModel]:
    """The scene, the result and the predicate model of a run of :data:`PLANNED`."""
    driver = build_driver(testing.compose([*PLANNED, "output.pictures=false"]), testing.plugin_host(), None)
    result = driver.run()
    assert result.status is RunStatus.SOLVED
    return driver.scene, result, driver.components.predicates


def test_pictures_per_placement_and_an_offline_animation(tmp_path):
    result = testing.run(PLANNED, output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED
    pictures = sorted(p.name for p in (tmp_path / "pictures").glob("*.png"))
    steps = result.geometric_plan.steps
    moves = [f"{i:02d}_{str(s.action).strip('()').replace(' ', '_')}.png" for i, s in enumerate(steps, 1)]
    placed = [name for name, s in zip(moves, steps, strict=True) if s.primitive.kind is PrimitiveKind.MOVE]
    assert pictures == sorted(["00_initial.png", *placed, "final.png"]) and len(placed) == 2
    assert all((tmp_path / "pictures" / p).stat().st_size > 10_000 for p in pictures)
    data, frames = figure(offline(tmp_path / "plan.html"))
    # no robot track: one frame per step, labelled with its action, showing every object
    assert [f["name"] for f in frames] == ["start"] + [
        f"{i}: {s.action}" for i, s in enumerate(result.geometric_plan.steps, 1)
    ]
    assert {t["type"] for f in frames for t in f["data"]} == {"mesh3d"} and len(data) == len(frames[0]["data"])


def test_the_animation_shows_the_robot_carrying_the_cup_as_simulated(tmp_path):
    result = testing.run(["+robot=kuka", "+scene=tray_a", "scene.cups=1"], output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED
    simulation = result.simulation
    track, cup = simulation.robot_track, simulation.tracks["cup1"]
    assert track is not None and track.times[-1] == cup.times[-1]
    cup_at = dict(zip(cup.times, cup.poses, strict=True))
    assert set(track.times) <= set(cup_at)  # the robot is sampled at some of the objects' times
    steps = result.geometric_plan.steps
    grasp = next(i for i, s in enumerate(steps) if s.primitive.kind is PrimitiveKind.GRASP)
    offset = np.linalg.norm(steps[grasp].grasp.object_in_tool.position)
    tool = track.links.index("tool")
    # from the end of the grasp to the release, the tool holds the cup where the grasp put it
    held = [
        i
        for i, t in enumerate(track.times)
        if simulation.step_starts[grasp + 1] <= t <= simulation.step_starts[grasp + 2]
    ]
    gaps = [np.linalg.norm(track.positions[i, tool] - cup_at[track.times[i]].position) for i in held]
    assert len(held) > 3 and max(abs(gap - offset) for gap in gaps) < 0.02
    assert cup_at[track.times[held[-1]]].position != cup_at[track.times[held[0]]].position

    data, frames = figure(offline(tmp_path / "plan.html"))
    samples = sorted({bisect.bisect_right(track.times, t) - 1 for t in frame_times(track.times[-1])})
    assert len(frames) == len(samples) > 10  # one frame per sample of simulated time
    assert frames[0]["name"] == "0.00 s, start" and frames[-1]["name"] == f"{track.times[-1]:.2f} s, end"
    running = {f["name"].split(", ", 1)[1] for f in frames[1:-1]}
    assert running == {"start"} | {f"step {i}: {s.action}" for i, s in enumerate(steps, 1)}
    robot = [t for t in data if t["type"] == "scatter3d"]
    assert robot and all(t["mode"] == "lines+markers" for t in robot)
    # a frame redraws the cup and the robot, where the tracks put them
    moved = [i for i, t in enumerate(data) if t["type"] == "scatter3d" or t["name"] == "cup1"]
    middle = len(frames) // 2
    assert frames[middle]["traces"] == moved and len(frames[middle]["data"]) == len(moved)
    arm = next(t for t in frames[middle]["data"] if "tool" in t.get("hovertext", ()))
    at = arm["hovertext"].index("tool")
    drawn = [arm[axis][at] for axis in "xyz"]
    np.testing.assert_allclose(drawn, track.positions[samples[middle], tool], atol=1e-3)
    tools = [next(t for t in f["data"] if "tool" in t.get("hovertext", ()))["x"][at] for f in frames]
    assert np.ptp(tools) > 0.1  # the arm moves


def test_heatmaps_show_where_each_placement_holds(planned):
    scene, result, model = planned
    index, step = next((i, s) for i, s in enumerate(result.geometric_plan.steps, 1) if s.primitive.kind.value == "move")
    moved = step.action.args[step.primitive.object_arg]
    xs, ys, probabilities, _ = placement_heatmap(model, scene, step.state, result.symbolic_plan.states[index], moved)
    placed = step.state[moved].position
    assert probabilities[np.abs(ys - placed[1]).argmin(), np.abs(xs - placed[0]).argmin()] > 0.8  # where it was put
    assert probabilities[0, 0] < 0.2  # off the tray


def test_a_crowded_placements_heatmap_is_blocked_where_the_cup_would_cut_into_another_object():
    overrides = ["+robot=kuka", "+scene=tray_f", "motion=none", "simulator=none", "output.pictures=false"]
    driver = build_driver(testing.compose(overrides), testing.plugin_host(), None)
    result, model, scene = driver.run(), driver.components.predicates, driver.scene
    assert result.status is RunStatus.SOLVED
    index, step = [(i, s) for i, s in enumerate(result.geometric_plan.steps, 1) if s.primitive.kind.value == "move"][-1]
    moved, state, symbolic = step.action.args[step.primitive.object_arg], step.state, result.symbolic_plan.states[index]
    xs, ys, probabilities, _ = placement_heatmap(model, scene, state, symbolic, moved)

    def cell(x: float, y: float) -> float:
        return float(probabilities[np.abs(ys - y).argmin(), np.abs(xs - x).argmin()])

    wall, placed = state["wall"].position, state[moved].position
    assert np.isnan(cell(wall[0], wall[1]))  # inside the fixed wall
    others = [state[f"cup{k}"].position for k in range(1, 4)]
    assert all(np.isnan(cell(x, y)) for x, y, _ in others)  # on the cups placed before
    # about where it was put, the map shows the probability the state has there
    literals = literals_for(model, scene, symbolic, [moved])
    (at_placed,) = np.exp(log_probability_at(model, scene, state, literals, moved, np.array([placed])))
    row, column = np.abs(ys - placed[1]).argmin(), np.abs(xs - placed[0]).argmin()
    assert at_placed > 0.5 and np.nanmax(probabilities[row - 1 : row + 2, column - 1 : column + 2]) > 0.9 * at_placed
    free = ~np.isnan(probabilities)
    assert 0.05 < free.mean() < 0.6  # the tray is crowded, the table around it free
    # elsewhere the map is Eq. 1 itself (to the KDE's single-precision batches), down to where it shows zero
    grid_x, grid_y = np.meshgrid(xs, ys)
    positions = np.column_stack([grid_x[free], grid_y[free], np.full(free.sum(), placed[2])])
    exact = np.exp(log_probability_at(model, scene, state, literals, moved, positions))
    shown = probabilities[free]
    assert (
        np.allclose(shown[exact >= 1e-3], exact[exact >= 1e-3], rtol=0.02, atol=1e-6)
        and (shown[exact < 1e-3] < 1e-3).all()
    )


def test_output_options_turn_the_files_off(tmp_path):
    testing.run([*PLANNED, "output.pictures=false", "output.animation=false"], output_dir=tmp_path)
    assert (tmp_path / "result.json").exists()
    assert not (tmp_path / "pictures").exists() and not (tmp_path / "plan.html").exists()


@pytest.mark.parametrize("heatmaps", [False, True])
def test_each_picture_is_the_whole_figure_drawn(tmp_path, heatmaps, planned):
    scene, result, model = planned
    states = [result.geometric_plan.initial, *(step.state for step in result.geometric_plan.steps)]
    canvas = Canvas(scene, states, heatmaps=heatmaps)
    for index in (0, 2, len(states) - 1):
        state = states[index]
        heatmap = (
            placement_heatmap(model, scene, state, result.symbolic_plan.states[index], "cup1") if heatmaps else None
        )
        canvas.draw(state, f"state {index}", tmp_path / f"{index}.png", heatmap)
        whole = Canvas(scene, states, heatmaps=heatmaps)
        whole.place(state, f"state {index}", heatmap)
        whole.figure.savefig(tmp_path / f"{index}_whole.png", dpi=DPI)
        pixels, expected = (np.asarray(Image.open(tmp_path / name)) for name in (f"{index}.png", f"{index}_whole.png"))
        np.testing.assert_array_equal(pixels, expected)


def test_the_pictures_show_the_robot_as_the_simulation_had_it(tmp_path):
    overrides = ["+robot=kuka", "+scene=tray_a", "scene.cups=1", "output.animation=false", "output.heatmaps=false"]
    result = testing.run(overrides, output_dir=tmp_path / "robot")
    planned = testing.run([*overrides, "simulator=none"], output_dir=tmp_path / "none")
    plan, simulation = result.geometric_plan, result.simulation
    assert planned.simulation is None and planned.geometric_plan == plan  # the same pictures, without a robot
    track = simulation.robot_track
    lines = robot_lines(simulation, len(plan.steps))
    # the initial state has the first sample, the state after each step the one
    # nearest the next step's start, the last step's the last sample
    ends = [track.times[0], *simulation.step_starts[1:], track.times[-1]]
    tool = track.links.index("tool")
    for drawn, end in zip(lines, ends, strict=True):
        sample = int(np.abs(np.asarray(track.times) - end).argmin())
        assert any(np.allclose(point, track.positions[sample, tool]) for point in drawn)
    move = next(i for i, s in enumerate(plan.steps, 1) if s.primitive.kind is PrimitiveKind.MOVE)
    held = np.linalg.norm(plan.steps[move - 1].grasp.object_in_tool.position)
    cup = plan.steps[move - 1].state["cup1"].position
    assert np.nanmin(abs(np.linalg.norm(lines[move] - cup, axis=1) - held)) < 0.02  # the tool holds the cup

    scene = testing.scene(overrides)
    canvas = Canvas(scene, [plan.initial, *(step.state for step in plan.steps)])
    canvas.figure.canvas.draw()
    height = int(canvas.figure.bbox.height)
    inside = np.zeros((height, int(canvas.figure.bbox.width)), dtype=bool)
    for view in (canvas.top, canvas.side):
        (x0, y0), (x1, y1) = view.bbox.get_points()
        inside[height - int(y1) : height - int(y0) + 1, int(x0) : int(x1) + 1] = True
    grey = np.array([*ImageColor.getrgb(ROBOT_COLOUR), 255])
    for name in ("02_move_cup1_tray.png", "final.png"):
        with_robot, without = (np.asarray(Image.open(tmp_path / run / "pictures" / name)) for run in ("robot", "none"))
        assert np.all(with_robot == grey, axis=-1).sum() > 20 and not np.all(without == grey, axis=-1).any()
        changed = np.any(with_robot != without, axis=-1)
        assert changed.any() and not changed[~inside].any()  # in the views, which keep their limits
    # the worker drew what the whole figure shows with the robot
    canvas.place(plan.steps[move - 1].state, f"after step {move}, {plan.steps[move - 1].action}", robot=lines[move])
    canvas.figure.savefig(tmp_path / "whole.png", dpi=DPI)
    drawn = np.asarray(Image.open(tmp_path / "robot" / "pictures" / "02_move_cup1_tray.png"))
    np.testing.assert_array_equal(drawn, np.asarray(Image.open(tmp_path / "whole.png")))


def test_a_state_the_physics_check_did_not_reach_has_no_robot():
    # a two-link arm sampled at t = 0, 1, 2, 3 s, its tip at x = t; steps start at 0, 1 and 2 s
    positions = np.array([[[0.0, 0.0, 0.0], [t, 0.0, 1.0]] for t in range(4)])
    track = RobotTrack((0.0, 1.0, 2.0, 3.0), ("base", "tip"), (-1, 0), positions)
    done = SimulationResult(StageStatus.OK, states=(), robot_track=track, step_starts=(0.0, 1.0, 2.0))
    lines = robot_lines(done, 3)
    assert lines.shape == (4, 3, 3)  # the chain's two points and a NaN row, for each state
    np.testing.assert_array_equal(lines[:, 1, 0], [0.0, 1.0, 2.0, 3.0])
    failed = dataclasses.replace(
        done, status=StageStatus.FAILED, states=None, failure=Failure(Stage.SIMULATION, "fell", "cup1 fell")
    )
    lines = robot_lines(failed, 3)  # the check failed during step 3: the states after steps 0 to 2 only
    np.testing.assert_array_equal(lines[:3, 1, 0], [0.0, 1.0, 2.0])
    assert np.isnan(lines[3]).all()
    assert robot_lines(dataclasses.replace(done, robot_track=dataclasses.replace(track, parents=())), 3) is None
