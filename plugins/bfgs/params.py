"""The config parameters of the ``bfgs`` geometry optimiser (``conf/optimiser/bfgs.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class BfgsParams:
    """How hard the optimiser tries and what it accepts (the defaults are
    ``conf/optimiser/bfgs.yaml``'s).

    ``restarts`` is the restart budget (each restart draws new initial poses
    from positive examples); the search stops early once ``Pr(S|G)`` reaches
    ``target``, or ``patience`` restarts after the first valid solution below
    it (the best valid one is returned). ``max_iterations`` bounds one BFGS run. ``mask_scale`` is the
    standard deviation of a backtracking mask (Eq. 7) as a fraction of the
    moved object's size; a solution counts as different from a masked one
    when no mask exceeds ``mask_limit`` there. ``penetration_weight`` weighs
    the squared depth (metres) by which objects interpenetrate;
    ``collision_margin`` is how deep (metres) contact may press in before
    FCL calls it a collision. ``gradient_tolerance`` ends a BFGS run once the
    gradient (in nats per centimetre) is that small, or once ``Pr(S|G)``
    reaches ``stop_probability`` (at least ``target``: near the optimum the
    last iterations gain next to nothing). ``evaluations`` is a request's budget of objective
    evaluations over all its restarts: when it is spent the request ends, as
    ``no_geometry`` unless a valid solution was found, so a plan whose geometry
    keeps failing gives way to the next plan quickly, after the same work
    (and so with the same outcome) however busy the machine. ``time_limit``
    caps one request's seconds (besides the run's deadline) as a safety net.
    The solution's placed objects that nest in no cup and hold none are then
    lowered onto what lies beneath them, by at most ``settle_limit`` metres,
    where the state still holds there (the learned ``touching`` accepts a few
    millimetres of air, through which a released object drops; 0: never).
    """

    restarts: int = 30
    target: float = 0.95
    stop_probability: float = 0.99
    patience: int = 1
    max_iterations: int = 60
    evaluations: int = 600
    gradient_tolerance: float = 1.0e-5
    time_limit: float = 20.0
    mask_scale: float = 0.5
    mask_limit: float = 0.5
    penetration_weight: float = 1.0e6
    collision_margin: float = 0.002
    settle_limit: float = 0.01
