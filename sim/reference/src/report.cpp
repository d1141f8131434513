#include "scanshade/sim/report.hpp"

#include "scanshade/sim/measure.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace scanshade::sim {

namespace {

std::string num(double v, int precision = 6) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", precision, v);
  return b;
}

std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

}  // namespace

std::vector<report_config> report_configs() {
  std::vector<report_config> c;
  c.push_back({"default", {16, 2, 1024}, 0});
  for (int sb : {8, 12, 20}) c.push_back({"span_bits=" + std::to_string(sb), {sb, 2, 1024}, 0});
  for (int nw : {0, 1}) c.push_back({"newton=" + std::to_string(nw), {16, nw, 1024}, 0});
  for (std::uint32_t t : {64u, 256u}) c.push_back({"specular_table=" + std::to_string(t), {16, 2, t}, 0});
  c.push_back({"default@frame100000", {16, 2, 1024}, 100000});
  for (int tol : {1, 2, 4, 8}) c.push_back({"fast_tolerance=" + std::to_string(tol), {16, 2, 1024, double(tol)}, 0, true});
  return c;
}

report_row measure_row(const scene_desc& scene, const std::string& scene_name, const std::string& mode,
                       const report_config& config, int timed) {
  report_row row;
  row.scene = scene_name;
  row.mode = mode;
  row.config = config.name;
  render_options opt;
  opt.format = pixel_format::rgb565;
  opt.numeric = config.numeric;
  frame_renderer r(scene, opt);
  row.instantiation = r.instantiation();
  std::vector<double> ms;
  r.render(config.frame, nullptr);  // warm-up
  timed = std::max(timed, 5);
  for (int i = 0; i < timed; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(config.frame, nullptr);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  row.ms_per_frame = median(ms);
  row.timed_frames = timed;
  const reference_comparison c = compare_with_reference(scene, config.numeric, config.frame);
  row.same_model = c.same_model;
  row.model = c.model;
  return row;
}

std::string report_json(const std::vector<report_row>& rows) {
  std::ostringstream o;
  o << "{\"rows\": [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const report_row& r = rows[i];
    o << (i ? ",\n  " : "\n  ") << "{\"scene\": \"" << json_escape(r.scene) << "\", \"mode\": \"" << r.mode << "\", \"config\": \""
      << json_escape(r.config) << "\", \"ms_per_frame\": " << num(r.ms_per_frame) << ", \"max_abs_err\": " << num(r.same_model.max_abs_err)
      << ", \"rmse\": " << num(r.same_model.rmse) << ", \"psnr_db\": " << num(r.same_model.psnr_db)
      << ", \"coverage_mismatch\": " << r.same_model.coverage_mismatch << ", \"model_max_abs_err\": " << num(r.model.max_abs_err)
      << ", \"model_rmse\": " << num(r.model.rmse) << ", \"mean_abs_err\": " << num(r.same_model.mean_abs_err)
      << ", \"model_mean_abs_err\": " << num(r.model.mean_abs_err) << ", \"compared_pixels\": " << r.same_model.compared_pixels
      << ", \"timed_frames\": " << r.timed_frames << ", \"instantiation\": \"" << r.instantiation << "\"}";
  }
  o << "\n]}";
  return o.str();
}

std::string report_markdown(const std::vector<report_row>& rows, const std::string& command, const std::string& machine,
                            const std::string& plot_file) {
  std::ostringstream o;
  o << "# Accuracy against run time\n\n"
    << "Generated, not hand-typed: every figure below was produced by\n\n    " << command << "\n\n"
    << "on " << machine << ".\n\n"
    << "Each row renders one scene in one shading mode with one numeric configuration of the core.\n"
    << "`ms_per_frame` is the median of " << (rows.empty() ? 31 : rows.front().timed_frames)
    << " timed rgb565 renders of the frame (after one warm-up; host CPU, not the board).\n"
    << "Errors are in 8-bit LSB over the three channels of the pixels both renderers cover, the core's rgb888\n"
    << "intensities against unrounded double-precision references drawn on the core's snapped geometry:\n"
    << "`max_abs_err`, `rmse`, `psnr_db` against the reference of the same shading model (a perfect core that\n"
    << "rounds at the end has max_abs_err <= 0.5), `coverage_mismatch` the pixels covered by one and not the\n"
    << "other, `model_max_abs_err` / `model_rmse` against per-pixel Phong illumination (normals interpolated and\n"
    << "normalised per pixel): how far the shading model itself is from the ideal.\n\n"
    << "Configurations: `default` = 16 span fraction bits, 2 Newton steps, 1024-entry specular table; the others\n"
    << "change one of these; `default@frame100000` renders animation frame 100000.\n\n";
  if (!plot_file.empty()) o << "![max_abs_err against ms_per_frame](" << plot_file << ")\n\n";
  o << "| scene | mode | config | ms_per_frame | max_abs_err | rmse | psnr_db | coverage_mismatch | model_max_abs_err | model_rmse |\n"
    << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const report_row& r : rows)
    o << "| " << r.scene << " | " << r.mode << " | " << r.config << " | " << num(r.ms_per_frame, 4) << " | "
      << num(r.same_model.max_abs_err, 4) << " | " << num(r.same_model.rmse, 4) << " | " << num(r.same_model.psnr_db, 4) << " | "
      << r.same_model.coverage_mismatch << " | " << num(r.model.max_abs_err, 4) << " | " << num(r.model.rmse, 4) << " |\n";
  return o.str();
}

