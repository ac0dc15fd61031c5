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

// Every field of every record survives a write and a read: the stroke-end reason, the raw
// pressure and state flags of samples, the device's ranges, pad events.
TEST(Session, EveryFieldRoundTrips) {
  Session s;
  DeviceInfo d;
  d.id = 3, d.name = "Tablet \"T\"", d.vendor_id = 0x256c, d.product_id = 0x006d, d.width_mm = 160, d.height_mm = 100;
  d.max_pressure = 8191, d.x_max = 32000, d.y_max = 20000;
  d.pen_buttons = 2, d.pad_buttons = 8, d.pad_wheels = 1, d.pad_strips = 2, d.monitor = "DP-1";
  s.devices.push_back(d);
  Stroke st;
  st.device = 3, st.id = 7, st.t_begin_us = 100, st.t_end_us = 300, st.ended = true;
  st.end_reason = StrokeEndReason::device_lost;
  Sample smp;
  smp.device = 3, smp.stroke = 7, smp.seq = 1, smp.t_us = 100, smp.x = 0.25, smp.y = 0.75, smp.pressure = 0.5;
  smp.tilt_x = -30, smp.tilt_y = 12.5, smp.buttons = 2, smp.pressure_raw = 4095, smp.flags = kTipDown | kButtonsChange;
  st.samples.push_back(smp);
  s.strokes.push_back(st);
  s.pad_events.push_back({3, 250, PadControl::ring, 1, 42, 71});
  std::ostringstream out;
  write_session(out, s);
  const Session back = parse(out.str());
  ASSERT_EQ(back.devices.size(), 1u);
  EXPECT_EQ(back.devices[0].name, d.name);
  EXPECT_EQ(back.devices[0].x_max, 32000);
  EXPECT_EQ(back.devices[0].y_max, 20000);
  EXPECT_EQ(back.devices[0].max_pressure, 8191);
  EXPECT_EQ(back.devices[0].pen_buttons, 2);
  EXPECT_EQ(back.devices[0].pad_buttons, 8);
  EXPECT_EQ(back.devices[0].pad_wheels, 1);
  EXPECT_EQ(back.devices[0].pad_strips, 2);
  EXPECT_EQ(back.devices[0].monitor, "DP-1");
  ASSERT_EQ(back.strokes.size(), 1u);
  ASSERT_TRUE(back.strokes[0].end_reason);
  EXPECT_EQ(*back.strokes[0].end_reason, StrokeEndReason::device_lost);
  const Sample& b = back.strokes[0].samples.at(0);
  EXPECT_EQ(b.pressure_raw, 4095u);
  EXPECT_EQ(b.flags, std::uint32_t(kTipDown | kButtonsChange));
  EXPECT_EQ(b.buttons, 2u);
  EXPECT_DOUBLE_EQ(b.tilt_y, 12.5);
  ASSERT_EQ(back.pad_events.size(), 1u);
  EXPECT_EQ(back.pad_events[0].control, PadControl::ring);
  EXPECT_EQ(back.pad_events[0].index, 1);
  EXPECT_EQ(back.pad_events[0].value, 42);
  EXPECT_EQ(back.pad_events[0].max, 71);
  // And the text is stable: written again, byte for byte the same.
  std::ostringstream again;
  write_session(again, back);
  EXPECT_EQ(again.str(), out.str());
}

// A stroke_end without a reason (files from before the reason was recorded, drawings
// saved by the viewer) reads as ended with no reason, and is written back without one.
TEST(Session, ButtonCountsOutOfRangeNameTheLine) {
  std::istringstream in(R"({"type":"device","device":1,"pad_buttons":-3})" "\n");
  try {
    read_session(in, "t.jsonl");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.jsonl:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pad_buttons"), std::string::npos) << e.what();
  }
}

TEST(Session, StrokeEndWithoutReasonStaysWithoutOne) {
  const Session s = parse(kTwoStrokes);
  EXPECT_TRUE(s.strokes[0].ended);
  EXPECT_FALSE(s.strokes[0].end_reason);
  std::ostringstream out;
  write_session(out, s);
  EXPECT_EQ(out.str().find("\"reason\""), std::string::npos);
  EXPECT_EQ(error_line(R"({"type":"stroke_begin","stroke":1}
{"type":"stroke_end","stroke":1,"reason":"a_future_reason"})"),
            -1);  // a reason this reader does not know is not an error
}

TEST(Session, RecordsNameTheirReasonAndPadControl) {
  EXPECT_EQ(record_json(StrokeEnd{1, 2, 30, StrokeEndReason::tool_change}),
            R"({"type":"stroke_end","device":1,"stroke":2,"t_us":30,"reason":"tool_change"})");
  EXPECT_EQ(record_json(PadEvent{1, 5, PadControl::button, 3, 1, 0}),
            R"({"type":"pad","device":1,"t_us":5,"control":"button","index":3,"value":1,"max":0})");
  EXPECT_EQ(record_json(Dropped{12}), R"({"type":"dropped","count":12})");
  EXPECT_EQ(record_json(Dropped{0, 3}), R"({"type":"dropped","count":0,"device":3})");
  EXPECT_EQ(error_line(R"({"type":"pad","device":1,"control":"knob"})"), 1);
}

