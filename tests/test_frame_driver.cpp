// The freestanding frame driver (core/frame_driver.hpp): frames drawn into a
// statically sized frame_work equal the host facade's pixel for pixel, in
// host order and big-endian, in one band and in bands, with one colour buffer
// and two; the capacity function sizes memory so that nothing is dropped; and
// core::validate, the one place of a scene's range checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scanshade/core/frame_driver.hpp"
#include "scanshade/core/validate.hpp"
#include "scanshade/sim/feature_sets.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "scratch_dir.hpp"

using namespace scanshade;
namespace fs = std::filesystem;

namespace {

// Limits large enough for every demo scene and the quads sphere.
constexpr core::scene_limits big = [] {
  core::scene_limits l{4096, 8192, 32768, 64, 1024, 320, 240, 16};
  l.objects = 16;
  return l;
}();
constexpr core::scene_limits big_frame = [] {
  core::scene_limits l = big;
  l.band_lines = 0;
  return l;
}();

// Static work memory: constinit proves there is no dynamic initialisation
// (no static constructor) for such an instance.
constinit core::frame_work<big, core::pixel_format::rgb565_be, 2> work_be2;
constinit core::frame_work<big_frame, core::pixel_format::rgb565, 1> work_frame;

std::vector<std::string> scene_files() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(SCANSHADE_SOURCE_DIR) + "/scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path().string());
  files.push_back(std::string(SCANSHADE_SOURCE_DIR) + "/tests/data/bench-sphere-quads.toml");
  return files;
}

std::vector<std::uint16_t> facade_frame(const sim::scene_desc& d, std::uint64_t frame, int band_lines) {
  sim::render_options o;
  o.band_lines = band_lines;
  sim::frame_renderer r(d, o);
  std::vector<std::uint16_t> px(static_cast<std::size_t>(r.width()) * static_cast<std::size_t>(r.height()));
  r.render(frame, [&](const sim::band_view& b) {
    for (int y = 0; y < b.lines; ++y) {
      const auto* row = static_cast<const std::uint16_t*>(b.pixels) + static_cast<std::ptrdiff_t>(y) * b.stride;
      std::copy(row, row + b.width, px.begin() + static_cast<std::ptrdiff_t>(b.y0 + y) * r.width());
    }
  });
  return px;
}

template <core::features F, class Work>
std::vector<std::uint16_t> driver_frame(const core::scene& sc, std::uint64_t frame, Work& work, core::frame_stats& st) {
  std::vector<std::uint16_t> px(static_cast<std::size_t>(sc.out.width) * static_cast<std::size_t>(sc.out.height));
  core::frame_memory mem = work.memory();
  const core::band_buffer buf = work.bands();
  const void* previous = nullptr;
  core::render_frame<F>(sc, frame, mem, buf, [&](const core::band_view& b) {
    EXPECT_EQ(b.format, F.format);
    EXPECT_EQ(b.stride, static_cast<std::int32_t>(buf.stride));
    if (buf.count == 2) {
      EXPECT_NE(b.pixels, previous) << "two buffers alternate";
    }
    previous = b.pixels;
    for (int y = 0; y < b.lines; ++y)
      for (int x = 0; x < b.width; ++x) {
        const auto* p = static_cast<const std::uint8_t*>(b.pixels) + 2 * (static_cast<std::ptrdiff_t>(y) * b.stride + x);
        std::uint16_t v;
        if (F.format == core::pixel_format::rgb565_be) v = static_cast<std::uint16_t>(p[0] << 8 | p[1]);
        else v = *reinterpret_cast<const std::uint16_t*>(p);
        px[static_cast<std::size_t>(b.y0 + y) * static_cast<std::size_t>(b.width) + static_cast<std::size_t>(x)] = v;
      }
    return true;
  }, st);
  return px;
}

}  // namespace

constexpr core::features f_be = sim::feature_sets::with(core::features{}, core::pixel_format::rgb565_be);
constexpr core::features f_host = core::features{};

// A row's band without a division (band_of_row, core/render.hpp): the
// quotient row / band_lines for every band height and every row an image of
// max_image_px rows has (and the row past its last), exhaustively.
TEST(FrameDriver, BandOfARowIsTheQuotientForEveryBandHeight) {
  for (std::uint32_t b = 1; b <= static_cast<std::uint32_t>(core::max_image_px); ++b) {
    std::uint32_t m = 0, shift = 0;
    core::band_reciprocal(b, m, shift);
    ASSERT_LE(m, 1u << 13) << b;
    for (std::uint32_t r = 0; r <= static_cast<std::uint32_t>(core::max_image_px); ++r)
      ASSERT_EQ(core::band_of_row(r, m, shift), r / b) << r << " / " << b;
  }
}

