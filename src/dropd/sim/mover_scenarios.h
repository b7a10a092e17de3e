#pragma once

// Scenarios for the motion consistency check (issue 14), all with walking_people's hand-held
// camera looking across the room at the +x wall:
//   unlisted_movers            one walking person (a listed class) plus movers no class covers:
//                              two carts of photo-textured crates sliding through the view 1.1-1.5
//                              m in front of the camera (together up to ~40 % of the image), a
//                              swinging door and a chair pushed along behind the table
//   unlisted_movers_reference  the same room, camera and person without the movers
//   static_people              three people standing still in view and one walking past
//   missed_people              walking_people's two people, the one walking round the table
//                              (partly hidden by it, often at the image border) without a class,
//                              as a segmenter that misses it reports it
// scenario.cc builds them; this file holds what differs from the other scenarios.

#include <string>
#include <vector>

#include "dropd/sim/scenario.h"

namespace dropd::sim {

std::vector<std::string> MoverScenarioNames();
bool IsMoverScenario(const std::string& name);
int MoverScenarioFrames(const std::string& name);

// Adds the scenario's people and movers to an unfinalised room. InputError naming a missing
// photo (unlisted_movers textures its crates with options.photo_dir's photos).
void AddMoverScenarioContent(const ScenarioOptions& options, Scene* scene);

}  // namespace dropd::sim
