// Scene texts for the loader's tests: the format page's cube as a one-prototype scene whose
// parts a test replaces, keeping track of the line each part lands on, and the check that a
// text is refused at a line with a reason.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/expect_input_error.h"
#include "input/scene.h"

namespace raycross::tb {

inline std::optional<InputError> scene_error(const std::string& text) {
  return input_error_of([&] { load_scene_text(text, "t.yaml"); });
}

struct CubeScene {
  std::string vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1]]";
  std::vector<std::string> faces = {"[4, 5, 6, 7]", "[0, 3, 2, 1]", "[1, 2, 6, 5]",
                                    "[0, 4, 7, 3]", "[2, 3, 7, 6]", "[0, 1, 5, 4]"};
  std::vector<std::string> objects = {"{prototype: p, position: [0, 0, 10]}"};
  std::string tail = "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n";

  static constexpr int kVerticesLine = 3;
  static constexpr int kFacesLine = 4;
  int face_line(int f) const { return 5 + f; }
  int object_line(int k) const { return 6 + static_cast<int>(faces.size()) + k; }
  int tail_line(int k) const { return 6 + static_cast<int>(faces.size() + objects.size()) + k; }

  std::string text() const {
    std::string out = "prototypes:\n  p:\n    vertices: " + vertices + "\n    faces:\n";
    for (const std::string& f : faces) out += "      - " + f + "\n";
    out += "objects:\n";
    for (const std::string& o : objects) out += "  - " + o + "\n";
    return out + tail;
  }
};

inline std::string camera_scene(const std::string& camera) {
  CubeScene s;
  s.tail = "camera: " + camera + "\n";
  return s.text();
}
constexpr int kCameraLine = 13;  // the `camera:` line of camera_scene()

}  // namespace raycross::tb

// The error must name t.yaml, the given line and contain the fragment.
#define EXPECT_SCENE_ERROR(text, expected_line, fragment) \
  EXPECT_INPUT_ERROR(::raycross::tb::scene_error(text), text, "t.yaml", expected_line, fragment)
