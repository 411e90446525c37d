"""The ``sapien`` simulator: executes geometric plans in SAPIEN physics before the robot does.

Registered through the ``tampkit`` entry-point group like any third-party
plugin. Importing this package only registers the component; SAPIEN is
imported when a simulator is built.
"""

from __future__ import annotations

import warnings

from tampkit_plugins.sapien_sim.params import SapienParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind
from tampkit.registry import ComponentRegistry


def _build(context: ComponentContext) -> object:
    with warnings.catch_warnings():
        # Physics needs no Vulkan; SAPIEN's fallback notice is noise on machines without a GPU.
        warnings.filterwarnings("ignore", message="Failed to find system libvulkan")
        from tampkit_plugins.sapien_sim.simulator import make_simulator

    return make_simulator(context)


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register simulator ``sapien``."""
    registry.add(
        ComponentKind.SIMULATOR,
        "sapien",
        _build,
        params=SapienParams,
        description="SAPIEN physics (CPU): executes each step, checks contacts, tipping, falls and poses",
    )
