// Rendering on one core while the other sends: the frame driver draws band
// b + 1 into one buffer while a transfer thread sends band b from the other.
// No pixel is copied: submit hands over the driver's buffer, and returns once
// the band before it is sent (its buffer is then the driver's again).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "scanshade/hal/dbi_bus.hpp"
#include "scanshade/hal/status.hpp"

namespace scanshade::fw {

class band_pipeline {
 public:
  // Called on the transfer thread, one band at a time, in order.
  using send_fn = std::function<hal::status(int y0, const hal::pixel_view& band, bool end_of_frame)>;

  explicit band_pipeline(send_fn send);
  ~band_pipeline();  // sends what was submitted, then stops the thread
  band_pipeline(const band_pipeline&) = delete;
  band_pipeline& operator=(const band_pipeline&) = delete;

  // Queues the band (its pixels must stay untouched until the next submit or
  // drain returns), then waits until no earlier band is queued or in flight.
  // False once a transfer has failed (drain says how).
  bool submit(int y0, const hal::pixel_view& band, bool end_of_frame);
  // Waits until every submitted band is sent; the first failure, if any.
  hal::status drain();

 private:
  struct job {
    int y0 = 0;
    hal::pixel_view band{};
    bool end_of_frame = false;
  };
  void run();

  send_fn send_;
  job queue_[2];
  int head_ = 0, count_ = 0;  // count_: queued or in flight
  bool quit_ = false;
  hal::status failed_;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread worker_;  // last: started once the members above exist
};

}  // namespace scanshade::fw
