; A seed for the PDDL fuzzer: put an unseen apple on a plate the robot knows.
(define (problem seed) (:domain household)
  (:objects start plate_1 - place apple - item)
  (:init (robot-at start) (seen start) (seen plate_1) (receptacle plate_1) (hand-empty) (graspable apple) (loose apple))
  (:goal (in apple plate_1)))
