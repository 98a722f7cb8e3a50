// ovallab trade: what each cheaper setting costs in accuracy, measured against the scene as
// written, its noise floor (the same run with 1e-12 m moved in one grain) and the seed scatter.
//
// Decisions where the issue is silent:
// - each --vary is tried on its own, one setting at a time (no grid of combinations); a --variant
//   sets several keys together as one run (disks with a rolling law are three keys), and is a
//   shear variant only when every one of its keys is a shear key;
// - keys of a stage after the preparation (the test), [time], the damping mode and coefficient and [output] are
//   shear settings: their variants resume the reference's prepared packing, so they differ only
//   in the shear. Every other key (the sample, contact stiffness, density, the compression
//   stages, the seed) changes the preparation: those variants are run whole, and the prepared
//   state they reach is reported beside the reference's;
// - every run writes about 200 series rows per half cycle, whatever its strain increment, so
//   the curves are compared at the same resolution;
// - cost is the wall time of the whole run (the reference's preparation plus the variant's
//   shear for a shear variant), measured in this process, run after run, reported beside the
//   steps and particle-steps that time paid for, so a speed-up can be read from the work too;
// - the reference and the noise floor step the same shear, so their shear times are a check of
//   the clock: each shear is timed in chunks of kChunk steps, and when the two differ by more
//   than three standard deviations of a sum of such chunks (from their chunk-to-chunk spread),
//   trade.md says so and by how much: the machine's speed changed between the runs.
// - the output directory must be new (or empty): a trade never overwrites another.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "frames.h"
#include "ovallab/engine/error.h"
#include "ovallab/protocol/compare.h"
#include "ovallab/files/csv.h"
#include "ovallab/protocol/run.h"
#include "ovallab/files/run_files.h"

namespace ovallab::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t kChunk = 250;  // steps per timed chunk of a shear

struct Entry {
  std::string name, kind, key, value;
  double prep_s = 0, shear_s = 0;  // wall time of what this run stepped itself
  double shear_sd_s = 0;           // the standard deviation of shear_s from its chunks' spread
  double cost_s = 0;               // of the whole run from scratch
  std::int64_t cost_steps = 0;     // the steps cost_s paid for (a shear variant: the reference's preparation too)
  double cost_particle_steps = 0;
  std::int64_t steps = 0;          // of the shear
  double rate = 0;                 // particle-steps/s of the shear
  CurveErrors err;
  double residual = 0;
  bool prepared = false;           // ran its own preparation
  SeriesRow prep;                  // the state at the end of its preparation
  double stress_error = 0;
  std::int64_t prep_steps = 0;
  std::vector<SeriesRow> rows;
  std::string verdict;
};

Entry entry(std::string name, std::string kind, std::string key = {}, std::string value = {}) {
  Entry e;
  e.name = std::move(name);
  e.kind = std::move(kind);
  e.key = std::move(key);
  e.value = std::move(value);
  return e;
}

int shear_stage_of(const Scene& s) {
  const int k = first_test_stage(s);
  if (k < 0) throw Error(s.path + ": the scene has no stage after its preparation, so there is no shear to trade");
  return k;
}

// a key that changes only the shear (see above)
bool is_shear_key(const Scene& s, const std::string& key) {
  const auto dot = key.find('.');
  const std::string table = key.substr(0, dot);
  if (table == "time" || table == "output" || key == "threads" || key == "material.damping" ||
      key == "material.damping_coefficient")
    return true;
  if (table == "stage") {
    const auto second = key.find('.', dot + 1);
    const std::size_t n = std::stoul(key.substr(dot + 1, second - dot - 1));
    return n >= 1 && n <= s.stages.size() && !s.stages[n - 1].traits().preparation;
  }
  return false;
}

// ~200 rows per half cycle of the (first) shear stage
std::string sampling_override(const Scene& s) {
  const Stage& st = s.stages[static_cast<std::size_t>(shear_stage_of(s))];
  const std::int64_t half = std::visit([](const auto& k) { return k.half_cycle_steps(); }, st.params);
  if (half <= 0) return "output.series_every=" + std::to_string(s.output.series_every);
  const auto every = std::max<std::int64_t>(1, half / 200);
  return "output.series_every=" + std::to_string(every);
}

