// End to end for every bundled example: its XP-Pen trace → sketchd → socket → `sketch run`
// → mesh; the mesh is closed and manifold and equal to what `sketch decode` + `sketch mesh`
// make of the same trace offline.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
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

// True size (`sketch mesh --units mm`): the model is as large as it was drawn. The
// expected size comes from the session itself: its silhouette samples' extent (normalized
// tablet coordinates) times the tablet's active area in mm (its device record); the mesh's
// outline is the resampled strokes, within 1 % of it. `--size-mm` sets the longest side;
// a session without a tablet size says so and uses 0.25 mm a pixel.
TEST(TrueSize, TheModelIsAsLargeAsItWasDrawn) {
  const std::string session = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.jsonl";
  double width_mm = 0, height_mm = 0, x0 = 1, x1 = 0, y0 = 1, y1 = 0;
  {
    std::ifstream in(session);
    std::string line, phase = "silhouette";
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      const std::string type = j.at("type");
      if (type == "device") width_mm = j.at("width_mm"), height_mm = j.at("height_mm");
      if (type == "phase") phase = j.at("phase");
      if (type == "sample" && phase == "silhouette" && !j.at("stroke").is_null()) {
        const double x = j.at("x"), y = j.at("y");
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  }
  ASSERT_GT(width_mm, 0);
  const double want_w = (x1 - x0) * width_mm, want_h = (y1 - y0) * height_mm;
  test::TempDir dir;
  auto extent = [](const std::string& path) {
    const TriMesh m = read_mesh(path);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (auto v : m.vertices())
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], double(m.point(v)[k])), hi[k] = std::max(hi[k], double(m.point(v)[k]));
    return std::array<double, 3>{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  };
  const std::string mm = (dir / "mm.stl").string(), sixty = (dir / "sixty.stl").string();
  test::Process a({SKETCH_BINARY, "mesh", session, "--units", "mm", "-o", mm});
  ASSERT_EQ(a.wait(std::chrono::seconds(60)), 0);
  const auto e = extent(mm);
  EXPECT_NEAR(e[0], want_w, 0.01 * want_w);
  EXPECT_NEAR(e[1], want_h, 0.01 * want_h);
  test::Process b({SKETCH_BINARY, "mesh", session, "--size-mm", "60", "-o", sixty});
  ASSERT_EQ(b.wait(std::chrono::seconds(60)), 0);
  const auto f = extent(sixty);
  EXPECT_NEAR(std::max({f[0], f[1], f[2]}), 60.0, 60.0 * 1e-5);  // STL's float32
  EXPECT_NEAR(f[0] / f[1], e[0] / e[1], 1e-4);                   // the same shape, scaled

  // Drawn with the mouse: no tablet size in the session.
  {
    std::ifstream in(session);
    std::ofstream out(dir / "mouse.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      auto j = nlohmann::json::parse(line);
      if (j.at("type") == "device") j.erase("width_mm"), j.erase("height_mm");
      out << j.dump() << "\n";
    }
  }
  const std::string log = (dir / "mouse.log").string();
  {
    std::FILE* p = ::popen(fmt::format("'{}' mesh '{}' --units mm -o '{}' > '{}' 2>&1", SKETCH_BINARY,
                                       (dir / "mouse.jsonl").string(), (dir / "mouse.stl").string(), log)
                               .c_str(),
                           "r");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(::pclose(p), 0);
  }
  std::ifstream l(log);
  const std::string said((std::istreambuf_iterator<char>(l)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("at 0.25 mm a pixel: the session has no tablet size"), std::string::npos) << said;
}
