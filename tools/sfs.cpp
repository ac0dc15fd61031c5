// `sketch sfs IMAGE -o DEPTH.pfm`: the shape from shading alone.
#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "commands.hpp"
#include "sketch/image.hpp"
#include "sketch/cli/parse.hpp"
#include "sketch/shading/sfs.hpp"

namespace sketch::tools {

namespace {

struct SfsOptions {
  std::string image, output, png;
  std::string light = "0,0,1";
  int iterations = SfsParams{}.iterations;
  std::string precision = "f64";
};

int run_sfs(const SfsOptions& o) {
  SfsParams p;
  p.light = cli::parse_light(o.light);
  p.iterations = o.iterations;
  p.precision = cli::parse_precision(o.precision);
  auto t0 = Clock::now();
  const Image e = read_gray8(o.image);
  const Image z = tsai_shah(e, p);
  const double ms = ms_since(t0);
  write_pfm(o.output, z);
  if (!o.png.empty()) write_png16_normalized(o.png, z);
  auto [lo, hi] = std::minmax_element(z.pixels.begin(), z.pixels.end());
  fmt::print("{}: {}x{} depth after {} sweeps ({}), Z in [{:.4g}, {:.4g}]; {:.1f} ms\n", o.output, z.width, z.height,
             p.iterations, o.precision, *lo, *hi, ms);
  return 0;
}

}  // namespace

Command add_sfs(CLI::App& app) {
  auto o = std::make_shared<SfsOptions>();
  auto* cmd = app.add_subcommand("sfs", "Tsai-Shah shape from shading of a grayscale image");
  cmd->add_option("image", o->image, "8-bit grayscale PGM or PNG (value/255 = brightness)")->required();
  cmd->add_option("-o,--output", o->output, "Depth map, PFM")->required();
  cmd->add_option("--png", o->png, "Also write a normalized 16-bit PNG preview");
  cmd->add_option("--light", o->light, "Light direction X,Y,Z")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "Sweeps")->capture_default_str();
  cmd->add_option("--precision", o->precision, "f64 or f32")->capture_default_str();
  return {cmd, [o] { return run_sfs(*o); }};
}

}  // namespace sketch::tools
