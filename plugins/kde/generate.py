"""The generator of labelled "natural" scenes and the shipped datasets.

Each scene has the table, a tray (with up to three obstacles on it) or a
saucer, and two upright cups arranged as people and robot programs leave
them: standing on the table, on the tray or saucer (most with the whole
base on it, some set down across its rim), beside an edge or another cup, against an obstacle, held in the air
(some just above a surface), held over or nested in the other cup. Every
ordered pair (cup, other object) of an admitted type is labelled with the
rules of :mod:`tampkit_plugins.kde.labelling`, and the datasets are drawn
from the pooled examples with exactly the requested numbers of positives and
negatives.

Regenerate the shipped datasets (bit-identical for the same seed)::

    python -m tampkit_plugins.kde.generate --seed 0
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tampkit_plugins.kde.dataset import DATA_DIR, LabelledDataset, save_dataset
from tampkit_plugins.kde.labelling import CONTACT_GAP, NEST_RISE, RULES, Body, centre_over, interpenetrate

from tampkit.features import object_pair_features
from tampkit.model import Pose, Shape, WorldObject

MANIFEST = "datasets.json"

TABLE = WorldObject("table", "table", (1.0, 0.8, 0.72))
TRAY = WorldObject("tray", "tray", (0.40, 0.30, 0.02))
SAUCER = WorldObject("saucer", "saucer", (0.16, 0.16, 0.015))
CUP_SIZE = (0.08, 0.08, 0.10)


@dataclass(frozen=True)
class PredicateTarget:
    """How many positive and negative examples of a predicate to draw, and
    the types its second argument admits (the first is always a cup)."""

    positives: int
    negatives: int
    second_types: tuple[str, ...]


PAPER_TARGETS = {
    "above": PredicateTarget(328, 1672, ("cup", "tray", "saucer")),
    "touching": PredicateTarget(384, 1872, ("cup", "tray", "saucer", "table")),
}
"""The paper's dataset sizes (Section 5)."""


@dataclass(frozen=True)
class GeneratorSpec:
    """What the generator draws: the number of scenes pooled, the targets
    per predicate, and the probability of a saucer scene instead of a tray."""

    scenes: int = 3000
    targets: dict[str, PredicateTarget] = field(default_factory=lambda: dict(PAPER_TARGETS))
    saucer_share: float = 0.25


@dataclass
class _Scene:
    objects: list[WorldObject]
    poses: dict[str, Pose]

    def bodies(self, skip: str = "") -> Iterator[Body]:
        for obj in self.objects:
            if obj.name != skip:
                yield Body.of(obj, self.poses[obj.name])

    def fits(self, obj: WorldObject, pose: Pose) -> bool:
        body = Body.of(obj, pose)
        return not any(interpenetrate(body, other) for other in self.bodies(skip=obj.name))

    def add(self, obj: WorldObject, pose: Pose) -> None:
        self.objects.append(obj)
        self.poses[obj.name] = pose


def _cup(name: str) -> WorldObject:
    return WorldObject(name, "cup", CUP_SIZE, Shape.CUP, movable=True, properties=("stackable",))


def _find(scene: _Scene, name: str) -> WorldObject:
    return next(o for o in scene.objects if o.name == name)


def _top(scene: _Scene, name: str) -> float:
    obj = _find(scene, name)
    return scene.poses[name].position[2] + obj.size[2]


def _in_footprint(rng: np.random.Generator, scene: _Scene, name: str, inset: float) -> tuple[float, float]:
    """A random point of an object's footprint shrunk by ``inset`` on every side."""
    obj = _find(scene, name)
    x, y, _ = scene.poses[name].position
    hx, hy = max(obj.size[0] / 2 - inset, 0.0), max(obj.size[1] / 2 - inset, 0.0)
    return float(x + rng.uniform(-hx, hx)), float(y + rng.uniform(-hy, hy))


def _beside(rng: np.random.Generator, scene: _Scene, name: str, distance: float) -> tuple[float, float]:
    """A random point ``distance`` outside the edge of an object's footprint (its circle for a round object)."""
    obj = _find(scene, name)
    x, y, _ = scene.poses[name].position
    hx, hy = obj.size[0] / 2 + distance, obj.size[1] / 2 + distance
    if obj.shape in (Shape.CUP, Shape.CYLINDER):
        angle = rng.uniform(0, 2 * math.pi)
        return float(x + hx * math.cos(angle)), float(y + hx * math.sin(angle))
    side = rng.integers(4)
    along = rng.uniform(-1, 1)
    if side < 2:
        return float(x + (hx if side == 0 else -hx)), float(y + along * (hy - distance))
    return float(x + along * (hx - distance)), float(y + (hy if side == 2 else -hy))


def _edge_gap(rng: np.random.Generator) -> float:
    """How far from an edge a cup put beside a tray, saucer or obstacle stands:
    near it but clearly apart (natural scenes rarely leave a cup pressed
    against the side of a tray, or millimetres from it)."""
    return float(rng.uniform(0.02, 0.06))


