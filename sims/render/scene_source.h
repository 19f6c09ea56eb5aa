// A module that can be drawn: a simulator adds its bodies to a scene. `skygraph-run render`
// and the app find such modules in a graph and draw them with the one renderer.
#pragma once

#include "sims/render/scene.h"

namespace skygraph::render {

class SceneSource {
 public:
  virtual ~SceneSource() = default;
  // Appends this module's shapes and, if it has one, sets the point the camera follows.
  virtual void appendScene(Scene& scene) const = 0;
};

}  // namespace skygraph::render
