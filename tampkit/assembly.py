"""Building the components a config names, with their parameters checked."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException, ValidationError

from tampkit.components import COMPONENT_PROTOCOLS, ComponentContext, ComponentKind
from tampkit.errors import InputError
from tampkit.plugins import PluginLoadError
from tampkit.registry import ComponentRegistry, ComponentSpec, UnknownComponentError

DISABLED = "none"
"""The component name that skips an optional stage (motion or simulation)."""

OPTIONAL_KINDS = frozenset({ComponentKind.MOTION_PLANNER, ComponentKind.SIMULATOR})


def checked_params(spec: ComponentSpec, params: Mapping[str, Any]) -> dict[str, Any]:
    """``params`` merged over the defaults of the component's schema.

    Raises :class:`InputError` naming the key when one is unknown or of the
    wrong type.
    """
    prefix = f"{spec.kind.value}.params"
    if spec.params is None:
        if params:
            raise InputError(f"{prefix}: {spec.kind.value} {spec.name!r} takes no parameters, got {sorted(params)}")
        return {}
    try:
        merged = OmegaConf.merge(OmegaConf.structured(spec.params), dict(params))
    except ValidationError as error:  # a known key with a value of the wrong type
        raise InputError(f"{prefix}.{error.full_key}: {str(error).splitlines()[0]}") from None
    except OmegaConfBaseException as error:
        known = ", ".join(f.name for f in dataclasses.fields(spec.params))
        first_line = str(error).splitlines()[0]
        raise InputError(f"{prefix} of {spec.kind.value} {spec.name!r}: {first_line} (known: {known})") from None
    result = OmegaConf.to_container(merged, resolve=True)
    assert isinstance(result, dict)
    return {str(k): v for k, v in result.items()}


def build_component(
    registry: ComponentRegistry, kind: ComponentKind, name: str, params: Mapping[str, Any], context: ComponentContext
) -> object | None:
    """The component ``name`` of ``kind`` built for this run, or ``None`` when
    an optional stage is disabled with the name ``none``. Raises
    :class:`InputError` for a name no plugin registered and
    :class:`PluginLoadError` when the plugin builds what is not a ``kind``."""
    if kind in OPTIONAL_KINDS and name == DISABLED:
        return None
    try:
        spec = registry.get(kind, name)
    except UnknownComponentError as error:
        raise InputError(f"{kind.value}={name}: {error}") from None
    component = spec.factory(dataclasses.replace(context, params=checked_params(spec, params)))
    protocol = COMPONENT_PROTOCOLS[kind]
    if not isinstance(component, protocol):
        raise PluginLoadError(
            f"{kind.value} {name!r} from plugin {spec.plugin!r} built a {type(component).__name__}, "
            f"which lacks the methods of {protocol.__name__}"
        )
    return component
