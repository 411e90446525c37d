"""The ``bfgs`` geometry optimiser: the reverse mapping of Section 3.

For a :class:`~tampkit.components.GeometryRequest` it maximises
``Pr(S|G)`` (Eq. 1) over the positions of the placed objects with BFGS,
restarting from initial estimates drawn from the predicates' positive
examples until the probability reaches the target or the request's budget of
objective evaluations (or, as a safety net, its time) runs out. A solution is accepted when every literal holds at the
model's threshold, no two objects collide (FCL) and no backtracking mask is
strong there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize
from tampkit_plugins.bfgs.contact import ContactPairs, collisions, drop_onto_support, nesting_pairs
from tampkit_plugins.bfgs.objective import Evaluation, LiteralGroup, Objective, constant_features
from tampkit_plugins.bfgs.params import BfgsParams
from tampkit_plugins.kde.labelling import NEST_RISE

from tampkit.components import GeometryRequest, GeometryResult, PredicateModel, StageStatus
from tampkit.features import SIZE_A, SIZES, TRANSLATION
from tampkit.model import Failure, Literal, Pose, Stage, WorldObject
from tampkit.timing import Deadline

if TYPE_CHECKING:
    from scipy.optimize import OptimizeResult

FloatArray = npt.NDArray[np.float64]

NO_GEOMETRY = "no_geometry"

DRAWS = 200
"""Candidates drawn per object for an initial estimate (see ``_Setup._draw``)."""


@runtime_checkable
class ExampleSource(Protocol):
    """A predicate model that can hand out its positive training examples."""

    def positive_examples(self, predicate: str) -> FloatArray:
        """The positive examples of ``predicate`` as (n, D) feature rows."""
        ...


@dataclass(frozen=True)
class _Candidate:
    variables: FloatArray
    evaluation: Evaluation
    violated: tuple[Literal, ...]
    collisions: tuple[tuple[str, str], ...]
    masked: tuple[Literal, ...]

    @property
    def valid(self) -> bool:
        return not (self.violated or self.collisions or self.masked)


def _failure(message: str, **details: object) -> GeometryResult:
    return GeometryResult(StageStatus.FAILED, failure=Failure(Stage.GEOMETRY, NO_GEOMETRY, message, details))


def static_problems(request: GeometryRequest) -> GeometryResult | None:
    """A failure for requests no pose can satisfy or that name unknown things, else None."""
    names = {o.name for o in request.scene.objects}
    unknown = sorted({n for n in request.place if n not in names})
    if unknown:
        return _failure(f"cannot place unknown objects {unknown}", reason="unknown_object", objects=unknown)
    missing = sorted(names - set(request.place) - set(request.fixed.poses))
    if missing:
        return _failure(f"objects {missing} are neither placed nor fixed", reason="unknown_pose", objects=missing)
    by_atom: dict[object, bool] = {}
    for literal in request.literals:
        atom = literal.atom
        signature = request.model.signatures.get(atom.predicate)
        if signature is None:
            return _failure(f"{literal} is not a learned predicate", reason="unknown_predicate", literal=str(literal))
        if len(atom.args) != signature.arity:
            return _failure(
                f"{literal} has {len(atom.args)} arguments, but {atom.predicate} takes {signature.arity}",
                reason="wrong_arity",
                literal=str(literal),
            )
        if any(a not in names for a in atom.args):
            return _failure(f"{literal} names an unknown object", reason="unknown_object", literal=str(literal))
        if len(set(atom.args)) != len(atom.args) and literal.positive:
            return _failure(f"{literal} relates an object to itself", reason="self_relation", literal=str(literal))
        if by_atom.get(atom, literal.positive) is not literal.positive:
            return _failure(f"{atom} is asked to hold and not to hold", reason="contradiction", atom=str(atom))
        by_atom[atom] = literal.positive
    return None


class BfgsOptimiser:
    """Implements :class:`tampkit.components.GeometryOptimiser` with BFGS and random restarts."""

    def __init__(self, params: BfgsParams) -> None:
        self.params = params

    def solve(self, request: GeometryRequest) -> GeometryResult:
        """Poses for ``request.place`` making ``request.literals`` hold, or a ``no_geometry`` failure."""
        problem = static_problems(request)
        if problem is not None:
            return problem
        if not request.place:
            return GeometryResult(StageStatus.OK, poses={}, probability=1.0)
        setup = _Setup.build(request, self.params)
        rng = np.random.default_rng(request.seed)
        best: _Candidate | None = None
        best_any: _Candidate | None = None
        restarts = 0
        own = Deadline.after(self.params.time_limit)
        stop = -math.log(self.params.stop_probability)
        run = _Run(setup.objective, self.params.evaluations, stop, (own, request.deadline))
        since_valid = 0
        for attempt in range(1, self.params.restarts + 1):
            if run.over or (best is not None and since_valid >= self.params.patience):
                break
            restarts = attempt
            start = setup.initial_variables(rng)
            result = minimize(
                run,
                start,
                jac=True,
                method="BFGS",
                options={"maxiter": self.params.max_iterations, "gtol": self.params.gradient_tolerance},
                callback=run.callback,
            )
            candidate = setup.judge(result.x)
            since_valid += best is not None
            if (
                best_any is None
                or candidate.evaluation.masked_log_probability > best_any.evaluation.masked_log_probability
            ):
                best_any = candidate
            if candidate.valid and (
                best is None or candidate.evaluation.masked_log_probability > best.evaluation.masked_log_probability
            ):
                best = candidate
            if best is not None and math.exp(best.evaluation.log_probability) >= self.params.target:
                break
        if best is not None:
            best = setup.settled(best)
            poses = setup.objective.poses(best.variables)
            return GeometryResult(StageStatus.OK, poses=poses, probability=math.exp(best.evaluation.log_probability))
        details: dict[str, object] = {
            "restarts": restarts,
            "evaluations": run.calls,
            "literals": [str(lit) for lit in request.literals],
        }
        if best_any is not None:
            details.update(
                best_probability=math.exp(best_any.evaluation.log_probability),
                violated=[str(lit) for lit in best_any.violated],
                collisions=[list(pair) for pair in best_any.collisions],
                masked=[str(lit) for lit in best_any.masked],
            )
        if request.deadline.expired:
            failure = Failure(Stage.GEOMETRY, "timeout", f"out of time after {restarts} restarts", details)
            return GeometryResult(StageStatus.TIMEOUT, failure=failure)
        reason = _describe(best_any)
        spent = f"{restarts} restarts"
        if run.spent:
            spent += f" (its budget of {self.params.evaluations} evaluations)"
        elif own.expired:
            spent += f" (its time limit of {self.params.time_limit:g} s)"
        return _failure(f"no geometry for {', '.join(request.place)} after {spent}: {reason}", **details)


class _Run:
    """The objective as BFGS sees it, counting its evaluations against a request's budget.

    As BFGS's callback it ends a run (scipy keeps its last point) once the objective is at
    most ``stop`` (``-log`` of ``stop_probability``: the masked ``Pr(S|G)`` reaches it with next
    to no interpenetration), once the budget is spent, or once a deadline passes.
    """

    def __init__(self, objective: Objective, evaluations: int, stop: float, deadlines: tuple[Deadline, ...]) -> None:
        self.objective = objective
        self.evaluations = evaluations
        self.stop = stop
        self.deadlines = deadlines
        self.calls = 0

    def __call__(self, variables: FloatArray) -> tuple[float, FloatArray]:
        """The objective and its gradient at ``variables``."""
        self.calls += 1
        return self.objective(variables)

    @property
    def spent(self) -> bool:
        """Whether the evaluation budget is used up."""
        return self.calls >= self.evaluations

    @property
    def over(self) -> bool:
        """Whether the request must stop: its budget spent or a deadline passed."""
        return self.spent or any(deadline.expired for deadline in self.deadlines)

    def callback(self, intermediate_result: OptimizeResult) -> None:
        """Called by BFGS after each iteration."""
        if intermediate_result.fun <= self.stop or self.over:
            raise StopIteration


def _describe(candidate: _Candidate | None) -> str:
    if candidate is None:
        return "no restart ran"
    parts = []
    if candidate.violated:
        parts.append("the best solution misses " + " ".join(str(lit) for lit in candidate.violated))
    if candidate.collisions:
        parts.append("it collides: " + ", ".join(f"{a}-{b}" for a, b in candidate.collisions))
    if candidate.masked:
        parts.append("it repeats a rejected solution")
    return "; ".join(parts)


@dataclass(frozen=True)
class _Anchor:
    """A positive literal placing object ``i`` relative to object ``j``: the translations
    ``p_i - p_j`` of its predicate's positive examples with this pair's object sizes, and
    where the objective holds it (its group and row)."""

    j: int
    translations: FloatArray
    group: int
    row: int


@dataclass(frozen=True)
class _Setup:
    """Everything derived once per request: the objective, the anchors for initial estimates, the FCL inputs."""

    request: GeometryRequest
    params: BfgsParams
    objects: tuple[WorldObject, ...]
    poses: tuple[Pose, ...]
    placed: tuple[int, ...]
    nested: frozenset[tuple[int, int]]
    objective: Objective
    anchors: dict[int, list[_Anchor]]

    @classmethod
    def build(cls, request: GeometryRequest, params: BfgsParams) -> _Setup:
        objects = request.scene.objects
        index = {o.name: i for i, o in enumerate(objects)}
        poses = tuple(
            request.fixed.poses[o.name] if o.name in request.fixed else request.scene.initial[o.name] for o in objects
        )
        placed = tuple(index[name] for name in request.place)
        nested = frozenset(nesting_pairs(objects, (lit.atom for lit in request.literals if lit.positive)))
        groups = _groups(request, objects, poses, index, params)
        contacts = ContactPairs.build(objects, placed, set(nested))
        objective = Objective(request.model, objects, poses, placed, groups, contacts, params.penetration_weight)
        anchors: dict[int, list[_Anchor]] = {i: [] for i in placed}
        for number, group in enumerate(groups):
            for row, lit in enumerate(group.literals):
                i, j = int(group.first[row]), int(group.second[row])
                if lit.positive and len(lit.atom.args) == 2 and i in anchors:
                    translations = _matching_translations(request.model, group.predicate, group.base[row])
                    anchors[i].append(_Anchor(j, translations, number, row))
        return cls(request, params, tuple(objects), poses, placed, nested, objective, anchors)

    def initial_variables(self, rng: np.random.Generator) -> FloatArray:
        """Initial positions: each placed object set relative to one of its
        positive literals' other object by a random positive example of that
        predicate (objects anchored on other placed objects after those)."""
        positions: dict[int, FloatArray] = {}
        pending = list(self.placed)
        for _ in range(len(pending) + 1):
            for i in list(pending):
                options = [a for a in self.anchors[i] if a.j not in pending]
                if self.anchors[i] and not options:
                    continue
                pending.remove(i)
                positions[i] = self._draw(rng, i, options, positions)
        for i in pending:
            positions[i] = self._draw(rng, i, [], positions)
        return self.objective.variables(positions)

    def _draw(
        self, rng: np.random.Generator, i: int, options: Sequence[_Anchor], positions: dict[int, FloatArray]
    ) -> FloatArray:
        """A start for object ``i`` by importance resampling: :data:`DRAWS` candidates from
        positive examples, of which one is drawn with probability proportional to the product
        of its positive literals' probabilities (with the objects already placed), among those
        that overlap no fixed or already drawn object (a cup may sit in the cup it nests in)."""
        candidates = self._candidates(rng, i, options, positions)
        score = np.zeros(DRAWS)
        for anchor in options:
            translations = candidates - self._position(anchor.j, positions)
            score += self.objective.literal_log_p(anchor.group, anchor.row, translations)
        free = self._free(i, candidates, positions)
        if free.any():
            score = np.where(free, score, -np.inf)
        weights = np.exp(score - score.max())
        chosen: FloatArray = candidates[int(rng.choice(DRAWS, p=weights / weights.sum()))]
        return chosen

    def _position(self, k: int, positions: dict[int, FloatArray]) -> FloatArray:
        """Object ``k``'s position: drawn already, else fixed (or initial)."""
        return positions[k] if k in positions else np.array(self.poses[k].position)

    def _free(self, i: int, candidates: FloatArray, positions: dict[int, FloatArray]) -> npt.NDArray[np.bool_]:
        """Per candidate position of object ``i``: whether it leaves ``i`` clear of every fixed or
        already drawn object (within a micrometre; a cup may sit in the cup it nests in)."""
        scenes = np.repeat(self.objective.positions_of(positions)[None], len(candidates), axis=0)
        scenes[:, i] = candidates
        contacts = self.objective.contacts
        other = np.where(contacts.first == i, contacts.second, contacts.first)
        known = np.array([k not in self.placed or k in positions for k in range(len(self.objects))])
        checked = ((contacts.first == i) | (contacts.second == i)) & ~contacts.nested & known[other]
        free: npt.NDArray[np.bool_] = (contacts.overlaps(scenes)[:, checked] <= 1e-6).all(axis=1)
        return free

    def _candidates(
        self, rng: np.random.Generator, i: int, options: Sequence[_Anchor], positions: dict[int, FloatArray]
    ) -> FloatArray:
        """:data:`DRAWS` candidate positions of object ``i``, each by a random one of ``options``."""
        if not options:
            return np.array(self.poses[i].position) + rng.normal(0.0, 0.05, size=(DRAWS, 3)) * (1, 1, 0)
        chosen = rng.integers(len(options), size=DRAWS)
        candidates = np.empty((DRAWS, 3))
        for k, anchor in enumerate(options):
            picked = np.flatnonzero(chosen == k)
            base = self._position(anchor.j, positions)
            translations = anchor.translations
            if len(translations):
                candidates[picked] = base + translations[rng.integers(len(translations), size=len(picked))]
            else:
                size = np.array(self.objects[anchor.j].size)
                spread = rng.uniform(-0.5, 0.5, size=(len(picked), 3)) * size * (1, 1, 0)
                candidates[picked] = base + spread + (0, 0, size[2])
        return candidates

    def settled(self, candidate: _Candidate) -> _Candidate:
        """``candidate`` with every placed object that nests in no cup lowered, lowest first,
        onto what lies beneath it, and then every placed cup nested in another onto its nest
        (:data:`NEST_RISE` above the lower cup's bottom), each by at most ``settle_limit``, if
        the state still holds there; the learned ``touching`` accepts a few millimetres of
        air, through which the object would drop when the robot lets go of it (and which, the
        cup held a little higher in the hand, can end the touching)."""
        limit = self.params.settle_limit
        nesting = [(inner, outer) for inner, outer in self.nested if inner in self.placed]
        holding_unmoved = {outer for inner, outer in self.nested if inner not in self.placed}
        inners = {inner for inner, _ in self.nested}
        resting = [i for i in self.placed if i not in inners and i not in holding_unmoved]
        if limit <= 0 or not (resting or nesting):
            return candidate
        poses = self._scene_poses(candidate.variables)
        lowered = False

        def lower(i: int, drop: float) -> None:
            nonlocal lowered
            if drop > 0:
                x, y, z = poses[i].position
                poses[i] = replace(poses[i], position=(x, y, z - drop))
                lowered = True

        for i in sorted(resting, key=lambda k: poses[k].position[2]):
            lower(i, drop_onto_support(self.objects, poses, i, limit))
        for inner, outer in sorted(nesting, key=lambda pair: poses[pair[1]].position[2]):
            air = poses[inner].position[2] - (poses[outer].position[2] + NEST_RISE)
            lower(inner, air if air <= limit else 0.0)
        if not lowered:
            return candidate
        settled = self.judge(self.objective.variables({i: np.array(poses[i].position) for i in self.placed}))
        return settled if settled.valid else candidate

    def _scene_poses(self, variables: FloatArray) -> list[Pose]:
        """Every object's pose, the placed ones at ``variables``."""
        placed = self.objective.poses(variables)
        return [placed.get(o.name, pose) for o, pose in zip(self.objects, self.poses, strict=True)]

    def judge(self, variables: FloatArray) -> _Candidate:
        """Check a BFGS result: literals at the model's threshold, FCL collisions, masks."""
        evaluation = self.objective.evaluate(variables)
        threshold = self.request.model.threshold
        violated = tuple(
            lit
            for lit, p in evaluation.literal_probabilities.items()
            if (p < threshold if lit.positive else p <= 1.0 - threshold)
        )
        masked = tuple(lit for lit, value in evaluation.mask_values.items() if value > self.params.mask_limit)
        poses = self._scene_poses(variables)
        colliding = collisions(self.objects, poses, self.placed, set(self.nested), self.params.collision_margin)
        return _Candidate(variables, evaluation, violated, tuple(colliding), masked)


