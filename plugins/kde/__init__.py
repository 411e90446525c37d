"""The ``kde`` predicate model (Section 3 of the paper): kernel density
classifiers learned from labelled scenes, one per geometric predicate.

Choose it with ``predicates=kde``; its parameters are in ``conf/predicates/kde.yaml``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tampkit_plugins.kde.params import KdeParams

from tampkit.components import ComponentContext, ComponentKind
from tampkit.hookspecs import hookimpl

if TYPE_CHECKING:
    from tampkit_plugins.kde.model import KdePredicateModel

    from tampkit.registry import ComponentRegistry


def build(context: ComponentContext) -> KdePredicateModel:
    """The factory of ``predicates=kde``."""
    from omegaconf import OmegaConf
    from tampkit_plugins.kde.model import KdePredicateModel

    params = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(KdeParams), dict(context.params)))
    assert isinstance(params, KdeParams)
    return KdePredicateModel.from_params(params)


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register ``predicates=kde``."""
    registry.add(
        ComponentKind.PREDICATE_MODEL,
        "kde",
        build,
        params=KdeParams,
        description="kernel density classifiers learned from labelled scenes (Eqs. 4-6)",
    )
