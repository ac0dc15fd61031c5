#include "sketch/cli/model_options.hpp"

#include <cmath>
#include <stdexcept>

#include "sketch/cli/parse.hpp"

namespace sketch::cli {

void add_model_options(CLI::App& app, ModelOptions& o) {
  app.add_option("--canvas", o.canvas, "Canvas size WxH in pixels")->capture_default_str();
  app.add_option("--irc", o.irc, "Input Point Resampling Constant, px")->capture_default_str();
  app.add_option("--sls", o.sls, "Sweep Line Spacing, px")->capture_default_str();
  app.add_option("--tec", o.tec, "Triangulation Edge Constant, px (default: the SLS)");
  app.add_option("--ic", o.ic, "Inflation Constant (0 flat, 1 round)")->capture_default_str();
  app.add_option("--thickness", o.thickness, "Slab thickness when IC = 0, px")->capture_default_str();
  app.add_option("--inflate", o.inflate, "auto (the general method), sweep (the thesis's, separate outlines only) or general")
      ->capture_default_str();
  app.add_option("--inner", o.inner, "Closed strokes inside a part: raised (parts on it) or holes")->capture_default_str();
  app.add_option("--raised", o.raised, "Height of a raised part over its part, times its own inflation")
      ->capture_default_str();
  app.add_option("--depth", o.depth, "Height-field depth D, px (Eq. 3.4)")->capture_default_str();
  app.add_option("--light", o.light, "SFS light direction X,Y,Z")->capture_default_str();
  app.add_option("--iterations", o.iterations, "SFS sweeps")->capture_default_str();
  app.add_option("--precision", o.precision, "SFS arithmetic: f64 or f32")->capture_default_str();
  app.add_option("--brush", o.brush, "Brush: small, medium, large or a radius in px")->capture_default_str();
  app.add_flag("--no-shading", o.no_shading, "Ignore the shading strokes");
  app.add_flag("--emboss", o.emboss, "Ink raises the surface instead of carving it");
  app.add_flag("--both-sides", o.both_sides, "Apply the height field to the back half too");
  app.add_option("--displace", o.displace, "Move vertices along z or the normal")->capture_default_str();
  app.add_option("--adaptive", o.adaptive,
                 "Adaptive mesh: merge smooth cells into blocks up to 64 cells wide wherever they stay within this "
                 "many px of the uniform grid's surface, shading included (0: every cell)")
      ->capture_default_str();
  app.add_option("--memory-budget", o.memory_budget_mb,
                 "MB a build may use: settings whose grid, mesh or canvas would need more are refused up front "
                 "(default: 80 % of the memory available)");
}

ModelParams model_params(const ModelOptions& o) {
  ModelParams p;
  p.canvas = parse_canvas_size(o.canvas);
  p.silhouette.irc_px = o.irc;
  p.inflate = {o.sls, o.tec > 0 ? o.tec : o.sls, o.ic, o.thickness, o.raised};
  if (!std::isfinite(o.memory_budget_mb) || o.memory_budget_mb < 0 || o.memory_budget_mb > 1e9)
    throw std::invalid_argument("--memory-budget must be a number of MB >= 0 (0: 80 % of the memory available)");
  p.inflate.memory_budget = static_cast<std::size_t>(o.memory_budget_mb * 1e6);
  if (!std::isfinite(o.adaptive) || o.adaptive < 0) throw std::invalid_argument("--adaptive must be a number of px >= 0");
  p.inflate.adaptive_error_px = o.adaptive;
  if (o.inner != "raised" && o.inner != "holes") throw std::invalid_argument("--inner must be raised or holes");
  p.silhouette.inner_holes = o.inner == "holes";
  if (!std::isfinite(o.raised) || o.raised < 0) throw std::invalid_argument("--raised must be >= 0");
  p.method = parse_inflate_method(o.inflate);
  p.shading.enabled = !o.no_shading;
  p.shading.brush = parse_brush(o.brush);
  p.shading.sfs.light = parse_light(o.light);
  p.shading.sfs.iterations = o.iterations;
  p.shading.sfs.precision = parse_precision(o.precision);
  if (!std::isfinite(o.depth) || o.depth < 0) throw std::invalid_argument("--depth must be >= 0 px");
  p.shading.apply.depth_px = o.depth;
  p.shading.apply.emboss = o.emboss;
  p.shading.apply.both_sides = o.both_sides;
  if (o.displace != "z" && o.displace != "normal") throw std::invalid_argument("--displace must be z or normal");
  p.shading.apply.displace = o.displace == "z" ? Displace::z : Displace::normal;
  return p;
}

std::string describe(const ModelOptions& o) {
  auto num = [](double v) {
    std::string t = std::to_string(v);
    while (t.find('.') != std::string::npos && (t.back() == '0' || t.back() == '.')) {
      const bool dot = t.back() == '.';
      t.pop_back();
      if (dot) break;
    }
    return t;
  };
  return "canvas " + o.canvas + ", IRC " + num(o.irc) + ", SLS " + num(o.sls) + ", TEC " + num(o.tec > 0 ? o.tec : o.sls) +
         ", IC " + num(o.ic) + ", inflate " + o.inflate + ", inner " + o.inner + ", depth " + num(o.depth) + ", light " +
         o.light + ", brush " + o.brush;
}

}  // namespace sketch::cli
