// End to end for every bundled example: its XP-Pen trace → sketchd → socket → `sketch run`
// → mesh; the mesh is closed and manifold and equal to what `sketch decode` + `sketch mesh`
// make of the same trace offline.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hid/decode.hpp"
#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"
#include "support/process.hpp"

using namespace sketch;

namespace {

struct Example {
  std::string name;
  double ic = 0.6, thickness = 2;
};

std::vector<Example> examples() {
  std::ifstream in(std::string(SKETCH_SOURCE_DIR) + "/examples/gallery.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<Example> out;
  for (const auto& e : j.at("examples")) out.push_back({e.at("name"), e.at("ic"), e.value("thickness", 2.0)});
  return out;
}

ModelParams params_for(const Example& e) {
  ModelParams p;
  p.inflate.ic = e.ic;
  p.inflate.thickness_px = e.thickness;
  p.inflate.sls_px = p.inflate.tec_px = 4;  // coarse: the path is under test, not the resolution
  return p;
}

}  // namespace

class EndToEnd : public ::testing::TestWithParam<Example> {};

TEST_P(EndToEnd, TraceThroughTheDaemonEqualsTheOfflineModel) {
  const Example& e = GetParam();
  const std::string trace = std::string(SKETCH_SOURCE_DIR) + "/examples/" + e.name + ".hid.txt";
  test::TempDir dir;
  const std::string sock = (dir / "samples.sock").string();
  test::Process daemon({SKETCHD_BINARY, "--socket", sock, "--replay", trace, "--as-fast-as-possible", "--wait-clients",
                        "1", "--exit-when-done"},
                       (dir / "sketchd.log").string());
  test::Process client({SKETCH_BINARY, "run", "--socket", sock, "--out", (dir / "out").string(), "--ic",
                        std::to_string(e.ic), "--sls", "4", "--thickness", std::to_string(e.thickness)},
                       (dir / "run.log").string());
  ASSERT_EQ(client.wait(std::chrono::seconds(120)), 0);
  ASSERT_EQ(daemon.wait(std::chrono::seconds(30)), 0);

  // What went through the socket, as the client saved it, modelled again here.
  const Session streamed = read_session_file((dir / "out/session.jsonl").string());
  const Model online = build_model(streamed, params_for(e));

  // Offline: decode the trace, write the session, read it back, model it.
  auto t = hid::read_trace_file(trace);
  ASSERT_TRUE(t);
  std::stringstream jsonl;
  hid::write_session_jsonl(jsonl, hid::decode_trace(*t));
  const Model offline = build_model(read_session(jsonl, "decode"), params_for(e));

  ASSERT_EQ(online.mesh.vertices.size(), offline.mesh.vertices.size());
  EXPECT_EQ(online.mesh.triangles, offline.mesh.triangles);
  for (std::size_t i = 0; i < online.mesh.vertices.size(); ++i) ASSERT_EQ(online.mesh.vertices[i], offline.mesh.vertices[i]);
  const MeshReport r = analyze(online.mesh);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler % 2, 0);
  // The files `sketch run` wrote are that mesh.
  TriMesh obj = read_mesh((dir / "out/model.obj").string());
  EXPECT_EQ(obj.n_faces(), online.mesh.triangles.size());
  EXPECT_TRUE(analyze(to_indexed(obj)).closed_manifold());
  TriMesh stl = read_mesh((dir / "out/model.stl").string());
  EXPECT_EQ(stl.n_faces(), online.mesh.triangles.size());
}

INSTANTIATE_TEST_SUITE_P(Examples, EndToEnd, ::testing::ValuesIn(examples()),
                         [](const auto& info) { return info.param.name; });
