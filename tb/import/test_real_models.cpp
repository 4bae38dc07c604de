// The real models of scenes/real/ (Debian's assimp-testmodels, installed by tools/setup.sh):
// each imports with every part and node use accounted for, every vertex of every node's mesh
// inside that node's object (read here with Assimp directly, transforms composed here), and the
// scene runs with no mismatch against the reference model.
#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "common/cli_util.h"
#include "import/model_files.h"
#include "import/model_import.h"
#include "import/real_models.h"

namespace raycross {
namespace {

struct NodeUse {
  unsigned mesh;
  std::vector<glm::dvec3> world;  // the mesh's vertices used by faces, in the world
  double bound = 0.0;  // how far a shared prototype may move them: kInstanceTolerance's effect
};

// In double, so that the test's own rounding stays below the tolerance it checks.
glm::dmat4 to_double(const aiMatrix4x4& m) {
  glm::dmat4 g(1.0);
  const ai_real* e = &m.a1;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = e[r * 4 + c];
  return g;
}

void walk(const aiScene* s, const aiNode* n, glm::dmat4 m, std::vector<NodeUse>& out) {
  m = m * to_double(n->mTransformation);
  for (unsigned i = 0; i < n->mNumMeshes; ++i) {
    const aiMesh* mesh = s->mMeshes[n->mMeshes[i]];
    NodeUse use{n->mMeshes[i], {}, 0.0};
    double frobenius = 0.0;
    for (int c = 0; c < 3; ++c) frobenius += glm::dot(glm::dvec3(m[c]), glm::dvec3(m[c]));
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      for (unsigned k = 0; k < mesh->mFaces[f].mNumIndices; ++k) {
        const aiVector3D& v = mesh->mVertices[mesh->mFaces[f].mIndices[k]];
        use.world.push_back(glm::dvec3(m * glm::dvec4(v.x, v.y, v.z, 1.0)));
        // |(R B - A) v| <= kInstanceTolerance |A|_F |v| (model_import.h).
        use.bound = std::max(use.bound, kInstanceTolerance * std::sqrt(frobenius) *
                                            glm::length(glm::dvec3(v.x, v.y, v.z)));
      }
    out.push_back(std::move(use));
  }
  for (unsigned c = 0; c < n->mNumChildren; ++c) walk(s, n->mChildren[c], m, out);
}

class RealModel : public ::testing::TestWithParam<tb::RealModel> {};

TEST_P(RealModel, ImportsWithEveryVertexInsideItsObjectAndRuns) {
  const tb::RealModel& model = GetParam();
  ASSERT_TRUE(tb::fs::exists(model.source))
      << model.source << " is missing: tools/setup.sh installs assimp-testmodels";
  tb::TempDir tmp;
  const tb::Outcome o =
      tb::run_raycross({"import", model.source, "--out", (tmp / "scene.yaml").string(), "--camera",
                        "32,24", "--report", (tmp / "report.json").string()},
                       tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json report = nlohmann::json::parse(tb::slurp(tmp / "report.json"));
  const Scene scene = load_scene((tmp / "scene.yaml").string());

  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(model.source, aiProcess_Triangulate);
  ASSERT_NE(s, nullptr);
  std::vector<NodeUse> uses;
  walk(s, s->mRootNode, glm::dmat4(1.0), uses);
  EXPECT_EQ(report["node_uses"], uses.size());
  EXPECT_EQ(report["skipped"].size(), 0u);
  EXPECT_EQ(scene.objects.size(), uses.size());  // every node use is one object (hull)

  std::size_t contained = 0;
  for (const NodeUse& use : uses) {
    glm::dvec3 lo = use.world[0], hi = use.world[0];
    for (const glm::dvec3& w : use.world) {
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
    // The format's own tolerance (1e-9 of the size), plus what sharing a prototype may move.
    const double tol = 1e-9 * glm::length(hi - lo) + use.bound;
    const std::string prefix = "m" + std::to_string(use.mesh);
    for (const Object& object : scene.objects) {
      const std::string& name = scene.prototypes[object.prototype].name;
      if (name != prefix && name.rfind(prefix + "_", 0) != 0) continue;
      bool inside = true;
      for (const glm::dvec3& w : use.world)
        if (tb::outside_by(scene, object, w) > tol) {
          inside = false;
          break;
        }
      if (inside) {
        ++contained;
        break;
      }
    }
  }
  EXPECT_EQ(contained, uses.size()) << "node uses whose vertices no object of theirs contains";

  const tb::Outcome run =
      tb::run_raycross({"run", "--config", tb::source_path("configs/default.yaml"), "--scene",
                        (tmp / "scene.yaml").string(), "--out", (tmp / "run").string(), "--set",
                        "error.rays=0", "--strict"},
                       tmp);
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json stats = nlohmann::json::parse(tb::slurp(tmp / "run" / "stats.json"));
  EXPECT_GT(stats["rays_hit"].get<int>(), 0);
}

INSTANTIATE_TEST_SUITE_P(Manifest, RealModel, ::testing::ValuesIn(tb::real_models()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace raycross
