// Dirty mode planning: only what changed, merged where a window move costs more.
#include <gtest/gtest.h>

#include <vector>

#include "scanshade/hal/dirty.hpp"

using namespace scanshade;

namespace {
struct frame {
  int w, h;
  std::vector<std::uint16_t> px;
  frame(int width, int height) : w(width), h(height), px(static_cast<std::size_t>(width) * height) {}
  std::uint16_t& at(int x, int y) { return px[static_cast<std::size_t>(y) * w + x]; }
  hal::pixel_view band(int y0, int lines) const { return {px.data() + y0 * w, w, lines, w}; }
};
}  // namespace

TEST(HalDirty, FirstFrameAndModeOffSendEverything) {
  frame f(16, 8);
  hal::dirty_tracker off(16, 8, hal::dirty_mode::off, 11);
  hal::dirty_tracker spans(16, 8, hal::dirty_mode::spans, 11);
  for (auto* t : {&off, &spans}) {
    const auto& r = t->plan(0, f.band(0, 8));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].w * r[0].h, 128);
    t->end_frame();
  }
  EXPECT_EQ(off.plan(0, f.band(0, 8)).size(), 1u);
  EXPECT_TRUE(spans.plan(0, f.band(0, 8)).empty());  // nothing changed
}

TEST(HalDirty, SpansCoverChangesAndMergeSmallGaps) {
  frame f(64, 32);
  hal::dirty_tracker t(64, 32, hal::dirty_mode::spans, 11);
  t.plan(0, f.band(0, 32));
  t.end_frame();
  f.at(3, 2) = 1;
  f.at(5, 3) = 1;   // next row, close: merged into one window
  f.at(60, 20) = 1; // far away: its own window
  const auto& r = t.plan(0, f.band(0, 32));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].x, 3);
  EXPECT_EQ(r[0].y, 2);
  EXPECT_EQ(r[0].w, 3);
  EXPECT_EQ(r[0].h, 2);
  EXPECT_EQ(r[1].x, 60);
  EXPECT_EQ(r[1].y, 20);
  EXPECT_EQ(r[1].w * r[1].h, 1);
}

TEST(HalDirty, RowsModeSendsWholeRowsPerBand) {
  frame f(64, 32);
  hal::dirty_tracker t(64, 32, hal::dirty_mode::rows, 11);
  t.plan(0, f.band(0, 16));
  t.plan(16, f.band(16, 16));
  t.end_frame();
  f.at(10, 4) = 7;
  f.at(11, 20) = 7;
  EXPECT_EQ(t.plan(0, f.band(0, 16)).size(), 1u);
  const auto& r = t.plan(16, f.band(16, 16));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].x, 0);
  EXPECT_EQ(r[0].w, 64);
  EXPECT_EQ(r[0].y, 20);
  EXPECT_EQ(r[0].h, 1);
}
