// What a material's shading prepares once per render (prepareMaterial) and how shadePoint
// uses it.
#include <gtest/gtest.h>

#include "scene/shading_inputs.hpp"
#include "trace/surface_shading.hpp"

namespace crossray {
namespace {

TEST(PreparedMaterial, UnmappedBlinnPhongIsItsOwnPointAndReadsNoTangentFrame) {
  MaterialDesc m;
  m.diffuse = Color(0.8, 0.5, 0.2);
  m.specular = Color(0.4);
  m.shininess = 60;
  m.emission = Color(0.1, 0, 0);
  const PreparedMaterial p = prepareMaterial(m, MaterialTextures{});
  EXPECT_FALSE(p.mapped);
  EXPECT_EQ(p.detail, SurfaceDetail::Shading);
  EXPECT_EQ(p.factors.model, brdf::kModelBlinnPhong);
  // Material_Apply with texels 1 (7.10, 7.11, 7.22): the factors themselves.
  EXPECT_EQ(p.unmapped.model, brdf::kModelBlinnPhong);
  EXPECT_EQ(p.unmapped.diffuse, Vec3(0.8, 0.5, 0.2));
  EXPECT_EQ(p.unmapped.specular, Vec3(0.4));
  EXPECT_EQ(p.unmapped.emission, Vec3(0.1, 0, 0));
  EXPECT_EQ(p.unmapped.shininess, 60.0);
  EXPECT_EQ(p.unmapped.occlusion, 1.0);

  // shadePoint gives that point and leaves the normal as it is.
  SurfaceRecord surface;
  const Vec3 N = glm::normalize(Vec3(1, 2, 3));
  const ShadedPoint s = shadePoint(m, p, MaterialTextures{}, surface, N, UvFootprint{});
  EXPECT_EQ(s.N, N);
  EXPECT_EQ(s.material.diffuse, p.unmapped.diffuse);
  EXPECT_EQ(s.material.specular, p.unmapped.specular);
}

TEST(PreparedMaterial, AnisotropicCookTorranceReadsTheTangent) {
  MaterialDesc m;
  m.model = BrdfModel::CookTorrance;
  m.roughnessX = 0.2;
  m.roughnessY = 0.4;
  const PreparedMaterial p = prepareMaterial(m, MaterialTextures{});
  EXPECT_FALSE(p.mapped);
  EXPECT_EQ(p.unmapped.model, brdf::kModelCookTorranceAnisotropic);
  EXPECT_EQ(p.detail, SurfaceDetail::Full);
  m.roughnessY = 0.2;  // isotropic (7.71): no tangent
  EXPECT_EQ(prepareMaterial(m, MaterialTextures{}).detail, SurfaceDetail::Shading);
}

TEST(PreparedMaterial, AnyMapNeedsTheFullRecord) {
  MaterialTextures maps;
  maps.occlusion =
      std::make_shared<const MipChain>(MipChain::build(1, 1, {0.5f, 0.5f, 0.5f, 1.0f}));
  const PreparedMaterial p = prepareMaterial(MaterialDesc{}, maps);
  EXPECT_TRUE(p.mapped);
  EXPECT_EQ(p.detail, SurfaceDetail::Full);
}

}  // namespace
}  // namespace crossray
