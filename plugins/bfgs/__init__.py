"""The ``bfgs`` geometry optimiser (Sections 2-3 of the paper): maximise
``Pr(S|G)`` over the placed objects' poses with BFGS, random restarts from
positive examples, masks for geometric backtracking, FCL collision checks.

Choose it with ``optimiser=bfgs``; its parameters are in ``conf/optimiser/bfgs.yaml``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from tampkit_plugins.bfgs.params import BfgsParams

from tampkit.components import ComponentContext, ComponentKind
from tampkit.errors import InputError
from tampkit.hookspecs import hookimpl

if TYPE_CHECKING:
    from tampkit_plugins.bfgs.optimiser import BfgsOptimiser

    from tampkit.registry import ComponentRegistry


def build(context: ComponentContext) -> BfgsOptimiser:
    """The factory of ``optimiser=bfgs``."""
    from tampkit_plugins.bfgs.optimiser import BfgsOptimiser

    params = BfgsParams(**context.params)
    not_finite = [f"{k}={v}" for k, v in vars(params).items() if isinstance(v, float) and not math.isfinite(v)]
    if not_finite:
        raise InputError(f"optimiser.params: {', '.join(not_finite)}: must be a finite number")
    if min(params.restarts, params.max_iterations, params.evaluations) < 1 or params.patience < 0:
        raise InputError(
            "optimiser.params: restarts, max_iterations and evaluations must be at least 1, patience at least 0"
        )
    if not 0.0 < params.target <= 1.0 or params.mask_scale <= 0 or not 0.0 < params.mask_limit < 1.0:
        raise InputError("optimiser.params: target must lie in (0, 1], mask_scale > 0, mask_limit in (0, 1)")
    if not params.target <= params.stop_probability <= 1.0:
        raise InputError("optimiser.params: stop_probability must lie in [target, 1]")
    if not (params.gradient_tolerance > 0 and params.time_limit > 0):
        raise InputError("optimiser.params: gradient_tolerance and time_limit must be positive")
    if min(params.penetration_weight, params.collision_margin, params.settle_limit) < 0:
        raise InputError("optimiser.params: penetration_weight, collision_margin and settle_limit must not be negative")
    return BfgsOptimiser(params)


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register ``optimiser=bfgs``."""
    registry.add(
        ComponentKind.GEOMETRY_OPTIMISER,
        "bfgs",
        build,
        params=BfgsParams,
        description="BFGS over the placed objects' poses with restarts, masks and FCL checks (Eqs. 1, 7-8)",
    )
