#include "band_pipeline.hpp"

#include <utility>

namespace scanshade::fw {

band_pipeline::band_pipeline(send_fn send) : send_(std::move(send)), worker_([this] { run(); }) {}

band_pipeline::~band_pipeline() {
  {
    std::lock_guard lock(m_);
    quit_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

bool band_pipeline::submit(int y0, const hal::pixel_view& band, bool end_of_frame) {
  std::unique_lock lock(m_);
  // At most one band is pending here (the previous submit waited for that),
  // so a slot is free.
  if (!failed_.ok()) return false;
  queue_[(head_ + count_) % 2] = job{y0, band, end_of_frame};
  ++count_;
  cv_.notify_all();
  cv_.wait(lock, [&] { return count_ <= 1; });
  return failed_.ok();
}

hal::status band_pipeline::drain() {
  std::unique_lock lock(m_);
  cv_.wait(lock, [&] { return count_ == 0; });
  return failed_;
}

void band_pipeline::run() {
  std::unique_lock lock(m_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || count_ > 0; });
    if (count_ == 0) return;  // quit, nothing left to send
    const job j = queue_[head_];
    const bool skip = !failed_.ok();  // after a failure: no more transfers
    lock.unlock();
    const hal::status st = skip ? hal::status{} : send_(j.y0, j.band, j.end_of_frame);
    lock.lock();
    if (!st.ok() && failed_.ok()) failed_ = st;
    head_ = (head_ + 1) % 2;
    --count_;  // the band's buffer is free from here
    cv_.notify_all();
  }
}

}  // namespace scanshade::fw
