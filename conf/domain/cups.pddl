; The manipulation domain of Dearden and Burbridge (ICAPS 2013), Section 2:
; (grasp ?x) moves the hand to cup ?x and grips it, (move ?x ?y) moves the
; grasped ?x to be above and touching ?y, (release ?x) lets go of it.
; `above` and `touching` are the learned geometric predicates; `holds`,
; `handempty` and `stackable` are symbolic.
(define (domain cups)
  (:requirements :adl)
  (:types
    surface cup obstacle - thing
    table tray saucer - surface)
  (:predicates
    (above ?x - thing ?y - thing)
    (touching ?x - thing ?y - thing)
    (holds ?x - cup)
    (handempty)
    (stackable ?x - cup))

  (:action grasp
    :parameters (?x - cup)
    :precondition (and (handempty) (not (exists (?z - cup) (above ?z ?x))))
    :effect (and (holds ?x) (not (handempty))))

  (:action release
    :parameters (?x - cup)
    :precondition (holds ?x)
    :effect (and (handempty) (not (holds ?x))))

  (:action move
    :parameters (?x - cup ?y - surface)
    :precondition (and (holds ?x) (not (above ?x ?y)))
    :effect (and (forall (?z - thing) (when (above ?x ?z) (not (above ?x ?z))))
                 (forall (?z - thing) (when (touching ?x ?z) (not (touching ?x ?z))))
                 (above ?x ?y) (touching ?x ?y)))

  ; The same motion onto another cup: nest ?x in the stackable, empty cup ?y.
  (:action stack
    :parameters (?x - cup ?y - cup)
    :precondition (and (holds ?x) (not (= ?x ?y)) (stackable ?y)
                       (not (exists (?z - cup) (above ?z ?y))))
    :effect (and (forall (?z - thing) (when (above ?x ?z) (not (above ?x ?z))))
                 (forall (?z - thing) (when (touching ?x ?z) (not (touching ?x ?z))))
                 (above ?x ?y) (touching ?x ?y)))
)