def _place_cup(rng: np.random.Generator, scene: _Scene, cup: WorldObject, mode: str, support: str) -> bool:
    """Try to put ``cup`` in the scene as ``mode`` says; False if the draw collides."""
    radius = cup.size[0] / 2
    other = next((o.name for o in scene.objects if o.type == "cup"), None)
    obstacles = [o.name for o in scene.objects if o.type == "obstacle"]
    table_top = _top(scene, "table")
    if mode == "on_support":
        # Set down properly (the whole base on the support) or carelessly across its rim.
        if rng.random() < 0.7:
            x, y = _in_footprint(rng, scene, support, radius)
        else:
            x, y = _beside(rng, scene, support, -rng.uniform(-0.5 * radius, 0.25 * radius))
        z = _top(scene, support)
    elif mode == "on_table":
        x, y = _in_footprint(rng, scene, "table", radius)
        z = table_top
    elif mode == "beside_support":
        x, y = _beside(rng, scene, support, radius + _edge_gap(rng))
        z = table_top
    elif mode == "held_over_support":
        x, y = _in_footprint(rng, scene, support, radius)
        z = _top(scene, support) + rng.uniform(0.01, 0.25)
    elif mode == "just_above_support":
        x, y = _in_footprint(rng, scene, support, radius)
        z = _top(scene, support) + rng.uniform(0.01, 0.04)
    elif mode == "held_over_table":
        x, y = _in_footprint(rng, scene, "table", 0.0)
        z = table_top + rng.uniform(0.01, 0.3)
    elif mode in ("nested", "held_over_cup", "beside_cup_touching", "beside_cup_near") and other is not None:
        ox, oy, oz = scene.poses[other].position
        if mode == "nested":
            angle, offset = rng.uniform(0, 2 * math.pi), rng.uniform(0, 0.003)
            rise = NEST_RISE + rng.uniform(0.0, CONTACT_GAP / 2)
            x, y, z = ox + offset * math.cos(angle), oy + offset * math.sin(angle), oz + rise
        elif mode == "held_over_cup":
            angle, offset = rng.uniform(0, 2 * math.pi), rng.uniform(0, 0.8 * radius)
            x, y, z = (
                ox + offset * math.cos(angle),
                oy + offset * math.sin(angle),
                oz + CUP_SIZE[2] + rng.uniform(0.01, 0.15),
            )
        else:
            gap = rng.uniform(0.0, CONTACT_GAP / 2) if mode == "beside_cup_touching" else rng.uniform(0.02, 0.06)
            angle = rng.uniform(0, 2 * math.pi)
            x, y, z = ox + (2 * radius + gap) * math.cos(angle), oy + (2 * radius + gap) * math.sin(angle), oz
    elif mode == "beside_obstacle" and obstacles:
        x, y = _beside(rng, scene, str(rng.choice(obstacles)), radius + _edge_gap(rng))
        z = _top(scene, support)
        if not centre_over(Body.of(cup, Pose((x, y, z))), Body.of(_find(scene, support), scene.poses[support])):
            return False
    else:
        return False
    pose = Pose((x, y, z))
    if not scene.fits(cup, pose):
        return False
    scene.add(cup, pose)
    return True


FIRST_CUP_MODES = {
    "on_support": 0.4,
    "on_table": 0.25,
    "beside_support": 0.06,
    "held_over_support": 0.1,
    "just_above_support": 0.05,
    "held_over_table": 0.05,
    "beside_obstacle": 0.03,
}
SECOND_CUP_MODES = {
    **FIRST_CUP_MODES,
    "nested": 0.12,
    "held_over_cup": 0.08,
    "beside_cup_touching": 0.04,
    "beside_cup_near": 0.04,
}


def _draw(rng: np.random.Generator, modes: dict[str, float]) -> str:
    names = list(modes)
    weights = np.array([modes[n] for n in names])
    return names[int(rng.choice(len(names), p=weights / weights.sum()))]


OBSTACLES = (
    ((0.10, 0.10, 0.05), Shape.BOX),
    ((0.40, 0.10, 0.04), Shape.BOX),
    ((0.40, 0.16, 0.04), Shape.BOX),
    ((0.40, 0.18, 0.04), Shape.BOX),
    ((0.05, 0.12, 0.04), Shape.BOX),
    ((0.04, 0.10, 0.04), Shape.BOX),
)
"""The clutter put on trays: the sizes and shapes of the fixed objects of the cluttered trays
(``conf/scene/tray_b.yaml`` to ``tray_f.yaml``: a block, walls across the tray, posts)."""


def _obstacle(rng: np.random.Generator, index: int) -> WorldObject:
    size, shape = OBSTACLES[int(rng.integers(len(OBSTACLES)))]
    return WorldObject(f"obstacle{index}", "obstacle", size, shape)


