// `raycross stability`: the catalogue of stiff and extreme cases (scenes/stiff/cases.yaml) run
// in every datapath format against the exact reference (high-precision sin/cos), as a table of
// case, format, pass or fail and the worst error against the format's bound.
//
// A ray passes when the datapath agrees with the exact reference on hit or miss, on the nearest
// object (unless the exact reference has a tie there, which the lowest-index rule decides) and
// on the entry face (unless the exact entry faces tie), gives a finite t, and its t is within
// the bound |t - t_exact| <= 64 u (|t_exact| + 1), u = 2^-p the format's unit roundoff (for
// fixed point, 2^-frac_bits): a few dozen roundings, the count on the way to t. A case passes
// when every ray does. A case may name a table ROM (`rom`): the datapath then reads its sin/cos
// there (interpolated ones give non-orthogonal matrices) and the reference is exact on those
// values, so the case measures the arithmetic on that D. Each case lists the formats that may fail
// it and why (the error bound that does not hold there); a failure in any other format is
// unexpected. `--config` adds the configured datapath (per-stage formats, divider) as one more
// column.
//
// Stored records: the rows rec-fp32, rec-fp16 and rec-bf16 run the fp64 datapath on the scene as
// memory.record_format stores it (positions, angles unless ROM indices, and face planes as in
// owned geometry: every value a record can hold; memory/record_layout.h stored_scene) against
// the exact reference on the scene as written. A stored value is off by up to u_r of itself
// (u_r the storage format's unit roundoff), so the object moves by up to u_r |P|, turns by
// u_r |angle| per angle and its planes shift by up to u_r (|n| rho + |d|) / |n|, rho the
// prototype's plane radius (largest |d| / |n|): the entry point moves by a length, whatever t
// is. The bound adds 64 u_r (|P| + rho (2 + sum |angle| pi / 180)) of the hit object to the
// datapath's 64 u (|t_exact| + 1). A case allows such a row to fail under its name
// (`rec-fp16`).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "datapath/number_format.h"
#include "input/config.h"
#include "input/configured_datapath.h"

namespace raycross {

struct StabilityCase {
  std::string name;
  std::string scene_file;  // resolved path
  // A table ROM for the datapath's sin/cos, and the exact reference on its values; none:
  // exact sin/cos for both.
  std::optional<RomConfig> rom;
  std::string what;                   // one line: what the case exercises
  std::vector<std::string> may_fail;  // format names allowed to fail
  std::string why;                    // why those formats may fail
};

struct StabilityOutcome {
  std::string case_name, format;
  std::size_t rays = 0, failed_rays = 0;
  double worst = 0.0;  // largest |t - t_exact| / bound over rays both hit on the same object
  bool pass = false;
  bool allowed = false;       // a failure the case allows for this format
  std::string first_failure;  // what went wrong on the first failing ray
};

// Reads the catalogue; InputError (file:line) for a bad entry or a scene that does not load.
std::vector<StabilityCase> load_stability_catalogue(const std::string& path);

// The formats every case runs in: fp64, fp32, fp16, bf16 and Q20.24 fixed point.
std::vector<NumberFormat> stability_formats();
// The catalogue name of a format ("fixed" for any fixed layout).
std::string stability_format_name(const NumberFormat& format);

StabilityOutcome run_stability_case(const StabilityCase& c, const NumberFormat& format);

// A configured datapath (its stages' formats and its divider; its ROM is the case's) as one more
// column, `config`. Its bound takes u of its least precise stage, and a case allows it to fail
// where it allows that stage's format.
struct StabilityDatapath {
  Datapath datapath;
  std::string name;     // Config::format_name()
  double unit;          // u of the least precise stage
  std::string weakest;  // that stage's format kind, as may_fail names it
  // How the objects are stored (memory.record_format) and which planes that includes; fp64
  // stores the scene as written.
  FormatKind records = FormatKind::fp64;
  GeometryMode geometry = GeometryMode::owned;
};
// The configured datapath, on its configured record format and geometry.
StabilityDatapath stability_datapath(const Config& config);

// The storage formats every case also runs in (fp32, fp16, bf16), on the fp64 datapath.
std::vector<FormatKind> stability_record_formats();
// The row of the fp64 datapath on records stored in `records`: named stability_records_name().
StabilityDatapath stability_records(FormatKind records);
// "rec-fp16": the row's name, and how may_fail names it.
std::string stability_records_name(FormatKind records);
// Every row the command runs without --config: the datapath formats, then the record formats.
std::vector<StabilityDatapath> stability_rows();
StabilityOutcome run_stability_case(const StabilityCase& c, const StabilityDatapath& datapath);

struct StabilityOptions {
  std::string catalogue;               // scenes/stiff/cases.yaml
  std::string out_csv;                 // optional: the table as CSV
  std::string config;                  // optional: also run the cases in this config's datapath
  std::vector<std::string> overrides;  // --set "key=value", applied to `config`
};

// Prints the table; exit status 0 when every failure is an allowed one, 3 otherwise, 2 for
// invalid input.
int stability_command(const StabilityOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
