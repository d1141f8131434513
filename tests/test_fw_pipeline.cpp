// The firmware's band pipeline (firmware/src/band_pipeline.*): bands are sent
// in order, a buffer handed over is never drawn into again before its band
// is sent (the frame driver's two buffers alternate), a failure stops the
// transfers and is reported, and nothing submitted is lost at shutdown.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include "band_pipeline.hpp"

using namespace scanshade;

namespace {

constexpr int width = 16, lines = 4;

// What the driver does: band k drawn (every pixel = k) into buffer k % 2,
// then submitted.
struct two_buffers {
  std::vector<std::uint16_t> px[2] = {std::vector<std::uint16_t>(width * lines), std::vector<std::uint16_t>(width * lines)};
  hal::pixel_view draw(int k) {
    std::vector<std::uint16_t>& b = px[k % 2];
    std::fill(b.begin(), b.end(), static_cast<std::uint16_t>(k));
    return {b.data(), width, lines, width, hal::pixel_order::wire};
  }
};

}  // namespace

TEST(BandPipeline, SendsInOrderAndNeverWhileTheBufferIsRedrawn) {
  for (int round = 0; round < 20; ++round) {
    std::mt19937 rng(static_cast<unsigned>(round));
    std::vector<int> delays_us(64);
    for (int& d : delays_us) d = static_cast<int>(rng() % 300);
    std::vector<int> sent;
    std::vector<bool> eof;
    std::atomic<int> torn{0};
    two_buffers bufs;
    {
      fw::band_pipeline p([&](int y0, const hal::pixel_view& band, bool end_of_frame) {
        const int k = y0 / lines;
        std::this_thread::sleep_for(std::chrono::microseconds(delays_us[static_cast<std::size_t>(k)]));
        for (int y = 0; y < band.height; ++y)
          for (int x = 0; x < band.width; ++x)
            if (band.row(y)[x] != k) ++torn;
        sent.push_back(k);
        eof.push_back(end_of_frame);
        return hal::status{};
      });
      for (int k = 0; k < 64; ++k) {
        if (k % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(delays_us[static_cast<std::size_t>(63 - k)]));
        ASSERT_TRUE(p.submit(k * lines, bufs.draw(k), k % 16 == 15));
        if (k % 16 == 15) {
          ASSERT_TRUE(p.drain().ok());  // between frames
        }
      }
    }
    EXPECT_EQ(torn.load(), 0) << "a band was drawn over while it was being sent";
    ASSERT_EQ(sent.size(), 64u);
    for (int k = 0; k < 64; ++k) {
      EXPECT_EQ(sent[static_cast<std::size_t>(k)], k);
      EXPECT_EQ(eof[static_cast<std::size_t>(k)], k % 16 == 15);
    }
  }
}

TEST(BandPipeline, AFailureStopsTheTransfersAndIsReported) {
  std::vector<int> sent;
  two_buffers bufs;
  fw::band_pipeline p([&](int y0, const hal::pixel_view&, bool) {
    sent.push_back(y0 / lines);
    if (y0 / lines == 3) return hal::status::failure(hal::errc::io_error, 5, "the link went away");
    return hal::status{};
  });
  int accepted = 0;
  for (int k = 0; k < 10; ++k) {
    if (!p.submit(k * lines, bufs.draw(k), false)) break;
    ++accepted;
  }
  const hal::status s = p.drain();
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "the link went away");
  EXPECT_GE(accepted, 3);
  EXPECT_LE(accepted, 5);  // refused at the latest once band 4 waited for band 3
  ASSERT_GE(sent.size(), 4u);
  EXPECT_EQ(sent.back(), 3) << "no transfer after the failure";
  EXPECT_FALSE(p.submit(0, bufs.draw(0), false));
}

TEST(BandPipeline, ShutdownSendsWhatWasSubmitted) {
  int sent = 0;
  two_buffers bufs;
  {
    fw::band_pipeline p([&](int, const hal::pixel_view&, bool) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ++sent;
      return hal::status{};
    });
    ASSERT_TRUE(p.submit(0, bufs.draw(0), false));
    ASSERT_TRUE(p.submit(lines, bufs.draw(1), true));
  }  // no drain: the destructor sends the band still queued
  EXPECT_EQ(sent, 2);
}