def _matching_translations(model: PredicateModel, predicate: str, row: FloatArray) -> FloatArray:
    """The translations of ``predicate``'s positive examples whose object sizes match the feature
    ``row``'s (none for a model that cannot hand out its examples)."""
    if not isinstance(model, ExampleSource):
        return np.empty((0, 3))
    examples = model.positive_examples(predicate)
    match = np.all(np.abs(examples[:, SIZES] - row[SIZES]) < 1e-6, axis=1)
    rows: FloatArray = examples[match, TRANSLATION]
    return rows


def _groups(
    request: GeometryRequest,
    objects: Sequence[WorldObject],
    poses: Sequence[Pose],
    index: dict[str, int],
    params: BfgsParams,
) -> list[LiteralGroup]:
    """The literals grouped by predicate, with their constant features and masks.

    A mask (Eq. 7) is kept per predicate: every rejected solution in
    ``request.avoid`` contributes, for each positive literal relating a placed
    object to a fixed one, the translation it had there; it then masks that
    translation for every literal of the predicate whose objects have the same
    sizes, so a place found not to fit is avoided by every cup. Literals
    between two placed objects make no mask: their translation says how the
    objects stand to each other (a cup nested in another always has the same
    one), not where, and masking it would forbid every other nest as well.
    """
    placed = set(request.place)
    by_predicate: dict[str, list[Literal]] = {}
    for literal in request.literals:
        by_predicate.setdefault(literal.atom.predicate, []).append(literal)
    groups = []
    for predicate, literals in sorted(by_predicate.items()):
        first = np.array([index[lit.atom.args[0]] for lit in literals], dtype=np.intp)
        unary = len(literals[0].atom.args) == 1
        second = first if unary else np.array([index[lit.atom.args[1]] for lit in literals], dtype=np.intp)
        base = constant_features(objects, poses, first, None if unary else second)
        masks = _mask_centres(request, objects, index, literals, placed, unary, params.mask_scale)
        mask_rows, mask_means, mask_sigmas = [], [], []
        for row, lit in enumerate(literals):
            for size, mean, sigma in masks:
                if lit.positive and np.allclose(size, _pair_sizes(base[row], unary)):
                    mask_rows.append(row)
                    mask_means.append(mean)
                    mask_sigmas.append(sigma)
        groups.append(
            LiteralGroup(
                predicate,
                tuple(literals),
                first,
                second,
                np.array([lit.positive for lit in literals]),
                base,
                np.array(mask_rows, dtype=np.intp),
                np.array(mask_means).reshape(-1, 3),
                np.array(mask_sigmas).reshape(-1, 3),
            )
        )
    return groups