// The recorder behind `sketch run`, `sketch listen --json` and the reader: it says what
// does not fit the stream, and applies the thesis's default phases when finished.
TEST(SessionRecorder, BuildsTheSessionFromEvents) {
  SessionRecorder r;
  EXPECT_FALSE(r.add(DeviceInfo{1, "pad", 0, 0, {}, {}, 1, 0, 0, "", false}));
  // A client that joins in the middle of a stroke: its tail opens the stroke.
  Sample tail;
  tail.device = 1, tail.stroke = 4, tail.t_us = 10, tail.x = 0.5, tail.y = 0.5;
  EXPECT_FALSE(r.add(tail));
  EXPECT_EQ(r.open_strokes(), 1u);
  EXPECT_FALSE(r.add(StrokeEnd{1, 4, 20, StrokeEndReason::tip_up}));
  EXPECT_EQ(r.open_strokes(), 0u);
  EXPECT_TRUE(r.add(StrokeEnd{1, 4, 21, StrokeEndReason::tip_up}));  // not open: told, nothing changes
  EXPECT_TRUE(r.add(tail));                                           // a sample after its stroke ended
  EXPECT_FALSE(r.add(StrokeBegin{1, 5, 30}));
  EXPECT_TRUE(r.add(StrokeBegin{1, 5, 31}));  // begins twice
  Sample s = tail;
  s.stroke = 5, s.t_us = 40;
  EXPECT_FALSE(r.add(s));
  EXPECT_FALSE(r.add(StrokeEnd{1, 5, 50, StrokeEndReason::proximity_out}));
  Sample hover = tail;
  hover.stroke.reset();
  EXPECT_FALSE(r.add(hover));
  EXPECT_FALSE(r.add(Dropped{3}));
  EXPECT_FALSE(r.add(Dropped{0, 1}));  // a tablet's kernel queue overflowed: counted apart
  EXPECT_EQ(r.samples(), 2u);
  EXPECT_EQ(r.dropped(), 3u);
  EXPECT_EQ(r.overruns(), 1u);
  const Session done = r.finish();
  ASSERT_EQ(done.strokes.size(), 2u);
  EXPECT_EQ(done.strokes[0].phase, Phase::silhouette);
  EXPECT_EQ(done.strokes[1].phase, Phase::shading);
  EXPECT_EQ(*done.strokes[1].end_reason, StrokeEndReason::proximity_out);
  EXPECT_EQ(done.strokes[1].t_end_us, 50);
  EXPECT_EQ(done.hover_samples, 1u);
  EXPECT_TRUE(r.session().strokes.empty());  // finished: the recorder starts over
}

// Hover distance and the tool's identity travel in the file where the tablet gave them.
TEST(Session, DistanceAndToolIdRoundTrip) {
  Sample s;
  s.device = 1, s.stroke = 1, s.seq = 3, s.t_us = 10, s.x = 0.25, s.y = 0.5, s.pressure = 0.5;
  s.flags = kDistance | kToolId, s.distance = 0.625, s.tool_serial = 0xffffffff00000001ull, s.tool_type = 0x802;
  const std::string line = record_json(Event{s});
  EXPECT_NE(line.find(R"("distance":0.625,"tool_serial":18446744069414584321,"tool_type":2050)"), std::string::npos)
      << line;
  auto read = [](const std::string& sample_line) {
    std::istringstream in("{\"type\":\"session\",\"version\":1}\n"
                          "{\"type\":\"stroke_begin\",\"device\":1,\"stroke\":1,\"t_us\":10}\n" +
                          sample_line + "\n{\"type\":\"stroke_end\",\"device\":1,\"stroke\":1,\"t_us\":10,\"reason\":\"tip_up\"}\n");
    return read_session(in);
  };
  const Session back = read(line);
  ASSERT_EQ(back.strokes.size(), 1u);
  const Sample& b = back.strokes[0].samples.at(0);
  EXPECT_EQ(b.distance, 0.625);
  EXPECT_EQ(b.tool_serial, 0xffffffff00000001ull);
  EXPECT_EQ(b.tool_type, 0x802u);
  // A distance outside [0,1] or a negative serial names the line.
  std::string bad = line;
  bad.replace(bad.find("0.625"), 5, "1.500");
  try {
    read(bad);
    ADD_FAILURE() << "a distance of 1.5 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("distance"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 3u);
  }
  bad = line;
  bad.replace(bad.find("18446744069414584321"), 20, "-5");
  EXPECT_THROW(read(bad), InputError);
  Sample plain = s;
  plain.flags = 0;
  EXPECT_EQ(record_json(Event{plain}).find("distance"), std::string::npos);
}

// A smoothed sample keeps the raw position beside the filtered one, in the file too.
TEST(Session, SmoothedSampleKeepsItsRawPosition) {
  Sample s;
  s.device = 1, s.stroke = 1, s.seq = 3, s.t_us = 10, s.x = 0.25, s.y = 0.5, s.pressure = 0.5;
  s.flags = kSmoothed, s.raw_x = 0.2578125, s.raw_y = 0.4921875;
  const std::string line = record_json(Event{s});
  EXPECT_NE(line.find(R"("raw_x":0.2578125,"raw_y":0.4921875)"), std::string::npos) << line;
  std::istringstream in("{\"type\":\"session\",\"version\":1}\n"
                        "{\"type\":\"stroke_begin\",\"device\":1,\"stroke\":1,\"t_us\":10}\n" +
                        line + "\n{\"type\":\"stroke_end\",\"device\":1,\"stroke\":1,\"t_us\":10,\"reason\":\"tip_up\"}\n");
  const Session back = read_session(in);
  ASSERT_EQ(back.strokes.size(), 1u);
  ASSERT_EQ(back.strokes[0].samples.size(), 1u);
  EXPECT_EQ(back.strokes[0].samples[0].raw_x, 0.2578125);
  EXPECT_EQ(back.strokes[0].samples[0].raw_y, 0.4921875);
  Sample plain = s;
  plain.flags = 0;
  EXPECT_EQ(record_json(Event{plain}).find("raw_x"), std::string::npos);  // only when smoothed
}
