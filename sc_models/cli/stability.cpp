#include "cli/stability.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "datapath/divider_core.h"
#include "input/scene.h"
#include "memory/record_layout.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace fs = std::filesystem;

std::vector<NumberFormat> stability_formats() {
  return {NumberFormat::fp64(), NumberFormat::fp32(), NumberFormat::fp16(), NumberFormat::bf16(),
          NumberFormat::fixed(20, 24)};
}

std::string stability_format_name(const NumberFormat& format) {
  return format.is_float() ? format.name() : "fixed";
}

std::vector<StabilityCase> load_stability_catalogue(const std::string& path) {
  const YAML::Node root = yaml_load_text(read_text_file(path), path);
  const YamlReader r(path);
  r.require_map(root, "", {"cases"});
  const YAML::Node list = r.required(root, "", "cases");
  r.require_sequence(list, "cases");
  const fs::path dir = fs::path(path).parent_path();
  std::vector<StabilityCase> cases;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = YamlReader::element("cases", i);
    const YAML::Node n = list[i];
    r.require_map(n, at, {"name", "scene", "what", "may_fail", "why", "rom"});
    StabilityCase c;
    c.name = r.string(r.required(n, at, "name"), YamlReader::child(at, "name"));
    c.scene_file =
        (dir / r.string(r.required(n, at, "scene"), YamlReader::child(at, "scene"))).string();
    c.what = r.string(r.required(n, at, "what"), YamlReader::child(at, "what"));
    if (const YAML::Node m = r.optional(n, at, "may_fail")) {
      r.require_sequence(m, YamlReader::child(at, "may_fail"));
      for (std::size_t k = 0; k < m.size(); ++k)
        c.may_fail.push_back(
            r.choice(m[k], YamlReader::element(YamlReader::child(at, "may_fail"), k),
                     {"fp32", "fp16", "bf16", "fixed", "rec-fp32", "rec-fp16", "rec-bf16"}));
      const YAML::Node why = r.required(n, at, "why");  // an allowance needs its reason
      c.why = r.string(why, YamlReader::child(at, "why"));
    }
    if (const YAML::Node rom = r.optional(n, at, "rom")) {
      const std::string where = YamlReader::child(at, "rom");
      r.require_map(rom, where, {"entries", "word_frac_bits", "interpolation"});
      RomConfig t;
      t.values = RomValues::table;
      t.ports = 0;
      if (const YAML::Node e = r.optional(rom, where, "entries"))
        t.entries = static_cast<int>(r.integer(e, YamlReader::child(where, "entries"), 4, 1048576));
      if (const YAML::Node w = r.optional(rom, where, "word_frac_bits"))
        t.word_frac_bits =
            static_cast<int>(r.integer(w, YamlReader::child(where, "word_frac_bits"), 0, 52));
      if (const YAML::Node i = r.optional(rom, where, "interpolation"))
        t.linear = r.choice(i, YamlReader::child(where, "interpolation"), {"nearest", "linear"}) ==
                   "linear";
      c.rom = t;
    }
    for (const StabilityCase& other : cases)
      if (other.name == c.name) r.fail(n, at, "case '" + c.name + "' is listed twice");
    load_scene(c.scene_file);  // a case whose scene does not load is an error of the catalogue
    cases.push_back(std::move(c));
  }
  return cases;
}

