#include "scanshade/hal/dbi_bus.hpp"

#include <algorithm>
#include <cstring>

namespace scanshade::hal {

dbi_bus::dbi_bus(dbi_link& link, std::span<std::uint8_t> scratch, bus_clocks clocks)
    : link_(link), scratch_(scratch), clocks_(clocks) {}

status dbi_bus::send(dc_level level, std::span<const std::uint8_t> bytes, clock_class clock) {
  const std::size_t limit = std::max<std::size_t>(link_.max_transfer(), 1);
  while (!bytes.empty()) {
    const auto piece = bytes.first(std::min(bytes.size(), limit));
    if (log_) log_->record(level, piece);
    if (status s = link_.transfer(level, piece, clock); !s) return s;
    ++counters_.transfers;
    (clock == clock_class::command ? counters_.command_bytes : counters_.pixel_bytes) +=
        piece.size();
    bytes = bytes.subspan(piece.size());
  }
  return {};
}

status dbi_bus::command(std::uint8_t cmd, std::span<const std::uint8_t> params) {
  const std::uint8_t c[1] = {cmd};
  if (status s = send(dc_level::command, c, clock_class::command); !s) return s;
  if (!params.empty()) return send(dc_level::data, params, clock_class::command);
  return {};
}

status dbi_bus::write_pixels(const pixel_view& pixels) {
  // Even-sized chunks so no pixel is split across transfers.
  const std::size_t chunk = std::min(scratch_.size(), link_.max_transfer()) & ~std::size_t{1};
  if (chunk == 0)
    return status::failure(errc::invalid_argument, 0, "pixel scratch buffer too small");
  std::size_t fill = 0;
  if (pixels.order == pixel_order::wire) {
    const auto row_bytes = static_cast<std::size_t>(pixels.width) * 2;
    if (pixels.height == 1 || pixels.stride == pixels.width) {
      // back to back: the caller's bytes, in the same chunks as below
      std::span<const std::uint8_t> all(reinterpret_cast<const std::uint8_t*>(pixels.data),
                                        row_bytes * static_cast<std::size_t>(pixels.height));
      zero_copy_bytes_ += all.size();
      while (!all.empty()) {
        const auto piece = all.first(std::min(all.size(), chunk));
        if (status s = send(dc_level::data, piece, clock_class::pixel); !s) return s;
        all = all.subspan(piece.size());
      }
      return {};
    }
    for (int y = 0; y < pixels.height; ++y) {
      std::span<const std::uint8_t> row(reinterpret_cast<const std::uint8_t*>(pixels.row(y)), row_bytes);
      while (!row.empty()) {
        const std::size_t n = std::min(row.size(), chunk - fill);
        std::memcpy(scratch_.data() + fill, row.data(), n);
        fill += n;
        row = row.subspan(n);
        if (fill == chunk) {
          if (status s = send(dc_level::data, scratch_.first(fill), clock_class::pixel); !s) return s;
          fill = 0;
        }
      }
    }
    if (fill) return send(dc_level::data, scratch_.first(fill), clock_class::pixel);
    return {};
  }
  for (int y = 0; y < pixels.height; ++y) {
    const std::uint16_t* src = pixels.row(y);
    for (int x = 0; x < pixels.width; ++x) {
      const std::uint16_t v = src[x];  // RGB565, sent MSB first
      scratch_[fill] = static_cast<std::uint8_t>(v >> 8);
      scratch_[fill + 1] = static_cast<std::uint8_t>(v & 0xFF);
      fill += 2;
      if (fill == chunk) {
        if (status s = send(dc_level::data, scratch_.first(fill), clock_class::pixel); !s) return s;
        fill = 0;
      }
    }
  }
  if (fill) return send(dc_level::data, scratch_.first(fill), clock_class::pixel);
  return {};
}

}  // namespace scanshade::hal
