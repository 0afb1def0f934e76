#pragma once
// What the robot knows before a search starts: the home's furniture and fixtures.
//
// An object is known when it is not pickupable in the scene metadata: counters, cabinets,
// fridges and sinks, and also the furniture AI2-THOR marks `moveable` (beds, sofas, armchairs,
// tables, desks, dressers, TV stands, chairs) and the standing appliances (microwave, toaster,
// coffee machine). Moveable means a person could push it; it does not mean it wanders. A robot's
// semantic map of a home has its bed and its sofa, and the prior's point ("a book near the
// bed") needs them: with only the never-moveable objects known, a living room's map is its
// cabinets, drawers, shelves and windows, and no ordering of those can find a remote control
// any sooner (eval search's `truth` ordering measured it). Three exceptions:
//   - the Floor, which is structure, not a place to search;
//   - any object of the target's own type (a Faucet search does not know where the faucets are);
//   - any object whose model category is the target's (a target that maps onto "sink" does not
//     know the sinks), so the model cannot score the answer it was asked for.
// Pickupable receptacles (Bowl, Plate, Box, Pan, ...) are never known: they are found while
// searching, like every other object the robot or a person carries about. Every method and
// every evaluation (object search, the prior's ranking, instruction following) draws its known
// map from this one function.
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnnav/runtime/search_map.h"
#include "gnnav/sim/thor_scene.h"

namespace gnnav::sim {

// The model's category of each AI2-THOR type (-1: none), mapped once before episodes run in
// parallel (the label mapper caches and is not thread-safe).
using CategoryOf = std::unordered_map<std::string, int32_t>;

// Whether an object is furniture or a fixture, part of the home's map: not pickupable.
inline bool is_stationary(const ThorObject& o) { return !o.pickupable; }

// The scene's known objects for a search for `target` (indices into scene.objects, in scene
// order). `categories` may lack a type; such a type has no category to compare.
std::vector<int> known_objects(const ThorScene& scene, const std::string& target, const CategoryOf& categories);

// Whether an object would reveal the target: of its type, or of its (mapped) category.
bool reveals_target(const ThorObject& o, const std::string& target, const CategoryOf& categories);

class SearchWorld;
// The known objects as the robot's map has them: type, category, position, box, THOR id as the
// key, and the parent when that is known too (an index into `known`).
std::vector<runtime::KnownObject> known_objects_of(const SearchWorld& world, const std::vector<int>& known,
                                                   const CategoryOf& categories);
// The searcher's map of the world for a target with these detector rates: the world's free grid
// and the known objects; what blocks sight the searcher derives from the known boxes itself.
std::shared_ptr<const runtime::SearchMap> make_search_map(const SearchWorld& world, const std::vector<int>& known,
                                                          const CategoryOf& categories,
                                                          const runtime::DetectorRates& target,
                                                          const runtime::SearchMapOptions& options);

}  // namespace gnnav::sim