namespace {

double unit(const NumberFormat& f) {
  return f.is_float() ? unit_roundoff(f) : std::ldexp(1.0, -f.frac_bits);
}

NumberFormat of_kind(FormatKind kind) {
  NumberFormat f;
  f.kind = kind;
  return f;
}

// The length by which storing `o` in a format of unit roundoff 1 can move its entry point, up
// to a constant (stability.h): position, rotation and plane rounding.
double stored_scale(const Scene& scene, const Object& o) {
  double rho = 0.0;
  for (const Face& f : scene.prototypes[o.prototype].faces)
    rho = std::max(rho, std::fabs(f.d) / glm::length(f.normal));
  const double turn =
      (std::fabs(o.angles_deg.x) + std::fabs(o.angles_deg.y) + std::fabs(o.angles_deg.z)) *
      (3.14159265358979323846 / 180.0);
  return glm::length(o.position) + rho * (2.0 + turn);
}

std::string describe(std::size_t ray, const NearestHit& got, const ExactNearestHit& want,
                     const char* what) {
  std::ostringstream os;
  os << "ray " << ray << ": " << what << " (datapath hit " << got.hit << " object " << got.object
     << " face " << got.face << " t " << got.t << "; exact hit " << want.hit << " object "
     << want.object << " face " << want.face << " t " << want.t << ")";
  return os.str();
}

}  // namespace

StabilityOutcome run_stability_case(const StabilityCase& c, const NumberFormat& format) {
  return run_stability_case(
      c, StabilityDatapath{uniform_datapath(format), stability_format_name(format), unit(format),
                           stability_format_name(format)});
}

std::vector<FormatKind> stability_record_formats() {
  return {FormatKind::fp32, FormatKind::fp16, FormatKind::bf16};
}

std::string stability_records_name(FormatKind records) { return "rec-" + of_kind(records).name(); }

StabilityDatapath stability_records(FormatKind records) {
  StabilityDatapath d{uniform_datapath(NumberFormat::fp64()), stability_records_name(records),
                      unit(NumberFormat::fp64()), "fp64"};
  d.records = records;
  return d;
}

std::vector<StabilityDatapath> stability_rows() {
  std::vector<StabilityDatapath> rows;
  for (const NumberFormat& f : stability_formats())
    rows.push_back(
        {uniform_datapath(f), stability_format_name(f), unit(f), stability_format_name(f)});
  for (FormatKind r : stability_record_formats()) rows.push_back(stability_records(r));
  return rows;
}

StabilityDatapath stability_datapath(const Config& config) {
  StabilityDatapath d{datapath(config), config.format_name(), 0.0, "fp64"};
  d.records = config.memory.record_format;
  d.geometry = config.memory.geometry;
  for (Stage s : kStages) {
    const NumberFormat& f = config.format(s);
    if (unit(f) > d.unit) {
      d.unit = unit(f);
      d.weakest = stability_format_name(f);
    }
  }
  return d;
}

StabilityOutcome run_stability_case(const StabilityCase& c, const StabilityDatapath& d) {
  const Scene scene = load_scene(c.scene_file);
  // The datapath reads the objects as stored; the exact reference the scene as written.
  Config storage;
  storage.memory.record_format = d.records;
  storage.memory.geometry = d.geometry;
  if (c.rom) storage.rom = *c.rom;
  const Scene stored = stored_scene(scene, storage);
  const double u_records = d.records == FormatKind::fp64 ? 0.0 : unit(of_kind(d.records));
  // Exact sin/cos unless the case names a ROM: the cases test the arithmetic, so with a ROM the
  // reference takes the ROM's values (of the angles as written) as exact.
  const SinCosRom rom(c.rom ? *c.rom : RomConfig{});
  const std::vector<PoseSinCos> sincos = rom_lookups(stored, rom);
  const std::unique_ptr<ExactReference> exact =
      c.rom ? std::make_unique<ExactReference>(scene, rom_lookups(scene, rom))
            : std::make_unique<ExactReference>(scene);
  const Datapath& a = d.datapath;
  const double u = d.unit;

  StabilityOutcome o;
  o.case_name = c.name;
  o.format = d.name;
  o.rays = scene.rays.size();
  for (std::size_t r = 0; r < scene.rays.size(); ++r) {
    const NearestHit got = trace_in_datapath(a, stored, sincos, scene.rays[r]);
    const ExactNearestHit want = exact->trace(scene.rays[r]);
    std::string failure;
    if (got.hit != want.hit) {
      failure = describe(r, got, want, got.hit ? "false hit" : "false miss");
    } else if (got.hit) {
      if (!std::isfinite(got.t)) {
        failure = describe(r, got, want, "non-finite t");
      } else if (got.object != want.object && !want.object_tie) {
        failure = describe(r, got, want, "another object");
      } else if (got.object == want.object) {
        if (got.face != want.face && !want.entry_tie)
          failure = describe(r, got, want, "another face");
        const double bound =
            64.0 * u * (std::fabs(want.t) + 1.0) +
            64.0 * u_records *
                stored_scale(scene, scene.objects[static_cast<std::size_t>(want.object)]);
        const double err = std::fabs((got.t - want.t) - want.t_lo);
        o.worst = std::max(o.worst, err / bound);
        if (failure.empty() && !(err <= bound))
          failure = describe(r, got, want, "t beyond the bound");
      }
    }
    if (!failure.empty()) {
      if (o.first_failure.empty()) o.first_failure = failure;
      ++o.failed_rays;
    }
  }
  o.pass = o.failed_rays == 0;
  const auto allows = [&](const std::string& name) {
    return std::find(c.may_fail.begin(), c.may_fail.end(), name) != c.may_fail.end();
  };
  // A configured datapath on stored records may fail where either its arithmetic or its storage
  // may.
  o.allowed = allows(d.weakest) ||
              (d.records != FormatKind::fp64 && allows(stability_records_name(d.records)));
  return o;
}