std::string report_svg(const std::vector<report_row>& rows) {
  const double W = 960, H = 640, left = 70, right = 300, top = 30, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  auto yval = [](const report_row& r) { return std::max(r.same_model.max_abs_err, 1e-3); };
  auto xval = [](const report_row& r) { return std::max(r.ms_per_frame, 1e-4); };
  for (const report_row& r : rows) {
    xmin = std::min(xmin, xval(r)); xmax = std::max(xmax, xval(r));
    ymin = std::min(ymin, yval(r)); ymax = std::max(ymax, yval(r));
  }
  if (rows.empty()) { xmin = 0.1; xmax = 10; ymin = 0.1; ymax = 10; }
  const double lx0 = std::floor(std::log10(xmin)), lx1 = std::max(lx0 + 1, std::ceil(std::log10(xmax)));
  const double ly0 = std::floor(std::log10(ymin)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(ymax)));
  auto px = [&](double x) { return left + (std::log10(x) - lx0) / (lx1 - lx0) * pw; };
  auto py = [&](double y) { return top + ph - (std::log10(y) - ly0) / (ly1 - ly0) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" font-family=\"sans-serif\" font-size=\"10\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double e = lx0; e <= lx1; e += 1) {
    const double x = px(std::pow(10.0, e));
    o << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + ph << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << x << "\" y=\"" << top + ph + 14 << "\" text-anchor=\"middle\">" << num(std::pow(10.0, e)) << "</text>\n";
  }
  for (double e = ly0; e <= ly1; e += 1) {
    const double y = py(std::pow(10.0, e));
    o << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << left - 4 << "\" y=\"" << y + 3 << "\" text-anchor=\"end\">" << num(std::pow(10.0, e)) << "</text>\n";
  }
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 20 << "\" text-anchor=\"middle\" font-size=\"12\">ms per frame (rgb565, log scale)</text>\n"
    << "<text transform=\"translate(18," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">"
    << "max_abs_err vs same-model reference, LSB (log scale)</text>\n";
  // Pareto front: sorted by time, each row more accurate than every faster one
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return xval(rows[a]) != xval(rows[b]) ? xval(rows[a]) < xval(rows[b]) : yval(rows[a]) < yval(rows[b]);
  });
  std::ostringstream front;
  double best = 1e300;
  bool first = true;
  std::vector<bool> on_front(rows.size(), false);
  for (std::size_t i : order) {
    if (yval(rows[i]) < best) {
      if (!first) front << " " << px(xval(rows[i])) << "," << py(best);  // step
      best = yval(rows[i]);
      front << " " << px(xval(rows[i])) << "," << py(best);
      on_front[i] = true;
      first = false;
    }
  }
  o << "<polyline points=\"" << front.str() << "\" fill=\"none\" stroke=\"#2a2\" stroke-width=\"1.5\"/>\n";
  const std::map<std::string, std::string> colour{{"flat", "#1f77b4"}, {"gouraud", "#d62728"}, {"phong", "#9467bd"}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const report_row& r = rows[i];
    const auto it = colour.find(r.mode);
    const std::string c = it == colour.end() ? "black" : it->second;
    const double x = px(xval(r)), y = py(yval(r));
    o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"3\" fill=\"" << c << "\"" << (on_front[i] ? " stroke=\"#2a2\" stroke-width=\"2\"" : "")
      << "><title>" << xml(r.scene + " " + r.mode + " " + r.config) << "</title></circle>"
      << "<text x=\"" << x + 5 << "\" y=\"" << y - 3 << "\" font-size=\"7\" fill=\"" << c << "\">"
      << xml(std::filesystem::path(r.scene).stem().string() + "/" + r.mode + "/" + r.config) << "</text>\n";
  }
  double ly = top + 10;
  for (const auto& [mode, c] : colour) {
    o << "<circle cx=\"" << W - right + 20 << "\" cy=\"" << ly << "\" r=\"3\" fill=\"" << c << "\"/><text x=\"" << W - right + 28
      << "\" y=\"" << ly + 3 << "\">" << mode << "</text>\n";
    ly += 14;
  }
  o << "<line x1=\"" << W - right + 14 << "\" y1=\"" << ly << "\" x2=\"" << W - right + 26 << "\" y2=\"" << ly
    << "\" stroke=\"#2a2\" stroke-width=\"1.5\"/><text x=\"" << W - right + 28 << "\" y=\"" << ly + 3
    << "\">Pareto front</text>\n</svg>\n";
  return o.str();
}

std::string machine_class() {
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) { cpu = line.substr(line.find(':') + 2); break; }
  utsname u{};
  std::string os = "unknown OS";
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  std::ostringstream o;
  o << (cpu.empty() ? "an unknown CPU" : cpu) << ", " << std::thread::hardware_concurrency() << " hardware threads, " << os;
  return o.str();
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::filesystem::path p(path);
  const std::filesystem::path tmp = p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot write (" + tmp.string() + ")");
    out << content;
    out.close();
    if (!out) { std::filesystem::remove(tmp); throw std::runtime_error(path + ": write failed"); }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, p, ec);
  if (ec) { std::filesystem::remove(tmp); throw std::runtime_error(path + ": " + ec.message()); }
}

}  // namespace scanshade::sim