TEST(FrameDriver, StaticWorkFramesEqualTheFacade) {
  int checked = 0;
  for (const std::string& file : scene_files()) {
    SCOPED_TRACE(file);
    const sim::scene_desc d = sim::load_scene(file);
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    ASSERT_TRUE(core::fits(big, core::limits_of(sc, 16)));
    ASSERT_TRUE(core::fits(big_frame, core::limits_of(sc, 0)));
    for (std::uint64_t frame : {0u, 7u}) {
      core::frame_stats st_banded{}, st_frame{};
      const std::vector<std::uint16_t> banded = driver_frame<f_be>(sc, frame, work_be2, st_banded);
      const std::vector<std::uint16_t> whole = driver_frame<f_host>(sc, frame, work_frame, st_frame);
      EXPECT_EQ(st_banded.dropped, 0u);
      EXPECT_EQ(st_frame.dropped, 0u);
      EXPECT_GT(st_frame.pixels_shaded, 0u);
      EXPECT_EQ(banded, facade_frame(d, frame, 16)) << "frame " << frame;
      EXPECT_EQ(whole, facade_frame(d, frame, 0)) << "frame " << frame;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
}

// Narrow refs (frame.hpp, narrow_ref: 4 bytes against 12, its rows derived), which a set
// without wide indices keeps (features::wide_indices: fewer than 65,535 polygons
// and 256 objects): on every scene, banded and whole, the frames are the
// facade's (12-byte refs), and so is every polygon's record.
constexpr core::features f_narrow = [] {
  core::features f = f_host;
  f.wide_indices = false;
  return f;
}();
constinit core::frame_work<big, f_narrow.format, 1, sizeof(core::polygon_setup), sizeof(core::transformed_vertex), true, true,
                           false>
    work_narrow;
constinit core::frame_work<big_frame, f_narrow.format, 1, sizeof(core::polygon_setup), sizeof(core::transformed_vertex), true,
                           true, false>
    work_narrow_frame;

TEST(FrameDriver, NarrowRefsDrawTheSameFramesAndRecords) {
  static_assert(sizeof(work_narrow.refs) * 3 == sizeof(work_be2.refs));
  static_assert(std::is_same_v<core::frame_work_of<big, f_narrow>, decltype(work_narrow)>);
  std::uint32_t compared = 0;
  for (const std::string& file : scene_files()) {
    SCOPED_TRACE(file);
    const sim::scene_desc d = sim::load_scene(file);
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    for (const int lines : {16, 0}) {
      sim::host_frame_memory wide(core::limits_of(sc, static_cast<std::uint32_t>(lines)), f_host.format);
      for (std::uint64_t frame : {0u, 7u}) {
        core::frame_stats st{};
        const std::vector<std::uint16_t> px = lines == 16 ? driver_frame<f_narrow>(sc, frame, work_narrow, st)
                                                          : driver_frame<f_narrow>(sc, frame, work_narrow_frame, st);
        EXPECT_EQ(st.dropped, 0u);
        EXPECT_EQ(px, facade_frame(d, frame, lines)) << "frame " << frame;
        core::frame_memory narrow = lines == 16 ? work_narrow.memory() : work_narrow_frame.memory();
        ASSERT_EQ(narrow.refs, nullptr);
        core::frame_stats sw{}, sn{};
        const core::frame_geometry gw =
            core::build_frame<f_host>(sc, frame, wide.memory(), static_cast<std::uint32_t>(lines), sw);
        const core::frame_geometry gn = core::build_frame<f_narrow>(sc, frame, narrow, static_cast<std::uint32_t>(lines), sn);
        ASSERT_EQ(gw.polygon_count, gn.polygon_count);
        for (std::uint32_t i = 0; i < gw.polygon_count; ++i) {
          const core::polygon_record rw = core::record_of<f_host>(sc, wide.memory(), i);
          const core::polygon_record rn = core::record_of<f_narrow>(sc, narrow, i);
          EXPECT_EQ(rw.row_min, rn.row_min) << i;
          EXPECT_EQ(rw.row_max, rn.row_max) << i;
          EXPECT_EQ(rw.object, rn.object) << i;
          EXPECT_EQ(rw.face, rn.face) << i;
          EXPECT_EQ(rw.corners, rn.corners) << i;
          EXPECT_EQ(rw.back_face, rn.back_face) << i;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 1000u);  // (4,016 polygons on the project's scenes)
}

// A set without wide indices in memory that keeps only wide refs draws
// nothing and counts every polygon it would have emitted as dropped (no
// index is cut to 16 bits).
TEST(FrameDriver, NarrowRefsNeedTheirMemory) {
  const sim::scene_desc d = sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/bench-sphere-gouraud.toml");
  const sim::quantised_scene q(d);
  core::frame_memory mem = work_be2.memory(), narrow = work_narrow.memory();
  ASSERT_EQ(mem.narrow_refs, nullptr);
  core::frame_stats st{}, fits{};
  const core::frame_geometry geo = core::build_frame<f_narrow>(q.scene(), 0, mem, 16, st);
  core::build_frame<f_narrow>(q.scene(), 0, narrow, 16, fits);
  EXPECT_EQ(geo.polygon_count, 0u);
  EXPECT_EQ(st.polygons_emitted, 0u);
  EXPECT_GT(fits.polygons_emitted, 0u);
  EXPECT_EQ(st.dropped, fits.polygons_emitted);
}

// The active list smaller than the polygons crossing a band: the band is
// drawn in several passes (its depth band kept between them), and the frames
// are those of a list that holds every polygon, pixel for pixel, with nothing
// dropped; a list of one polygon takes a pass per polygon. Fewer kept set-ups
// than polygons crossing into a later band (those without one are set up
// again at each band they cross) draw the same frames too.
template <core::features F>
core::frame_geometry render_host(const core::scene& sc, std::uint64_t frame, sim::host_frame_memory& work,
                                 std::vector<std::uint16_t>& px, core::frame_stats& st) {
  return core::render_frame<F>(sc, frame, work.memory(), work.bands(), [&](const core::band_view& b) {
    for (int y = 0; y < b.lines; ++y) {
      const auto* row = static_cast<const std::uint16_t*>(b.pixels) + static_cast<std::ptrdiff_t>(y) * b.stride;
      std::copy(row, row + b.width, px.begin() + static_cast<std::ptrdiff_t>(b.y0 + y) * b.width);
    }
    return true;
  }, st);
}

// (with wide refs and active entries, and with narrow ones: 16-bit slots and
// bands, rows derived)
TEST(FrameDriver, ASmallActivePoolDrawsTheSameFrames) {
  std::vector<std::string> files = scene_files();
  files.push_back(std::string(SCANSHADE_SOURCE_DIR) + "/tests/data/scene-load/full.toml");       // two-sided, screen polygons
  files.push_back(std::string(SCANSHADE_SOURCE_DIR) + "/tests/data/facing/mirrored-sphere.toml");  // two-sided, mirrored
  std::uint64_t split = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const sim::scene_desc d = sim::load_scene(file);
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    for (const std::uint32_t lines : {16u, 5u}) {
      const std::vector<std::uint16_t> want = facade_frame(d, 3, static_cast<int>(lines));
      // a pool of every polygon first: it never splits a band, and says how
      // many cross the busiest one, the smallest pool that splits none
      std::uint32_t most = 0;
      bool narrow = false;
      auto draw = [&](std::uint32_t pool, std::uint32_t kept = 0) {
        core::scene_limits l = core::limits_of(sc, lines);
        l.active_polygons = pool;
        l.kept_setups = kept;
        sim::host_frame_memory work(l, f_host.format);
        const std::uint32_t list = pool == 0 ? work.capacity().polygons : std::min(pool, work.capacity().polygons);
        EXPECT_EQ(work.capacity().active, list);
        EXPECT_EQ(work.capacity().setups, (kept == 0 ? list : std::min(kept, list)) + 1);
        core::frame_stats st{};
        std::vector<std::uint16_t> px(want.size());
        const core::frame_geometry geo =
            narrow ? render_host<f_narrow>(sc, 3, work, px, st) : render_host<f_host>(sc, 3, work, px, st);
        EXPECT_EQ(st.dropped, 0u);
        EXPECT_EQ(px, want) << "bands of " << lines << ", list " << pool << ", kept " << kept << (narrow ? ", narrow" : "");
        if (kept > 0) {
          EXPECT_LE(geo.most_kept, kept);
        }
        split += geo.passes;
        return geo;
      };
      for (const bool n : {false, true}) {
        narrow = n;
        const core::frame_geometry all = draw(0);
        EXPECT_EQ(all.passes, 0u);
        most = all.most_active;
        ASSERT_GE(most, 2u) << "some band is crossed by two polygons";
        EXPECT_EQ(draw(most).passes, 0u);
        EXPECT_GT(draw(most - 1).passes, 0u);
        EXPECT_GT(draw(1).passes, 0u);
        draw(2);
        EXPECT_EQ(draw(most, 1).passes, 0u);
        const std::uint32_t kept_all = all.most_kept;
        if (kept_all > 1) {
          EXPECT_EQ(draw(most, kept_all / 2).passes, 0u);
          EXPECT_EQ(draw(most, kept_all).most_kept, kept_all);
        }
        draw(most - 1, 1);
      }
    }
  }
  EXPECT_GT(split, 0u);
}

// Fast Phong sets set their polygons up in batches where the build optimises
// for speed (core/render.hpp, setups_batched): the batches draw the same
// pixels and keep the same set-ups from band to band as the loop that sets up
// each polygon as it is drawn. The unbatched loop is that of the same set
// without fast Phong (every scene here draws the same pixels in both: none sets
// a Phong tolerance), so the two must agree on the pixels, on the most set-ups
// kept at once, the passes and the busiest list, for every pool, band height
// and frame.
TEST(FrameDriver, BatchedSetUpsKeepWhatTheUnbatchedLoopKeeps) {
  constexpr core::features f_unbatched = [] {
    core::features f = f_host;
    f.fast_phong = false;
    return f;
  }();
  static_assert(core::detail::setups_batched<f_host> && !core::detail::setups_batched<f_unbatched>);
  std::uint32_t compared = 0, kept_any = 0;
  for (const std::string& file : scene_files()) {
    SCOPED_TRACE(file);
    const sim::scene_desc d = sim::load_scene(file);
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    ASSERT_EQ(sc.fast_phong_tolerance_q16, 0) << "a scene without fast Phong: both sets draw the same pixels";
    for (const std::uint32_t lines : {16u, 5u}) {
      for (const std::uint32_t kept : {0u, 1u, 3u}) {
        for (const std::uint64_t frame : {0u, 7u}) {
          auto draw = [&]<core::features F>(std::vector<std::uint16_t>& px) {
            core::scene_limits l = core::limits_of(sc, lines);
            l.kept_setups = kept;
            sim::host_frame_memory work(l, F.format);
            core::frame_stats st{};
            px.assign(static_cast<std::size_t>(sc.out.width) * static_cast<std::size_t>(sc.out.height), 0);
            const core::frame_geometry g = render_host<F>(sc, frame, work, px, st);
            EXPECT_EQ(st.dropped, 0u);
            return g;
          };
          std::vector<std::uint16_t> a, b;
          const core::frame_geometry ga = draw.template operator()<f_host>(a);
          const core::frame_geometry gb = draw.template operator()<f_unbatched>(b);
          EXPECT_EQ(a, b) << "bands of " << lines << ", kept " << kept << ", frame " << frame;
          EXPECT_EQ(ga.most_kept, gb.most_kept) << "bands of " << lines << ", kept " << kept << ", frame " << frame;
          EXPECT_EQ(ga.most_active, gb.most_active);
          EXPECT_EQ(ga.passes, gb.passes);
          kept_any += ga.most_kept > 0 ? 1 : 0;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(kept_any, 0u) << "some frame keeps set-ups from band to band";
  std::printf("[ measured ] %u frames compared, %u of them keep set-ups between bands\n", compared, kept_any);
}

// Bands drawn in any order (here bottom to top, then one band twice): a band
// that does not follow the one drawn before builds its active list anew.
TEST(FrameDriver, BandsInAnyOrderDrawTheSamePixels) {
  const sim::scene_desc d = sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/bench-sphere.toml");
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  const std::vector<std::uint16_t> want = facade_frame(d, 5, 16);
  sim::host_frame_memory work(core::limits_of(sc, 16), f_host.format);
  core::frame_stats st{};
  core::frame_geometry geo = core::build_frame<f_host>(sc, 5, work.memory(), 16, st);
  ASSERT_GT(geo.band_count, 2u);
  std::vector<std::uint16_t> px(want.size()), depth(static_cast<std::size_t>(sc.out.width) * 16);
  auto band = [&](std::uint32_t b) {
    const int y0 = static_cast<int>(b * geo.band_lines);
    const int lines = std::min(static_cast<int>(geo.band_lines), sc.out.height - y0);
    const core::band_target t{px.data() + static_cast<std::ptrdiff_t>(y0) * sc.out.width, depth.data(), sc.out.width,
                              sc.out.width, y0, lines};
    core::render_band<f_host>(sc, work.memory(), geo, b, t, st);
  };
  for (std::uint32_t b = geo.band_count; b-- > 0;) band(b);
  EXPECT_EQ(px, want);
  band(geo.band_count / 2);
  band(geo.band_count / 2);
  band(geo.band_count / 2 + 1);
  EXPECT_EQ(px, want);
  EXPECT_EQ(st.dropped, 0u);
}

// What the facade allocated before the driver existed, for each scene: the
// capacity function gives the same sizes (so the same frames, and no drop).
TEST(FrameDriver, CapacityIsTheFacadeSizing) {
  for (const std::string& file : scene_files()) {
    SCOPED_TRACE(file);
    const sim::quantised_scene q(sim::load_scene(file));
    const core::scene& sc = q.scene();
    for (std::uint32_t lines : {0u, 1u, 16u, 1000u}) {
      const core::frame_capacity c = core::capacity(core::limits_of(sc, lines));
      const std::uint32_t h = static_cast<std::uint32_t>(sc.out.height);
      const std::uint32_t bl = lines == 0 || lines > h ? h : lines;
      const std::uint32_t bands = (h + bl - 1) / bl;
      EXPECT_EQ(c.vertices, std::max<std::uint32_t>(1, q.total_object_vertices()));
      EXPECT_EQ(c.screen_vertices, q.total_face_vertices());
      EXPECT_EQ(c.polygons, std::max<std::uint32_t>(1, q.total_polygons()));
      EXPECT_EQ(c.bands, bands);
      EXPECT_EQ(c.active, c.polygons) << "the default list: every polygon";
      EXPECT_EQ(c.setups, c.polygons + 1) << "the default pool: a set-up per polygon, and the scratch slot";
      EXPECT_EQ(c.bin_entries, c.polygons) << "each polygon once, under its first band";
      EXPECT_EQ(c.band_pixels, static_cast<std::uint32_t>(sc.out.width) * bl);
    }
  }
}

// Memory sized as the bake sizes a scene that no face clips (may_clip
// false): a face's record names its object's transformed vertices, and only
// a Gouraud back face (lit with flipped normals) has corners of its own, so
// the screen vertices hold the two-sided objects' faces' corners and no more.
// A two-sided plane seen from both sides (frame 7 turns it over), a
// two-sided flat cube, a mirrored Phong sphere, through a small pool: the
// frames equal the facade's, nothing dropped.
TEST(FrameDriver, FacesNameTheirVerticesWithoutClipRoom) {
  const fs::path dir = test::scratch_dir("scanshade-corners");  // scratch_dir.hpp: kept when a test fails
  const fs::path file = dir / "s.toml";
  std::ofstream(file) << "[output]\nwidth = 160\nheight = 120\n[camera]\neye = [0.0, 1.0, 7.0]\nfov_y_deg = 40.0\n"
                         "[[light]]\nkind = \"point\"\nposition = [2.0, 3.0, 4.0]\nintensity = [0.9, 0.8, 0.7]\n"
                         "[[material]]\nname = \"m\"\ncolor = [200, 160, 60]\nkd = 0.7\nks = 0.4\nshininess = 16.0\n"
                         "[[object]]\nprimitive = \"plane\"\nsize = 2.0\nsubdivisions = 4\nmaterial = \"m\"\n"
                         "shading = \"gouraud\"\ntwo_sided = true\nrotate_deg = [70.0, 0.0, 0.0]\n"
                         "spin_deg_per_frame = [25.0, 0.0, 0.0]\ntranslate = [-1.5, 0.0, 0.0]\n"
                         "[[object]]\nprimitive = \"cube\"\nsize = 1.0\nmaterial = \"m\"\nshading = \"flat\"\n"
                         "two_sided = true\ntranslate = [1.5, 0.5, 0.0]\nspin_deg_per_frame = [0.0, 10.0, 0.0]\n"
                         "[[object]]\nprimitive = \"sphere\"\nmaterial = \"m\"\nshading = \"phong\"\n"
                         "scale = [-0.6, 0.6, 0.6]\ntranslate = [0.0, -1.0, 0.0]\n";
  const sim::scene_desc d = sim::load_scene(file.string());
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  core::scene_limits l = core::limits_of(sc, 16);
  l.may_clip = false;
  l.active_polygons = 6;
  ASSERT_GT(l.two_sided_face_vertices, 0u);
  ASSERT_LT(l.two_sided_face_vertices, l.face_vertices);
  sim::host_frame_memory work(l, f_host.format);
  EXPECT_EQ(work.capacity().screen_vertices, l.two_sided_face_vertices);
  EXPECT_EQ(work.capacity().vertices, q.total_object_vertices());
  std::uint32_t backs = 0, own = 0;
  for (std::uint64_t frame : {0u, 7u}) {
    SCOPED_TRACE(frame);
    core::frame_stats st{};
    const std::vector<std::uint16_t> px = driver_frame<f_host>(sc, frame, work, st);
    EXPECT_EQ(st.dropped, 0u);
    EXPECT_EQ(st.clipped, 0u);
    EXPECT_EQ(px, facade_frame(d, frame, 16));
    for (std::uint32_t i = 0; i < st.polygons_emitted; ++i) {
      const core::polygon_record r = core::record_of<f_host>(sc, work.memory(), i);
      backs += r.back_face;
      own += r.corners == nullptr;
      EXPECT_EQ(r.corners == nullptr, r.back_face && r.mode == core::shading::gouraud) << "polygon " << i;
    }
  }
  EXPECT_GT(own, 0u) << "the plane's back faces";
  EXPECT_GT(backs, own) << "and the cube's";
}

// Set-ups sized by the feature set (setup.hpp, polygon_setup_of): a set of
// lit Gouraud triangles that never clip has four attribute slots, a convex
// walk of three vertices (a triangle outside the planes' bounds) and no fast
// Phong terms, a slot far smaller than every set's. A pool of such slots draws
// the bench sphere as the facade does; a set whose set-ups do not fit the
// slots draws nothing and counts every polygon as dropped.
constexpr core::features gouraud_triangles = [] {
  core::features f = f_host;
  f.phong = false;
  f.fast_phong = false;
  f.clipping = false;
  f.polygon_vertices = 3;
  return f;
}();
constexpr core::scene_limits small_pool = [] {
  core::scene_limits l = big;
  l.active_polygons = 12;
  return l;
}();
constinit core::frame_work<small_pool, core::pixel_format::rgb565, 1, core::setup_bytes<gouraud_triangles>> work_tri;

TEST(FrameDriver, SetUpsSizedByTheFeatureSet) {
  static_assert(core::setup_bytes<gouraud_triangles> * 5 < sizeof(core::polygon_setup) * 3);  // below 60 %
  static_assert(core::setup_bytes<core::generic_rgb888> == sizeof(core::polygon_setup));
  const sim::scene_desc d = sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/bench-sphere-gouraud.toml");
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  const core::features need = q.needed_features(core::pixel_format::rgb565);
  ASSERT_FALSE(need.phong || need.fast_phong || need.clipping || need.polygon_vertices > 3);
  ASSERT_TRUE(core::fits(small_pool, core::limits_of(sc, 16)));
  for (std::uint64_t frame : {0u, 37u}) {
    core::frame_stats st{};
    EXPECT_EQ(driver_frame<gouraud_triangles>(sc, frame, work_tri, st), facade_frame(d, frame, 16)) << "frame " << frame;
    EXPECT_EQ(st.dropped, 0u);
  }
  core::frame_stats st{};
  core::frame_memory mem = work_tri.memory();
  const core::frame_geometry geo = core::build_frame<f_host>(sc, 0, mem, 16, st);
  EXPECT_EQ(geo.polygon_count, 0u);
  EXPECT_GT(st.dropped, 0u);
  EXPECT_EQ(st.dropped, st.polygons_emitted);
}

// Transformed vertices sized by the feature set (frame.hpp,
// transformed_vertex_of): a set that lights at vertices, never clips and
// draws front faces only keeps 28 bytes of a Gouraud vertex (16 of a flat
// one), lit as it is transformed, and copies a polygon's corners out for
// set-up; the frames are the facade's. A set whose vertices do not fit the
// slots draws no object and counts every face as dropped.
constexpr core::features gouraud_front_faces = [] {
  core::features f = gouraud_triangles;
  f.two_sided = false;
  return f;
}();
constexpr core::features flat_front_faces = [] {
  core::features f = gouraud_front_faces;
  f.gouraud = false;
  return f;
}();
constinit core::frame_work<small_pool, core::pixel_format::rgb565, 1, core::setup_bytes<gouraud_front_faces>,
                           core::vertex_bytes<gouraud_front_faces>>
    work_compact;

TEST(FrameDriver, VerticesSizedByTheFeatureSet) {
  static_assert(core::compact_vertices(gouraud_front_faces) && core::compact_vertices(flat_front_faces));
  static_assert(!core::compact_vertices(gouraud_triangles) && !core::compact_vertices(core::generic_rgb565));
  static_assert(core::vertex_bytes<gouraud_front_faces> * 2 < sizeof(core::transformed_vertex));
  static_assert(core::vertex_bytes<flat_front_faces> < core::vertex_bytes<gouraud_front_faces>);
  for (const char* name : {"bench-sphere-gouraud.toml", "bench-sphere-flat.toml"}) {
    SCOPED_TRACE(name);
    const sim::scene_desc d = sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/" + name);
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    const core::features need = q.needed_features(core::pixel_format::rgb565);
    ASSERT_FALSE(need.phong || need.clipping || need.two_sided || need.polygon_vertices > 3);
    ASSERT_TRUE(core::fits(small_pool, core::limits_of(sc, 16)));
    for (std::uint64_t frame : {0u, 37u}) {
      core::frame_stats st{};
      EXPECT_EQ(driver_frame<gouraud_front_faces>(sc, frame, work_compact, st), facade_frame(d, frame, 16)) << "frame " << frame;
      EXPECT_EQ(st.dropped, 0u);
      EXPECT_GT(st.pixels_shaded, 0u);
    }
  }
  const sim::quantised_scene q(sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/bench-sphere-gouraud.toml"));
  core::frame_stats st{};
  core::frame_memory mem = work_compact.memory();
  const core::frame_geometry geo = core::build_frame<gouraud_triangles>(q.scene(), 0, mem, 16, st);
  EXPECT_EQ(geo.polygon_count, 0u);
  EXPECT_EQ(st.dropped, 960u);
  EXPECT_EQ(st.polygons, 960u);
}

// Memory sized below the scene: the stages count what they drop and write
// nothing past it (the vectors are exactly the capacity).
TEST(FrameDriver, TooLittleMemoryDropsAndCounts) {
  const sim::quantised_scene q(sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/bench-sphere.toml"));
  const core::scene& sc = q.scene();
  core::scene_limits l = core::limits_of(sc, 16);
  l.faces = 100;
  l.face_vertices = 300;
  sim::host_frame_memory work(l, core::features{}.format);
  core::frame_stats st{};
  int bands = 0;
  core::render_frame<core::features{}>(sc, 0, work.memory(), work.bands(), [&](const core::band_view&) { return ++bands < 3; }, st);
  EXPECT_GT(st.dropped, 0u);
  EXPECT_EQ(bands, 3) << "a flush returning false ends the frame";
}

TEST(Validate, DemoScenesPass) {
  for (const std::string& file : scene_files()) {
    const sim::quantised_scene q(sim::load_scene(file));
    EXPECT_TRUE(core::validate(q.scene()).ok()) << file;
  }
}

// Each check on a copy of a valid scene with one value moved past its bound
// (and one just inside it).
TEST(Validate, EachBoundNamesItsProblem) {
  const sim::quantised_scene q(sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/trio.toml"));
  const core::scene& base = q.scene();
  ASSERT_GE(base.light_count, 1u);
  ASSERT_GE(base.object_count, 2u);
  {
    core::scene s = base;
    s.out.width = core::max_image_px;
    s.out.height = 1;
    EXPECT_TRUE(core::validate(s).ok());
    s.out.width = core::max_image_px + 1;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::image_size);
    s.out.width = 240;
    s.out.height = 0;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::image_size);
  }
  {
    core::scene s = base;
    s.cam.scale_q8 = core::max_magnification_q8;
    EXPECT_TRUE(core::validate(s).ok());
    s.cam.scale_q8 += 1;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::camera_magnification);
    s.cam.scale_q8 = 0;  // (the vertex stage takes the scale as an int32: 0 .. max_magnification_q8)
    EXPECT_TRUE(core::validate(s).ok());
    s.cam.scale_q8 = -1;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::camera_magnification);
  }
  {
    core::scene s = base;
    s.cam.far_q24 = core::max_extent_q24 + 1;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::camera_far);
  }
  {
    std::vector<core::light> lights(base.lights, base.lights + base.light_count);
    core::scene s = base;
    s.lights = lights.data();
    lights.back().intensity[2] = core::max_intensity_q16 + 1;
    const core::scene_check c = core::validate(s);
    EXPECT_EQ(c.problem, core::scene_problem::light_intensity);
    EXPECT_EQ(c.index, base.light_count - 1);
    EXPECT_EQ(c.channel, 2);
    lights.back() = base.lights[base.light_count - 1];
    // 300 + 300 + 300 units: 519.6 from the eye
    for (int i = 0; i < 3; ++i) lights.back().position[i] = std::int64_t{300} << 24;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::light_distance);
    for (int i = 0; i < 3; ++i) lights.back().position[i] = std::int64_t{295} << 24;  // 510.9
    EXPECT_TRUE(core::validate(s).ok());
    lights.back().position[0] = INT64_MIN;  // no overflow on the way
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::light_distance);
  }
  {
    std::vector<core::object> o(base.objects, base.objects + base.object_count);
    core::scene s = base;
    s.objects = o.data();
    o[1].matrix_exponent += 12;  // 4096 times larger
    const core::scene_check c = core::validate(s);
    EXPECT_EQ(c.problem, core::scene_problem::object_reach);
    EXPECT_EQ(c.index, 1u);
    o[1] = base.objects[1];
    o[1].translate[0] = INT64_MAX;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::object_reach);
  }
  {
    std::vector<core::screen_polygon> p = {core::screen_polygon{}};
    core::scene s = base;
    s.polygons = p.data();
    s.polygon_count = 1;
    p[0].count = core::max_polygon_vertices;
    EXPECT_TRUE(core::validate(s).ok());
    p[0].count = core::max_polygon_vertices + 1;
    EXPECT_EQ(core::validate(s).problem, core::scene_problem::polygon_vertices);
  }
}

// The facade's messages come from validate's answer, worded as before.
TEST(Validate, FacadeMessages) {
  const fs::path dir = test::scratch_dir("scanshade-validate");  // scratch_dir.hpp: kept when a test fails
  auto message = [&](const std::string& toml) -> std::string {
    const fs::path p = dir / "s.toml";
    std::ofstream(p) << toml;
    try {
      const sim::quantised_scene q(sim::load_scene(p.string()));
    } catch (const sim::input_error& e) {
      return e.message();
    }
    return std::string("(accepted)");
  };
  const std::string cube = "[[object]]\nprimitive = \"cube\"\n";
  // far and intensities past the bounds the loader refuses first: a
  // scene_desc built by a program
  auto quantise_message = [&](sim::scene_desc d) -> std::string {
    try {
      const sim::quantised_scene q(d);
    } catch (const sim::input_error& e) {
      return e.message();
    }
    return std::string("(accepted)");
  };
  std::ofstream(dir / "cube.toml") << cube << "\n[[light]]\ndirection = [0, 0, -1]\n";
  const sim::scene_desc base = sim::load_scene((dir / "cube.toml").string());
  sim::scene_desc d = base;
  d.camera.far = 600;
  EXPECT_NE(quantise_message(d).find("[camera] far = 600.000000 is beyond the fixed-point range (at most 512 world units)"),
            std::string::npos) << quantise_message(d);
  d = base;
  d.lights.at(0).intensity[1] = 65;
  EXPECT_NE(quantise_message(d).find("a light intensity above 64 is outside the fixed-point range"), std::string::npos);
  d = base;
  d.ambient = glm::dvec3(1, 70, 1);
  EXPECT_NE(quantise_message(d).find("an ambient intensity above 64 is outside the fixed-point range"), std::string::npos);
  d.camera.far = 600;  // the camera is reported first, as before
  EXPECT_NE(quantise_message(d).find("[camera] far = "), std::string::npos);
  EXPECT_NE(message("[[light]]\nkind = \"point\"\nposition = [0, 0, 600]\n" + cube)
                .find("a point light is more than 512 world units from the eye"),
            std::string::npos);
  EXPECT_NE(message(cube + "\n[[object]]\nprimitive = \"cube\"\nscale = 1e6\n").find("[[object]] 2: it reaches 1"),
            std::string::npos);
  EXPECT_EQ(message(cube), "(accepted)");
}
// The pool the microcontroller builds hold (SCANSHADE_MCU_ACTIVE_POLYGONS,
// firmware/mcu/CMakeLists.txt): the most triangles crossing one band of the
// bench sphere over frames 0..719 of its spin, printed here for 16- and
// 8-line bands; a pool of that many draws every band of those frames in one
// pass, one fewer does not.
TEST(FrameDriver, TheMcuSpheresBusiestBand) {
  const sim::scene_desc d = sim::load_scene(std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/bench-sphere-gouraud.toml");
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  for (const std::uint32_t lines : {16u, 8u}) {
    std::uint32_t most_kept = 0;
    auto spin = [&](std::uint32_t pool, std::uint32_t& most, std::uint32_t& passes) {
      core::scene_limits l = core::limits_of(sc, lines);
      l.active_polygons = pool;
      sim::host_frame_memory work(l, f_host.format);
      most = passes = most_kept = 0;
      for (std::uint64_t fr = 0; fr < 720; ++fr) {
        core::frame_stats st{};
        const core::frame_geometry g =
            core::render_frame<f_host>(sc, fr, work.memory(), work.bands(), [](const core::band_view&) { return true; }, st);
        most = std::max(most, g.most_active);
        most_kept = std::max(most_kept, g.most_kept);
        passes += g.passes;
      }
    };
    std::uint32_t most = 0, passes = 0, m = 0;
    spin(0, most, passes);
    std::printf("bench-sphere, %u-line bands, frames 0..719: at most %u of %u triangles cross one band, "
                "at most %u keep a set-up at once (cross into a later band)\n", lines, most,
                static_cast<std::uint32_t>(q.total_polygons()), most_kept);
    EXPECT_LE(most_kept, most);
    spin(most, m, passes);
    EXPECT_EQ(passes, 0u);
    spin(most - 1, m, passes);
    EXPECT_GT(passes, 0u);
  }
}