bool prepared(const Run& r, int shear) { return r.protocol().state().stage >= shear && r.protocol().state().started; }

double stress_error(const Run& r, const Scene& s) {
  double P = 0;
  for (const auto& st : s.stages)
    if (const double p = std::visit([](const auto& k) { return k.prepared_stress_Pa(); }, st.params); p > 0) P = p;
  if (!(P > 0)) return 0.0;
  const auto& sg = r.sim().stress().sigma;
  return std::max(std::fabs(sg(0, 0) / P - 1), std::fabs(sg(1, 1) / P - 1));
}

// steps a run to its end, timing the preparation and the shear apart
void run_out(Run& r, int shear, Entry& e, bool quiet) {
  auto t = Clock::now();
  const std::int64_t s0 = r.sim().step_count();
  while (!prepared(r, shear)) r.step();
  if (r.sim().step_count() > s0) {
    e.prepared = true;
    e.prep_s = std::chrono::duration<double>(Clock::now() - t).count();
    e.prep = r.protocol().measure();
    e.prep_steps = r.sim().step_count() - s0;
    e.stress_error = stress_error(r, r.scene());
  }
  t = Clock::now();
  const std::int64_t s1 = r.sim().step_count();
  // the shear in timed chunks: their spread is the timing's own noise
  std::vector<double> chunk;  // seconds per step of each whole chunk
  auto c0 = t;
  std::int64_t in_chunk = 0;
  while (!r.done()) {
    r.step();
    if (++in_chunk == kChunk) {
      const auto now = Clock::now();
      chunk.push_back(std::chrono::duration<double>(now - c0).count() / kChunk);
      c0 = now;
      in_chunk = 0;
    }
  }
  e.shear_s = std::chrono::duration<double>(Clock::now() - t).count();
  e.steps = r.sim().step_count() - s1;
  if (chunk.size() >= 2) {
    double m = 0, v = 0;
    for (double c : chunk) m += c / static_cast<double>(chunk.size());
    for (double c : chunk) v += (c - m) * (c - m) / static_cast<double>(chunk.size() - 1);
    // a sum of steps/kChunk independent chunks, each with the chunks' spread
    e.shear_sd_s = std::sqrt(v) * kChunk * std::sqrt(static_cast<double>(e.steps) / kChunk);
  }
  e.rate = static_cast<double>(e.steps) * static_cast<double>(r.sim().particles().size()) / std::max(1e-9, e.shear_s);
  e.rows = r.series();
  e.residual = r.series().empty() ? 0.0 : r.series().back().energy_residual;
  if (!quiet)
    std::fprintf(stderr, "  %-36s %s%.1f s shear, %.3g particle-steps/s, energy residual %+.2g\n", e.name.c_str(),
                 e.prepared ? ("preparation " + std::to_string(e.prep_steps) + " steps " +
                               std::to_string(static_cast<int>(std::lround(e.prep_s))) + " s, ").c_str()
                            : "",
                 e.shear_s, e.rate, e.residual);
}

std::vector<std::string> split_values(const std::string& vary, std::string& key) {
  const auto eq = vary.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--vary '" + vary + "': give KEY=V1,V2,... (e.g. time.dt_fraction=0.1,0.2,0.3)");
  key = vary.substr(0, eq);
  std::vector<std::string> values;
  std::stringstream ss(vary.substr(eq + 1));
  for (std::string v; std::getline(ss, v, ',');)
    if (!v.empty()) values.push_back(v);
  if (values.empty()) throw Error("--vary '" + vary + "' gives no values");
  return values;
}

