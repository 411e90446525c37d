"""The registry plugins fill with named component factories."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

from tampkit.components import ComponentContext, ComponentKind

Factory = Callable[[ComponentContext], object]


class UnknownComponentError(LookupError):
    """A config names a component that no loaded plugin registers."""

    def __init__(self, kind: ComponentKind, name: str, available: list[str]) -> None:
        self.kind = kind
        self.name = name
        self.available = available
        options = ", ".join(available) if available else "none installed"
        super().__init__(
            f"no {kind.value} component named {name!r} is registered (available: {options}); "
            f"install or enable the plugin that provides it (see `tampkit --plugins`)"
        )


@dataclass(frozen=True)
class ComponentSpec:
    """One registered component.

    ``params`` is a dataclass describing the component's config parameters
    (with defaults); config values are checked against it before ``factory``
    is called. ``plugin`` is the name of the plugin that registered it.
    """

    kind: ComponentKind
    name: str
    factory: Factory
    params: type | None
    description: str
    plugin: str


class ComponentRegistry:
    """Named factories per component kind.

    Plugins receive one in :func:`tampkit.hookspecs.tampkit_register_components`
    and call :meth:`add`; the core looks components up by the name the config
    gives.
    """

    def __init__(self) -> None:
        self._specs: dict[tuple[ComponentKind, str], ComponentSpec] = {}
        self._current_plugin = "?"

    def registering_for(self, plugin: str) -> ComponentRegistry:
        """Attribute the following :meth:`add` calls to ``plugin``."""
        self._current_plugin = plugin
        return self

    def add(
        self,
        kind: ComponentKind,
        name: str,
        factory: Factory,
        *,
        params: type | None = None,
        description: str = "",
    ) -> None:
        """Register ``factory`` as component ``name`` of ``kind``.

        Raises ``ValueError`` if another plugin already registered that name.
        """
        kind = ComponentKind(kind)
        key = (kind, name)
        if key in self._specs:
            other = self._specs[key].plugin
            raise ValueError(
                f"{kind.value} component {name!r} is registered twice ({other} and {self._current_plugin})"
            )
        self._specs[key] = ComponentSpec(kind, name, factory, params, description, self._current_plugin)

    def get(self, kind: ComponentKind, name: str) -> ComponentSpec:
        """The component ``name`` of ``kind``; raises :class:`UnknownComponentError` listing the registered ones."""
        try:
            return self._specs[(kind, name)]
        except KeyError:
            raise UnknownComponentError(kind, name, self.names(kind)) from None

    def names(self, kind: ComponentKind) -> list[str]:
        """The registered names of ``kind``, sorted."""
        return sorted(name for k, name in self._specs if k is kind)

    def __iter__(self) -> Iterator[ComponentSpec]:
        return iter(sorted(self._specs.values(), key=lambda s: (s.kind.value, s.name)))
