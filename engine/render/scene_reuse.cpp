#include "render/scene_reuse.h"

#include "shading/pack.h"

namespace sl {

namespace {

// The values of `from` that reach the GPU only through DrawItem::material and ::specular.
void takeDrawnValues(Material &to, const Material &from) {
  to.ambient = from.ambient;
  to.diffuse = from.diffuse;
  to.specular = from.specular;
  to.shininess = from.shininess;
  to.specularModel = from.specularModel;
  to.reflect = from.reflect;
  to.refractAmount = from.refractAmount;
  to.ior = from.ior;
  to.fresnel = from.fresnel;
  to.emissive = from.emissive;
}

} // namespace

SceneReuse sceneReuse(Scene uploaded, const Scene &next) {
  uploaded.camera = next.camera;
  uploaded.output.width = next.output.width;
  uploaded.output.height = next.output.height;
  uploaded.output.samples = next.output.samples;
  // The display transform is read per frame (the frame block, the pipelines' key).
  uploaded.output.exposure = next.output.exposure;
  uploaded.output.tonemap = next.output.tonemap;
  if (shadowLayout(uploaded) == shadowLayout(next)) uploaded.lights = next.lights;
  const bool materialsDiffer = uploaded.materials != next.materials;
  if (materialsDiffer && uploaded.materials.size() == next.materials.size())
    for (std::size_t i = 0; i < next.materials.size(); ++i)
      takeDrawnValues(uploaded.materials[i], next.materials[i]);
  if (!(uploaded == next)) return SceneReuse::None; // one pass over the images and meshes
  return materialsDiffer ? SceneReuse::Materials : SceneReuse::Whole;
}

void refreshMaterials(GpuScene &s, const Scene &scene) {
  for (DrawItem &d : s.draws) {
    const Material &m = scene.materials.at(scene.objects.at(d.objectIndex).material);
    d.material = packMaterial(m);
    d.specular = m.specularModel;
  }
}

Scene &useSharedScene(GpuSession &session, SharedUpload &shared, Scene scene) {
  SceneReuse reuse = SceneReuse::None;
  if (shared.scene && session.scene.descriptorPool)
    reuse = sceneReuse(std::move(*shared.scene), scene);
  if (reuse == SceneReuse::None) {
    shared.scene.reset(); // freed before the upload, not after
    useScene(session, scene);
    ++shared.uploads;
  } else {
    if (reuse == SceneReuse::Materials) refreshMaterials(session.scene, scene);
    ++shared.reuses;
  }
  shared.scene = std::move(scene);
  return *shared.scene;
}

} // namespace sl
