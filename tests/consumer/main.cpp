// Loads a model with the installed runtime, ranks two pieces of furniture, fuses a detection.
#include <cstdio>

#include "gnnav/runtime/link_predictor.h"
#include "gnnav/runtime/localization.h"
#include "gnnav/runtime/runtime_model.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const auto model = gnnav::runtime::RuntimeModel::load(argv[1]);
    gnnav::runtime::SceneGraph scene;
    for (int i = 0; i < 2; ++i) {
      gnnav::runtime::SceneObject o;
      o.label = model.vocabulary()[static_cast<size_t>(i)];
      o.category = i;
      o.position = {static_cast<float>(3 * i), 0.f, 0.f};
      o.stationary = true;
      scene.add(o);
    }
    const auto ranked = gnnav::runtime::LinkPredictor(model).rank(scene, 2, {0, 1});
    const auto fused = gnnav::runtime::fuse_observations({{1, 2, 3}, {1.02, 2, 3}}, {});
    std::printf("ranked %zu, best %s p=%.3f, fused x=%.2f\n", ranked.size(), scene.object(ranked[0].object).label.c_str(),
                ranked[0].probability, fused.position.x());
    return ranked.size() == 2 && ranked[0].probability >= ranked[1].probability ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