// --variant '[NAME:] KEY=V;KEY=V': the keys of one run, each once, and its name (a key has no ':')
std::vector<std::pair<std::string, std::string>> split_variant(const std::string& given, std::string& name) {
  std::string variant = given;
  const auto colon = variant.find(':');
  if (colon != std::string::npos && colon < variant.find('=')) {
    name = variant.substr(0, colon);
    variant = variant.substr(colon + 1);
  }
  const auto trim = [](std::string t) {
    const auto a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
  };
  std::vector<std::pair<std::string, std::string>> kvs;
  std::stringstream ss(variant);
  for (std::string part; std::getline(ss, part, ';');) {
    part = trim(part);
    if (part.empty()) continue;
    const auto eq = part.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == part.size())
      throw Error("--variant '" + variant + "': '" + part + "' is not KEY=VALUE; give KEY=V;KEY=V;... (e.g. "
                  "'sample.aspect_ratio=1.0;material.contact_law=\"rolling\"')");
    const std::string key = trim(part.substr(0, eq));
    for (const auto& kv : kvs)
      if (kv.first == key) throw Error("--variant '" + variant + "' sets " + key + " twice: give each key once");
    kvs.emplace_back(key, trim(part.substr(eq + 1)));
  }
  if (kvs.empty()) throw Error("--variant '" + given + "' sets no key: give [NAME:] KEY=V;KEY=V;...");
  name = trim(name);
  if (colon != std::string::npos && colon < given.find('=') && name.empty())
    throw Error("--variant '" + given + "': the name before ':' is empty; give 'NAME: KEY=V;...' or leave out the ':'");
  return kvs;
}

// a run's name as a file name in runs/: what is not a letter, digit, space or one of . _ = + - becomes _
std::string file_name(const std::string& name) {
  std::string f;
  for (char c : name) f += std::isalnum(static_cast<unsigned char>(c)) || std::string(" ._=+-").find(c) != std::string::npos ? c : '_';
  return f;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The reference and the noise floor step the same shear: a check of the clock itself
std::string clock_check(const Entry& ref, const Entry& fl) {
  const double diff = std::fabs(ref.shear_s - fl.shear_s), allowed = 3.0 * std::hypot(ref.shear_sd_s, fl.shear_sd_s);
  const double pct = 100.0 * diff / std::max(1e-9, std::min(ref.shear_s, fl.shear_s));
  std::string s = "Clock check: the reference and the noise floor stepped the same shear (" + std::to_string(ref.steps) +
                  " steps each) in " + fmt("%.3g", ref.shear_s) + " s and " + fmt("%.3g", fl.shear_s) + " s, " +
                  fmt("%.1f", pct) + " % apart; their chunk-to-chunk spread (" + std::to_string(kChunk) +
                  " steps a chunk) allows " + fmt("%.2g", allowed) + " s (three standard deviations).";
  if (ref.steps != fl.steps)
    return s + " **They did not do the same work** (" + std::to_string(fl.steps) + " steps for the floor): costs are "
               "not comparable.";
  if (diff > allowed)
    s += " **The two differ by " + fmt("%.2g", diff) + " s (" + fmt("%.1f", pct) + " %), more than their spread allows**: the "
         "machine's speed changed between the runs (another job, a frequency change), so cost differences below about " +
         fmt("%.0f", std::ceil(pct)) + " % are not resolved by this trade; read the speed-ups from the steps and "
         "particle-steps, or measure again on a quiet machine.";
  else
    s += " Within it: the costs of this trade are comparable to that resolution.";
  return s;
}

// trade.png: error against cost, one labelled point per run, the floor and the scatter dashed
void draw_trade_chart(const std::vector<Entry>& entries, const Entry& fl, int seeds, double scatter_qp, double scatter_Z,
                      const std::string& path) {
  std::vector<render::ChartPanel> panels(2);
  const char* what[2] = {"q/p", "Z"};
  for (int k = 0; k < 2; ++k) {
    auto& p = panels[static_cast<std::size_t>(k)];
    p.title = std::string(k == 0 ? "stress ratio q/p" : "coordination number Z") +
              ": error against cost (the reference is the scene as written)";
    p.log_y = true;
    p.x_label = "cost of the whole run (s)";
    p.y_label = std::string("RMS error of ") + what[k] + "(eps_1) against the reference";
    double x0 = 1e300, x1 = 0;
    for (const auto& e : entries) {
      if (e.kind == "reference") continue;  // no error against itself
      const double err = k == 0 ? e.err.qp_rms : e.err.Z_rms;
      const int colour = e.kind == "noise floor" ? 1 : e.kind == "seed" ? 2 : 3;
      p.points.push_back({e.cost_s, err, e.name, colour});
      x0 = std::min(x0, e.cost_s), x1 = std::max(x1, e.cost_s);
    }
    const auto level = [&](double y, const std::string& label, int colour) {
      render::ChartLine l;
      l.x = {x0, x1};
      l.y = {y, y};
      l.label = label;
      l.colour = colour;
      l.dashed = true;
      p.lines.push_back(l);
    };
    level(k == 0 ? fl.err.qp_rms : fl.err.Z_rms, "noise floor", 1);
    if (seeds > 0) level(k == 0 ? scatter_qp : scatter_Z, "seed scatter (" + std::to_string(seeds) + " seeds)", 2);
  }
  draw_chart(panels, 2, 1800, 800, path);
}

}  // namespace