def _pair_sizes(row: FloatArray, unary: bool) -> FloatArray:
    sizes: FloatArray = row[SIZE_A] if unary else row[SIZES]
    return sizes


def _mask_centres(
    request: GeometryRequest,
    objects: Sequence[WorldObject],
    index: dict[str, int],
    literals: Sequence[Literal],
    placed: set[str],
    unary: bool,
    scale: float,
) -> list[tuple[FloatArray, FloatArray, FloatArray]]:
    """(object sizes, mask mean over the translation, standard deviations) per masked state of a predicate."""
    centres = []
    for rejected in request.avoid:
        for lit in literals:
            args = lit.atom.args
            if (
                not lit.positive
                or len(placed.intersection(args)) != 1
                or not all(a in rejected or a in request.fixed for a in args)
            ):
                continue
            moved = objects[index[next(a for a in args if a in placed)]]
            sigma = np.array(moved.size) * scale
            state = [rejected.poses.get(a, request.fixed.poses.get(a)) for a in args]
            first = objects[index[args[0]]]
            if unary:
                centres.append((np.array(first.size), np.array(state[0].position), sigma))
            else:
                second = objects[index[args[1]]]
                sizes = np.concatenate([first.size, second.size])
                centres.append((sizes, np.array(state[0].position) - np.array(state[1].position), sigma))
    return centres
