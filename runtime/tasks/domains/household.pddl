; The household domain of gnnav: one robot with one hand, for the five tasks of the Symbolic
; Goal Learning data. The tasks share every action and differ only in their goals:
;   pick and place  contain X Y    (in X Y)
;   delivery        contain X hand (delivered X)
;   cook            cook X A       (cooked-in X A), or (cooked X) when A is unknown
;   clean           clean X sink   (clean X)
;   cut             cut X knife    (sliced X)
; Objects the robot has not seen are (not (seen ?o)); search moves the robot to one (the
; runtime's SearchSession does it), so a plan for an unseen object starts with a search.
(define (domain household)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions)
  (:types item place - object)  ; item: what the hand can carry; place: furniture and appliances
  (:predicates
    (seen ?o - object) (robot-at ?o - object) (hand-empty) (holding ?i - item)
    (in ?i - item ?r - object)        ; on or in a receptacle, by a put
    (inside ?i - item ?c - object)    ; inside an openable container (hidden while it is shut)
    (loose ?i - item)                 ; not inside a closed-able container: can be picked where it is
    (graspable ?i - item) (receptacle ?r - object) (openable ?c - object) (open ?c - object)
    (toggleable ?t - object) (is-on ?t - object)
    (cooker ?c - object) (cooked ?i - item) (cooked-in ?i - item ?c - object)
    (sink ?s - object) (faucet ?f - object) (clean ?i - item)
    (knife ?k - item) (sliceable ?i - item) (sliced ?i - item)
    (user ?u - object) (delivered ?i - item))

  (:action search
    :parameters (?from - object ?o - object)
    :precondition (and (robot-at ?from) (not (seen ?o)))
    :effect (and (seen ?o) (robot-at ?o) (not (robot-at ?from))))

  (:action goto
    :parameters (?from - object ?to - object)
    :precondition (and (robot-at ?from) (seen ?to) (not (robot-at ?to)))
    :effect (and (robot-at ?to) (not (robot-at ?from))))

  (:action pick
    :parameters (?i - item)
    :precondition (and (robot-at ?i) (graspable ?i) (loose ?i) (hand-empty))
    :effect (and (holding ?i) (not (hand-empty)) (not (loose ?i))))

  (:action pick-from
    :parameters (?i - item ?c - object)
    :precondition (and (robot-at ?c) (inside ?i ?c) (open ?c) (graspable ?i) (hand-empty))
    :effect (and (holding ?i) (not (hand-empty)) (not (inside ?i ?c))))

  (:action put
    :parameters (?i - item ?r - object)
    :precondition (and (holding ?i) (robot-at ?r) (receptacle ?r) (not (openable ?r)))
    :effect (and (in ?i ?r) (loose ?i) (hand-empty) (not (holding ?i))))

  (:action put-inside
    :parameters (?i - item ?c - object)
    :precondition (and (holding ?i) (robot-at ?c) (receptacle ?c) (openable ?c) (open ?c))
    :effect (and (in ?i ?c) (inside ?i ?c) (hand-empty) (not (holding ?i))))

  (:action open
    :parameters (?c - object)
    :precondition (and (robot-at ?c) (openable ?c) (not (open ?c)))
    :effect (open ?c))

  (:action close
    :parameters (?c - object)
    :precondition (and (robot-at ?c) (openable ?c) (open ?c))
    :effect (not (open ?c)))

  (:action toggle-on
    :parameters (?t - object)
    :precondition (and (robot-at ?t) (toggleable ?t) (not (is-on ?t)))
    :effect (is-on ?t))

  (:action cook
    :parameters (?i - item ?c - object)
    :precondition (and (robot-at ?c) (cooker ?c) (in ?i ?c) (is-on ?c) (or (not (openable ?c)) (not (open ?c))))
    :effect (and (cooked ?i) (cooked-in ?i ?c)))

  (:action rinse
    :parameters (?i - item ?s - object ?f - object)
    :precondition (and (robot-at ?f) (sink ?s) (faucet ?f) (in ?i ?s) (is-on ?f))
    :effect (clean ?i))

  (:action slice
    :parameters (?i - item ?k - item)
    :precondition (and (robot-at ?i) (knife ?k) (holding ?k) (sliceable ?i) (not (sliced ?i)))
    :effect (sliced ?i))

  (:action give
    :parameters (?i - item ?u - object)
    :precondition (and (robot-at ?u) (user ?u) (holding ?i))
    :effect (and (delivered ?i) (hand-empty) (not (holding ?i)))))