// trade.png again from a trade directory's trade.csv (after a new renderer, or to look again)
int trade_plot(const std::string& dir) {
  const std::string path = dir + "/trade.csv";
  const CsvTable t = read_csv(path, "a trade table written by ovallab trade");
  if (t.cut) throw Error(path + ":" + std::to_string(t.cut_line) + ": a partial row (ovallab trade writes the file whole: it is damaged)");
  const std::size_t c_run = t.col("run"), c_kind = t.col("kind"), c_cost = t.col("cost_s"), c_qp = t.col("qp_rms"),
                    c_z = t.col("Z_rms");
  if (t.rows.empty()) throw Error(path + " holds no runs (only its header): nothing to draw; run ovallab trade again");
  std::vector<Entry> entries;
  Entry fl;
  int seeds = 0, references = 0, floors = 0;
  double scatter_qp = 0, scatter_Z = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Entry e = entry(t.text(r, c_run), t.text(r, c_kind));
    if (e.kind != "reference" && e.kind != "noise floor" && e.kind != "seed" && e.kind != "shear variant" && e.kind != "full variant")
      t.fail(r, c_kind, "= '" + e.kind.substr(0, 40) + "' is not a kind of run (reference, noise floor, seed, shear variant, full variant)");
    e.cost_s = t.number(r, c_cost, 1e-9, 1e12);  // a cost is a positive time
    e.err.qp_rms = t.number(r, c_qp, 0, 1e6);
    e.err.Z_rms = t.number(r, c_z, 0, 1e6);
    if (e.kind == "reference") ++references;
    if (e.kind == "noise floor") fl = e, ++floors;
    if (e.kind == "seed") ++seeds, scatter_qp += e.err.qp_rms, scatter_Z += e.err.Z_rms;
    entries.push_back(e);
  }
  if (references != 1 || floors != 1)
    throw Error(path + " holds " + std::to_string(references) + " reference and " + std::to_string(floors) +
                " noise-floor rows, where a trade writes one of each: not a trade's table");
  if (seeds > 0) scatter_qp /= seeds, scatter_Z /= seeds;
  if (!FrameRecorder::available()) throw Error("this ovallab was built without the renderer (OVALLAB_RENDER=OFF)");
  draw_trade_chart(entries, fl, seeds, scatter_qp, scatter_Z, dir + "/trade.png");
  std::printf("wrote %s/trade.png\n", dir.c_str());
  return 0;
}

