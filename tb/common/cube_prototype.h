// The format page's cube ([-1, 1]^3, faces +z, -z, +x, -x, +y, -y) as a scene's `prototypes:`
// section, for tests that write small scenes around it.
#pragma once

#include <string>

namespace raycross::tb {

inline const std::string kCubePrototype = R"(prototypes:
  cube:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1],
               [-1,-1, 1], [1,-1, 1], [1,1, 1], [-1,1, 1]]
    faces:
      - [4, 5, 6, 7]
      - [0, 3, 2, 1]
      - [1, 2, 6, 5]
      - [0, 4, 7, 3]
      - [2, 3, 7, 6]
      - [0, 1, 5, 4]
)";

}  // namespace raycross::tb