int stability_command(const StabilityOptions& options, std::ostream& out, std::ostream& err) {
  std::vector<StabilityCase> cases;
  std::vector<StabilityDatapath> datapaths = stability_rows();
  try {
    std::vector<ConfigOverride> sets;
    for (const std::string& text : options.overrides) sets.push_back(parse_override(text));
    if (options.config.empty() && !sets.empty())
      throw InputError("--set " + options.overrides.front(), 0, "--set needs --config");
    cases = load_stability_catalogue(options.catalogue);
    if (!options.config.empty()) {
      StabilityDatapath configured = stability_datapath(load_config(options.config, sets));
      out << "config: " << configured.name << " (bound from its " << configured.weakest << " stage";
      if (configured.records != FormatKind::fp64)
        out << ", on records stored as " << stability_records_name(configured.records);
      out << ")\n";
      configured.name = "config";
      datapaths.push_back(std::move(configured));
    }
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }
  std::ostringstream csv;
  csv << "case,format,rays,failed_rays,result,worst_error_over_bound,allowed\n";
  out << std::left << std::setw(22) << "case" << std::setw(10) << "format" << std::setw(6) << "rays"
      << std::setw(16) << "result"
      << "error/bound\n";
  int unexpected = 0;
  for (const StabilityCase& c : cases) {
    for (const StabilityDatapath& d : datapaths) {
      const StabilityOutcome o = run_stability_case(c, d);
      const char* result = o.pass ? "pass" : o.allowed ? "fail (allowed)" : "FAIL";
      if (!o.pass && !o.allowed) ++unexpected;
      std::ostringstream worst;
      worst << std::setprecision(3) << o.worst;
      out << std::left << std::setw(22) << c.name << std::setw(10) << o.format << std::setw(6)
          << o.rays << std::setw(16) << result << worst.str() << "\n";
      if (!o.pass && !o.allowed) out << "    " << o.first_failure << "\n";
      csv << c.name << "," << o.format << "," << o.rays << "," << o.failed_rays << ","
          << (o.pass ? "pass" : "fail") << "," << worst.str() << "," << (o.allowed ? 1 : 0) << "\n";
    }
  }
  if (!options.out_csv.empty()) write_atomically(options.out_csv, csv.str());
  out << cases.size() << " cases x " << stability_formats().size() << " formats"
      << (options.config.empty() ? " and " : ", ") << stability_record_formats().size()
      << " record formats" << (options.config.empty() ? "" : " and the config's datapath") << ": "
      << unexpected << " unexpected failures\n";
  return unexpected == 0 ? 0 : 3;
}

}  // namespace raycross
