// sweep.csv: one row per finished point, its swept values then the figures of its stats.json.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep_definition.h"

namespace raycross::sweep_detail {

// The row of a finished point (its stats.json parses), else nullopt.
std::optional<std::string> finished_row(const Sweep& s, const Point& p,
                                        const std::filesystem::path& dir);

// Writes the header and the rows present, atomically.
void write_csv(const std::filesystem::path& path, const Sweep& s,
               const std::vector<std::optional<std::string>>& rows);

}  // namespace raycross::sweep_detail
