#pragma once
// What the robot knows of an AI2-THOR floorplan, as the household planner's objects
// (runtime/household.h): every object with its class and flags; the stationary ones (furniture,
// fixtures, appliances) are seen, the items are not (the robot must search for them) unless
// `items_seen`. Names are the lower-case class with a number for repeats ("cabinet_3"); the
// sink basin is the "sink" (where things are washed), the sink's frame "sinkfixture".
#include <vector>

#include "gnnav/runtime/household.h"
#include "gnnav/sim/thor_scene.h"

namespace gnnav::eval {

// Whether the robot can switch the object on. A stove burner counts: AI2-THOR switches it with
// its knob (a separate StoveKnob object); the simulator lets the burner stand for its knob.
bool thor_switchable(const sim::ThorObject& o);

// `index`, if given, receives each task object's index in scene.objects.
std::vector<runtime::TaskObject> thor_task_objects(const sim::ThorScene& scene, bool items_seen = false,
                                                   std::vector<int>* index = nullptr);

}  // namespace gnnav::eval
