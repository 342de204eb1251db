// chain1d: the seed paper's 1D validation. A 5x5 square grid of spheres
// (R = 10.32 mm) standing on a floor is struck on top of its middle column by
// an incident sphere at v_im; the wave speed c_w is fitted from the peak-force
// times down the column, for an impact-speed sweep and for the paper's steel
// and soft materials. Straight chains check the solitary-wave speed of an
// uncompressed chain and the sound speed of a precompressed one against
// theory. Writes <out>/chain1d_sweep.csv, <out>/chain1d_straight.csv and the
// plot <out>/chain1d.png (with gnuplot), and prints a report.
//
// usage: chain1d --out DIR [--material steel|soft|both] [--vmin V] [--vmax V]
//                [--per-decade N] [--gravity G] [--steel-dt DT] [--soft-dt DT]
//                [--strong-from V] [--properties CSV] [--no-straight] [--no-plot]
// (--help for every option with its unit and default; with no arguments it
// prints its usage)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <graindem/validation/chain_impact.hpp>

#include "../common/command_line.hpp"
#include "../common/gnuplot.hpp"
#include "../common/output_file.hpp"

namespace gd = graindem;
namespace gv = graindem::validation;
namespace th = graindem::theory;

namespace {

struct options {
  std::string out = "out", material = "both", properties;  // empty: share/graindem/paper's
  double vmin = 1e-5, vmax = 10, gravity = 1.625, steel_dt = 0, soft_dt = 0, strong_from = 1.0;
  int per_decade = 2;
  bool straight = true, plot = true;
};

// The options, or the exit status when the program is to stop here.
std::variant<options, int> parse(int argc, char** argv) {
  options o;
  graindem_programs::command_line cli(
      "chain1d",
      "The seed paper's 1D validation: a 5x5 grid of spheres on a floor struck on its middle column, the wave "
      "speed fitted from the peak-force times, for an impact-speed sweep and the paper's steel and soft "
      "materials; straight chains against the solitary-wave and sound-speed theory. Writes OUT/chain1d_sweep.csv, "
      "OUT/chain1d_straight.csv and OUT/chain1d.png.");
  cli.text("--out", o.out, "folder for the outputs", "DIR");
  cli.choice("--material", o.material, {"steel", "soft", "both"}, "which of the paper's materials");
  cli.number("--vmin", o.vmin, "slowest impact speed", "m/s")->check(cli.positive);
  cli.number("--vmax", o.vmax, "fastest impact speed", "m/s")->check(cli.positive);
  cli.count("--per-decade", o.per_decade, "impact speeds per decade")->check(CLI::Range(1, 100));
  cli.number("--gravity", o.gravity, "gravity along -z", "m/s^2")->check(cli.non_negative);
  cli.number("--steel-dt", o.steel_dt, "time step for steel (0: the material's own)", "s")->check(cli.non_negative);
  cli.number("--soft-dt", o.soft_dt, "time step for the soft material (0: the material's own)", "s")
      ->check(cli.non_negative);
  cli.number("--strong-from", o.strong_from, "impact speed from which the strong-impact power law is fitted", "m/s")
      ->check(cli.positive);
  cli.text("--properties", o.properties,
           "the paper's chain table (materials and reference speeds; default: share/graindem/paper/"
           "chain1d_properties.csv beside the program's folder)",
           "CSV")
      ->check(CLI::ExistingFile);
  bool no_straight = false, no_plot = false;
  cli.flag("--no-straight", no_straight, "skip the straight chains");
  cli.flag("--no-plot", no_plot, "no gnuplot figure");
  if (const auto done = cli.parse(argc, argv, "chain1d --out out/chain1d")) return *done;
  if (!(o.vmin < o.vmax)) {
    std::fprintf(stderr, "chain1d: --vmin %g m/s must be below --vmax %g m/s\n", o.vmin, o.vmax);
    return 2;
  }
  o.straight = !no_straight;
  o.plot = !no_plot;
  if (o.properties.empty()) {
    std::string searched;
    const auto found = graindem_programs::find_shared_file("paper/chain1d_properties.csv", "", &searched);
    if (!found) {
      std::fprintf(stderr, "chain1d: the paper's chain1d_properties.csv was not found (looked in %s); give "
                           "--properties CSV\n", searched.c_str());
      return 2;
    }
    o.properties = found->string();
  }
  return o;
}

// The static contact force that gives sound speed c0 (inverting c0(delta0)).
double implied_force(const gv::chain_material& m, double c0) {
  const double k = m.youngs_modulus * std::sqrt(2 * m.radius) * 6 * m.radius * m.radius /
                   (3 * (1 - m.poisson_ratio * m.poisson_ratio) * m.mass());
  const double delta0 = std::pow(c0 * c0 / k, 2);
  return th::static_force(m.youngs_modulus, m.poisson_ratio, m.radius, delta0);
}

// The script reads its folder from the gnuplot variable `dir` (handed over
// quoted, without a shell), so any folder name works and the script can be
// rerun by hand from inside the folder.
void write_plot(const options& o, const std::vector<std::string>& materials, double exponent_hint) {
  const std::string gp = o.out + "/chain1d.gp";
  graindem_programs::output_file g(gp);
  g << "# chain1d's figure: gnuplot -e \"dir='FOLDER'\" chain1d.gp (dir defaults to the current folder)\n"
    << "if (!exists(\"dir\")) dir = '.'\n"
    << "set terminal pngcairo size 900,650 font \",11\"\n"
    << "set output dir.'/chain1d.png'\n"
    << "set datafile separator ','\n"
    << "set logscale xy\nset format x '10^{%L}'\nset grid\n"
    << "set xlabel 'impact velocity v_{im} [m/s]'\nset ylabel 'c_w / c_w(v_{im} = 1 m/s)'\n"
    << "set title 'Normalized wave speed against impact velocity (5x5 grid, g = " << o.gravity << " m/s^2)'\n"
    << "set key top left\n"
    << "plot ";
  const char* colours[] = {"#1f77b4", "#d62728"};
  for (std::size_t k = 0; k < materials.size(); ++k)
    g << "dir.'/chain1d_sweep.csv' using 2:(stringcolumn(1) eq '" << materials[k]
      << "' ? $4 : 1/0) with linespoints lw 2 pt 7 lc rgb '" << colours[k % 2] << "' title '" << materials[k]
      << "', ";
  g << "(x >= 0.1 ? x**" << exponent_hint << " : 1/0) with lines dt 2 lw 2 lc rgb 'black' title 'v_{im}^{1/5}'\n";
  g.finish();
  const std::string why = graindem_programs::run_gnuplot({{"dir", o.out}}, gp);
  if (!why.empty())
    std::printf("  (no figure: %s; the plot script is %s)\n", why.c_str(), gp.c_str());
  else
    std::printf("  plot: %s/chain1d.png\n", o.out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = parse(argc, argv);
  if (const int* status = std::get_if<int>(&parsed)) return *status;
  const options& o = std::get<options>(parsed);
  try {
    std::filesystem::create_directories(o.out);
    const auto refs = gv::read_chain_references(o.properties);
    const std::vector<double> speeds = gv::log_spaced(o.vmin, o.vmax, o.per_decade);
    graindem_programs::output_file sweep(o.out + "/chain1d_sweep.csv");
    sweep.precision(10);
    sweep << "material,v_im_m_s,c_w_m_s,c_w_over_c_w_1,particles_fitted,c_w_error_m_s,steps\n";
    graindem_programs::output_file straight(o.out + "/chain1d_straight.csv");
    straight.precision(10);
    straight << "material,case,v_im_m_s,F0_N,measured_m_s,theory_m_s,relative_difference,particle_velocity_m_s,"
                "pulse_width_diameters\n";
    std::vector<std::string> plotted;

    for (const gv::chain_reference& ref : refs) {
      gv::chain_material m = ref.material;
      if (o.material != "both" && o.material != m.name) continue;
      if (m.name == "steel" && o.steel_dt > 0) m.dt = o.steel_dt;
      if (m.name == "soft" && o.soft_dt > 0) m.dt = o.soft_dt;
      plotted.push_back(m.name);
      std::printf("\n%s: E = %g Pa, nu = %g, rho = %g kg/m^3, R = %g mm, mu = %g, dt = %g s\n", m.name.c_str(),
                  m.youngs_modulus, m.poisson_ratio, m.density, m.radius * 1e3, m.friction, m.dt);
      std::printf("  material sound speed c_m = %.4g m/s (the paper prints %.4g)\n",
                  th::material_sound_speed(m.youngs_modulus, m.poisson_ratio, m.density), ref.material_sound_speed);

      // ---- the grid sweep ----
      std::vector<gv::impact_result> results;
      double c_at_1 = 0;
      for (double v : speeds) {
        const gv::impact_case c{.material = m, .impact_speed = v, .gravity = o.gravity};
        results.push_back(gv::run_impact(c));
        if (std::fabs(std::log10(v)) < 1e-9) c_at_1 = results.back().wave_speed;
      }
      if (c_at_1 == 0) {  // 1 m/s not in the sweep: normalise by the fastest run's trend
        const gv::impact_case c{.material = m, .impact_speed = 1.0, .gravity = o.gravity};
        c_at_1 = gv::run_impact(c).wave_speed;
      }
      double c0_sum = 0;
      int c0_n = 0;
      for (std::size_t k = 0; k < speeds.size(); ++k) {
        const gv::impact_result& r = results[k];
        sweep << m.name << ',' << speeds[k] << ',' << r.wave_speed << ',' << r.wave_speed / c_at_1 << ','
              << r.fit.points << ',' << r.fit.slope_error << ',' << r.steps << '\n';
        std::printf("  v_im = %-8.3g c_w = %8.4g m/s  (%zu of %zu particles fitted)%s\n", speeds[k], r.wave_speed,
                    r.fit.points, r.arrival.size(), r.complete ? "" : "  [wave did not cross]");
        if (speeds[k] <= 1e-4 * (1 + 1e-9) && r.complete) {
          c0_sum += r.wave_speed;
          ++c0_n;
        }
      }
      const gv::impact_case slow{.material = m, .impact_speed = speeds.front(), .gravity = o.gravity};
      const double predicted = gv::predicted_sound_speed(slow, results.front());
      if (c0_n) {
        const double c0 = c0_sum / c0_n;
        std::printf("  c0 (mean c_w for v_im <= 1e-4 m/s) = %.4g m/s; the paper: %.2f +- %.2f m/s\n", c0,
                    ref.sound_speed, ref.sound_speed_sigma);
        std::printf("    theory for this grid's gravity-loaded contacts (Coste delta0, Nesterenko c0): %.4g m/s\n",
                    predicted);
        std::printf("    the paper's c0 needs a static contact force of %.3g N (%.2f sphere weights at g = %g)\n",
                    implied_force(m, ref.sound_speed), implied_force(m, ref.sound_speed) / (m.mass() * o.gravity),
                    o.gravity);
      }
      const auto law = gv::power_law(speeds, results, o.strong_from, o.vmax);
      std::printf("  strong-impact exponent (v_im from %g to %g m/s): %.4f +- %.4f; expected 1/5\n", o.strong_from,
                  o.vmax, law.slope, law.slope_error);

      if (!o.straight) continue;
      // ---- straight chains ----
      // The straight chains resolve each contact with 5000 steps at least, and
      // use a longer step than the paper's when that is enough (steel's 1e-10 s
      // would take minutes for waves crossing 40 spheres).
      auto straight_dt = [&](double v) {
        const double yeff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
        return std::max(m.dt, th::hertz_contact_time(m.mass() / 2, m.radius / 2, yeff, v) / 5000);
      };
      std::printf("  straight chain of 40, no precompression (solitary waves):\n");
      for (double v : {1e-3, 1e-2, 1e-1}) {
        const gv::impact_case c{.material = m, .layout = gv::chain_layout::straight, .length = 40,
                                .impact_speed = v, .dt = straight_dt(v), .skip = 12};
        const gv::impact_result r = gv::run_impact(c);
        const double vs = th::soliton_speed(m.youngs_modulus, m.poisson_ratio, m.density, r.particle_velocity);
        std::printf("    v_im = %-6g v_m = %.4g m/s: V = %.5g m/s, Nesterenko V_s = %.5g m/s (%+.2f%%), "
                    "width %.2f diameters (continuum %.2f)\n",
                    v, r.particle_velocity, r.wave_speed, vs, 100 * (r.wave_speed / vs - 1), r.pulse_width,
                    th::soliton_width(1e-3));
        straight << m.name << ",soliton," << v << ",0," << r.wave_speed << ',' << vs << ',' << r.wave_speed / vs - 1
                 << ',' << r.particle_velocity << ',' << r.pulse_width << '\n';
      }
      std::printf("  straight chain of 300 under a static force F0 at its ends, smooth push of 30 spacings"
                  " (sound waves):\n");
      const std::vector<double> forces = m.name == "steel" ? std::vector<double>{0.1, 1.0} : std::vector<double>{0.01, 0.1};
      for (double f : forces) {
        gv::chain_material mm = m;
        if (m.name == "steel") mm.dt = std::max(m.dt, 1e-8);  // the sound period is ~1e-4 s
        const gv::impact_case c{.material = mm, .layout = gv::chain_layout::straight, .length = 300,
                                .precompression = f, .skip = 60, .tail = 60,
                                .measure = gv::arrival_measure::overlap, .start = gv::excitation::smooth_push,
                                .push_spacings = 30, .push_amplitude = 1e-2};
        const gv::impact_result r = gv::run_impact(c);
        const double d0 = th::static_overlap(m.youngs_modulus, m.poisson_ratio, m.radius, f);
        const double c0 = th::chain_sound_speed(m.youngs_modulus, m.poisson_ratio, m.radius, m.mass(), d0);
        std::printf("    F0 = %-5g N: delta0 = %.4g m, c = %.5g m/s, c0(delta0) = %.5g m/s (%+.2f%%)\n", f, d0,
                    r.wave_speed, c0, 100 * (r.wave_speed / c0 - 1));
        straight << m.name << ",sound,," << f << ',' << r.wave_speed << ',' << c0 << ',' << r.wave_speed / c0 - 1
                 << ",," << '\n';
      }
    }
    sweep.finish();
    straight.finish();
    std::printf("\n  wrote %s/chain1d_sweep.csv and %s/chain1d_straight.csv\n", o.out.c_str(), o.out.c_str());
    if (o.plot && !plotted.empty()) write_plot(o, plotted, 0.2);
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
