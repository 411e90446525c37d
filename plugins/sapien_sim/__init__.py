"""The ``sapien`` simulator: executes geometric plans in SAPIEN physics before the robot does.

Registered through the ``tampkit`` entry-point group like any third-party
plugin. Importing this package only registers the component; SAPIEN is
imported when a simulator is built.
"""

from __future__ import annotations

from tampkit_plugins.sapien_sim.params import SapienParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind
from tampkit.registry import ComponentRegistry


def _build(context: ComponentContext) -> object:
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