int trade(const TradeOptions& o) {
  Scene base = load_scene(o.scene_path);
  const int shear = shear_stage_of(base);
  const std::string dir = o.out_dir;
  // a new directory: a trade never writes over another one, or over a run
  if (fs::exists(dir) && (!fs::is_directory(dir) || !fs::is_empty(dir)))
    throw Error("'" + dir + "' already exists and holds files (an earlier trade, or a run); a trade writes a new "
                "directory: choose another --out, or remove that one (nothing was written)");
  const auto load = [&](std::vector<std::string> overrides) {
    if (o.threads > 0) overrides.push_back("threads=" + std::to_string(o.threads));
    Scene s = load_scene(o.scene_path, overrides);
    overrides.push_back(sampling_override(s));
    return load_scene(o.scene_path, overrides);
  };
  // every variant is checked before anything runs: a bad key or value stops here
  if (o.vary.empty() && o.variant.empty())
    throw Error("nothing to trade: give --vary KEY=V1,V2,... or --variant 'KEY=V;KEY=V' (nothing was written)");
  struct Variant {
    std::string name, key, value;
    std::vector<std::string> overrides;
    bool shear = true;
  };
  std::vector<Variant> variants;
  for (const auto& v : o.vary) {
    std::string key;
    for (const auto& value : split_values(v, key)) {
      load({key + "=" + value});
      variants.push_back({key + "=" + value, key, value, {key + "=" + value}, is_shear_key(base, key)});
    }
  }
  for (const auto& v : o.variant) {
    Variant var;
    std::string name;
    for (const auto& [key, value] : split_variant(v, name)) {
      const std::string kv = key + "=" + value;
      var.name += (var.name.empty() ? "" : "; ") + kv;
      var.key += (var.key.empty() ? "" : ";") + key;
      var.value += (var.value.empty() ? "" : ";") + value;
      var.overrides.push_back(kv);
      var.shear = var.shear && is_shear_key(base, key);
    }
    if (!name.empty()) var.name = name;
    load(var.overrides);
    variants.push_back(var);
  }
  for (std::size_t a = 0; a < variants.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (variants[a].name == variants[b].name)
        throw Error("the variant '" + variants[a].name + "' is given twice: give each once (nothing was written)");
  if (!o.quiet)
    std::fprintf(stderr, "ovallab trade: %s, %zu variants, the noise floor and %d seeds -> %s\n", base.name.c_str(),
                 variants.size(), o.seeds, dir.c_str());
  fs::create_directories(dir + "/runs");

  std::vector<Entry> entries;
  // the reference: the scene as written; its prepared packing is kept for the shear variants
  Entry ref = entry("reference", "reference");
  {
    Run r(load({}));
    auto t = Clock::now();
    while (!prepared(r, shear)) r.step();
    ref.prepared = true;
    ref.prep_s = std::chrono::duration<double>(Clock::now() - t).count();
    ref.prep = r.protocol().measure();
    ref.prep_steps = r.sim().step_count();
    ref.stress_error = stress_error(r, r.scene());
    r.save(dir + "/prepared");
    run_out(r, shear, ref, o.quiet);
    ref.cost_steps = ref.prep_steps + ref.steps;
    ref.cost_particle_steps = static_cast<double>(ref.cost_steps) * static_cast<double>(r.sim().particles().size());
  }
  ref.cost_s = ref.prep_s + ref.shear_s;
  const std::string prepared_dir = dir + "/prepared";
  const auto shear_run = [&](Entry e, const std::vector<std::string>& overrides, bool perturb) {
    Run::ResumeOptions ro;
    ro.write = false;
    ro.threads = o.threads;
    ro.overrides = overrides;
    std::unique_ptr<Run> r = Run::resume(prepared_dir, ro);
    {
      // the shear's own sampling, after the overrides
      Scene s = r->scene();
      ro.overrides.push_back(sampling_override(s));
      r = Run::resume(prepared_dir, ro);
    }
    if (perturb) {  // 1e-12 m in one grain, its springs held
      const double dx = 1e-12 / r->sim().cell().H(0, 0);
      r->sim().edit_state([&](ParticleState& st) { st.sx[0] += dx; });
    }
    run_out(*r, shear, e, o.quiet);
    e.cost_s = ref.prep_s + e.shear_s;
    e.cost_steps = ref.prep_steps + e.steps;
    e.cost_particle_steps = static_cast<double>(e.cost_steps) * static_cast<double>(r->sim().particles().size());
    return e;
  };
  const auto full_run = [&](Entry e, const std::vector<std::string>& overrides) {
    Run r(load(overrides));
    run_out(r, shear, e, o.quiet);
    e.cost_s = e.prep_s + e.shear_s;
    e.cost_steps = e.prep_steps + e.steps;
    e.cost_particle_steps = static_cast<double>(e.cost_steps) * static_cast<double>(r.sim().particles().size());
    return e;
  };
  entries.push_back(ref);
  const Entry floor = shear_run(entry("noise floor", "noise floor", "", "1e-12 m in grain 0"), {}, true);
  entries.push_back(floor);
  std::vector<Entry> seeds;
  for (int k = 0; k < o.seeds; ++k) {
    const std::string seed = std::to_string(base.seed + 1 + static_cast<std::uint64_t>(k));
    seeds.push_back(full_run(entry("seed " + seed, "seed", "seed", seed), {"seed=" + seed}));
    entries.push_back(seeds.back());
  }
  for (const auto& v : variants)
    entries.push_back(v.shear ? shear_run(entry(v.name, "shear variant", v.key, v.value), v.overrides, false)
                              : full_run(entry(v.name, "full variant", v.key, v.value), v.overrides));

  // errors against the reference, and what they mean against the floor and the scatter
  double scatter_qp = 0, scatter_Z = 0;
  for (auto& e : entries) {
    if (&e != &entries[0]) e.err = compare_shear(ref.rows, e.rows, shear);
    std::string csv = series_header() + "\n";
    for (const auto& r : e.rows) csv += series_line(r) + "\n";
    write_file_atomic(dir + "/runs/" + file_name(e.name) + ".csv", csv);
  }
  const Entry& fl = entries[1];
  for (const auto& e : entries)
    if (e.kind == "seed") scatter_qp += e.err.qp_rms / o.seeds, scatter_Z += e.err.Z_rms / o.seeds;
  for (auto& e : entries) {
    if (e.kind == "reference" || e.kind == "noise floor" || e.kind == "seed") continue;
    if (e.err.qp_rms <= fl.err.qp_rms && e.err.Z_rms <= fl.err.Z_rms) e.verdict = "below the noise floor";
    else if (o.seeds > 0 && e.err.qp_rms <= scatter_qp && e.err.Z_rms <= scatter_Z) e.verdict = "within the seed scatter";
    else e.verdict = o.seeds > 0 ? "beyond the seed scatter" : "above the noise floor";
  }

  // trade.csv
  std::ostringstream csv;
  csv << "run,kind,key,value,cost_s,speedup,shear_s,shear_steps,particle_steps_per_s,qp_rms,qp_max,Z_rms,Z_max,"
         "epsv_rms,epsv_max,qp_reversal_max,Z_reversal_max,half_cycles,energy_residual,prep_steps,prep_s,"
         "prep_void_ratio,prep_Z,prep_Z_mech,prep_stress_error,verdict,steps,particle_steps,shear_s_sd\n";
  csv.precision(6);
  for (const auto& e : entries) {
    csv << csv_field(e.name) << ',' << csv_field(e.kind) << ',' << csv_field(e.key) << ',' << csv_field(e.value) << ','
        << e.cost_s << ',' << ref.cost_s / e.cost_s << ',' << e.shear_s << ',' << e.steps << ',' << e.rate << ',' << e.err.qp_rms << ','
        << e.err.qp_max << ',' << e.err.Z_rms << ',' << e.err.Z_max << ',' << e.err.epsv_rms << ',' << e.err.epsv_max << ','
        << e.err.qp_reversal_max << ',' << e.err.Z_reversal_max << ',' << e.err.half_cycles << ',' << e.residual << ',';
    if (e.prepared)
      csv << e.prep_steps << ',' << e.prep_s << ',' << e.prep.void_ratio << ',' << e.prep.Z << ',' << e.prep.Z_mech << ','
          << e.stress_error;
    else
      csv << ",,,,,";
    csv << ',' << csv_field(e.verdict) << ',' << e.cost_steps << ',' << e.cost_particle_steps << ',' << e.shear_sd_s << '\n';
  }
  write_file_atomic(dir + "/trade.csv", csv.str());

  // trade.md
  std::ostringstream md;
  md << "# Speed/accuracy trade: " << base.name << "\n\n"
     << "Errors are against the reference (the scene as written), curve against curve on the same strain path "
        "(q/p, Z and eps_v against eps_1, half cycle by half cycle, RMS), and at the reversals (largest). The noise "
        "floor is the reference run again with 1e-12 m moved in one grain";
  if (o.seeds > 0) md << "; the seed scatter is the mean error of " << o.seeds << " other seeds";
  md << ". Cost: wall time of the whole run on " << (o.threads > 0 ? o.threads : base.threads)
     << " threads, measured run after run in one process, beside the steps and particle-steps it paid for (a shear "
        "variant's include the reference's preparation).\n\n"
     << "| run | cost (s) | steps | particle-steps | speed-up | q/p RMS | Z RMS | eps_v RMS | q/p at reversals | Z at reversals "
        "| energy residual | prepared e, Z, Z_mech (steps) | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : entries) {
    md << "| " << e.name << " | " << fmt("%.1f", e.cost_s) << " | " << e.cost_steps << " | " << fmt("%.3g", e.cost_particle_steps)
       << " | " << fmt("%.2f", ref.cost_s / e.cost_s) << " | "
       << (e.kind == "reference" ? "-" : fmt("%.3g", e.err.qp_rms)) << " | "
       << (e.kind == "reference" ? "-" : fmt("%.3g", e.err.Z_rms)) << " | "
       << (e.kind == "reference" ? "-" : fmt("%.3g", e.err.epsv_rms)) << " | "
       << (e.kind == "reference" ? "-" : fmt("%.3g", e.err.qp_reversal_max)) << " | "
       << (e.kind == "reference" ? "-" : fmt("%.3g", e.err.Z_reversal_max)) << " | " << fmt("%+.1e", e.residual) << " | "
       << (e.prepared ? fmt("%.4f", e.prep.void_ratio) + ", " + fmt("%.3f", e.prep.Z) + ", " + fmt("%.3f", e.prep.Z_mech) +
                            " (" + std::to_string(e.prep_steps) + ")"
                      : std::string("as reference"))
       << " | " << e.verdict << " |\n";
  }
  md << "\nNoise floor: q/p RMS " << fmt("%.3g", fl.err.qp_rms) << ", Z RMS " << fmt("%.3g", fl.err.Z_rms) << ".";
  if (o.seeds > 0) {
    md << " Seed scatter: q/p RMS " << fmt("%.3g", scatter_qp) << ", Z RMS " << fmt("%.3g", scatter_Z) << ".";
    // the prepared state over the reference and the seeds: mean and standard deviation
    double n = 0, se = 0, se2 = 0, sz = 0, sz2 = 0, sm = 0, sm2 = 0;
    for (const auto& e : entries)
      if (e.kind == "reference" || e.kind == "seed") {
        n += 1, se += e.prep.void_ratio, se2 += e.prep.void_ratio * e.prep.void_ratio;
        sz += e.prep.Z, sz2 += e.prep.Z * e.prep.Z, sm += e.prep.Z_mech, sm2 += e.prep.Z_mech * e.prep.Z_mech;
      }
    const auto sd = [&](double s, double s2) { return std::sqrt(std::max(0.0, (s2 - s * s / n) / (n - 1))); };
    md << " Prepared state over the reference and the seeds (mean, standard deviation): e " << fmt("%.4f", se / n)
       << " +- " << fmt("%.4f", sd(se, se2)) << ", Z " << fmt("%.3f", sz / n) << " +- " << fmt("%.3f", sd(sz, sz2))
       << ", Z_mech " << fmt("%.3f", sm / n) << " +- " << fmt("%.3f", sd(sm, sm2)) << ".";
  }
  md << " A variant below the floor changes nothing measurable; one within the seed scatter changes no conclusion "
        "drawn from one sample.\n";
  md << "\n" << clock_check(ref, fl) << "\n";
  write_file_atomic(dir + "/trade.md", md.str());

  if (FrameRecorder::available()) draw_trade_chart(entries, fl, o.seeds, scatter_qp, scatter_Z, dir + "/trade.png");
  if (!o.quiet) std::fprintf(stderr, "wrote %s/trade.csv, trade.md, trade.png; the reference's prepared packing: %s\n",
                             dir.c_str(), prepared_dir.c_str());
  std::fputs(md.str().c_str(), stdout);
  return 0;
}

}  // namespace ovallab::cli