def natural_scene(rng: np.random.Generator, spec: GeneratorSpec) -> _Scene | None:
    """One random scene, or None when its draws keep colliding."""
    scene = _Scene([TABLE], {"table": Pose((0.0, 0.0, 0.0))})
    support = SAUCER if rng.random() < spec.saucer_share else TRAY
    margin = 0.12
    x = rng.uniform(-TABLE.size[0] / 2 + support.size[0] / 2 + margin, TABLE.size[0] / 2 - support.size[0] / 2 - margin)
    y = rng.uniform(-TABLE.size[1] / 2 + support.size[1] / 2 + margin, TABLE.size[1] / 2 - support.size[1] / 2 - margin)
    scene.add(support, Pose((x, y, TABLE.size[2])))
    if support is TRAY:
        for index in range(int(rng.choice(4, p=[0.4, 0.25, 0.2, 0.15]))):
            obstacle = _obstacle(rng, index + 1)
            for _ in range(20):
                free_x, free_y = (max(t - o, 0.0) / 2 for t, o in zip(TRAY.size[:2], obstacle.size[:2], strict=False))
                ox, oy = x + rng.uniform(-free_x, free_x), y + rng.uniform(-free_y, free_y)
                pose = Pose((ox, oy, _top(scene, "tray")))
                if scene.fits(obstacle, pose):
                    scene.add(obstacle, pose)
                    break
    for cup, modes in ((_cup("cup2"), FIRST_CUP_MODES), (_cup("cup"), SECOND_CUP_MODES)):
        if not any(_place_cup(rng, scene, cup, _draw(rng, modes), support.name) for _ in range(30)):
            return None
    return scene


def labelled_pairs(scene: _Scene, predicate: str, second_types: Sequence[str]) -> Iterator[tuple[np.ndarray, bool]]:
    """The 17-D vector and label of every (cup, other object) pair of a scene."""
    rule: Callable[[Body, Body], bool] = RULES[predicate]
    for a in scene.objects:
        if a.type != "cup":
            continue
        for b in scene.objects:
            if b.name == a.name or b.type not in second_types:
                continue
            pose_a, pose_b = scene.poses[a.name], scene.poses[b.name]
            yield object_pair_features(a, pose_a, b, pose_b), rule(Body.of(a, pose_a), Body.of(b, pose_b))


def generate(seed: int, spec: GeneratorSpec | None = None) -> dict[str, LabelledDataset]:
    """Datasets for every predicate of ``spec``, reproducible from ``seed``."""
    spec = spec or GeneratorSpec()
    rng = np.random.default_rng(seed)
    pools: dict[str, tuple[list[np.ndarray], list[np.ndarray]]] = {name: ([], []) for name in spec.targets}
    drawn = 0
    while drawn < spec.scenes:
        scene = natural_scene(rng, spec)
        if scene is None:
            continue
        drawn += 1
        for name, target in spec.targets.items():
            for features, label in labelled_pairs(scene, name, target.second_types):
                pools[name][0 if label else 1].append(features)
    datasets = {}
    for name, target in spec.targets.items():
        positives, negatives = pools[name]
        if len(positives) < target.positives or len(negatives) < target.negatives:
            raise ValueError(
                f"{spec.scenes} scenes gave {len(positives)}/{len(negatives)} {name} examples, "
                f"fewer than the {target.positives}/{target.negatives} asked for: draw more scenes"
            )
        pick_pos = np.sort(rng.choice(len(positives), target.positives, replace=False))
        pick_neg = np.sort(rng.choice(len(negatives), target.negatives, replace=False))
        datasets[name] = LabelledDataset(np.array(positives)[pick_pos], np.array(negatives)[pick_neg])
    return datasets


def write(seed: int, directory: Path, spec: GeneratorSpec | None = None) -> dict[str, Path]:
    """Generate the datasets into ``directory`` (one ``<predicate>.csv`` each, plus a manifest)."""
    spec = spec or GeneratorSpec()
    paths = {}
    manifest: dict[str, object] = {"seed": seed, "scenes": spec.scenes, "predicates": {}}
    for name, dataset in generate(seed, spec).items():
        paths[name] = directory / f"{name}.csv"
        save_dataset(paths[name], dataset)
        manifest["predicates"][name] = {  # type: ignore[index]
            "file": paths[name].name,
            "positives": len(dataset.positives),
            "negatives": len(dataset.negatives),
        }
    (directory / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n")
    return paths


def main(argv: Sequence[str] | None = None) -> None:
    """Command line: ``python -m tampkit_plugins.kde.generate [--seed N] [--out DIR]``."""
    parser = argparse.ArgumentParser(description="Generate the labelled datasets of the learned predicates.")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0, the shipped datasets)")
    parser.add_argument("--out", type=Path, default=DATA_DIR, help=f"output directory (default {DATA_DIR})")
    parser.add_argument("--scenes", type=int, default=GeneratorSpec.scenes, help="scenes to pool examples from")
    args = parser.parse_args(argv)
    for name, path in write(args.seed, args.out, GeneratorSpec(scenes=args.scenes)).items():
        print(f"{name}: {path}")


if __name__ == "__main__":
    main()
