; The manipulation domain of Dearden and Burbridge (ICAPS 2013), Section 2.
;
; (grasp ?x) moves the hand to cup ?x and grips it, (move ?x ?y) carries the
; grasped ?x to be above and touching the tray or saucer ?y, (stack ?x ?y)
; nests it in the stackable cup ?y, (putdown ?x ?y) sets it on the table, and
; (release ?x) lets go of it.
;
; `above` and `touching` are the learned geometric predicates, with the
; semantics the labelling rule uses:
; * (above ?a ?b): ?a's centre lies over ?b's footprint and ?a is higher. Its
;   first argument is a cup and its second a cup, tray or saucer (never the
;   table, which everything is over). It is transitive through nesting: a cup
;   nested in a cup on the tray is above both.
; * (touching ?a ?b): surfaces in contact. Its first argument is a cup; between
;   two cups it holds in both directions or in neither. A nested cup touches
;   the cup it is in, not what that cup stands on.
; `holds` and `handempty` belong to the robot, `stackable` is a property of
; cups. `movable` obstacles can be cleared off a surface they `block`; both
; are symbolic knowledge the planner adds when the geometry reports that a
; placement failed (the open problem of the paper's Section 6).
(define (domain cups)
  (:requirements :adl)
  (:types
    surface cup obstacle - thing
    support table - surface
    tray saucer - support)
  (:predicates
    (above ?x - cup ?y - thing)
    (touching ?x - cup ?y - thing)
    (holds ?x - thing)
    (handempty)
    (stackable ?x - cup)
    (movable ?x - obstacle)
    (blocks ?x - obstacle ?y - surface))

  (:action grasp
    :parameters (?x - cup)
    :precondition (and (handempty) (not (exists (?z - cup) (above ?z ?x))))
    :effect (and (holds ?x) (not (handempty))))

  (:action release
    :parameters (?x - cup)
    :precondition (holds ?x)
    :effect (and (handempty) (not (holds ?x))))

  ; Leaving a place ends every contact of ?x and everything ?x was above.
  (:action move
    :parameters (?x - cup ?y - support)
    :precondition (and (holds ?x) (not (touching ?x ?y))
                       (not (exists (?o - obstacle) (blocks ?o ?y))))
    :effect (and (forall (?z - thing) (when (touching ?x ?z) (not (touching ?x ?z))))
                 (forall (?z - cup) (when (touching ?z ?x) (not (touching ?z ?x))))
                 (forall (?z - thing) (when (and (above ?x ?z) (not (= ?z ?y))) (not (above ?x ?z))))
                 (above ?x ?y) (touching ?x ?y)))

  (:action putdown
    :parameters (?x - cup ?y - table)
    :precondition (and (holds ?x) (not (touching ?x ?y)))
    :effect (and (forall (?z - thing) (when (touching ?x ?z) (not (touching ?x ?z))))
                 (forall (?z - cup) (when (touching ?z ?x) (not (touching ?z ?x))))
                 (forall (?z - thing) (when (above ?x ?z) (not (above ?x ?z))))
                 (touching ?x ?y)))

  ; Nesting ?x in ?y puts it above everything ?y is above, touching ?y both ways.
  (:action stack
    :parameters (?x - cup ?y - cup)
    :precondition (and (holds ?x) (not (= ?x ?y)) (stackable ?y)
                       (not (exists (?z - cup) (above ?z ?y))))
    :effect (and (forall (?z - thing) (when (and (touching ?x ?z) (not (= ?z ?y))) (not (touching ?x ?z))))
                 (forall (?z - cup) (when (and (touching ?z ?x) (not (= ?z ?y))) (not (touching ?z ?x))))
                 (forall (?z - thing) (when (and (above ?x ?z) (not (above ?y ?z))) (not (above ?x ?z))))
                 (forall (?z - thing) (when (above ?y ?z) (above ?x ?z)))
                 (above ?x ?y) (touching ?x ?y) (touching ?y ?x)))

  ; Clearing a movable obstacle: grip it, set it on the table off every
  ; surface it blocks, let go.
  (:action pick
    :parameters (?x - obstacle)
    :precondition (and (handempty) (movable ?x) (exists (?s - surface) (blocks ?x ?s)))
    :effect (and (holds ?x) (not (handempty))))

  (:action clear
    :parameters (?x - obstacle ?y - table)
    :precondition (holds ?x)
    :effect (and (forall (?s - surface) (when (blocks ?x ?s) (not (blocks ?x ?s))))
                 (forall (?z - cup) (when (touching ?z ?x) (not (touching ?z ?x))))))

  (:action drop
    :parameters (?x - obstacle)
    :precondition (holds ?x)
    :effect (and (handempty) (not (holds ?x))))
)
