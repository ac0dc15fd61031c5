#include "sketch/session.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace sketch;

namespace {

Session parse(const std::string& text) {
  std::istringstream in(text);
  return read_session(in, "t.jsonl");
}

int error_line(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.line();
  }
  return -1;
}

const char* kTwoStrokes =
    R"({"type":"session","version":1}
{"type":"device","device":1,"name":"Deco","vendor_id":10429,"product_id":66,"width_mm":254.0,"height_mm":158.75,"max_pressure":8191}
{"type":"stroke_begin","device":1,"stroke":1,"t_us":10}
{"type":"sample","device":1,"stroke":1,"seq":1,"t_us":10,"x":0.1,"y":0.2,"pressure":0.5,"tilt_x":-12,"tilt_y":3.5,"buttons":0,"tool":"pen","future_field":7}
{"type":"sample","device":1,"stroke":1,"seq":2,"t_us":20,"x":0.2,"y":0.3,"pressure":0.6}
{"type":"stroke_end","device":1,"stroke":1,"t_us":30}
{"type":"something_new","payload":[1,2,3]}
{"type":"sample","device":1,"seq":3,"t_us":40,"x":0.5,"y":0.5}
{"type":"stroke_begin","device":1,"stroke":2,"t_us":50}
{"type":"sample","device":1,"stroke":2,"seq":4,"t_us":60,"x":0.3,"y":0.3,"tool":"eraser"}
{"type":"stroke_end","device":1,"stroke":2,"t_us":70}
)";

}  // namespace

TEST(Session, ReadsRecordsAndIgnoresUnknown) {
  Session s = parse(kTwoStrokes);
  ASSERT_EQ(s.devices.size(), 1u);
  EXPECT_EQ(s.devices[0].vendor_id, 0x28bd);
  EXPECT_DOUBLE_EQ(*s.devices[0].width_mm, 254.0);
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_EQ(s.strokes[0].samples.size(), 2u);
  EXPECT_DOUBLE_EQ(s.strokes[0].samples[0].tilt_y, 3.5);
  EXPECT_EQ(s.hover_samples, 1u);
  EXPECT_TRUE(s.strokes[0].ended);
  EXPECT_EQ(s.strokes[1].tool, Tool::eraser);
}

TEST(Session, WithoutMarkersFirstStrokeIsSilhouette) {
  Session s = parse(kTwoStrokes);
  EXPECT_EQ(s.strokes[0].phase, Phase::silhouette);
  EXPECT_EQ(s.strokes[1].phase, Phase::shading);
}

TEST(Session, PhaseMarkersAssignPhases) {
  Session s = parse(R"({"type":"phase","phase":"shading"}
{"type":"sample","stroke":1,"x":0.1,"y":0.1}
{"type":"phase","phase":"silhouette"}
{"type":"sample","stroke":2,"x":0.1,"y":0.1}
{"type":"sample","stroke":3,"x":0.1,"y":0.1}
)");
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].phase, Phase::shading);
  EXPECT_EQ(s.strokes[1].phase, Phase::silhouette);
  EXPECT_EQ(s.strokes[2].phase, Phase::silhouette);
}

TEST(Session, ErrorsNameTheLine) {
  EXPECT_EQ(error_line("{\"type\":\"session\"}\nnot json\n"), 2);
  EXPECT_EQ(error_line("{\"type\":\"sample\",\"stroke\":1,\"y\":0.5}\n"), 1);          // no x
  EXPECT_EQ(error_line("\n\n{\"type\":\"sample\",\"stroke\":1,\"x\":1.5,\"y\":0.5}\n"), 3);  // range
  EXPECT_EQ(error_line("{\"type\":\"sample\",\"stroke\":1,\"x\":0.5,\"y\":0.5,\"pressure\":-0.1}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"sample\",\"stroke\":1,\"x\":\"a\",\"y\":0.5}\n"), 1);
  EXPECT_EQ(error_line("[1,2]\n"), 1);
  EXPECT_EQ(error_line("{\"no_type\":1}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"phase\",\"phase\":\"colour\"}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"stroke_end\",\"stroke\":9}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"session\",\"version\":2}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"sample\",\"stroke\":1,\"x\":0.5,\"y\":0.5,\"tool\":\"brush\"}\n"), 1);
  EXPECT_EQ(error_line("{\"type\":\"sample\",\"stroke\":1,\"x\":0.5,\"y\":0.5}\n"
                       "{\"type\":\"stroke_end\",\"stroke\":1}\n"
                       "{\"type\":\"sample\",\"stroke\":1,\"x\":0.5,\"y\":0.5}\n"),
            3);
}

TEST(Session, ErrorMessageHasFileAndLine) {
  try {
    parse("{}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.jsonl:1: record has no string \"type\"");
  }
}

TEST(Session, EmptyInputIsAnEmptySession) {
  Session s = parse("");
  EXPECT_TRUE(s.strokes.empty());
}

TEST(Session, WriteThenReadRoundTrips) {
  Session a = parse(kTwoStrokes);
  std::ostringstream out;
  write_session(out, a);
  Session b = parse(out.str());
  ASSERT_EQ(b.strokes.size(), a.strokes.size());
  for (std::size_t i = 0; i < a.strokes.size(); ++i) {
    EXPECT_EQ(b.strokes[i].phase, a.strokes[i].phase);
    ASSERT_EQ(b.strokes[i].samples.size(), a.strokes[i].samples.size());
    for (std::size_t k = 0; k < a.strokes[i].samples.size(); ++k) {
      EXPECT_EQ(b.strokes[i].samples[k].x, a.strokes[i].samples[k].x);
      EXPECT_EQ(b.strokes[i].samples[k].pressure, a.strokes[i].samples[k].pressure);
      EXPECT_EQ(b.strokes[i].samples[k].tool, a.strokes[i].samples[k].tool);
    }
  }
  EXPECT_EQ(b.devices[0].name, "Deco");
}
