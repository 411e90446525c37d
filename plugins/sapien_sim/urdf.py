"""Loading a robot's URDF into a physics-only SAPIEN scene.

SAPIEN's loader needs a render device for ``<visual>`` elements, so they are
stripped first; mesh paths are made absolute so the stripped copy can live
in a temporary directory.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import sapien
import sapien.physx as physx

from tampkit.errors import InputError


@dataclass(frozen=True)
class Mimic:
    """A joint coupled to another: its position is ``multiplier * leader + offset``."""

    joint: str
    leader: str
    multiplier: float
    offset: float


def mimic_joints(path: Path) -> tuple[Mimic, ...]:
    """The ``<mimic>`` couplings of the URDF at ``path`` (SAPIEN's loader ignores them).

    Raises :class:`InputError` naming the file and joint when one is malformed.
    """
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as error:
        raise InputError(f"robot URDF {path}: {error}") from error
    couplings = []
    for joint in root.iter("joint"):
        element = joint.find("mimic")
        if element is None:
            continue
        name, leader = joint.get("name", ""), element.get("joint")
        if not leader:
            raise InputError(f"robot URDF {path}: joint {name!r}: <mimic> names no joint")
        try:
            multiplier = float(element.get("multiplier", "1"))
            offset = float(element.get("offset", "0"))
        except ValueError as error:
            raise InputError(f"robot URDF {path}: joint {name!r}: bad <mimic> number: {error}") from error
        couplings.append(Mimic(name, leader, multiplier, offset))
    return tuple(couplings)


def stripped_urdf(path: Path) -> str:
    """The URDF at ``path`` without ``<visual>`` elements and with absolute mesh paths.

    Raises :class:`InputError` naming the file when it does not parse.
    """
    try:
        tree = ET.parse(path)
    except (OSError, ET.ParseError) as error:
        raise InputError(f"robot URDF {path}: {error}") from error
    root = tree.getroot()
    for link in root.iter("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith("package://"):
            raise InputError(f"robot URDF {path}: mesh {filename!r} uses package://; give a path relative to the URDF")
        mesh_path = Path(filename.removeprefix("file://"))
        if not mesh_path.is_absolute():
            mesh_path = path.parent / mesh_path
        if not mesh_path.exists():
            raise InputError(f"robot URDF {path}: mesh file {filename!r} not found")
        mesh.set("filename", str(mesh_path.resolve()))
    return ET.tostring(root, encoding="unicode")


def load_articulation(scene: sapien.Scene, path: Path, *, fix_root: bool = True) -> physx.PhysxArticulation:
    """Load the URDF at ``path`` into ``scene`` without its visuals."""
    with tempfile.TemporaryDirectory(prefix="tampkit-urdf-") as folder:
        copy = Path(folder) / path.name
        copy.write_text(stripped_urdf(path))
        loader = scene.create_urdf_loader()
        loader.fix_root_link = fix_root
        articulation = loader.load(str(copy))
    if articulation is None:
        raise InputError(f"robot URDF {path}: SAPIEN could not build an articulation from it")
    return articulation
